//! The `slung` command line: one module per subcommand, each a thin layer over the
//! library.
//!
//! Exit status: 0 when the command did what was asked and every check passed, 1 when it
//! ran but a comparison or check failed (a trace difference, a failed verdict), 2 on any
//! error (bad input, a diverging simulation, an unwritable file).

pub mod diff;
pub mod run;

use clap::{Parser, Subcommand};

/// slung: a validation harness for geometric controllers of quadrotors with slung loads.
#[derive(Debug, Parser)]
#[command(name = "slung", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario on one plant and write DIR/trace.csv and DIR/run.json.
    Run(run::RunArgs),
    /// Compare two traces column by column; exit 1 when they differ.
    Diff(diff::DiffArgs),
}

/// How a command that ran to its end came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Everything asked for was done and every check passed (exit 0).
    Pass,
    /// It ran, but a comparison or check failed (exit 1).
    Fail,
}

impl From<bool> for Verdict {
    fn from(ok: bool) -> Self {
        if ok {
            Verdict::Pass
        } else {
            Verdict::Fail
        }
    }
}

/// Runs the parsed command line; an error is printed by the binary (exit 2).
pub fn execute(cli: Cli) -> Result<Verdict, crate::HarnessError> {
    match cli.command {
        Command::Run(a) => run::execute(a).map(|()| Verdict::Pass),
        Command::Diff(a) => diff::execute(a).map(Verdict::from),
    }
}
