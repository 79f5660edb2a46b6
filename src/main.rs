//! `photon`: the headless renderer and, with no arguments, the visual debugger.
//!
//! Subcommands: `render`, `info`, `reference`, `compare`, `check`, `sweep`, `view`. Errors go to
//! stderr as `error: …` with exit status 1; with `--json` also as one JSON object on stderr
//! (a scene error with its kind and `file`, `line`, `col`, and under `errors` every error the
//! file has), for scripts.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let json = std::env::args().any(|a| a == "--json");
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if json {
                eprintln!("{}", error_json(&e));
            }
            std::process::ExitCode::from(1)
        }
    }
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
        None => serde_json::json!({"error": {"message": format!("{e:#}"), "kind": "command"}}),
    }
}
