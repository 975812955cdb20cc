//! `slung check-gains` through the binary: every condition printed with its numbers,
//! exit 0 when all hold, 1 when one fails, 2 on an error (with a message naming the file
//! and the problem, never a panic).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(format!("{name}.toml"))
}

fn check(path: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["check-gains", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = slung(&args);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "panicked: {err}");
    (o.status.code().unwrap_or(-1), out, err)
}

#[test]
fn cable_controller_with_the_printed_gains_passes_with_its_eigenvalues() {
    let (code, out, _) = check(&scenario("ch3-five-link"), &[]);
    assert_eq!(code, 0, "{out}");
    // The slowest mode of the printed gains (docs/controllers.md §4.3).
    assert!(
        out.contains("Re λ, λ = -0.505211 ± 1.949629i (×2)"),
        "{out}"
    );
    assert!(
        out.contains("δ = ‖Δ_x‖_∞ < k_z σ: 0.012500 < 0.040000"),
        "{out}"
    );
    assert!(!out.contains("FAIL"), "{out}");
}

#[test]
fn flip_fails_prop_2_3_and_says_which_condition_and_by_how_much() {
    let (code, out, _) = check(&scenario("ch2-flip"), &[]);
    assert_eq!(code, 1, "{out}");
    // Prop. 2.2 holds for the attitude phase, with B₂ from sup‖Ω_d‖ = 4π.
    assert!(out.contains("Prop. 2.2"), "{out}");
    assert!(out.contains("sup‖Ω_d‖ = 12.566371 rad/s"), "{out}");
    assert!(out.contains("[ok] λ_min(W₂) (eq. W2)"), "{out}");
    // Prop. 2.3 fails: W₁ is indefinite at the attitude error the flip leaves.
    assert!(out.contains("[FAIL] λ_min(W₁) (eq. W1)"), "{out}");
    assert!(
        out.contains("conditions hold; the failing ones are marked FAIL"),
        "{out}"
    );
}

#[test]
fn domain_constants_can_be_overridden() {
    let (code, out, _) = check(
        &scenario("ch2-flip-tenth-inertia"),
        &["--psi1", "0.05", "--ex-max", "0.1"],
    );
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("ψ₁ = 0.050000 (--psi1"), "{out}");
    assert!(out.contains("e_x,max = 0.100000 m (--ex-max)"), "{out}");
}

#[test]
fn open_loop_scenario_is_an_error() {
    let path = scenario("ch2-open-loop-tumble");
    let (code, _, err) = check(&path, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("ch2-open-loop-tumble.toml") && err.contains("open loop"),
        "{err}"
    );
}

#[test]
fn missing_analysis_constants_bad_flags_and_missing_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenario("ch5-lissajous"))
        .unwrap()
        .replace("c1 = 0.1\n", "");
    let p = dir.path().join("no-c1.toml");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = check(&p, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no-c1.toml") && err.contains("controller.c1"),
        "{err}"
    );

    let (code, _, err) = check(&scenario("ch2-flip"), &["--psi1", "-0.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--psi1"), "{err}");

    let (code, _, err) = check(Path::new("/nonexistent/s.toml"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/s.toml"), "{err}");
}
