//! `slung run SCENARIO --plant analytic|rapier[,…] --out DIR [--replay]`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use slung_controllers::Controller;
use slung_plant::Plant;

use crate::atomic_csv::TableFormat;
use crate::control::control_trace::ControlTraceWriter;
use crate::output_budget::{OutputLimit, PlannedFile, DEFAULT_MAX_OUTPUT};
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
    /// Refuse a run whose output could exceed this size (`1GiB`, `500MB`, … or `none`);
    /// the free space of DIR's file system is always a limit.
    #[arg(long, default_value = DEFAULT_MAX_OUTPUT)]
    pub max_output: OutputLimit,
    /// Also write DIR/replay.html, a 3-D replay of the run(s), the first plant drawn
    /// solid (as `slung replay`).
    #[arg(long)]
    pub replay: bool,
    /// The replay's frame budget: at most this many frames per simulated second.
    #[arg(long, default_value_t = DEFAULT_FPS, requires = "replay")]
    pub fps: f64,
    /// How the trace (and control trace) are written: `csv` (DIR/trace.csv) or
    /// `parquet` (DIR/trace.parquet, the same columns, bit for bit; `slung diff`,
    /// `plot` and `replay` read either).
    #[arg(long, value_enum, default_value = "csv")]
    pub format: TableFormat,
}

/// What [`write_run`] wrote.
#[derive(Clone, Debug)]
pub struct RunWritten {
    /// Control steps taken.
    pub steps: usize,
    /// Wall time of the loop and of writing every row until the files are in place, s.
    pub wall_seconds: f64,
    /// The trace.
    pub trace: PathBuf,
    /// True when a control.csv was written (a closed loop).
    pub closed_loop: bool,
}

/// Where a run writes and how: its directory, the plant's name, a progress bar, the
/// output limit, and what to add to its run record.
#[derive(Clone, Debug)]
pub struct RunOutput<'a> {
    /// The scenario file, named in messages.
    pub source: &'a Path,
    /// The plant's name in the record and messages.
    pub plant_name: &'a str,
    /// The output directory.
    pub out: &'a Path,
    /// Draw a progress bar.
    pub progress: bool,
    /// The output limit ([`crate::output_budget`]).
    pub max_output: OutputLimit,
    /// Merged into the run record's top level when given.
    pub extra: Option<serde_json::Value>,
}

/// Runs `scenario` on `plant` and writes `out`/trace.csv, control.csv (closed loop) and
/// run.json. Refused before it starts when its output could exceed the limit or the free
/// space; a run that does not finish keeps its rows as `*.failed.csv` with
/// `run.failed.json` ([`failed_run`]).
pub fn write_run(
    scenario: &dyn Scenario,
    plant: &mut dyn Plant,
    o: &RunOutput<'_>,
) -> Result<RunWritten, HarnessError> {
    let mut controller = scenario.controller();
    write_run_with(scenario, plant, controller.as_mut(), o)
}

/// [`write_run`] with a controller other than the scenario's own: one written outside
/// this workspace (the Python package, `python/`, steps a Python controller through it),
/// so that its run writes the same files the same way. `o.extra` should then say which
/// controller flew, as the run record otherwise describes the scenario's.
pub fn write_run_with(
    scenario: &dyn Scenario,
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    o: &RunOutput<'_>,
) -> Result<RunWritten, HarnessError> {
    write_run_as(scenario, plant, controller, o, TableFormat::Csv)
}

