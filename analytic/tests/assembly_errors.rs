//! Bad models, states, inputs and options give a clear `PlantError`, never a panic, and a
//! failed step leaves the plant's state and work as they were.

mod assembly_common;

use assembly_common::*;
use slung_analytic::assembly::{
    assembly_accelerations, assembly_accelerations_with, AssemblyAnalyticPlant, AssemblyOptions,
    AssemblySolver,
};
use slung_geometry::Vec3;
use slung_models::GRAVITY;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant, PlantError};

fn hover(n: usize) -> Vec<Input> {
    vec![
        Input {
            f: 9.0,
            moment: Vec3::zeros()
        };
        n
    ]
}

fn plant() -> AssemblyAnalyticPlant {
    let m = thesis_box_4x5();
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap()
}

fn err_text(e: PlantError) -> String {
    e.to_string()
}

#[test]
fn the_plant_reports_its_name_and_solve() {
    let p = plant();
    assert_eq!(p.name(), "analytic");
    assert!(p.uses_structured_solve());
    let m = thesis_box(5, 0.01, 0.15, 1e-7);
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let p = AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap();
    assert!(
        p.uses_structured_solve(),
        "links with inertia take the structured solve too (joint-force cables)"
    );
}

#[test]
fn wrong_number_of_inputs() {
    let mut p = plant();
    let e = err_text(p.step(&hover(3), 1e-3).unwrap_err());
    assert!(e.contains("3 inputs") && e.contains("4 vehicles"), "{e}");
}

#[test]
fn non_finite_input_names_the_vehicle() {
    let mut p = plant();
    let mut u = hover(4);
    u[2].moment.y = f64::NAN;
    let e = err_text(p.step(&u, 1e-3).unwrap_err());
    assert!(e.contains("vehicle 3") && e.contains("quad3"), "{e}");
}

#[test]
fn bad_step_size() {
    let mut p = plant();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(p.step(&hover(4), dt), Err(PlantError::Input(_))),
            "dt = {dt}"
        );
    }
}

#[test]
fn divergence_is_an_error_and_leaves_the_state() {
    let mut p = plant();
    p.step(&hover(4), 1e-3).unwrap();
    let before = p.assembly_state();
    let work = p.work();
    let mut u = hover(4);
    u[0].f = 1e300;
    let e = p.step(&u, 1.0).unwrap_err();
    assert!(matches!(e, PlantError::Diverged { .. }), "{e}");
    assert_eq!(p.assembly_state(), before);
    assert_eq!(p.work(), work);
    // And the plant can go on.
    p.step(&hover(4), 1e-3).unwrap();
}

/// Whether the failure shows in an evaluation (a thrust whose accelerations overflow: the
/// state untouched) or only in what a step reached (a moment whose power overflows: the
/// attitude equations decouple from the cables, so every evaluation is finite and the
/// work is not), with one substep (the stepper puts the state back) or several (the
/// plant's copy does), the plant is left as it was before the step.
#[test]
fn a_failed_step_leaves_the_state_whichever_check_fails() {
    let mut seen = Vec::new();
    for substeps in [1, 3] {
        for (thrust, moment) in [(f64::MAX, 0.0), (GRAVITY, 1e155)] {
            let m = thesis_box_4x5();
            let options = AssemblyOptions {
                substeps,
                ..AssemblyOptions::default()
            };
            let initial = AssemblyState::hanging(&m, Vec3::zeros());
            let mut p =
                AssemblyAnalyticPlant::new(m, initial, AssemblyDisturbance::default(), options)
                    .unwrap();
            p.step(&hover(4), 1e-3).unwrap();
            let (before, work) = (p.assembly_state(), p.work());
            let mut u = hover(4);
            u[0].f = thrust;
            u[0].moment.x = moment;
            let e = p.step(&u, 1e-3).unwrap_err();
            assert!(matches!(e, PlantError::Diverged { .. }), "{e}");
            assert_eq!(p.assembly_state(), before, "{substeps} substeps, {e}");
            assert_eq!(p.work().to_bits(), work.to_bits());
            p.step(&hover(4), 1e-3).unwrap();
            seen.push(err_text(e));
        }
    }
    // Both checks were exercised.
    assert!(
        seen.iter().any(|e| e.contains("payload equations")),
        "{seen:?}"
    );
    assert!(
        seen.iter().any(|e| e.contains("NaN or infinite")),
        "{seen:?}"
    );
}

