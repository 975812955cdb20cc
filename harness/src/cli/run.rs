//! `slung run SCENARIO --plant analytic|rapier --out DIR`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;

use crate::control::control_trace::ControlTraceWriter;
use crate::output_budget::{OutputLimit, PlannedFile, DEFAULT_MAX_OUTPUT};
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
    /// Refuse a run whose output could exceed this size (`1GiB`, `500MB`, … or `none`);
    /// the free space of DIR's file system is always a limit.
    #[arg(long, default_value = DEFAULT_MAX_OUTPUT)]
    pub max_output: OutputLimit,
}

/// Runs it.
pub fn execute(a: RunArgs) -> Result<(), HarnessError> {
    let line = run(&a)?;
    eprintln!("{line}");
    plots(&a)
}

/// Runs it without printing (`slung bench`).
pub fn execute_quietly(a: RunArgs) -> Result<(), HarnessError> {
    run(&a).map(|_| ())
}

/// The run itself; returns the line a finished run prints.
fn run(a: &RunArgs) -> Result<String, HarnessError> {
    let scenario = crate::load_scenario(&a.scenario)?;
    let scenario = scenario.as_ref();
    create_out(&a.out)?;
    let mut plant = scenario.build_plant(a.plant)?;
    let mut controller = scenario.controller();
    let trace_path = a.out.join("trace.csv");
    let control_path = a.out.join("control.csv");
    let columns = controller.diagnostic_columns();
    let grid = scenario.grid();
    let rows = (grid.steps / grid.output_every) as u64 + 1;
    let mut planned = vec![PlannedFile {
        path: trace_path.clone(),
        rows,
        columns: crate::trace::columns(scenario.system()).len() as u64,
    }];
    if !columns.is_empty() {
        planned.push(PlannedFile {
            path: control_path.clone(),
            rows,
            columns: columns.len() as u64,
        });
    }
    crate::output_budget::check(&a.out, &planned, a.max_output)
        .map_err(|e| HarnessError::scenario(&a.scenario, e.to_string()))?;
    let mut trace = TraceWriter::create(&trace_path, scenario.system())?;
    // Closed loop: the controller's diagnostics go to control.csv, row by row with the
    // trace (docs/trace-format.md).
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
        Some(ControlTraceWriter::create(&control_path, &columns)?)
    };
    let progress = !a.quiet && std::io::stderr().is_terminal();
    let started = std::time::Instant::now();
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
    let mut outcome = match outcome {
        Ok(o) => o,
        Err(e) => return Err(failed_run(a, scenario, e, trace, control)),
    };
    let rows = trace.rows();
    trace.finish()?;
    let closed_loop = control.is_some();
    if let Some(c) = control {
        c.finish()?;
    }
    // What the user waits for: the loop and every row on disk.
    outcome.wall_seconds = started.elapsed().as_secs_f64();
    write_json_atomic(
        &a.out.join("run.json"),
        &record(scenario, a.plant.name(), &outcome, rows),
    )?;
    let (steps, wall, duration) = (outcome.steps, outcome.wall_seconds, scenario.duration());
    let factor = duration / wall.max(1e-12);
    Ok(format!(
        "{}: {steps} steps on the {} plant in {wall:.3} s ({}× real time); wrote {}{} and run.json",
        scenario.name(),
        a.plant.name(),
        if factor >= 10.0 {
            format!("{factor:.0}")
        } else {
            format!("{factor:.2}")
        },
        trace_path.display(),
        if closed_loop { ", control.csv" } else { "" }
    ))
}

/// The plots of a finished run, when asked for.
fn plots(a: &RunArgs) -> Result<(), HarnessError> {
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

/// What a run that did not finish leaves and says: the rows written so far as
/// `trace.failed.csv` (and `control.failed.csv`), `run.failed.json` with the error, the
/// earlier complete outputs untouched and no hidden partial file. An interruption keeps
/// its own error, so that the process exits 130 / 143.
fn failed_run(
    a: &RunArgs,
    scenario: &dyn crate::Scenario,
    error: HarnessError,
    trace: TraceWriter,
    control: Option<ControlTraceWriter>,
) -> HarnessError {
    let rows = trace.rows();
    let trace_failed = trace.failed_path().to_path_buf();
    let control_failed = control.as_ref().map(|c| c.failed_path().to_path_buf());
    // Dropped unfinished, each writer moves its rows to its `.failed.csv`.
    drop(trace);
    drop(control);
    let mut kept = format!("{rows} trace rows in {}", trace_failed.display());
    if let Some(c) = &control_failed {
        kept.push_str(&format!(" and {}", c.display()));
    }
    let record = serde_json::json!({
        "slung_version": env!("CARGO_PKG_VERSION"),
        "plant": a.plant.name(),
        "scenario": scenario.resolved_json(),
        "status": if matches!(error, HarnessError::Interrupted { .. }) { "interrupted" } else { "failed" },
        "error": error.to_string(),
        "trace_rows": rows,
        "kept": {
            "trace": trace_failed.display().to_string(),
            "control": control_failed.as_ref().map(|c| c.display().to_string()),
        },
    });
    let record_path = a.out.join("run.failed.json");
    if let Err(e) = write_json_atomic(&record_path, &record) {
        kept.push_str(&format!(" (and {e})"));
    } else {
        kept.push_str(&format!(", the record in {}", record_path.display()));
    }
    let untouched = format!("{} was not touched", a.out.join("trace.csv").display());
    match error {
        e @ HarnessError::Interrupted { .. } => {
            eprintln!("{}: {e}; kept {kept}; {untouched}", a.scenario.display());
            e
        }
        e => HarnessError::Other(format!(
            "{}: {} plant: {e}\n(kept {kept}; {untouched})",
            a.scenario.display(),
            a.plant.name(),
        )),
    }
}

fn create_out(dir: &std::path::Path) -> Result<(), HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "cannot create the output directory",
        source,
    })
}