/// [`write_run_with`] writing the trace and control trace as `format`: trace.csv or
/// trace.parquet (control.csv or control.parquet). When the run succeeds, the trace and
/// control trace of the other format that an earlier run left in the directory are
/// removed, as they would no longer belong to its run.json.
pub fn write_run_as(
    scenario: &dyn Scenario,
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    o: &RunOutput<'_>,
    format: TableFormat,
) -> Result<RunWritten, HarnessError> {
    create_out(o.out)?;
    let ext = format.extension();
    let trace_path = o.out.join(format!("trace.{ext}"));
    let control_path = o.out.join(format!("control.{ext}"));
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
    crate::output_budget::check(o.out, &planned, o.max_output)
        .map_err(|e| HarnessError::scenario(o.source, e.to_string()))?;
    let mut trace = TraceWriter::create_as(&trace_path, scenario.system(), format)?;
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
        Some(ControlTraceWriter::create_as(
            &control_path,
            &columns,
            format,
        )?)
    };
    let started = std::time::Instant::now();
    let outcome = simulate(&grid, plant, controller, o.progress, |s, u, c| {
        trace.write(s, u)?;
        match (control.as_mut(), c) {
            (Some(w), Some(row)) => w.write(row),
            _ => Ok(()),
        }
    });
    let mut outcome = match outcome {
        Ok(o) => o,
        Err(e) => return Err(failed_run(scenario, o, e, trace, control, &trace_path)),
    };
    let rows = trace.rows();
    trace.finish()?;
    let closed_loop = control.is_some();
    if let Some(c) = control {
        c.finish()?;
    }
    // What the user waits for: the loop and every row on disk.
    outcome.wall_seconds = started.elapsed().as_secs_f64();
    let mut value = record(scenario, o.plant_name, &outcome, rows);
    if let (serde_json::Value::Object(v), Some(serde_json::Value::Object(x))) =
        (&mut value, o.extra.clone())
    {
        v.extend(x);
    }
    write_json_atomic(&o.out.join("run.json"), &value)?;
    let other = match format {
        TableFormat::Csv => TableFormat::Parquet,
        TableFormat::Parquet => TableFormat::Csv,
    }
    .extension();
    for stale in ["trace", "control"] {
        let path = o.out.join(format!("{stale}.{other}"));
        if path.exists() {
            std::fs::remove_file(&path).map_err(|source| HarnessError::Io {
                path: path.clone(),
                what: "cannot remove the stale trace of the other format",
                source,
            })?;
        }
    }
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
        let mut plant = scenario.build_plant(*kind)?;
        let mut controller = scenario.controller();
        let w = write_run_as(
            scenario,
            plant.as_mut(),
            controller.as_mut(),
            &RunOutput {
                source: &a.scenario,
                plant_name: kind.name(),
                out: dir,
                progress: !a.quiet && std::io::stderr().is_terminal(),
                max_output: a.max_output,
                extra: None,
            },
            a.format,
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
        note!("{}", crate::cli::replay::describe(&s));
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
    note!(
        "{name}: {steps} steps on the {plant} plant in {wall:.3} s ({}× real time); wrote {}{} and run.json",
        if factor >= 10.0 {
            format!("{factor:.0}")
        } else {
            format!("{factor:.2}")
        },
        trace_path.display(),
        if closed_loop {
            format!(", control.{}", a.format.extension())
        } else {
            String::new()
        }
    );
    if a.plots {
        let written = crate::plot::plot_dir(dir, None)?;
        note!(
            "wrote {} plots to {}",
            written.len(),
            dir.join("plots").display()
        );
    }
    Ok(())
}

/// What a run that did not finish leaves and says: the rows written so far as
/// `trace.failed.csv` (and `control.failed.csv`), `run.failed.json` with the error, the
/// earlier complete outputs untouched and no hidden partial file. An interruption keeps
/// its own error, so that the process exits 130 / 143.
fn failed_run(
    scenario: &dyn Scenario,
    o: &RunOutput<'_>,
    error: HarnessError,
    trace: TraceWriter,
    control: Option<ControlTraceWriter>,
    trace_path: &Path,
) -> HarnessError {
    let rows = trace.rows();
    let trace_failed = trace.failed_path().to_path_buf();
    let control_failed = control.as_ref().map(|c| c.failed_path().to_path_buf());
    // Each writer moves its rows to its `.failed.csv` (`.failed.parquet`).
    let trace_whole = trace.keep_failed();
    let control_whole = control.is_none_or(|c| c.keep_failed());
    let whole = trace_whole && control_whole;
    let mut kept = if whole {
        format!("{rows} trace rows in {}", trace_failed.display())
    } else {
        format!(
            "what reached the disk of {rows} trace rows in {}",
            trace_failed.display()
        )
    };
    if let Some(c) = &control_failed {
        kept.push_str(&format!(" and {}", c.display()));
    }
    if !whole {
        kept.push_str(if trace_failed.extension().is_some_and(|e| e == "parquet") {
            " (a write failed, so the file is cut short: a Parquet file without its footer, which readers cannot open)"
        } else {
            " (a write failed, so the file is cut short: its last line may be incomplete)"
        });
    }
    let interrupted = matches!(error, HarnessError::Interrupted { .. });
    let record = serde_json::json!({
        "slung_version": env!("CARGO_PKG_VERSION"),
        "plant": o.plant_name,
        "scenario": scenario.resolved_json(),
        "status": if interrupted { "interrupted" } else { "failed" },
        "error": error.to_string(),
        "trace_rows": rows,
        // False when a write failed: the kept files hold only what fit.
        "kept_whole": whole,
        "kept": {
            "trace": trace_failed.display().to_string(),
            "control": control_failed.as_ref().map(|c| c.display().to_string()),
        },
    });
    let record_path = o.out.join("run.failed.json");
    if let Err(e) = write_json_atomic(&record_path, &record) {
        kept.push_str(&format!(" (and {e})"));
    } else {
        kept.push_str(&format!(", the record in {}", record_path.display()));
    }
    let untouched = if trace_path.exists() {
        format!("{} was not touched", trace_path.display())
    } else {
        format!("there was no earlier {}", trace_path.display())
    };
    match error {
        e @ HarnessError::Interrupted { .. } => {
            note!("{}: {e}; kept {kept}; {untouched}", o.source.display());
            e
        }
        e => HarnessError::Other(format!(
            "{}: {} plant: {e}\n(kept {kept}; {untouched})",
            o.source.display(),
            o.plant_name,
        )),
    }
}

fn create_out(dir: &Path) -> Result<(), HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "cannot create the output directory",
        source,
    })
}
