//! MuJoCo as a third plant (`slung crossval --peer mujoco`): neither slung plant nor
//! any code written here integrates it, so it is the strongest check the harness can run
//! on itself.
//!
//! For one scenario (already cut to the study's horizon) the peer
//! 1. runs the reference — the analytic plant on the model the engine simulates
//!    (`Scenario::engine_equivalent`: every point-mass link with the rapier link inertia)
//!    at 4× and 8× the scenario's substeps — and the rapier plant at the ladder's finest
//!    rung, each with a trace row at every control step (so the traces hold every input);
//! 2. exports the same model as MJCF (`crate::export`, the same link inertia);
//! 3. runs `python/mujoco_peer.py` (embedded in the binary, written beside the report)
//!    on the reference trace at K and 2K RK4 steps per control step: MuJoCo starts from
//!    the trace's first row and replays its inputs (zero-order hold, body frame);
//! 4. compares the three per body (`three_way`) and judges MuJoCo against the reference.
//!
//! The interpreter is `$SLUNG_PYTHON`, else `python3`; `scripts/test` makes a virtual
//! environment with the pinned MuJoCo wheel (`python/requirements.txt`) and sets it.

pub mod three_way;

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::cli::run::{write_run, RunOutput};
use crate::export::{export, write_new, ExportOptions, Target};
use crate::output_budget::{OutputLimit, DEFAULT_MAX_OUTPUT_BYTES};
use crate::plants::PlantKind;
use crate::trace_read::Trace;
use crate::{HarnessError, Scenario};

pub use three_way::{PeerRow, ThreeWay};

/// The checker, as shipped in the repository; the binary carries its own copy.
pub const CHECKER: &str = include_str!("../../../python/mujoco_peer.py");

/// How to install what the peer needs, for every message that finds it missing.
pub const INSTALL_HINT: &str = "install MuJoCo into a virtual environment and point slung \
    at it: `python3 -m venv .venv && .venv/bin/pip install -r python/requirements.txt && \
    export SLUNG_PYTHON=$PWD/.venv/bin/python` (scripts/test does all of this)";

/// The exit status of the checker when MuJoCo or numpy cannot be imported.
const CHECKER_MISSING_MODULE: i32 = 3;

/// The peer's options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeerOptions {
    /// MuJoCo RK4 steps per control step of the coarser MuJoCo run, ≥ 1 (the finer has
    /// twice as many). Default 4: 0.25 ms and 0.125 ms for a 1 ms control step.
    pub substeps: usize,
}

impl Default for PeerOptions {
    fn default() -> Self {
        Self { substeps: 4 }
    }
}

/// The Python interpreter the peer runs: `$SLUNG_PYTHON`, else `python3`.
pub fn python() -> PathBuf {
    std::env::var_os("SLUNG_PYTHON")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("python3"))
}

/// `Ok(version)` when `python` can import MuJoCo and numpy, else the reason and how to
/// install them.
pub fn mujoco_available(python: &Path) -> Result<String, String> {
    let out = Command::new(python)
        .args([
            "-c",
            "import mujoco, numpy; print(mujoco.__version__, numpy.__version__)",
        ])
        .output()
        .map_err(|e| {
            format!(
                "cannot start the Python interpreter {} ({e}); {INSTALL_HINT}",
                python.display()
            )
        })?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
    } else {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("").trim().to_string();
        Err(format!(
            "MuJoCo is not importable from {} ({last}); {INSTALL_HINT}",
            python.display()
        ))
    }
}

/// Refuses a scenario the peer cannot replay: one with a disturbance (a trace does not
/// carry it).
pub fn check_replayable(s: &dyn Scenario) -> Result<(), HarnessError> {
    if undisturbed(s) {
        Ok(())
    } else {
        Err(HarnessError::scenario(
            s.path(),
            "--peer mujoco replays a trace, which does not carry the scenario's disturbance \
             (Δ_x, Δ_R); cross-validate an undisturbed scenario with --peer",
        ))
    }
}

/// True when the scenario's disturbance is zero everywhere.
fn undisturbed(s: &dyn Scenario) -> bool {
    fn zero(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(n) => n.as_f64() == Some(0.0),
            serde_json::Value::Array(a) => a.iter().all(zero),
            serde_json::Value::Object(o) => o.values().all(zero),
            _ => true,
        }
    }
    zero(&s.resolved_json()["disturbance"])
}

/// Runs `plant` over the scenario into `dir` and reads its trace back.
fn run_into(
    s: &dyn Scenario,
    mut plant: Box<dyn slung_plant::Plant>,
    kind: PlantKind,
    dir: &Path,
    role: &str,
) -> Result<Trace, HarnessError> {
    write_run(
        s,
        plant.as_mut(),
        &RunOutput {
            source: s.path(),
            plant_name: kind.name(),
            out: dir,
            progress: false,
            max_output: OutputLimit::Bytes(DEFAULT_MAX_OUTPUT_BYTES),
            extra: Some(serde_json::json!({ "mujoco_peer": { "role": role } })),
        },
    )?;
    Trace::read(&dir.join("trace.csv"))
}

