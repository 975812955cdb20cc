//! The `slung` binary: parses arguments, runs the command, reports errors on stderr with
//! a non-zero exit and never a panic on bad input.

use clap::Parser;
use slung_harness::cli::{execute, Cli};

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    match execute(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
