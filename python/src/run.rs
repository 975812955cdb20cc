//! Runs, cross-validations, traces and their comparison, as `slung run`, `slung
//! crossval`, `slung diff` do them; the GIL released whenever no Python is running.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use slung_controllers::Controller;
use slung_harness::atomic_csv::TableFormat;
use slung_harness::cli::run::{write_run_as, RunOutput};
use slung_harness::output_budget::{OutputLimit, DEFAULT_MAX_OUTPUT};
use slung_harness::plants::PlantKind;
use slung_harness::run::simulate;
use slung_harness::trace_diff::{diff as trace_diff, DiffOptions};
use slung_harness::trace_read::Trace;
use slung_harness::{trace, HarnessError};

use crate::controller::{step_function, PythonController};
use crate::errors::{self, Phase};
use crate::scenario::ScenarioPy;

fn plant_kind(name: &str) -> PyResult<PlantKind> {
    match name {
        "analytic" => Ok(PlantKind::Analytic),
        "rapier" => Ok(PlantKind::Rapier),
        other => Err(PyValueError::new_err(format!(
            "plant: expected \"analytic\" or \"rapier\", got {other:?}"
        ))),
    }
}

fn table_format(name: &str) -> PyResult<TableFormat> {
    match name {
        "csv" => Ok(TableFormat::Csv),
        "parquet" => Ok(TableFormat::Parquet),
        other => Err(PyValueError::new_err(format!(
            "format: expected \"csv\" or \"parquet\", got {other:?}"
        ))),
    }
}

fn table<'py>(py: Python<'py>, rows: &[Vec<f64>], width: usize) -> PyResult<Bound<'py, PyAny>> {
    let data: Vec<f64> = rows.iter().flatten().copied().collect();
    let a = Array2::from_shape_vec((rows.len(), width), data)
        .map_err(|e| PyValueError::new_err(format!("trace rows of unequal length: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Why a run failed: the harness's error, where, and a Python controller's exception.
type Failed = (HarnessError, Phase, Option<PyErr>);

/// What a run gives back before it is turned into Python objects.
struct Ran {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
    steps: usize,
    wall_seconds: f64,
    controller: String,
}

/// Runs `scenario` on `plant`, flown by `controller` (a callable or an object with
/// `step(t, state) -> inputs`) or by the scenario's own controller when None; with `out`,
/// writes trace.csv, control.csv (the scenario's closed loop) and run.json there as
/// `slung run` does (trace.parquet and control.parquet with `format = "parquet"`).
/// Returns (columns, rows as an array, a dict about the run).
#[pyfunction]
#[pyo3(signature = (scenario, plant = "analytic", controller = None, out = None, format = "csv"))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: PyRef<'py, ScenarioPy>,
    plant: &str,
    controller: Option<Bound<'py, PyAny>>,
    out: Option<PathBuf>,
    format: &str,
) -> PyResult<(Vec<String>, Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let kind = plant_kind(plant)?;
    let format = table_format(format)?;
    let step = controller.as_ref().map(step_function).transpose()?;
    let name = match &controller {
        Some(c) => format!("python:{}", c.get_type().qualname()?),
        None => String::new(),
    };
    let sc = scenario.inner.clone();
    let out_dir = out.clone();
    let max_output: OutputLimit = DEFAULT_MAX_OUTPUT
        .parse::<OutputLimit>()
        .map_err(PyValueError::new_err)?;
    // The whole run without the GIL; a Python controller takes it for its own calls.
    let ran = py.detach(move || -> Result<Ran, Box<Failed>> {
        let setup = |e| Box::new((e, Phase::Setup, None));
        let mut plant = sc.build_plant(kind).map_err(setup)?;
        let system = Arc::new(sc.system().clone());
        let mut python = step.map(|s| PythonController::new(s, name.clone(), system.clone()));
        let mut own = None;
        let ctrl: &mut dyn Controller = match python.as_mut() {
            Some(c) => c,
            None => own.insert(sc.controller()).as_mut(),
        };
        let controller_name = ctrl.name().to_owned();
        let columns = trace::columns(&system);
        let result = match &out {
            Some(dir) => {
                let extra = (!name.is_empty()).then(
                    || serde_json::json!({ "controller": { "kind": "python", "name": name } }),
                );
                write_run_as(
                    sc.as_ref(),
                    plant.as_mut(),
                    ctrl,
                    &RunOutput {
                        source: sc.path(),
                        plant_name: kind.name(),
                        out: dir,
                        progress: false,
                        max_output,
                        extra,
                    },
                    format,
                )
                .and_then(|w| {
                    let t = Trace::read(&w.trace)?;
                    Ok((t.rows, w.steps, w.wall_seconds))
                })
            }
            None => {
                let mut rows = Vec::new();
                let mut row = Vec::with_capacity(columns.len());
                simulate(&sc.grid(), plant.as_mut(), ctrl, false, |s, u, _| {
                    row.clear();
                    trace::row(&system, s, u, &mut row);
                    rows.push(row.clone());
                    Ok(())
                })
                .map(|o| (rows, o.steps, o.wall_seconds))
            }
        };
        match result {
            Ok((rows, steps, wall_seconds)) => Ok(Ran {
                columns,
                rows,
                steps,
                wall_seconds,
                controller: controller_name,
            }),
            Err(e) => Err(Box::new((
                e,
                Phase::Simulation,
                python.and_then(|c| c.error),
            ))),
        }
    });
    let ran = match ran.map_err(|b| *b) {
        Ok(r) => r,
        // The Python controller's own exception (or the ValueError of its return value)
        // is raised as it was; the harness's error stays in its notes.
        Err((_, _, Some(python))) => return Err(python),
        Err((e, phase, None)) => return Err(errors::harness(e, phase, None)),
    };
    let info = PyDict::new(py);
    info.set_item("scenario", scenario.inner.name())?;
    info.set_item("plant", kind.name())?;
    info.set_item("controller", &ran.controller)?;
    info.set_item("steps", ran.steps)?;
    info.set_item("wall_seconds", ran.wall_seconds)?;
    info.set_item(
        "real_time_factor",
        scenario.inner.duration() / ran.wall_seconds.max(1e-12),
    )?;
    if let Some(dir) = &out_dir {
        info.set_item("out", dir)?;
    }
    let width = ran.columns.len();
    Ok((ran.columns, table(py, &ran.rows, width)?, info))
}

/// Reads a trace CSV: (columns, rows as an array).
#[pyfunction]
pub fn read_trace<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(Vec<String>, Bound<'py, PyAny>)> {
    let t = py
        .detach(|| Trace::read(&path))
        .map_err(|e| errors::harness(e, Phase::Setup, Some(&path)))?;
    let w = t.columns.len();
    Ok((t.columns, table(py, &t.rows, w)?))
}

/// Compares two trace files column by column as `slung diff` does.
#[pyfunction]
#[pyo3(signature = (a, b, *, atol = 1e-9, rtol = 0.0, columns = None, interpolate = false))]
pub fn diff<'py>(
    py: Python<'py>,
    a: PathBuf,
    b: PathBuf,
    atol: f64,
    rtol: f64,
    columns: Option<Vec<String>>,
    interpolate: bool,
) -> PyResult<Bound<'py, PyDict>> {
    for (name, v) in [("atol", atol), ("rtol", rtol)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "{name} must be a finite non-negative number, got {v}"
            )));
        }
    }
    let selected = columns.as_ref().is_some_and(|c| !c.is_empty());
    let o = DiffOptions {
        atol,
        rtol,
        columns: columns.unwrap_or_default(),
        interpolate,
    };
    let d = py.detach(|| -> Result<_, (HarnessError, PathBuf)> {
        let ta = Trace::read(&a).map_err(|e| (e, a.clone()))?;
        let tb = Trace::read(&b).map_err(|e| (e, b.clone()))?;
        trace_diff(&ta, &tb, &o).map_err(|e| (e, a.clone()))
    });
    let d = d.map_err(|(e, p)| errors::harness(e, Phase::Setup, Some(&p)))?;
    let out = PyDict::new(py);
    out.set_item("agrees", d.agrees(selected))?;
    out.set_item(
        "first_divergence",
        d.first_divergence().map(|(t, c)| (t, c.to_owned())),
    )?;
    out.set_item("samples", d.samples)?;
    out.set_item("interpolated", d.interpolated)?;
    out.set_item("only_in_a", &d.only_in_a)?;
    out.set_item("only_in_b", &d.only_in_b)?;
    out.set_item("span_mismatch", &d.span_mismatch)?;
    let cols = PyDict::new(py);
    for c in &d.columns {
        let e = PyDict::new(py);
        e.set_item("max_abs", c.max_abs)?;
        e.set_item("t_max", c.t_max)?;
        e.set_item("first_exceeds", c.first_exceeds)?;
        cols.set_item(&c.name, e)?;
    }
    out.set_item("columns", cols)?;
    Ok(out)
}

