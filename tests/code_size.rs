//! Every source file stays small enough to hold in one's head: no file over 600 lines and no
//! function over 120, outside tests (a file's `#[cfg(test)]` module, the `tests/` and `benches/`
//! folders) — so a reader can find each step where the book says it is and read it whole.

use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 600;
const MAX_FN_LINES: usize = 120;

/// The Rust sources of the crates and the `photon` binary (not their tests or benches).
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The lines before the file's test module.
fn code_lines(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .collect()
}

/// Whether the (trimmed) line starts a function: `fn`, after any visibility and qualifiers.
fn declares_fn(line: &str) -> bool {
    let mut rest = line;
    if let Some(r) = rest.strip_prefix("pub(") {
        rest = r.split_once(')').map_or("", |(_, r)| r).trim_start();
    }
    for q in ["pub ", "const ", "async ", "unsafe "] {
        rest = rest.strip_prefix(q).unwrap_or(rest);
    }
    rest.starts_with("fn ")
}

/// Every function in `lines`: (name, first line, length in lines), counted from its `fn` line
/// to the brace that closes its body.
fn functions(lines: &[&str]) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let t = lines[i].trim_start();
        let is_fn = !t.starts_with("//") && declares_fn(t);
        if !is_fn {
            i += 1;
            continue;
        }
        let name = t
            .split("fn ")
            .nth(1)
            .and_then(|r| r.split(['(', '<']).next())
            .unwrap_or("")
            .to_string();
        let (mut depth, mut opened, mut j) = (0i32, false, i);
        while j < lines.len() {
            // Braces inside string and char literals would miscount: skip those.
            let mut in_str = false;
            let mut prev = ' ';
            for c in lines[j].chars() {
                match c {
                    '"' if prev != '\\' => in_str = !in_str,
                    '{' if !in_str && prev != '\'' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' if !in_str && prev != '\'' => depth -= 1,
                    _ => {}
                }
                prev = c;
            }
            if opened && depth <= 0 {
                break;
            }
            if !opened && lines[j].trim_end().ends_with(';') {
                break;
            }
            j += 1;
        }
        out.push((name, i + 1, j - i + 1));
        i = if opened { j + 1 } else { i + 1 };
    }
    out
}

#[test]
fn no_source_file_or_function_is_too_long() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in [
        "src",
        "crates/photon-core/src",
        "crates/photon-scene/src",
        "crates/photon-app/src",
    ] {
        sources(&root.join(d), &mut files);
    }
    assert!(files.len() > 50, "{} source files", files.len());
    let mut long = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let lines = code_lines(&text);
        let rel = f.strip_prefix(root).unwrap().display().to_string();
        if lines.len() > MAX_FILE_LINES {
            long.push(format!("{rel}: {} lines", lines.len()));
        }
        for (name, at, n) in functions(&lines) {
            if n > MAX_FN_LINES {
                long.push(format!("{rel}:{at}: fn {name} is {n} lines"));
            }
        }
    }
    assert!(
        long.is_empty(),
        "over {MAX_FILE_LINES} lines a file or {MAX_FN_LINES} a function:\n{}",
        long.join("\n")
    );
}

#[test]
fn the_function_counter_counts() {
    let text = "fn a() {\n    let s = \"}\";\n    if x {\n    }\n}\nfn b();\npub(crate) fn c<T>(x: T) -> T {\n    x\n}\n";
    let lines = code_lines(text);
    let f = functions(&lines);
    assert_eq!(
        f,
        vec![
            ("a".to_string(), 1, 5),
            ("b".to_string(), 6, 1),
            ("c".to_string(), 7, 3)
        ]
    );
}
