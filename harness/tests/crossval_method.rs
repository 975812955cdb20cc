//! The cross-validation machinery on a stand-in engine whose behaviour is known: the
//! analytic plant itself at a ladder of RKMK4 substeps (order 4). It must converge at
//! order 4 to the reference and pass; the same stand-in with a 1 % heavier payload must
//! fail on the gap, however fine its steps.

use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_harness::cli::crossval::reference_samples;
use slung_harness::crossval::{run_study, StudyOptions};
use slung_harness::plants::engine_equivalent_model;
use slung_harness::scenario::VehicleScenario;
use slung_plant::{Plant, PlantError};

const SCENARIO: &str = r#"
duration = 0.3
control_step = 0.01
output_step = 0.01
[model]
[model.quadrotor]
mass = 0.5
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]
[model.uniform_cable]
links = 3
mass = 0.1
length = 0.1
[[initial.links]]
q = [0.0, 0.6, 0.8]
omega = [1.0, 0.8, -0.6]
[[initial.links]]
q = [0.6, 0.0, 0.8]
omega = [0.8, -1.5, -0.6]
[[initial.links]]
q = [0.0, 0.0, 1.0]
omega = [0.5, 0.0, 0.0]
[[input.segments]]
f = "hover"
M = [1e-3, -2e-3, 5e-4]
"#;

fn stand_in(
    mass_factor: f64,
) -> impl Fn(&VehicleScenario, usize) -> Result<Box<dyn Plant>, PlantError> {
    move |s: &VehicleScenario, k: usize| {
        let mut m = engine_equivalent_model(&s.model, &s.rapier);
        if let Some(l) = m.cable.last_mut() {
            l.mass *= mass_factor;
        }
        Ok(Box::new(AnalyticPlant::new(
            m,
            s.initial.clone(),
            s.disturbance(),
            AnalyticOptions {
                substeps: k,
                ..Default::default()
            },
        )?) as Box<dyn Plant>)
    }
}

fn options() -> StudyOptions {
    StudyOptions {
        ladder: vec![1, 2, 4],
        horizon: None,
        position: None,
        angle: None,
        velocity: None,
        rate: None,
        expected_order: 4.0,
    }
}

#[test]
fn an_order_four_stand_in_converges_at_order_four_and_passes() {
    let s = VehicleScenario::parse(SCENARIO, std::path::Path::new("stand-in.toml")).unwrap();
    let study = run_study(&s, &options(), &reference_samples, &stand_in(1.0)).unwrap();
    let payload = study
        .quantities
        .iter()
        .find(|q| q.name == "payload position")
        .unwrap();
    let p = payload.orders[0].expect("resolvable errors");
    assert!((p - 4.0).abs() < 0.4, "observed order {p}");
    // The reference runs at 4 substeps, the finest rung too: what is left is the
    // reference's own O(h⁴) error seen through the extrapolation, far below 1e-5 m.
    assert!(payload.gap < 1e-7, "gap {}", payload.gap);
    assert!(
        study.pass,
        "{:#?}",
        study
            .quantities
            .iter()
            .filter(|q| !q.pass)
            .collect::<Vec<_>>()
    );
    assert!(
        (study.horizon - 0.3).abs() < 1e-12,
        "horizon {}",
        study.horizon
    );
}

#[test]
fn a_biased_stand_in_fails_on_the_gap() {
    let s = VehicleScenario::parse(SCENARIO, std::path::Path::new("stand-in.toml")).unwrap();
    let study = run_study(&s, &options(), &reference_samples, &stand_in(1.01)).unwrap();
    assert!(!study.pass);
    let payload = study
        .quantities
        .iter()
        .find(|q| q.name == "payload position")
        .unwrap();
    assert!(!payload.pass && payload.note.contains("gap"), "{payload:?}");
    assert!(payload.gap > 1e-5, "gap {}", payload.gap);
}

#[test]
fn the_report_is_written_with_plots() {
    let s = VehicleScenario::parse(SCENARIO, std::path::Path::new("stand-in.toml")).unwrap();
    let study = run_study(&s, &options(), &reference_samples, &stand_in(1.0)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let md = slung_harness::crossval::write_report(&study, dir.path()).unwrap();
    let text = std::fs::read_to_string(md).unwrap();
    assert!(text.contains("payload position") && text.contains("PASS"));
    assert!(dir.path().join("crossval-position.svg").exists());
}
