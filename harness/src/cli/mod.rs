//! The `slung` command line: one module per subcommand, each a thin layer over the
//! library.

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
}

/// Runs the parsed command line; the error is printed by the binary.
pub fn execute(cli: Cli) -> Result<(), crate::HarnessError> {
    match cli.command {
        Command::Run(a) => run::execute(a),
    }
}
