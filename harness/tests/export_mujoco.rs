//! `slung export` and the MuJoCo peer as a user runs them: every shipped model exported to
//! every target and loaded (and stepped) in MuJoCo; a zero-input drop that must be free
//! fall to round-off; MuJoCo's convergence on one control step; the three-way comparison
//! (analytic, rapier, MuJoCo) on the Ch. 3 open-loop swing and an open-loop Ch. 4 box;
//! bad input. PyBullet and Drake loading are `#[ignore]` tests (docs/export.md).
//!
//! Python is `$SLUNG_PYTHON`, else `python3` (scripts/test makes `.venv` with
//! python/requirements.txt and sets it). Without MuJoCo the tests print why and pass,
//! except with `CI=true`, where they fail.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn slung(args: &[&str]) -> Output {
    slung_env(args, &[])
}

fn slung_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slung"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("cannot run slung")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn python() -> PathBuf {
    slung_harness::peer::python()
}

/// The interpreter when it can import MuJoCo; `None` (with a line on stderr) otherwise,
/// a failure under `CI=true`.
fn mujoco_or_skip(test: &str) -> Option<PathBuf> {
    let py = python();
    match slung_harness::peer::mujoco_available(&py) {
        Ok(_) => Some(py),
        Err(why) if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("{test}: CI=true and {why}")
        }
        Err(why) => {
            let _ = writeln!(std::io::stderr(), "SKIP {test}: {why}");
            None
        }
    }
}

fn shipped_models() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
        .collect();
    v.sort();
    assert!(v.len() >= 8, "{v:?}");
    v
}

const TARGETS: [&str; 4] = ["mjcf", "urdf-mujoco", "urdf-drake", "urdf-pybullet"];

