//! The `slung` binary: parses arguments, runs the command, reports errors on stderr and
//! never panics on bad input. Exit 0: done and passed; 1: a check or comparison failed;
//! 2: an error; 130 / 143: interrupted by SIGINT / SIGTERM; 141: standard output was
//! closed by its reader (docs/reliability.md).

use std::io::Write;

use clap::Parser;
use slung_harness::cli::{execute, Cli, Verdict};

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    if let Err(e) = slung_harness::interrupt::install() {
        // Writes to standard error ignore a failure: there is nowhere left to report it.
        let _ = writeln!(
            std::io::stderr(),
            "warning: cannot install the SIGINT/SIGTERM handlers: {e}"
        );
    }
    match execute(cli) {
        Ok(Verdict::Pass) => std::process::ExitCode::SUCCESS,
        Ok(Verdict::Fail) => std::process::ExitCode::from(1),
        Err(e) => {
            // A closed standard output is the reader's choice (`| head`), not an error to
            // report.
            if !matches!(e, slung_harness::HarnessError::OutputClosed) {
                let _ = writeln!(std::io::stderr(), "error: {e}");
            }
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
