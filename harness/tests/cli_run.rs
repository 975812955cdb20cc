//! `slung run` end to end through the binary: a good scenario writes a complete trace
//! and run.json; every kind of bad input gets a message naming the file, the key and the
//! problem, a non-zero exit, no panic, and leaves earlier output untouched.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const GOOD: &str = r#"
name = "tiny"
duration = 0.05
control_step = 0.001
output_step = 0.01

[model]
[model.quadrotor]
mass = 0.5
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]
[[model.cable]]
mass = 0.1
length = 0.1
[[model.cable]]
mass = 0.1
length = 0.1

[initial]
x = [0.0, 0.0, 0.0]
[[initial.links]]
q = [0.0, 0.6, 0.8]
omega = [1.0, 0.8, -0.6]
[[initial.links]]
q = [0.0, 0.0, 1.0]
omega = [0.5, 0.0, 0.0]

[[input.segments]]
f = "hover"
M = [1e-3, 0.0, 0.0]
"#;

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs a scenario text that must be rejected; returns stderr.
fn rejected(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "bad.toml", text);
    let out = dir.path().join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "accepted a bad scenario:\n{text}");
    assert!(!err.contains("panicked"), "panicked: {err}");
    assert!(
        err.contains("bad.toml"),
        "message does not name the file: {err}"
    );
    assert!(
        !out.join("trace.csv").exists(),
        "wrote a trace for a bad scenario"
    );
    err
}

#[test]
fn good_scenario_writes_a_complete_trace_and_run_record() {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "good.toml", GOOD);
    let out = dir.path().join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let mut lines = trace.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t");
    assert!(header.contains(&"quadrotor.R33") && header.contains(&"payload.z"));
    assert!(header.contains(&"quadrotor.f") && header.contains(&"link1.qx"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6, "rows at t = 0, 0.01, …, 0.05");
    for r in &rows {
        assert_eq!(r.split(',').count(), header.len());
    }
    let last_t: f64 = rows[5].split(',').next().unwrap().parse().unwrap();
    assert!((last_t - 0.05).abs() < 1e-12);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["steps"], 50);
    assert_eq!(run["trace_rows"], 6);
    assert_eq!(run["plant"], "analytic");
    assert!(
        (run["scenario"]["model"]["hover_thrust"].as_f64().unwrap() - 0.7 * 9.81).abs() < 1e-12
    );
    // Nothing temporary is left behind.
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn unknown_top_level_key_is_named() {
    let e = rejected(&GOOD.replace("duration = 0.05", "duration = 0.05\nduraton = 1.0"));
    assert!(e.contains("duraton"), "{e}");
}

#[test]
fn unknown_nested_key_is_named() {
    let e = rejected(&GOOD.replace("mass = 0.5", "mass = 0.5\nmas = 0.5"));
    assert!(e.contains("mas"), "{e}");
}

#[test]
fn missing_field_is_named() {
    let e = rejected(&GOOD.replace("control_step = 0.001\n", ""));
    assert!(e.contains("control_step"), "{e}");
}

#[test]
fn nan_is_rejected_with_its_key() {
    let e = rejected(&GOOD.replace("mass = 0.5", "mass = nan"));
    assert!(e.contains("model.quadrotor.mass"), "{e}");
}

#[test]
fn infinity_is_rejected_with_its_key() {
    let e = rejected(&GOOD.replace("x = [0.0, 0.0, 0.0]", "x = [0.0, inf, 0.0]"));
    assert!(e.contains("initial.x[1]"), "{e}");
}

#[test]
fn non_unit_link_direction_is_rejected() {
    let e = rejected(&GOOD.replace("q = [0.0, 0.6, 0.8]", "q = [0.0, 0.6, 0.9]"));
    assert!(e.contains("link 1") && e.contains("unit vector"), "{e}");
}

#[test]
fn link_rate_not_perpendicular_to_its_link_is_rejected() {
    let e = rejected(&GOOD.replace("omega = [0.5, 0.0, 0.0]", "omega = [0.5, 0.0, 0.2]"));
    assert!(e.contains("link 2") && e.contains("tangent"), "{e}");
}

