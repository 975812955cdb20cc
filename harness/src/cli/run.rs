//! `slung run SCENARIO --plant analytic|rapier --out DIR`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use crate::plants::{self, PlantKind};
use crate::run::{controller_for, simulate};
use crate::run_record::{record, write_json_atomic};
use crate::scenario::Scenario;
use crate::trace::TraceWriter;
use crate::HarnessError;

/// Arguments of `slung run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Which plant simulates it.
    #[arg(long, value_enum, default_value = "analytic")]
    pub plant: PlantKind,
    /// Output directory (created if missing).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Never draw a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs it.
pub fn execute(a: RunArgs) -> Result<(), HarnessError> {
    let scenario = Scenario::load(&a.scenario)?;
    std::fs::create_dir_all(&a.out).map_err(|source| HarnessError::Io {
        path: a.out.clone(),
        what: "cannot create the output directory",
        source,
    })?;
    let mut plant = plants::build(a.plant, &scenario).map_err(|e| {
        HarnessError::scenario(&a.scenario, format!("{} plant: {e}", a.plant.name()))
    })?;
    let mut controller = controller_for(&scenario);
    let trace_path = a.out.join("trace.csv");
    let mut trace = TraceWriter::create(&trace_path, &scenario.model)?;
    let progress = !a.quiet && std::io::stderr().is_terminal();
    let model = scenario.model.clone();
    let outcome = simulate(
        &scenario,
        plant.as_mut(),
        controller.as_mut(),
        progress,
        |s, u| trace.write(&model, s, u),
    );
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            let failed = trace.failed_path().display().to_string();
            drop(trace);
            return Err(HarnessError::Other(format!(
                "{}: {} plant: {e}\n(the partial trace is in {failed}; {} was not touched)",
                a.scenario.display(),
                a.plant.name(),
                trace_path.display()
            )));
        }
    };
    let rows = trace.rows();
    trace.finish()?;
    write_json_atomic(
        &a.out.join("run.json"),
        &record(&scenario, a.plant.name(), &outcome, rows),
    )?;
    eprintln!(
        "{}: {} steps on the {} plant in {:.3} s ({:.0}× real time); wrote {} and run.json",
        scenario.name,
        outcome.steps,
        a.plant.name(),
        outcome.wall_seconds,
        scenario.duration / outcome.wall_seconds.max(1e-12),
        trace_path.display()
    );
    Ok(())
}
