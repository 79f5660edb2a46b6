//! `photon`: the headless renderer and, with no arguments, the visual debugger.
//!
//! Subcommands: `render`, `info`, `reference`, `compare`, `check`, `sweep`, `completions`,
//! `view`. Errors go to stderr as `error: …`; with `--json` also as one JSON object on stderr
//! (a scene error with its kind and `file`, `line`, `col`, and under `errors` every error the
//! file has; a usage error with kind `usage`), for scripts. Exit status: 0 done, 1 a runtime
//! error, 2 a usage error, 3 a failed `photon check` ([`cli::EXIT_STATUS`]).

mod cli;

use clap::Parser;
use clap::error::ErrorKind;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Read before parsing, so that an argument error comes out as JSON too.
    let json = std::env::args_os().skip(1).any(|a| a == "--json");
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(e, json),
    };
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if json {
                eprintln!("{}", error_json(&e));
            }
            let failed_check = e.downcast_ref::<cli::CheckFailed>().is_some();
            ExitCode::from(if failed_check { 3 } else { 1 })
        }
    }
}

/// Reports a command line clap refused (exit status 2), or prints the help or version it
/// asked for (0). With `--json`, the error is also one JSON object of kind `usage`.
fn usage_error(e: clap::Error, json: bool) -> ExitCode {
    let asked = matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion);
    if asked || !json {
        // clap's own output and status: help and version on stdout with 0, errors on stderr.
        let _ = e.print();
        return ExitCode::from(if e.use_stderr() { cli::EXIT_USAGE } else { 0 });
    }
    let message = e.render().to_string();
    // The first line without clap's `error: ` (the rest is usage and a hint to --help).
    let first = message
        .lines()
        .next()
        .unwrap_or_default()
        .trim_start_matches("error: ")
        .to_string();
    let v = serde_json::json!({"error": {
        "message": first,
        "kind": "usage",
        "clap_kind": e.kind().to_string(),
        "detail": message.trim_end(),
    }});
    // As for a runtime error: the line for people, then the object (the last line) for scripts.
    eprintln!("error: {first}");
    eprintln!("{v}");
    ExitCode::from(cli::EXIT_USAGE)
}

/// The error as one JSON object: its message and, for a scene error, where and of what kind.
fn error_json(e: &anyhow::Error) -> serde_json::Value {
    let scene = e
        .chain()
        .find_map(|c| c.downcast_ref::<photon_scene::LoadError>());
    let one = |l: &photon_scene::LoadError| {
        serde_json::json!({
            "message": l.message,
            "kind": l.kind.name(),
            "file": l.file,
            "line": l.line,
            "col": l.col,
        })
    };
    match scene {
        // The first error's fields, and every error of the file (the first too) in order.
        Some(l) => {
            let mut first = one(l);
            first["errors"] = l.all().map(one).collect();
            serde_json::json!({ "error": first })
        }
        None => {
            let kind = if e.downcast_ref::<cli::CheckFailed>().is_some() {
                "check"
            } else {
                "command"
            };
            serde_json::json!({"error": {"message": format!("{e:#}"), "kind": kind}})
        }
    }
}
