//! The `slung` command line: one module per subcommand, each a thin layer over the
//! library.
//!
//! Exit status: 0 when the command did what was asked and every check passed, 1 when it
//! ran but a comparison or check failed (a trace difference, a failed verdict), 2 on any
//! error (bad input, a diverging simulation, an unwritable file).

#[macro_use]
mod output;

pub mod bench;
pub mod check_gains;
pub mod check_model;
pub mod crossval;
pub mod diff;
pub mod export;
pub mod model;
pub mod plot;
pub mod replay;
pub mod roa;
pub mod run;
pub mod sweep;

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
    /// Cross-validate the engine plant against the analytic plant; exit 1 on a failed check.
    Crossval(crossval::CrossvalArgs),
    /// Load a URDF vehicle, validate it and print the model the plants simulate.
    CheckModel(check_model::CheckModelArgs),
    /// Write a vehicle (a thesis preset or explicit values, a cable of n links) as URDF.
    Model(Box<model::ModelArgs>),
    /// Check the stability conditions of a scenario's controller (Props. 2.2, 2.3; the
    /// eigenvalues of the cable controller's closed loop); exit 1 when one fails.
    CheckGains(check_gains::CheckGainsArgs),
    /// Write SVG plots of a run directory (trace.csv, control.csv) after the thesis figures.
    Plot(plot::PlotArgs),
    /// Time scenarios end to end (as `slung run`) beside the plant and controller alone.
    Bench(bench::BenchArgs),
    /// Write a 3-D replay of run directories of one model as one self-contained HTML page.
    Replay(replay::ReplayArgs),
    /// Run a scenario over grids and random draws of initial conditions, model errors and
    /// disturbances; write the outcome table (or `sweep merge` shard tables).
    Sweep(sweep::SweepArgs),
    /// Map where a controller converges over a 2-D slice (a sweep of two grids), with the
    /// thesis' proved domain; exit 1 when a case inside it did not converge.
    Roa(roa::RoaArgs),
    /// Write a vehicle or assembly for another engine: MJCF, or URDF for MuJoCo, Drake or
    /// PyBullet.
    Export(export::ExportArgs),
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
        Command::Crossval(a) => crossval::execute(a).map(Verdict::from),
        Command::CheckModel(a) => check_model::execute(a).map(|()| Verdict::Pass),
        Command::Model(a) => model::execute(*a).map(|()| Verdict::Pass),
        Command::CheckGains(a) => check_gains::execute(a).map(Verdict::from),
        Command::Plot(a) => plot::execute(a).map(|()| Verdict::Pass),
        Command::Bench(a) => bench::execute(a).map(|()| Verdict::Pass),
        Command::Replay(a) => replay::execute(a).map(|()| Verdict::Pass),
        Command::Sweep(a) => sweep::execute(a).map(|()| Verdict::Pass),
        Command::Roa(a) => roa::execute(a),
        Command::Export(a) => export::execute(a).map(|()| Verdict::Pass),
    }
}