/// Runs the checker on `trace` at `substeps` RK4 steps per row; returns MuJoCo's trace.
pub fn run_checker(
    python: &Path,
    checker: &Path,
    model: &Path,
    trace: &Path,
    substeps: usize,
    out_trace: &Path,
) -> Result<Trace, HarnessError> {
    let json = out_trace.with_extension("json");
    let out = Command::new(python)
        .arg(checker)
        .arg(model)
        .arg(trace)
        .arg("--substeps")
        .arg(substeps.to_string())
        .arg("--trace-out")
        .arg(out_trace)
        .arg("--json")
        .arg(&json)
        .output()
        .map_err(|e| {
            HarnessError::Other(format!(
                "cannot start {} {}: {e}; {INSTALL_HINT}",
                python.display(),
                checker.display()
            ))
        })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr).trim().to_string();
        let hint = if out.status.code() == Some(CHECKER_MISSING_MODULE) {
            ""
        } else {
            " (the MuJoCo peer failed)"
        };
        return Err(HarnessError::Other(format!("{err}{hint}")));
    }
    Trace::read(out_trace)
}

/// The three-way comparison of one scenario; its files go to `dir` (`peer/` beside the
/// report): model.xml, the traces of the reference, rapier and MuJoCo, three-way.json.
pub fn three_way(
    scenario: &dyn Scenario,
    finest_rung: usize,
    opts: &PeerOptions,
    dir: &Path,
) -> Result<ThreeWay, HarnessError> {
    if opts.substeps == 0 {
        return Err(HarnessError::Other(
            "--peer-substeps must be at least 1".into(),
        ));
    }
    check_replayable(scenario)?;
    let py = python();
    let versions = mujoco_available(&py).map_err(HarnessError::Other)?;
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "cannot create the directory",
        source,
    })?;
    let s = scenario.every_control_step();
    let s = s.as_ref();
    let equivalent = s.engine_equivalent();
    let n = s.substeps(PlantKind::Analytic) * 4;
    let reference = run_into(
        s,
        s.build_plant_with(PlantKind::Analytic, &equivalent, n)?,
        PlantKind::Analytic,
        &dir.join("analytic"),
        "reference: the analytic plant on the model the engine simulates",
    )?;
    let reference_fine = run_into(
        s,
        s.build_plant_with(PlantKind::Analytic, &equivalent, 2 * n)?,
        PlantKind::Analytic,
        &dir.join("analytic-fine"),
        "the reference at twice its substeps (its own step error)",
    )?;
    let rapier = run_into(
        s,
        s.build_plant_with(PlantKind::Rapier, s.system(), finest_rung)?,
        PlantKind::Rapier,
        &dir.join("rapier"),
        "the rapier plant at the finest rung of the ladder",
    )?;

    let model = dir.join("model.xml");
    let text = export(
        s.system(),
        Target::Mjcf,
        &ExportOptions {
            link_inertia: s.rapier().link_inertia,
            timestep: s.grid().control_step / opts.substeps as f64,
            source: s.path().display().to_string(),
        },
    )
    .map_err(|message| HarnessError::Model {
        path: s.path().to_path_buf(),
        message,
    })?;
    write_new(&model, &text, true)?;
    let checker = dir.join("mujoco_peer.py");
    write_new(&checker, CHECKER, true)?;
    let reference_csv = dir.join("analytic/trace.csv");
    let mujoco = run_checker(
        &py,
        &checker,
        &model,
        &reference_csv,
        opts.substeps,
        &dir.join("mujoco.csv"),
    )?;
    let mujoco_fine = run_checker(
        &py,
        &checker,
        &model,
        &reference_csv,
        2 * opts.substeps,
        &dir.join("mujoco-fine.csv"),
    )?;
    let control_step = s.grid().control_step;
    let result = ThreeWay::compare(
        s.system(),
        &three_way::Runs {
            reference: &reference,
            reference_fine: &reference_fine,
            rapier: &rapier,
            mujoco: &mujoco,
            mujoco_fine: &mujoco_fine,
        },
        three_way::Steps {
            reference: control_step / (2 * n) as f64,
            rapier: control_step / finest_rung as f64,
            mujoco: control_step / (2 * opts.substeps) as f64,
        },
        versions,
    )?;
    let json = serde_json::to_string_pretty(&result.json()).unwrap_or_default();
    write_new(&dir.join("three-way.json"), &(json + "\n"), true)?;
    Ok(result)
}
