//! The bad-input corpus: every file under `tests/bad-scenes/` is a scene wrong in one way, and
//! `tests/bad-scenes/expected.tsv` says how its error must read — the kind, `file:line:col`
//! (of the scene, or of the mesh file the mistake is in) and words the message must contain.
//! None may panic, and every one must be caught at load.
//!
//! `PRINT_ACTUAL=1 cargo test --test bad_scenes` prints each error as loaded, to write the table.

use photon_core::render::budget::MemoryLimit;
use photon_scene::{LoadOptions, load_file_with};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-scenes")
}

/// The table: scene file → (kind, location, message part).
fn expected() -> BTreeMap<String, (String, String, String)> {
    let text = std::fs::read_to_string(dir().join("expected.tsv")).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(
                f.len(),
                4,
                "expected.tsv: four tab-separated fields in '{l}'"
            );
            (
                f[0].to_string(),
                (f[1].to_string(), f[2].to_string(), f[3].to_string()),
            )
        })
        .collect()
}

#[test]
fn every_bad_scene_is_refused_with_its_kind_and_location() {
    let table = expected();
    let mut files: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".xml"))
        .collect();
    files.sort();
    assert!(files.len() >= 40, "the corpus has {} files", files.len());
    let print = std::env::var_os("PRINT_ACTUAL").is_some();
    // A fixed limit, so the memory cases do not depend on this machine.
    let opts = LoadOptions {
        memory_limit: Some(MemoryLimit::user("8G").unwrap()),
        ..Default::default()
    };
    let mut failures = Vec::new();
    for name in &files {
        let path = dir().join(name);
        let result = std::panic::catch_unwind(|| load_file_with(&path, &opts));
        let err = match result {
            Err(_) => {
                failures.push(format!("{name}: PANICKED"));
                continue;
            }
            Ok(Ok(_)) => {
                failures.push(format!("{name}: loaded without an error"));
                continue;
            }
            Ok(Err(e)) => e,
        };
        // Locations relative to the corpus folder, so the table does not depend on the checkout.
        let file = Path::new(&err.file);
        let shown = file
            .strip_prefix(dir())
            .or_else(|_| file.strip_prefix(dir().canonicalize().unwrap()))
            .map_or_else(|_| err.file.clone(), |p| p.display().to_string());
        let at = format!("{shown}:{}:{}", err.line, err.col);
        if print {
            println!("{name}\t{}\t{at}\t{}", err.kind.name(), err.message);
        }
        let Some((kind, loc, words)) = table.get(name) else {
            failures.push(format!("{name}: not in expected.tsv"));
            continue;
        };
        // Each file is wrong in one way: one error, nothing that follows from it.
        if !err.also.is_empty() {
            failures.push(format!(
                "{name}: {} errors, one wanted:\n{err}",
                err.also.len() + 1
            ));
        }
        if err.kind.name() != kind || &at != loc || !err.message.contains(words.as_str()) {
            failures.push(format!(
                "{name}: got {} at {at}: {}\n   wanted {kind} at {loc}: …{words}…",
                err.kind.name(),
                err.message
            ));
        }
    }
    for name in table.keys() {
        if !files.contains(name) {
            failures.push(format!(
                "expected.tsv names {name}, which is not in the corpus"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The same files through the `photon` command: a located message on stderr and a failing exit
/// status, never a crash.
#[test]
fn the_command_reports_bad_scenes_without_crashing() {
    for name in [
        "syntax-unclosed-element.xml",
        "mesh-nan-vertex.xml",
        "limit-ten-billion-photons.xml",
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_photon"))
            .args(["info"])
            .arg(dir().join(name))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(
            stderr.contains(".xml:") || stderr.contains(".obj:"),
            "{name}: {stderr}"
        );
    }
}

/// With `--json` a script gets the error's kind and location as one JSON object on stderr.
#[test]
fn json_errors_carry_the_kind_and_location() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_photon"))
        .args(["info", "--json"])
        .arg(dir().join("duplicate-id.xml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    let last = stderr.lines().last().unwrap();
    let v: serde_json::Value = serde_json::from_str(last).expect("a JSON object");
    let e = &v["error"];
    assert_eq!(e["kind"], "duplicate");
    assert_eq!((e["line"].as_u64(), e["col"].as_u64()), (Some(9), Some(26)));
    assert!(e["file"].as_str().unwrap().ends_with("duplicate-id.xml"));
    assert_eq!(e["message"], "id 'd' is defined twice");
}

/// A file with five independent mistakes: one load locates all five, in the file's order
/// (the BSDFs with ids are built first, as shapes may use them before they are defined), and
/// `--json` lists them.
#[test]
fn one_load_reports_every_independent_mistake() {
    let path = dir().join("multi/five-mistakes.xml");
    let err = load_file_with(&path, &LoadOptions::default()).unwrap_err();
    let found: Vec<(usize, usize, &str)> =
        err.all().map(|e| (e.line, e.col, e.kind.name())).collect();
    assert_eq!(
        found,
        [
            (11, 9, "unknown-property"),
            (6, 35, "wrong-type"),
            (14, 30, "invalid-value"),
            (17, 12, "unknown-plugin"),
            (18, 14, "unknown-plugin"),
        ],
        "{err}"
    );
    let shown = err.to_string();
    assert_eq!(shown.lines().count(), 6, "five lines and a count: {shown}");
    assert!(shown.ends_with("5 errors"), "{shown}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_photon"))
        .args(["info", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let json: serde_json::Value = stderr
        .lines()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON in {stderr}"));
    let errors = json["error"]["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 5, "{json}");
    assert_eq!(errors[4]["line"], 18);
    assert_eq!(json["error"]["line"], 11);
}
