//! `slung run SCENARIO --plant analytic|rapier --out DIR`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use crate::assembly::trace::AssemblyTraceWriter;
use crate::assembly::{scenario_kind, AssemblyScenario, ScenarioKind};
use crate::control::control_trace::ControlTraceWriter;
use crate::control::recorded_run::simulate_with_control;
use crate::plants::{self, PlantKind};
use crate::run::instrumented_controller_for;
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
    /// Also write SVG plots of the run to DIR/plots (as `slung plot DIR`).
    #[arg(long)]
    pub plots: bool,
}

/// Runs it.
pub fn execute(a: RunArgs) -> Result<(), HarnessError> {
    if scenario_kind(&a.scenario)? == ScenarioKind::Assembly {
        return execute_assembly(a);
    }
    let scenario = Scenario::load(&a.scenario)?;
    std::fs::create_dir_all(&a.out).map_err(|source| HarnessError::Io {
        path: a.out.clone(),
        what: "cannot create the output directory",
        source,
    })?;
    let mut plant = plants::build(a.plant, &scenario).map_err(|e| {
        HarnessError::scenario(&a.scenario, format!("{} plant: {e}", a.plant.name()))
    })?;
    let trace_path = a.out.join("trace.csv");
    let mut trace = TraceWriter::create(&trace_path, &scenario.model)?;
    // Closed loop: the controller's diagnostics go to control.csv, row by row with the
    // trace (docs/trace-format.md).
    let control_path = a.out.join("control.csv");
    let mut control = match instrumented_controller_for(&scenario) {
        Some(c) => Some(ControlTraceWriter::create(
            &control_path,
            &c.columns(),
            "control trace",
        )?),
        None => {
            // An open-loop run has none; one left by an earlier run here would be stale.
            if control_path.exists() {
                std::fs::remove_file(&control_path).map_err(|source| HarnessError::Io {
                    path: control_path.clone(),
                    what: "cannot remove the stale control trace",
                    source,
                })?;
            }
            None
        }
    };
    let progress = !a.quiet && std::io::stderr().is_terminal();
    let model = scenario.model.clone();
    let outcome = simulate_with_control(&scenario, plant.as_mut(), progress, |s, u, c| {
        trace.write(&model, s, u)?;
        match (control.as_mut(), c) {
            (Some(w), Some(row)) => w.write(row),
            _ => Ok(()),
        }
    });
    let outcome = match outcome {
        Ok((o, _)) => o,
        Err(e) => {
            let failed = trace.failed_path().display().to_string();
            drop(trace);
            drop(control);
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
    let closed_loop = control.is_some();
    if let Some(c) = control {
        c.finish()?;
    }
    write_json_atomic(
        &a.out.join("run.json"),
        &record(&scenario, a.plant.name(), &outcome, rows),
    )?;
    finish(
        &a,
        &scenario.name,
        (outcome.steps, outcome.wall_seconds, scenario.duration),
        &trace_path,
        closed_loop,
    )
}

/// The line a finished run prints, and its plots when asked for. `timing` is (control
/// steps, wall seconds, simulated seconds).
fn finish(
    a: &RunArgs,
    name: &str,
    timing: (usize, f64, f64),
    trace_path: &std::path::Path,
    closed_loop: bool,
) -> Result<(), HarnessError> {
    let (steps, wall, duration) = timing;
    let factor = duration / wall.max(1e-12);
    eprintln!(
        "{name}: {steps} steps on the {} plant in {wall:.3} s ({}× real time); wrote {}{} and run.json",
        a.plant.name(),
        if factor >= 10.0 {
            format!("{factor:.0}")
        } else {
            format!("{factor:.2}")
        },
        trace_path.display(),
        if closed_loop { ", control.csv" } else { "" }
    );
    if a.plots {
        let written = crate::plot::plot_dir(&a.out, None)?;
        eprintln!(
            "wrote {} plots to {}",
            written.len(),
            a.out.join("plots").display()
        );
    }
    Ok(())
}

fn create_out(dir: &std::path::Path) -> Result<(), HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "cannot create the output directory",
        source,
    })
}

/// `slung run` of an assembly scenario (thesis Ch. 4): trace.csv, control.csv (closed
/// loop), run.json and, with `--plots`, the §4.5 panels.
fn execute_assembly(a: RunArgs) -> Result<(), HarnessError> {
    let scenario = AssemblyScenario::load(&a.scenario)?;
    create_out(&a.out)?;
    let mut plant = crate::assembly::build_plant(a.plant, &scenario)?;
    let trace_path = a.out.join("trace.csv");
    let mut trace = AssemblyTraceWriter::create(&trace_path, &scenario.model)?;
    let control_path = a.out.join("control.csv");
    let mut control = match crate::assembly::control_columns(&scenario) {
        Some(cols) => Some(ControlTraceWriter::create(
            &control_path,
            &cols,
            "control trace",
        )?),
        None => {
            if control_path.exists() {
                std::fs::remove_file(&control_path).map_err(|source| HarnessError::Io {
                    path: control_path.clone(),
                    what: "cannot remove the stale control trace",
                    source,
                })?;
            }
            None
        }
    };
    let progress = !a.quiet && std::io::stderr().is_terminal();
    let outcome = crate::assembly::simulate(&scenario, plant.as_mut(), progress, |s, u, c| {
        trace.write(s, u)?;
        match (control.as_mut(), c) {
            (Some(w), Some(row)) => w.write(row),
            _ => Ok(()),
        }
    });
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            let failed = trace.failed_path().display().to_string();
            drop(trace);
            drop(control);
            return Err(HarnessError::Other(format!(
                "{e}\n(the partial trace is in {failed}; {} was not touched)",
                trace_path.display()
            )));
        }
    };
    let rows = trace.rows();
    trace.finish()?;
    let closed_loop = control.is_some();
    if let Some(c) = control {
        c.finish()?;
    }
    write_json_atomic(
        &a.out.join("run.json"),
        &crate::assembly::record::record(&scenario, a.plant.name(), &outcome, rows),
    )?;
    finish(
        &a,
        &scenario.name,
        (outcome.steps, outcome.wall_seconds, scenario.duration),
        &trace_path,
        closed_loop,
    )
}
