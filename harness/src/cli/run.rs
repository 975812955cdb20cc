//! `slung run SCENARIO --plant analytic|rapier[,…] --out DIR [--replay]`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use slung_plant::Plant;

use crate::control::control_trace::ControlTraceWriter;
use crate::plants::PlantKind;
use crate::replay::{ReplayOptions, DEFAULT_FPS};
use crate::run::simulate;
use crate::run_record::{record, write_json_atomic};
use crate::trace::TraceWriter;
use crate::{HarnessError, Scenario};

/// Arguments of `slung run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Which plant simulates it; several (`--plant analytic,rapier`) run one after the
    /// other, each into DIR/<plant>/.
    #[allow(rustdoc::invalid_html_tags)] // the text is the `--help` line, shown as written
    #[arg(long, value_enum, value_delimiter = ',', default_value = "analytic")]
    pub plant: Vec<PlantKind>,
    /// Output directory (created if missing).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Never draw a progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Also write SVG plots of the run to DIR/plots (as `slung plot DIR`).
    #[arg(long)]
    pub plots: bool,
    /// Also write DIR/replay.html, a 3-D replay of the run(s), the first plant drawn
    /// solid (as `slung replay`).
    #[arg(long)]
    pub replay: bool,
    /// The replay's frame budget: at most this many frames per simulated second.
    #[arg(long, default_value_t = DEFAULT_FPS, requires = "replay")]
    pub fps: f64,
}

/// What [`write_run`] wrote.
#[derive(Clone, Debug)]
pub struct RunWritten {
    /// Control steps taken.
    pub steps: usize,
    /// Wall time of the loop, s.
    pub wall_seconds: f64,
    /// The trace.
    pub trace: PathBuf,
    /// True when a control.csv was written (a closed loop).
    pub closed_loop: bool,
}

/// Runs `scenario` (read from `source`) on `plant`, named `plant_name`, and writes
/// `out`/trace.csv, control.csv (closed loop) and run.json, with `extra` merged into
/// the run record's top level when given.
pub fn write_run(
    scenario: &dyn Scenario,
    source: &Path,
    plant: &mut dyn Plant,
    plant_name: &str,
    out: &Path,
    progress: bool,
    extra: Option<serde_json::Value>,
) -> Result<RunWritten, HarnessError> {
    create_out(out)?;
    let mut controller = scenario.controller();
    let trace_path = out.join("trace.csv");
    let mut trace = TraceWriter::create(&trace_path, scenario.system())?;
    // Closed loop: the controller's diagnostics go to control.csv, row by row with the
    // trace (docs/trace-format.md).
    let control_path = out.join("control.csv");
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
    let outcome = simulate(
        &scenario.grid(),
        plant,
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
                "{}: {plant_name} plant: {e}\n(the partial trace is in {failed}; {} was not touched)",
                source.display(),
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
    let mut value = record(scenario, plant_name, &outcome, rows);
    if let (serde_json::Value::Object(v), Some(serde_json::Value::Object(x))) = (&mut value, extra)
    {
        v.extend(x);
    }
    write_json_atomic(&out.join("run.json"), &value)?;
    Ok(RunWritten {
        steps: outcome.steps,
        wall_seconds: outcome.wall_seconds,
        trace: trace_path,
        closed_loop,
    })
}

/// Runs it.
pub fn execute(a: RunArgs) -> Result<(), HarnessError> {
    let scenario = crate::load_scenario(&a.scenario)?;
    let scenario = scenario.as_ref();
    for (i, k) in a.plant.iter().enumerate() {
        if a.plant[..i].contains(k) {
            return Err(HarnessError::Other(format!(
                "--plant: `{}` is listed twice",
                k.name()
            )));
        }
    }
    // One plant writes into DIR itself, as always; several into DIR/<plant>/ each.
    let dirs: Vec<PathBuf> = if a.plant.len() == 1 {
        vec![a.out.clone()]
    } else {
        a.plant.iter().map(|k| a.out.join(k.name())).collect()
    };
    if a.replay {
        // Checked before simulating, not after minutes of it.
        ReplayOptions {
            fps: a.fps,
            interpolate: false,
        }
        .check()?;
    }
    for (kind, dir) in a.plant.iter().zip(&dirs) {
        create_out(dir)?;
        let mut plant = scenario.build_plant(*kind)?;
        let progress = !a.quiet && std::io::stderr().is_terminal();
        let w = write_run(
            scenario,
            &a.scenario,
            plant.as_mut(),
            kind.name(),
            dir,
            progress,
            None,
        )?;
        finish(
            &a,
            kind.name(),
            dir,
            scenario.name(),
            (w.steps, w.wall_seconds, scenario.duration()),
            &w.trace,
            w.closed_loop,
        )?;
    }
    if a.replay {
        let s = crate::replay::write(
            &dirs,
            &a.out.join("replay.html"),
            &ReplayOptions {
                fps: a.fps,
                interpolate: false,
            },
        )?;
        eprintln!("{}", crate::cli::replay::describe(&s));
    }
    Ok(())
}

/// The line a finished run prints, and its plots when asked for. `timing` is (control
/// steps, wall seconds, simulated seconds).
fn finish(
    a: &RunArgs,
    plant: &str,
    dir: &Path,
    name: &str,
    timing: (usize, f64, f64),
    trace_path: &Path,
    closed_loop: bool,
) -> Result<(), HarnessError> {
    let (steps, wall, duration) = timing;
    let factor = duration / wall.max(1e-12);
    eprintln!(
        "{name}: {steps} steps on the {plant} plant in {wall:.3} s ({}× real time); wrote {}{} and run.json",
        if factor >= 10.0 {
            format!("{factor:.0}")
        } else {
            format!("{factor:.2}")
        },
        trace_path.display(),
        if closed_loop { ", control.csv" } else { "" }
    );
    if a.plots {
        let written = crate::plot::plot_dir(dir, None)?;
        eprintln!(
            "wrote {} plots to {}",
            written.len(),
            dir.join("plots").display()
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