/// Cross-validates a scenario file's own controller or schedule as `slung crossval`
/// does: the analytic reference against the engine on a ladder of substeps, the report
/// (crossval.md and its plots) written to `out`.
#[pyfunction]
#[pyo3(signature = (scenario, out, *, ladder = None, long = false, horizon = None))]
pub fn crossval<'py>(
    py: Python<'py>,
    scenario: PyRef<'py, ScenarioPy>,
    out: PathBuf,
    ladder: Option<Vec<usize>>,
    long: bool,
    horizon: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let path = scenario.inner.path().to_path_buf();
    let ladder = ladder.unwrap_or_default();
    // The options are the caller's arguments: a bad ladder or horizon is a ValueError,
    // checked here as `crossval_file` will check them, before any study runs (what fails
    // after this is the study's, a SimulationError).
    slung_harness::cli::crossval::options_for(scenario.inner.crossval(), &ladder, long, horizon)
        .map_err(|e| errors::harness(e, Phase::Setup, Some(&path)))?;
    let (study, report) = py
        .detach(|| slung_harness::cli::crossval::crossval_file(&path, &ladder, long, horizon, &out))
        .map_err(|e| errors::harness(e, Phase::Simulation, Some(&path)))?;
    let d = PyDict::new(py);
    d.set_item("pass", study.pass)?;
    d.set_item("scenario", &study.scenario)?;
    d.set_item("report", &report)?;
    d.set_item("ladder", &study.ladder)?;
    d.set_item("horizon", study.horizon)?;
    d.set_item("horizon_reason", &study.horizon_reason)?;
    d.set_item(
        "summary",
        slung_harness::cli::crossval::describe(&study, &report),
    )?;
    let qs = pyo3::types::PyList::empty(py);
    for q in &study.quantities {
        let e = PyDict::new(py);
        e.set_item("name", &q.name)?;
        e.set_item("unit", q.kind.unit())?;
        e.set_item("max", &q.max)?;
        e.set_item("rms", &q.rms)?;
        e.set_item("at_horizon", &q.at_horizon)?;
        e.set_item("order", q.order)?;
        e.set_item("gap", q.gap)?;
        e.set_item("pass", q.pass)?;
        qs.append(e)?;
    }
    d.set_item("quantities", qs)?;
    Ok(d)
}
