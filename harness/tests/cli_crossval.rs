//! `slung crossval` as a user runs it: a generated scenario for a vehicle file and for
//! an assembly file (the walk-through of docs/adding-a-vehicle.md), several scenarios in
//! parallel with a summary, and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("cannot run slung")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The shipped generated scenario for `model` must be what `--model` writes today, so
/// that the walk-through reproduces it (and a change of the generator shows up here).
fn generated_matches_shipped(model: &str, scenario: &str) {
    let dir = tempfile::tempdir().unwrap();
    // The model path is written relative to the scenario directory, which differs here:
    // every line but `file =` is compared.
    let sdir = dir.path().join("scenarios");
    let out = dir.path().join("out");
    let m = root().join("models").join(model);
    let o = slung(&[
        "crossval",
        "--model",
        m.to_str().unwrap(),
        "--scenario-dir",
        sdir.to_str().unwrap(),
        "--ladder",
        "1,2,4",
        "--horizon",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    assert!(
        stdout.contains("wrote the hover-and-swing scenario"),
        "{stdout}"
    );
    assert!(stdout.contains("PASS"), "{stdout}");
    let written = std::fs::read_to_string(sdir.join(scenario)).unwrap();
    let shipped = std::fs::read_to_string(root().join("scenarios").join(scenario)).unwrap();
    let strip = |s: &str| -> String {
        s.lines()
            .filter(|l| !l.starts_with("file = "))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&written), strip(&shipped));
    assert!(out.join("crossval.md").exists());
}

#[test]
fn model_flag_writes_the_shipped_vehicle_scenario_and_passes() {
    generated_matches_shipped("x12-three-link.urdf", "x12-three-link-hover-swing.toml");
}

#[test]
fn model_flag_writes_the_shipped_assembly_scenario_and_passes() {
    generated_matches_shipped("a3-unequal.urdf", "a3-unequal-hover-swing.toml");
}

#[test]
fn several_scenarios_run_in_parallel_with_a_summary() {
    let out = tempfile::tempdir().unwrap();
    let s = root().join("scenarios");
    let o = slung(&[
        "crossval",
        s.join("ch2-open-loop-tumble.toml").to_str().unwrap(),
        s.join("ch4-rod.toml").to_str().unwrap(),
        "--ladder",
        "1,2,4",
        "--horizon",
        "0.1",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    assert!(
        stdout.contains("2 scenarios: 2 passed, 0 failed, 0 errors"),
        "{stdout}"
    );
    let summary = std::fs::read_to_string(out.path().join("summary.md")).unwrap();
    assert!(summary.contains("| ch4-rod | PASS |"), "{summary}");
    assert!(out.path().join("ch2-open-loop-tumble/crossval.md").exists());
}

#[test]
fn bad_input_is_a_clear_error() {
    let out = tempfile::tempdir().unwrap();
    let o = slung(&["crossval", "--out", out.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("give a scenario file or directory, or --model FILE"));
    let o = slung(&["crossval", "--model", "no-such.urdf"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("no-such.urdf"),
        "{}",
        text(&o.stderr)
    );
    let empty = tempfile::tempdir().unwrap();
    let o = slung(&["crossval", empty.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("no scenario (*.toml)"),
        "{}",
        text(&o.stderr)
    );
    let s = root().join("scenarios/ch2-open-loop-tumble.toml");
    let o = slung(&["crossval", s.to_str().unwrap(), "--ladder", "4,2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--ladder"), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("panicked"));
}