fn export_all(dir: &Path) -> Vec<(PathBuf, String, PathBuf)> {
    let mut out = Vec::new();
    for m in shipped_models() {
        let stem = m.file_stem().unwrap().to_string_lossy().to_string();
        for t in TARGETS {
            let file = dir.join(format!(
                "{stem}.{t}.{}",
                if t == "mjcf" { "xml" } else { "urdf" }
            ));
            let o = slung(&[
                "export",
                m.to_str().unwrap(),
                "--to",
                t,
                "--out",
                file.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{stem} {t}: {}", text(&o.stderr));
            out.push((m.clone(), t.to_string(), file));
        }
    }
    out
}

/// What MuJoCo must find in an export: a free root, one ball per other body, four
/// actuators per vehicle (MJCF), and a finite state after 100 steps at hover thrust.
const LOAD_IN_MUJOCO: &str = r#"
import sys, mujoco, numpy as np
path, nbodies, nvehicles, mjcf = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "1"
m = mujoco.MjModel.from_xml_path(path)
types = [int(t) for t in m.jnt_type]
assert types[0] == mujoco.mjtJoint.mjJNT_FREE, types
assert all(t == mujoco.mjtJoint.mjJNT_BALL for t in types[1:]), types
assert m.nbody == nbodies + 1 and len(types) == nbodies, (m.nbody, types)
assert m.nv == 6 + 3 * (nbodies - 1), m.nv
assert m.nu == (4 * nvehicles if mjcf else 0), m.nu
d = mujoco.MjData(m)
total = sum(m.body_mass)
if mjcf:
    for v in range(nvehicles):
        d.ctrl[4 * v] = total * 9.81 / nvehicles
for _ in range(100):
    mujoco.mj_step(m, d)
assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
print("ok", m.nq, m.nv, m.nu)
"#;

fn counts(model: &Path) -> (usize, usize) {
    let s = slung_models::System::load_urdf(model).unwrap();
    (s.body_names().len(), s.vehicle_count())
}

#[test]
fn every_shipped_model_exports_to_every_target_and_simulates_in_mujoco() {
    let dir = tempfile::tempdir().unwrap();
    let files = export_all(dir.path());
    let Some(py) =
        mujoco_or_skip("every_shipped_model_exports_to_every_target_and_simulates_in_mujoco")
    else {
        return;
    };
    for (model, target, file) in &files {
        if !target.contains("mujoco") && target != "mjcf" {
            continue;
        }
        let (n, v) = counts(model);
        let o = Command::new(&py)
            .arg("-c")
            .arg(LOAD_IN_MUJOCO)
            .arg(file)
            .arg(n.to_string())
            .arg(v.to_string())
            .arg(if target == "mjcf" { "1" } else { "0" })
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{} as {target}: {}{}",
            model.display(),
            text(&o.stdout),
            text(&o.stderr)
        );
    }
}

/// A scenario of the Ch. 3 vehicle with no input, the cable bent and every body at the
/// same velocity without rotation: no cable force arises, and every body falls freely,
/// x(t) = x₀ + v₀t + ½gt²e₃ (thesis frame, e₃ down) — which RK4 integrates exactly.
const DROP: &str = r#"
name = "drop"
duration = 0.2
control_step = 0.001
output_step = 0.001
[model]
file = "MODEL"
[initial]
x = [0.1, -0.2, 0.3]
v = [0.3, -0.2, -1.0]
Omega = [0.0, 0.0, 0.0]
[[initial.links]]
q = [0.0, 0.6, 0.8]
[[initial.links]]
q = [0.6, 0.0, 0.8]
[[initial.links]]
q = [0.36, 0.48, 0.8]
[[initial.links]]
q = [-0.48, 0.36, 0.8]
[[initial.links]]
q = [0.0, -0.6, 0.8]
[[input.segments]]
start = 0.0
f = 0.0
M = [0.0, 0.0, 0.0]
"#;

#[test]
fn a_zero_input_drop_is_free_fall_in_mujoco() {
    let Some(py) = mujoco_or_skip("a_zero_input_drop_is_free_fall_in_mujoco") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let model = root().join("models/ch3-five-link.urdf");
    let scenario = dir.path().join("drop.toml");
    std::fs::write(&scenario, DROP.replace("MODEL", model.to_str().unwrap())).unwrap();
    let run = dir.path().join("run");
    let o = slung(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let xml = dir.path().join("m.xml");
    let o = slung(&[
        "export",
        model.to_str().unwrap(),
        "--to",
        "mjcf",
        "--out",
        xml.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mj = dir.path().join("mujoco.csv");
    let o = Command::new(&py)
        .arg(root().join("python/mujoco_peer.py"))
        .args([&xml, &run.join("trace.csv")])
        .args(["--substeps", "2", "--trace-out", mj.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o.stderr));
    let t = slung_harness::trace_read::Trace::read(&mj).unwrap();
    let first = &t.rows[0];
    let mut worst = 0.0_f64;
    for body in ["quadrotor", "link1", "link2", "link3", "link4", "payload"] {
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let j = t.column(&format!("{body}.{axis}")).unwrap();
            let jv = t.column(&format!("{body}.v{axis}")).unwrap();
            for row in &t.rows {
                let time = row[0];
                let g = if k == 2 { slung_models::GRAVITY } else { 0.0 };
                let x = first[j] + first[jv] * time + 0.5 * g * time * time;
                let v = first[jv] + g * time;
                worst = worst.max((row[j] - x).abs()).max((row[jv] - v).abs());
            }
        }
    }
    // Round-off of 400 RK4 steps on positions of order 1 m.
    assert!(worst < 1e-12, "MuJoCo's drop leaves free fall by {worst:e}");
}

/// One control step (1 ms) of the Ch. 3 swing from the reference's first row: MuJoCo's
/// difference from the reference must fall at a steady order as its step halves. RK4 on a
/// vector space would give 4; measured 3.0 (docs/engine-convergence.md, "MuJoCo").
#[test]
fn mujoco_converges_on_one_control_step_as_its_step_halves() {
    let Some(py) = mujoco_or_skip("mujoco_converges_on_one_control_step_as_its_step_halves") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cv");
    let scenario = root().join("scenarios/ch3-open-loop-swing.toml");
    let o = slung_env(
        &[
            "crossval",
            scenario.to_str().unwrap(),
            "--peer",
            "mujoco",
            "--ladder",
            "1,2,4",
            "--horizon",
            "0.01",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(
        o.status.success() || o.status.code() == Some(1),
        "{}",
        text(&o.stderr)
    );
    let peer = out.join("peer");
    let mut errors = Vec::new();
    for k in [1, 2, 4, 8] {
        let json = dir.path().join(format!("k{k}.json"));
        let o = Command::new(&py)
            .arg(root().join("python/mujoco_peer.py"))
            .args([
                &peer.join("model.xml"),
                &peer.join("analytic-fine/trace.csv"),
            ])
            .args([
                "--substeps",
                &k.to_string(),
                "--rows",
                "2",
                "--json",
                json.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o.stderr));
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        errors.push(r["bodies"]["payload"]["max"]["position"].as_f64().unwrap());
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!(
        "one 1 ms step, MuJoCo at 1, 2, 4, 8 RK4 steps: payload {errors:?}, orders {orders:.2?}"
    );
    assert!(
        errors[3] > 1e-13,
        "the finest error {:e} is round-off: no order to measure",
        errors[3]
    );
    for p in &orders {
        assert!((2.7..=4.3).contains(p), "order {p:.2} (errors {errors:?})");
    }
}

fn three_way(scenario: &Path, out: &Path) -> serde_json::Value {
    let o = slung(&[
        "crossval",
        scenario.to_str().unwrap(),
        "--peer",
        "mujoco",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    assert!(stdout.contains("MuJoCo peer: PASS"), "{stdout}");
    let md = std::fs::read_to_string(out.join("crossval.md")).unwrap();
    assert!(
        md.contains("## Three-way comparison: analytic, rapier, MuJoCo"),
        "{md}"
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("peer/three-way.json")).unwrap())
        .unwrap()
}

/// The three plants on one scenario: MuJoCo within its derived tolerance of the reference
/// for every body and quantity, far closer to it than rapier is (first order), and rapier
/// as far from MuJoCo as from the reference.
fn check_three_way(r: &serde_json::Value, payload_position_bound: f64) {
    assert_eq!(r["pass"], true, "{r:#}");
    let rows = r["rows"].as_array().unwrap();
    for row in rows {
        let f = |k: &str| row[k].as_f64().unwrap();
        assert!(f("analytic_mujoco") <= f("tolerance"), "{row}");
        if row["quantity"] == "position" {
            assert!(f("analytic_mujoco") < 0.01 * f("analytic_rapier"), "{row}");
            let (ar, rm) = (f("analytic_rapier"), f("rapier_mujoco"));
            assert!((ar - rm).abs() <= 0.01 * ar, "{row}");
        }
    }
    let payload = rows
        .iter()
        .find(|r| r["body"] == "payload" && r["quantity"] == "position")
        .unwrap();
    let gap = payload["analytic_mujoco"].as_f64().unwrap();
    assert!(gap < payload_position_bound, "payload gap {gap:e}");
}

#[test]
fn the_three_way_comparison_passes_on_the_ch3_open_loop_swing() {
    if mujoco_or_skip("the_three_way_comparison_passes_on_the_ch3_open_loop_swing").is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let r = three_way(
        &root().join("scenarios/ch3-open-loop-swing.toml"),
        dir.path(),
    );
    // Measured 9.6e-10 m at h = 0.125 ms (docs/engine-convergence.md).
    check_three_way(&r, 3e-9);
}

#[test]
fn the_three_way_comparison_passes_on_an_open_loop_ch4_box() {
    if mujoco_or_skip("the_three_way_comparison_passes_on_an_open_loop_ch4_box").is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let r = three_way(
        &root().join("harness/tests/data/ch4-box-open-loop.toml"),
        dir.path(),
    );
    // Measured 1.4e-11 m at h = 0.125 ms.
    check_three_way(&r, 1e-10);
}

#[test]
fn an_existing_output_is_refused_without_force_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.xml");
    std::fs::write(&out, "mine").unwrap();
    let model = root().join("models/ch3-five-link.urdf");
    let args = [
        "export",
        model.to_str().unwrap(),
        "--to",
        "mjcf",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = slung(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("m.xml") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
    let o = slung(&[&args[..], &["--force"]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(std::fs::read_to_string(&out).unwrap().contains("<mujoco"));
    // Nothing but the file itself: no partial left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn what_a_target_cannot_represent_is_refused_naming_the_body_and_why() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.xml");
    let model = root().join("models/ch4-box.urdf");
    let o = slung(&[
        "export",
        model.to_str().unwrap(),
        "--to",
        "mjcf",
        "--out",
        out.to_str().unwrap(),
        "--link-inertia",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("ch4-box.urdf") && err.contains("cable1_link5") && err.contains("mjMINVAL"),
        "{err}"
    );
    assert!(!out.exists());
    // A file that is not a model: the loader's message, naming the file.
    let bad = dir.path().join("bad.urdf");
    std::fs::write(&bad, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let o = slung(&[
        "export",
        bad.to_str().unwrap(),
        "--to",
        "urdf-drake",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("bad.urdf"), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("panicked"));
}

#[test]
fn a_missing_mujoco_says_how_to_install_it() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/ch3-open-loop-swing.toml");
    for py in ["/nonexistent/python3", "/bin/false"] {
        let o = slung_env(
            &[
                "crossval",
                scenario.to_str().unwrap(),
                "--peer",
                "mujoco",
                "--ladder",
                "1,2,4",
                "--horizon",
                "0.01",
                "--out",
                dir.path().to_str().unwrap(),
            ],
            &[("SLUNG_PYTHON", py)],
        );
        assert_eq!(o.status.code(), Some(2), "{py}");
        let err = text(&o.stderr);
        assert!(
            err.contains(py)
                && err.contains("pip install -r python/requirements.txt")
                && err.contains("scripts/test"),
            "{err}"
        );
    }
}

#[test]
fn the_checker_refuses_a_trace_of_another_model() {
    let Some(py) = mujoco_or_skip("the_checker_refuses_a_trace_of_another_model") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("m.xml");
    let model = root().join("models/ch5-one-link.urdf");
    assert!(slung(&[
        "export",
        model.to_str().unwrap(),
        "--to",
        "mjcf",
        "--out",
        xml.to_str().unwrap()
    ])
    .status
    .success());
    // A Ch. 3 trace (five links) against the one-link model, and a one-link trace whose
    // payload is not at the end of its cable.
    let trace = root().join("harness/tests/data/small-trace.csv");
    let o = Command::new(&py)
        .arg(root().join("python/mujoco_peer.py"))
        .args([&xml, &trace])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("mujoco_peer.py:"),
        "{}",
        text(&o.stderr)
    );
}

/// PyBullet: every URDF export loads with a floating base, one spherical joint per body
/// below the root, and the masses of the file. `pip install pybullet` into $SLUNG_PYTHON's
/// environment, then `cargo test -p slung-harness --test export_mujoco -- --ignored`.
#[test]
#[ignore = "needs pybullet in $SLUNG_PYTHON (docs/export.md)"]
fn every_export_loads_in_pybullet() {
    let dir = tempfile::tempdir().unwrap();
    let files = export_all(dir.path());
    let script = r#"
import sys, pybullet as p
path, nbodies, total = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
p.connect(p.DIRECT)
b = p.loadURDF(path, useFixedBase=False, flags=p.URDF_USE_INERTIA_FROM_FILE)
n = p.getNumJoints(b)
assert n == nbodies - 1, n
assert all(p.getJointInfo(b, j)[2] == p.JOINT_SPHERICAL for j in range(n))
m = p.getDynamicsInfo(b, -1)[0] + sum(p.getDynamicsInfo(b, j)[0] for j in range(n))
assert abs(m - total) < 1e-9 * total, (m, total)
print("ok")
"#;
    for (model, target, file) in files.iter().filter(|f| f.1 == "urdf-pybullet") {
        let s = slung_models::System::load_urdf(model).unwrap();
        let o = Command::new(python())
            .arg("-c")
            .arg(script)
            .arg(file)
            .arg(s.body_names().len().to_string())
            .arg(s.total_mass().to_string())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{} {target}: {}",
            model.display(),
            text(&o.stderr)
        );
    }
}

/// Drake: every URDF export parses into a MultibodyPlant with one floating body (7
/// positions: a quaternion and a position) and a ball joint per other body (Drake's
/// `drake:joint type="ball"` is a BallRpyJoint: 3 roll-pitch-yaw positions, 3 velocities).
/// `pip install drake` into $SLUNG_PYTHON's environment, then run with `--ignored`.
#[test]
#[ignore = "needs drake in $SLUNG_PYTHON (docs/export.md)"]
fn every_export_loads_in_drake() {
    let dir = tempfile::tempdir().unwrap();
    let files = export_all(dir.path());
    let script = r#"
import sys
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.parsing import Parser
path, nbodies = sys.argv[1], int(sys.argv[2])
plant = MultibodyPlant(0.0)
Parser(plant).AddModels(path)
plant.Finalize()
assert plant.num_positions() == 7 + 3 * (nbodies - 1), plant.num_positions()
assert plant.num_velocities() == 6 + 3 * (nbodies - 1), plant.num_velocities()
print("ok")
"#;
    for (model, target, file) in files.iter().filter(|f| f.1 == "urdf-drake") {
        let s = slung_models::System::load_urdf(model).unwrap();
        let o = Command::new(python())
            .arg("-c")
            .arg(script)
            .arg(file)
            .arg(s.body_names().len().to_string())
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{} {target}: {}",
            model.display(),
            text(&o.stderr)
        );
    }
}

#[test]
fn a_disturbed_scenario_is_refused_before_any_study_runs() {
    if mujoco_or_skip("a_disturbed_scenario_is_refused_before_any_study_runs").is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cv");
    let scenario = root().join("scenarios/ch3-five-link.toml");
    let o = slung(&[
        "crossval",
        scenario.to_str().unwrap(),
        "--peer",
        "mujoco",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("ch3-five-link.toml") && err.contains("disturbance"),
        "{err}"
    );
    assert!(
        !out.join("crossval.md").exists(),
        "the study ran before the refusal"
    );
}
