//! The `slung` binary: parses arguments, runs the command, reports errors on stderr and
//! never panics on bad input. Exit 0: done and passed; 1: a check or comparison failed;
//! 2: an error; 130 / 143: interrupted by SIGINT / SIGTERM (docs/reliability.md).

use clap::Parser;
use slung_harness::cli::{execute, Cli, Verdict};

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    if let Err(e) = slung_harness::interrupt::install() {
        eprintln!("warning: cannot install the SIGINT/SIGTERM handlers: {e}");
    }
    match execute(cli) {
        Ok(Verdict::Pass) => std::process::ExitCode::SUCCESS,
        Ok(Verdict::Fail) => std::process::ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