#[test]
fn initial_attitude_that_is_not_a_rotation_is_rejected() {
    let e = rejected(&GOOD.replace(
        "x = [0.0, 0.0, 0.0]",
        "x = [0.0, 0.0, 0.0]\nR = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    ));
    assert!(e.contains("R is not a rotation"), "{e}");
    let e = rejected(&GOOD.replace(
        "x = [0.0, 0.0, 0.0]",
        "x = [0.0, 0.0, 0.0]\nR = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    ));
    assert!(e.contains("R is not a rotation"), "{e}");
}

#[test]
fn non_positive_mass_length_and_steps_are_rejected() {
    let e = rejected(&GOOD.replace("mass = 0.5", "mass = -0.5"));
    assert!(e.contains("mass") && e.contains("positive"), "{e}");
    let e = rejected(&GOOD.replacen("length = 0.1", "length = 0.0", 1));
    assert!(e.contains("link1") && e.contains("length"), "{e}");
    let e = rejected(&GOOD.replace("control_step = 0.001", "control_step = 0.0"));
    assert!(e.contains("control_step"), "{e}");
    let e = rejected(&GOOD.replace("duration = 0.05", "duration = -1.0"));
    assert!(e.contains("duration"), "{e}");
    let e = rejected(&GOOD.replace("output_step = 0.01", "output_step = 0.0015"));
    assert!(e.contains("output_step"), "{e}");
}

#[test]
fn schedule_off_the_control_grid_is_rejected() {
    let e = rejected(&GOOD.replace("f = \"hover\"", "start = 0.0005\nf = \"hover\""));
    assert!(e.contains("input.segments[0].start"), "{e}");
}

#[test]
fn unwritable_output_directory_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "good.toml", GOOD);
    let blocker = write(dir.path(), "not-a-dir", "x");
    let out = blocker.join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("output directory") && err.contains("not-a-dir"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn diverging_run_keeps_the_previous_trace_and_marks_the_partial_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let good = write(dir.path(), "good.toml", GOOD);
    let o = slung(&[
        "run",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let before = std::fs::read(out.join("trace.csv")).unwrap();
    let run_before = std::fs::read(out.join("run.json")).unwrap();
    // A moment of 10⁷ N m on a 10⁻² kg m² body: RK4 at 1 ms blows up within steps.
    let bad = write(
        dir.path(),
        "diverge.toml",
        &GOOD.replace("M = [1e-3, 0.0, 0.0]", "M = [1e7, -2e7, 5e6]"),
    );
    let o = slung(&["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("diverge") && err.contains("diverge.toml"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    assert_eq!(std::fs::read(out.join("trace.csv")).unwrap(), before);
    assert_eq!(std::fs::read(out.join("run.json")).unwrap(), run_before);
    assert!(out.join("trace.failed.csv").exists());
}

#[test]
fn huge_numbers_are_refused_with_their_key() {
    for (from, to, key) in [
        (
            "mass = 0.5",
            "mass = 1e300",
            "model.quadrotor.mass = 1e300 is beyond ±1e15",
        ),
        (
            "M = [1e-3, 0.0, 0.0]",
            "M = [1e-3, 0.0, -2e15]",
            "input.segments[0].M[2] = -2e15 is beyond",
        ),
        (
            "x = [0.0, 0.0, 0.0]",
            "x = [0.0, 10000000000000000, 0.0]",
            "initial.x[1] = 10000000000000000 is beyond",
        ),
    ] {
        let e = rejected(&GOOD.replace(from, to));
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn an_array_where_a_table_belongs_is_refused() {
    // serde would read these as the tables' fields in order, or as every default.
    let e = rejected(&format!("plant = []\n{GOOD}"));
    assert!(e.contains("plant is an array, but it is a table"), "{e}");
    let e = rejected(&format!("{GOOD}[plant]\nrapier = [4, 1e-7]\n"));
    assert!(
        e.contains("plant.rapier is an array, but it is a table"),
        "{e}"
    );
    let e = rejected(&GOOD.replace(
        "[[input.segments]]\nf = \"hover\"\nM = [1e-3, 0.0, 0.0]",
        "[input]\nsegments = [[0.0, 1.0, [0.0, 0.0, 0.0]]]",
    ));
    assert!(e.contains("input.segments[0] is not a table"), "{e}");
}

#[test]
fn plant_steps_beyond_the_limit_are_refused() {
    // 50 control steps of 10¹⁰ substeps: a run that would not end.
    for (table, key) in [
        (
            "[plant.analytic]\nsubsteps = 10000000000\n",
            "plant.analytic.substeps",
        ),
        (
            "[plant.rapier]\nsubsteps = 10000000000\n",
            "plant.rapier.substeps",
        ),
        ("[crossval]\nladder = [1, 10000000000]\n", "crossval.ladder"),
    ] {
        let e = rejected(&format!("{GOOD}{table}"));
        assert!(
            e.contains(&format!("{key} = 10000000000 at 50 control steps")),
            "{e}"
        );
    }
    let e = rejected(&GOOD.replace(
        "[[model.cable]]\nmass = 0.1\nlength = 0.1\n[[model.cable]]\nmass = 0.1\nlength = 0.1\n",
        "[model.uniform_cable]\nlinks = 1000000000\nmass = 0.1\nlength = 0.1\n",
    ));
    assert!(e.contains("model.uniform_cable.links = 1000000000"), "{e}");
}

#[test]
fn inline_model_errors_name_their_key() {
    for (from, to, key) in [
        ("mass = 0.5", "mass = -0.5", "model.quadrotor.mass"),
        (
            "inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]",
            "inertia_diagonal = [0.557e-2, 0.557e-2, 2.05e-2]",
            "model.quadrotor.inertia_diagonal",
        ),
        (
            "inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]",
            "inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]\n\
             rotors = { arm_length = -0.1, torque_coefficient = 0.01, thrust_max = 3 }",
            "model.quadrotor.rotors.arm_length",
        ),
        (
            "[[model.cable]]\nmass = 0.1\nlength = 0.1\n[[model.cable]]\nmass = 0.1\nlength = 0.1",
            "[[model.cable]]\nmass = 0.1\nlength = 0.1\n[[model.cable]]\nmass = 0.1\nlength = 0.0",
            "model.cable[1].length",
        ),
    ] {
        let text = GOOD.replace(from, to);
        assert_ne!(text, GOOD, "{from}");
        let e = rejected(&text);
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn missing_scenario_file_is_reported() {
    let o = slung(&["run", "/nonexistent/scenario.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("/nonexistent/scenario.toml"), "{err}");
}
