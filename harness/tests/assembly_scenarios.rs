//! Assembly scenarios (thesis Ch. 4) in the harness: the TOML's errors name the key and
//! the problem, the kinds dispatch, the open-loop hover holds, the trace and diagnostics
//! have their documented columns, `slung run` writes its files, and `check-gains` fails
//! gains whose attitude loop is not Hurwitz.

use std::path::{Path, PathBuf};

use slung_harness::control::assembly_gain_check::check_assembly_gains;
use slung_harness::plants::PlantKind;
use slung_harness::recorded_run::run_recorded;
use slung_harness::run::simulate;
use slung_harness::scenario::{scenario_kind, AssemblyScenario, ScenarioKind};
use slung_harness::Scenario;

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn head(model: &str, duration: f64) -> String {
    format!(
        "duration = {duration}\ncontrol_step = 0.001\n[model]\nfile = \"{}\"\n",
        models().join(model).display()
    )
}

const ROD_CONTROLLER: &str = "[controller]\nkind = \"payload-assembly\"\nx0_d = [0.0, 0.0, -1.0]\n";

fn parse(text: &str) -> Result<AssemblyScenario, String> {
    AssemblyScenario::parse(text, Path::new("a.toml")).map_err(|e| e.to_string())
}

fn rejected(text: &str, needle: &str) {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            assert!(e.contains(needle), "`{needle}` not in: {e}");
            assert!(e.contains("a.toml"), "file not named: {e}");
        }
    }
}

#[test]
fn a_rod_scenario_resolves_with_its_defaults() {
    let s = parse(&format!("{}{ROD_CONTROLLER}", head("ch4-rod.urdf", 0.1))).unwrap();
    assert_eq!(s.model.vehicle_count(), 2);
    assert_eq!(s.steps, 100);
    assert_eq!((s.rapier.substeps, s.rapier.link_inertia), (16, 1e-7));
    assert_eq!(s.analytic.substeps, 1);
    // Hanging, level, at rest by default.
    assert!(s
        .initial
        .carriers
        .iter()
        .all(|c| c.r == nalgebra::Matrix3::identity()
            && c.links.iter().all(|l| l.q == nalgebra::Vector3::z())));
    let cols = s.controller().diagnostic_columns();
    for c in [
        "t", "ex1", "ex2", "ex3", "Psi0", "Psi1", "Psi2", "e_q", "f1", "f2",
    ] {
        assert!(cols.iter().any(|x| x == c), "no diagnostics column {c}");
    }
}

#[test]
fn unknown_keys_and_bad_values_are_named() {
    let h = head("ch4-rod.urdf", 0.1);
    rejected(&format!("{h}{ROD_CONTROLLER}speed = 1\n"), "speed");
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nxx = [0, 0, 0]\n"),
        "xx",
    );
    rejected(
        &format!(
            "{h}{ROD_CONTROLLER}[[initial.vehicles]]\nomega = [0, 0, 0]\n[[initial.vehicles]]\n"
        ),
        "omega",
    );
    rejected(&format!("{h}{ROD_CONTROLLER}k_x = 1.0\n"), "k_x");
    rejected(
        &format!("{h}{ROD_CONTROLLER}[controller.lqr]\nposition = -1.0\n"),
        "controller.lqr.position must be positive",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nx = [nan, 0, 0]\n"),
        "initial.x[0] must be a finite number",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[[initial.vehicles]]\nlinks = [[0.0, 0.0, 1.1]]\n[[initial.vehicles]]\n"),
        "initial.vehicles[0].links[0] is not a unit vector",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[[initial.vehicles]]\nlinks = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]\n[[initial.vehicles]]\n"),
        "initial.vehicles[0].links has 2 directions but cable 1 has 1 links",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[[initial.vehicles]]\n"),
        "has 1 entries but the model has 2 vehicles",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nR = [1, 0, 0, 0, 1, 0, 0, 0, 1]\nrotation = {{ axis = \"x\", degrees = 3 }}\n"),
        "gives both R and rotation",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nR = [1, 0, 0, 0, 1, 0, 0, 0]\n"),
        "initial.R must be 9 numbers",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nR = [2, 0, 0, 0, 1, 0, 0, 0, 1]\n"),
        "initial.R is not a rotation",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[initial]\nrotation = {{ axis = \"w\", degrees = 3 }}\n"),
        "initial.rotation.axis = \"w\"",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[[disturbance.vehicles]]\ndelta_x = [1, 0, 0]\n"),
        "[[disturbance.vehicles]] has 1 entries",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}k_z = 2.0\n"),
        "controller.k_z is not used when integral = false",
    );
    rejected(
        &format!(
            "{h}{}",
            ROD_CONTROLLER.replace("payload-assembly", "geometric")
        ),
        "an assembly scenario takes kind = \"payload-assembly\"",
    );
    rejected(
        &format!("{h}[controller]\nkind = \"payload-assembly\"\n"),
        "controller.x0_d is missing",
    );
    rejected(&h, "no [input] and no [controller]");
    rejected(
        &format!("{h}{ROD_CONTROLLER}[input]\n"),
        "both [input] and [controller]",
    );
    rejected(
        &format!("{h}[[input.vehicles]]\nf = \"float\"\n[[input.vehicles]]\n"),
        "input.vehicles[0].f = \"float\"",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[plant.rapier]\nsubsteps = 0\n"),
        "plant.rapier.substeps must be at least 1",
    );
    rejected(
        &format!("{h}{ROD_CONTROLLER}[plant.analytic]\nsolver = \"magic\"\n"),
        "plant.analytic.solver",
    );
    rejected(
        &format!("{}{ROD_CONTROLLER}", head("ch4-rod.urdf", 0.1005)),
        "not a whole number of control steps",
    );
    let missing = format!(
        "duration = 0.1\ncontrol_step = 0.001\n[model]\nfile = \"nope.urdf\"\n{ROD_CONTROLLER}"
    );
    rejected(&missing, "[model] file");
}

