//! `photon`: the headless renderer (and, later, the visual debugger).
//!
//! `photon render`, `photon info`; the app, `reference`, `compare`, `sweep` and `check` follow in
//! later issues under the same names.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(1)
        }
    }
}
