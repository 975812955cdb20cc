//! `slung run SCENARIO --plant analytic|rapier --out DIR`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use crate::control::control_trace::ControlTraceWriter;
use crate::plants::PlantKind;
use crate::run::simulate;
use crate::run_record::{record, write_json_atomic};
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
    let scenario = crate::load_scenario(&a.scenario)?;
    let scenario = scenario.as_ref();
    create_out(&a.out)?;
    let mut plant = scenario.build_plant(a.plant)?;
    let mut controller = scenario.controller();
    let trace_path = a.out.join("trace.csv");
    let mut trace = TraceWriter::create(&trace_path, scenario.system())?;
    // Closed loop: the controller's diagnostics go to control.csv, row by row with the
    // trace (docs/trace-format.md).
    let control_path = a.out.join("control.csv");
    let columns = controller.diagnostic_columns();
    let mut control = if columns.is_empty() {
        // An open-loop run has none; one left by an earlier run here would be stale.
        if control_path.exists() {
            std::fs::remove_file(&control_path).map_err(|source| HarnessError::Io {
                path: control_path.clone(),
                what: "cannot remove the stale control trace",
                source,
            })?;
        }
        None
    } else {
        Some(ControlTraceWriter::create(
            &control_path,
            &columns,
            "control trace",
        )?)
    };
    let progress = !a.quiet && std::io::stderr().is_terminal();
    let outcome = simulate(
        &scenario.grid(),
        plant.as_mut(),
        controller.as_mut(),
        progress,
        |s, u, c| {
            trace.write(s, u)?;
            match (control.as_mut(), c) {
                (Some(w), Some(row)) => w.write(row),
                _ => Ok(()),
            }
        },
    );
    let outcome = match outcome {
        Ok(o) => o,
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
        &record(scenario, a.plant.name(), &outcome, rows),
    )?;
    finish(
        &a,
        scenario.name(),
        (outcome.steps, outcome.wall_seconds, scenario.duration()),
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