#[test]
fn initial_state_is_checked() {
    let m = thesis_box_4x5();
    let mut s = AssemblyState::hanging(&m, Vec3::zeros());
    s.carriers[1].links[2].q = Vec3::new(0.0, 0.0, 1.01);
    let e = AssemblyAnalyticPlant::new(
        m.clone(),
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlantError::InitialState(_)), "{e}");
    let mut s = AssemblyState::hanging(&m, Vec3::zeros());
    s.carriers.pop();
    let e = AssemblyAnalyticPlant::new(
        m.clone(),
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap_err();
    assert!(err_text(e).contains("3 vehicle states"));
    let mut s = AssemblyState::hanging(&m, Vec3::zeros());
    s.payload.omega.x = f64::NAN;
    assert!(AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default()
    )
    .is_err());
}

#[test]
fn models_the_analytic_plant_cannot_run_are_refused() {
    let mut m = thesis_box_4x5();
    m.carriers[0].quadrotor.cable_attachment = Vec3::new(0.0, 0.0, 0.05);
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let e = AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlantError::Unsupported(_)), "{e}");

    let mut m = thesis_box_4x5();
    m.carriers[2].cable[1].center_of_mass = 0.05;
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let e = AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlantError::Unsupported(_)), "{e}");

    let mut m = thesis_box_4x5();
    m.payload.mass = -1.0;
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let e = AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlantError::Model(_)), "{e}");
}

#[test]
fn options_and_disturbances_are_checked() {
    let m = thesis_box_4x5();
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let e = AssemblyAnalyticPlant::new(
        m.clone(),
        s.clone(),
        AssemblyDisturbance::default(),
        AssemblyOptions {
            substeps: 0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(err_text(e).contains("substeps"));
    let d = AssemblyDisturbance {
        vehicle_force: vec![Vec3::zeros(); 3],
        vehicle_moment: vec![],
    };
    let e = AssemblyAnalyticPlant::new(m.clone(), s.clone(), d, AssemblyOptions::default())
        .unwrap_err();
    assert!(err_text(e).contains("vehicle_force has 3 entries"));
    let d = AssemblyDisturbance {
        vehicle_force: vec![],
        vehicle_moment: vec![Vec3::new(f64::INFINITY, 0.0, 0.0); 4],
    };
    assert!(
        AssemblyAnalyticPlant::new(m.clone(), s.clone(), d, AssemblyOptions::default()).is_err()
    );
    // The structured solve carries link inertia (joint-force cables).
    let mi = thesis_box(5, 0.01, 0.15, 1e-7);
    let si = AssemblyState::hanging(&mi, Vec3::zeros());
    assert!(AssemblyAnalyticPlant::new(
        mi,
        si,
        AssemblyDisturbance::default(),
        AssemblyOptions {
            substeps: 1,
            solver: AssemblySolver::Structured,
        },
    )
    .is_ok());
    let _ = s;
}

#[test]
fn the_pure_function_checks_its_arguments() {
    let m = thesis_box_4x5();
    let s = AssemblyState::hanging(&m, Vec3::zeros());
    let none = AssemblyDisturbance::default();
    assert!(assembly_accelerations(&m, &s, &hover(2), &none).is_err());
    let mut bad = s.clone();
    bad.carriers[0].links.pop();
    let e = err_text(assembly_accelerations(&m, &bad, &hover(4), &none).unwrap_err());
    assert!(e.contains("4 link states"), "{e}");
    // At hover thrust on the symmetric box the accelerations vanish.
    let f = (m.carriers[0].total_mass() + m.payload.mass / 4.0) * GRAVITY;
    let u = vec![
        Input {
            f,
            moment: Vec3::zeros()
        };
        4
    ];
    for solver in [AssemblySolver::Structured, AssemblySolver::Dense] {
        let a = assembly_accelerations_with(&m, &s, &u, &none, solver).unwrap();
        assert!(
            a.payload_acceleration.norm() < 1e-13,
            "{:?}",
            a.payload_acceleration
        );
        for c in &a.carriers {
            assert!(c
                .link_angular_accelerations
                .iter()
                .all(|w| w.norm() < 1e-12));
        }
    }
}
