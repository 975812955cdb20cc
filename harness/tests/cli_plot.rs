//! `slung run` of a closed-loop scenario writes control.csv row by row with trace.csv;
//! `slung plot DIR` and `slung run --plots` write the SVG panels; bad directories are
//! errors (exit 2, no panic).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const CLOSED: &str = r#"
name = "tiny-closed"
duration = 0.2
control_step = 0.001
output_step = 0.01

[model]
[model.quadrotor]
mass = 0.5
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]
rotors = { arm_length = 0.169, torque_coefficient = 0.1056, thrust_max = 3.2 }
[[model.cable]]
mass = 0.1
length = 0.3

[initial]
x = [0.1, 0.0, 0.0]
[[initial.links]]
q = [0.0, 0.6, 0.8]

[controller]
kind = "flexible-cable"
gains = "lqr"
mixer = true
k_R = 0.7
k_Omega = 0.12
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

fn lines(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn closed_loop_run_writes_control_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "c.toml", CLOSED);
    let out = dir.path().join("out");
    let o = slung(&[
        "run",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--plots",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let trace = lines(&out.join("trace.csv"));
    let control = lines(&out.join("control.csv"));
    assert_eq!(trace.len(), control.len(), "one control row per trace row");
    let header: Vec<&str> = control[0].split(',').collect();
    for c in [
        "t", "mode", "Psi", "eR1", "eW3", "Wd1", "Rc33", "xd1", "rotor4", "u3", "eI1", "ez1",
        "e_q", "e_omega", "defl1",
    ] {
        assert!(header.contains(&c), "control.csv lacks {c}: {header:?}");
    }
    for (a, b) in trace.iter().zip(&control).skip(1) {
        assert_eq!(a.split(',').next(), b.split(',').next(), "same times");
        assert_eq!(b.split(',').count(), header.len());
    }
    // The trace itself keeps the documented columns only.
    assert!(!trace[0].contains("Psi"));
    for f in [
        "psi.svg",
        "e_R.svg",
        "e_Omega.svg",
        "Omega.svg",
        "x.svg",
        "v.svg",
        "rotors.svg",
        "u.svg",
        "links.svg",
    ] {
        let p = out.join("plots").join(f);
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(
            text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["scenario"]["control"]["kind"], "flexible-cable");
    assert!(
        run["scenario"]["control"]["resolved"]["closed_loop_spectral_abscissa"]
            .as_f64()
            .is_some_and(|a| a < 0.0)
    );

    // `slung plot` into another directory.
    let other = dir.path().join("figs");
    let o = slung(&[
        "plot",
        out.to_str().unwrap(),
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(other.join("links.svg").exists());
}

#[test]
fn open_loop_run_removes_a_stale_control_csv_and_plots_what_it_has() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("control.csv"), "t,Psi\n0,0\n").unwrap();
    let open = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join("ch2-open-loop-tumble.toml");
    let o = slung(&[
        "run",
        open.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("control.csv").exists());
    let o = slung(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("plots").join("x.svg").exists());
    assert!(
        !out.join("plots").join("psi.svg").exists(),
        "no Ψ without a controller"
    );
}

#[test]
fn plot_of_a_directory_without_a_run_or_with_a_foreign_control_csv_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let o = slung(&["plot", dir.path().to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("trace.csv") && !err.contains("panicked"),
        "{err}"
    );

    let sc = write(dir.path(), "c.toml", CLOSED);
    let out = dir.path().join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success());
    std::fs::write(out.join("control.csv"), "t,Psi\n0,0\n5,1\n").unwrap();
    let o = slung(&["plot", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("control.csv") && !err.contains("panicked"),
        "{err}"
    );
}