#[test]
fn scenario_kinds_follow_the_model_file() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    assert_eq!(
        scenario_kind(&dir.join("ch4-box.toml")).unwrap(),
        ScenarioKind::Assembly
    );
    assert_eq!(
        scenario_kind(&dir.join("ch3-five-link.toml")).unwrap(),
        ScenarioKind::Vehicle
    );
    let e = scenario_kind(Path::new("/nonexistent/s.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/s.toml"), "{e}");
}

#[test]
fn open_loop_hover_holds_the_hanging_box_at_rest() {
    // The static equilibrium distribution of "hover" (the default for every vehicle):
    // the box must stay where it is to round-off over 0.2 s.
    let s = parse(&format!("{}[input]\n", head("ch4-box.urdf", 0.2))).unwrap();
    assert!(s.controller().diagnostic_columns().is_empty());
    let r = run_recorded(&s, PlantKind::Analytic).unwrap();
    assert!(r.control.is_empty());
    let z = r.series("payload.z").unwrap();
    let drift = z.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(drift < 1e-9, "the hovering box moved {drift:.3e} m");
    for c in [
        "t",
        "payload.x",
        "payload.R33",
        "payload.Wz",
        "quadrotor1.f",
        "quadrotor4.M3",
        "quadrotor2.R11",
        "cable3_link5.qz",
        "cable1_link1.vx",
        "cable4_link2.wy",
    ] {
        assert!(
            r.trace_columns.iter().any(|x| x == c),
            "no trace column {c}"
        );
    }
    // The vehicle sits 5 × 0.15 m above (e₃ down) its attachment on the top face.
    let qz = r.series("quadrotor1.z").unwrap();
    assert!((qz[0] - (-0.1 - 0.75)).abs() < 1e-12, "{}", qz[0]);
}

#[test]
fn a_diverging_open_loop_run_is_an_error_not_a_panic() {
    let text = format!(
        "{}{}",
        head("ch4-rod.urdf", 1.0),
        "[[input.vehicles]]\nf = 20000.0\n[[input.vehicles]]\nf = 20000.0\n"
    );
    let s = parse(&text).unwrap();
    let mut plant = s.build_plant(PlantKind::Analytic).unwrap();
    let mut controller = s.controller();
    let e = simulate(
        &s.grid(),
        plant.as_mut(),
        controller.as_mut(),
        false,
        |_, _, _| Ok(()),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("diverged"), "{e}");
}

#[test]
fn slung_run_writes_trace_control_json_and_plots_for_an_assembly() {
    let dir = tempfile::tempdir().unwrap();
    let scen = dir.path().join("rod.toml");
    std::fs::write(
        &scen,
        format!("{}{ROD_CONTROLLER}", head("ch4-rod.urdf", 0.05)),
    )
    .unwrap();
    let out = dir.path().join("out");
    slung_harness::cli::run::execute(slung_harness::cli::run::RunArgs {
        scenario: scen.clone(),
        plant: vec![PlantKind::Analytic],
        out: out.clone(),
        quiet: true,
        plots: true,
        max_output: slung_harness::output_budget::OutputLimit::None,
        replay: false,
        fps: slung_harness::replay::DEFAULT_FPS,
        format: slung_harness::atomic_csv::TableFormat::Csv,
    })
    .unwrap();
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let control = std::fs::read_to_string(out.join("control.csv")).unwrap();
    assert_eq!(trace.lines().count(), 52, "header + 51 rows");
    assert_eq!(control.lines().count(), 52);
    assert!(trace.starts_with("t,payload.x,"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["scenario"]["kind"], "assembly");
    assert_eq!(json["steps"], 50);
    for f in [
        "payload_x.svg",
        "psi0.svg",
        "psi_i.svg",
        "links.svg",
        "thrust.svg",
    ] {
        assert!(out.join("plots").join(f).exists(), "no plot {f}");
    }
}

#[test]
fn check_gains_fails_a_non_hurwitz_attitude_loop() {
    let h = head("ch4-rod.urdf", 0.1);
    let ok = parse(&format!("{h}{ROD_CONTROLLER}")).unwrap();
    let report = check_assembly_gains(&ok).unwrap();
    assert!(report.all_hold(), "{report}");
    // k_Ω(k_R + k_I) = 1e-4 · 100 < J k_I c₂ = 5.57e-3 · 100 · 100.
    let bad = parse(&format!(
        "{h}{ROD_CONTROLLER}integral = true\nk_R = 1e-4\nk_Omega = 1e-4\nk_I = 100.0\nc2 = 100.0\n"
    ))
    .unwrap();
    let report = check_assembly_gains(&bad).unwrap();
    assert!(!report.all_hold(), "{report}");
    let open = parse(&format!("{h}[input]\n")).unwrap();
    assert!(check_assembly_gains(&open)
        .unwrap_err()
        .to_string()
        .contains("open loop"));
}
