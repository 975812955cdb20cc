//! `slung check-model` and `slung model` as a user runs them.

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

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-models");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn assert_no_panic(o: &Output) {
    let err = text(&o.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

#[test]
fn check_model_accepts_every_shipped_model() {
    let mut seen = 0;
    for entry in std::fs::read_dir(models_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("urdf") {
            continue;
        }
        let o = slung(&["check-model", path.to_str().unwrap()]);
        let out = text(&o.stdout);
        assert!(
            o.status.success(),
            "{}: {}{}",
            path.display(),
            out,
            text(&o.stderr)
        );
        assert!(out.contains("hover thrust"), "{out}");
        assert!(out.contains("analytic  yes"), "{out}");
        assert!(out.contains("rapier    yes"), "{out}");
        seen += 1;
    }
    assert!(seen >= 6);
}

#[test]
fn check_model_describes_an_assembly() {
    let path = models_dir().join("ch4-box.urdf");
    let o = slung(&["check-model", path.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}{}", text(&o.stderr));
    assert!(out.contains("4 quadrotors carrying one payload"), "{out}");
    // M_T = 0.5 + 4 (0.755 + 5 · 0.01) = 3.72 kg.
    assert!(out.contains("total mass M_T     3.72 kg"), "{out}");
    assert!(out.contains("analytic  yes"), "{out}");
}

#[test]
fn check_model_prints_the_derived_model() {
    let o = slung(&[
        "check-model",
        models_dir().join("ch3-five-link.urdf").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for want in [
        "model \"ch3-five-link\" is valid",
        "joint5 (spherical) ─ payload",
        "cable: 5 link(s)",
        "total mass M₀₀     1 kg",
        "hover thrust       9.81 N",
        "rotors            not given",
    ] {
        assert!(out.contains(want), "no {want:?} in\n{out}");
    }
    let o = slung(&[
        "check-model",
        models_dir().join("ch2-quadrotor.urdf").to_str().unwrap(),
    ]);
    let out = text(&o.stdout);
    // Thesis-frame J₁₂ = +0.061785e-2 (the file has ixy = −0.061785e-2).
    assert!(out.contains(" 6.178500e-4"), "{out}");
    assert!(out.contains("thrust per rotor 0 … 3.2 N"), "{out}");
    assert!(out.contains("hover thrust       7.40655 N"), "{out}");
}

#[test]
fn check_model_reports_a_model_only_the_engine_can_run() {
    let path = scratch("offset.urdf");
    let o = slung(&[
        "model",
        "--from",
        "ch5",
        "--link-inertia",
        "1e-6",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // Move the attachment point 5 cm below the centre of mass.
    let t = std::fs::read_to_string(&path).unwrap().replacen(
        "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n  </joint>",
        "<origin xyz=\"0 0 -0.05\" rpy=\"0 0 0\"/>\n  </joint>",
        1,
    );
    std::fs::write(&path, t).unwrap();
    let o = slung(&["check-model", path.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}{}", text(&o.stderr));
    assert!(
        out.contains("analytic  no: quadrotor: the cable is attached at [0, 0, 0.05] m"),
        "{out}"
    );
    assert!(out.contains("rapier    yes"), "{out}");
}

#[test]
fn check_model_rejects_a_bad_file_without_panicking() {
    let path = scratch("bad.urdf");
    std::fs::write(
        &path,
        "<robot name=\"x\">\n  <link name=\"quad\">\n    <inertial>\n      <mass value=\"-1\"/>\n      \
         <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n    </inertial>\n  </link>\n</robot>\n",
    )
    .unwrap();
    let o = slung(&["check-model", path.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_no_panic(&o);
    let err = text(&o.stderr);
    assert!(err.starts_with("error: "), "{err}");
    assert!(
        err.contains(&format!(
            "{}:4: link \"quad\": mass must be positive",
            path.display()
        )),
        "{err}"
    );

    for (name, content) in [
        ("malformed.urdf", "<robot><link name=\"a\"></robot>"),
        ("empty.urdf", ""),
    ] {
        let path = scratch(name);
        std::fs::write(&path, content).unwrap();
        let o = slung(&["check-model", path.to_str().unwrap()]);
        assert!(!o.status.success(), "{name}");
        assert_no_panic(&o);
        assert!(
            text(&o.stderr).starts_with("error: "),
            "{}",
            text(&o.stderr)
        );
    }
    let o = slung(&["check-model", "/nonexistent/vehicle.urdf"]);
    assert!(!o.status.success());
    assert_no_panic(&o);
    assert!(
        text(&o.stderr).contains("error: /nonexistent/vehicle.urdf: cannot read"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn model_writes_a_file_that_check_model_accepts() {
    let path = scratch("fifty.urdf");
    let o = slung(&[
        "model",
        "--from",
        "ch3",
        "--links",
        "50",
        "--link-mass",
        "0.01",
        "--link-length",
        "0.01",
        "--payload-mass",
        "0.2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("50 cable link(s)"),
        "{}",
        text(&o.stderr)
    );
    let o = slung(&["check-model", path.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}{}", text(&o.stderr));
    assert!(out.contains("cable: 50 link(s)"), "{out}");
    assert!(out.contains("joint50 (spherical) ─ payload"), "{out}");
    // 0.5 + 49 × 0.01 + 0.2 kg.
    assert!(out.contains("total mass M₀₀     1.19 kg"), "{out}");
    assert!(out.contains("hover thrust       11.6739 N"), "{out}");

    // It refuses to overwrite without --force.
    let o = slung(&["model", "--from", "ch2", "--out", path.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_no_panic(&o);
    assert!(text(&o.stderr).contains("--force"), "{}", text(&o.stderr));
    let o = slung(&[
        "model",
        "--from",
        "ch2",
        "--force",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn model_with_explicit_values_and_per_link_lists() {
    let path = scratch("explicit.urdf");
    let o = slung(&[
        "model",
        "--mass",
        "1.2",
        "--inertia",
        "0.01,0.001,0,0.001,0.01,0,0,0,0.02",
        "--arm-length",
        "0.2",
        "--torque-coefficient",
        "0.01",
        "--thrust-max",
        "6",
        "--link-mass",
        "0.05,0.05,0.3",
        "--link-length",
        "0.2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let m = slung_models::load_urdf(&path).unwrap();
    assert_eq!(m.name, "explicit");
    assert_eq!(m.quadrotor.inertia[(0, 1)], 0.001);
    let masses: Vec<f64> = m.cable.iter().map(|l| l.mass).collect();
    assert_eq!(masses, [0.05, 0.05, 0.3]);
    assert!(m.cable.iter().all(|l| l.length == 0.2));
    assert_eq!(m.quadrotor.rotors.unwrap().thrust_max, 6.0);
}

#[test]
fn model_rejects_bad_arguments_with_a_message() {
    for (args, want) in [
        (vec!["model", "--out", "x.urdf"], "--from ch2|ch3|ch5"),
        (
            vec![
                "model",
                "--from",
                "ch3",
                "--links",
                "3",
                "--link-mass",
                "0.1,0.2",
                "--link-length",
                "0.1",
            ],
            "--link-mass has 2 values for 3 links",
        ),
        (
            vec![
                "model",
                "--from",
                "ch3",
                "--links",
                "3",
                "--link-length",
                "0.1",
            ],
            "needs --link-mass",
        ),
        (
            vec![
                "model",
                "--from",
                "ch3",
                "--link-mass",
                "-0.1",
                "--link-length",
                "0.1",
            ],
            "mass must be finite and positive",
        ),
        (
            vec!["model", "--from", "ch2", "--payload-mass", "0.1"],
            "payload mass needs a cable",
        ),
        (
            vec!["model", "--from", "ch3", "--inertia-diagonal", "1,1,3"],
            "triangle",
        ),
        (
            vec![
                "model",
                "--mass",
                "1",
                "--inertia-diagonal",
                "1,1,1",
                "--thrust-max",
                "3",
            ],
            "rotors need",
        ),
    ] {
        let mut a = args.clone();
        let out = scratch("never-written.urdf");
        if !a.contains(&"--out") {
            a.extend(["--out", out.to_str().unwrap()]);
        }
        let o = slung(&a);
        assert!(!o.status.success(), "{args:?}");
        assert_no_panic(&o);
        let err = text(&o.stderr);
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "{args:?} wrote a file");
    }
}

#[test]
fn model_to_stdout() {
    let o = slung(&["model", "--from", "ch5", "--out", "-"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let urdf = text(&o.stdout);
    let v = slung_models::parse_urdf(&urdf, "stdout").unwrap();
    let shipped = slung_models::load_urdf(&models_dir().join("ch5-one-link.urdf")).unwrap();
    assert_eq!(v.model, shipped);
}

/// The shipped scenarios name their vehicle by URDF file; the same vehicle written as an
/// inline `[model]` table (as the scenarios had it before) gives a byte-identical trace.
#[test]
fn urdf_and_inline_models_give_identical_traces() {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    for (name, inline) in [
        (
            "ch2-open-loop-tumble",
            r#"[model]
name = "ch2-quadrotor"

[model.quadrotor]
name = "quadrotor"
mass = 0.755
inertia = [
    [5.5711e-2, 0.061785e-2, -0.02506e-2],
    [0.061785e-2, 5.5757e-2, 0.010085e-2],
    [-0.02506e-2, 0.010085e-2, 1.05053e-2],
]

"#,
        ),
        (
            "ch3-open-loop-swing",
            r#"[model]
name = "ch3-five-link"

[model.quadrotor]
name = "quadrotor"
mass = 0.5
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]

[model.uniform_cable]
links = 5
mass = 0.1
length = 0.1

"#,
        ),
    ] {
        let file_scenario = scenarios.join(format!("{name}.toml"));
        let toml = std::fs::read_to_string(&file_scenario).unwrap();
        assert!(
            toml.contains("file = \"../models/"),
            "{name} no longer uses a URDF file"
        );
        let (start, end) = (
            toml.find("[model]").unwrap(),
            toml.find("[initial]").unwrap(),
        );
        let inline_scenario = scratch(&format!("{name}-inline.toml"));
        std::fs::write(
            &inline_scenario,
            format!("{}{inline}{}", &toml[..start], &toml[end..]),
        )
        .unwrap();
        let mut traces = Vec::new();
        for (tag, scenario) in [("file", &file_scenario), ("inline", &inline_scenario)] {
            let out = scratch(&format!("{name}-{tag}-out"));
            let _ = std::fs::remove_dir_all(&out);
            let o = slung(&[
                "run",
                scenario.to_str().unwrap(),
                "--plant",
                "analytic",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{name} ({tag}): {}", text(&o.stderr));
            traces.push(std::fs::read(out.join("trace.csv")).unwrap());
        }
        assert!(
            traces[0] == traces[1],
            "{name}: the URDF and inline traces differ"
        );
    }
}

#[test]
fn model_writes_an_assembly_that_check_model_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.urdf");
    let o = slung(&[
        "model",
        "--vehicles",
        "3",
        "--cable-links",
        "1,2,3",
        "--link-mass",
        "0.02",
        "--link-length",
        "0.3",
        "--payload-mass",
        "0.4",
        "--payload-box",
        "0.6,0.6,0.1",
        "--attach",
        "0.3,0,-0.05,-0.15,0.26,-0.05,-0.15,-0.26,-0.05",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("3 quadrotor(s), 6 cable link(s)"),
        "{}",
        text(&o.stderr)
    );
    let o = slung(&["check-model", path.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(o.status.success(), "{out}{}", text(&o.stderr));
    assert!(out.contains("3 quadrotors carrying one payload"), "{out}");
}
