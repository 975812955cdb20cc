//! The shipped default is accurate: scenarios/ch3-open-loop-swing.toml, run on the
//! analytic plant exactly as the scenario configures it (its control step, its
//! `[plant.analytic]` options), keeps the payload within 1e-6 m of a converged solution
//! over the first 1 s.
//!
//! The converged solution is the same plant with 16 RKMK4 substeps per control step (the
//! input is held over the control step in both, so only the integration error differs).
//! Its own error is estimated against 32 substeps and must be negligible (≤ 1e-9 m),
//! or the comparison would measure the reference.

use std::path::PathBuf;

use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_harness::control::controller_for;
use slung_harness::scenario::VehicleScenario;
use slung_plant::{Input, Plant, State};

fn scenario() -> VehicleScenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join("ch3-open-loop-swing.toml");
    VehicleScenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The states at every control step of the first `horizon` s, with `substeps`.
fn trajectory(sc: &VehicleScenario, options: AnalyticOptions, horizon: f64) -> Vec<State> {
    let mut plant = AnalyticPlant::new(
        sc.model.clone(),
        sc.initial.clone(),
        sc.disturbance(),
        options,
    )
    .unwrap();
    let mut controller = controller_for(sc);
    let dt = sc.control_step;
    let steps = ((horizon / dt).round() as usize).min(sc.steps);
    let mut out = Vec::with_capacity(steps);
    let mut input = [Input::zero()];
    for k in 0..steps {
        let mut measured = plant.state();
        measured.set_t(k as f64 * dt);
        controller.step(&measured, dt, &mut input).unwrap();
        plant.step(&input, dt).unwrap();
        out.push(plant.vehicle_state());
    }
    out
}

/// max over the trajectories of the payload distance, m.
fn max_payload_gap(sc: &VehicleScenario, a: &[State], b: &[State]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x.payload_position(&sc.model) - y.payload_position(&sc.model)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn ch3_open_loop_swing_default_keeps_the_payload_within_a_micrometre_over_one_second() {
    let sc = scenario();
    let default = sc.analytic;
    let with = |substeps| AnalyticOptions {
        substeps: default.substeps * substeps,
        ..default
    };
    let shipped = trajectory(&sc, default, 1.0);
    let converged = trajectory(&sc, with(16), 1.0);
    let finer = trajectory(&sc, with(32), 1.0);
    assert!((shipped.len() as f64 * sc.control_step - 1.0).abs() < 1e-9);

    let err = max_payload_gap(&sc, &shipped, &converged);
    let reference_err = max_payload_gap(&sc, &converged, &finer);
    let final_err = (shipped.last().unwrap().payload_position(&sc.model)
        - converged.last().unwrap().payload_position(&sc.model))
    .norm();
    eprintln!(
        "{}: control step {} s, {} substep(s), {:?} solve: max payload error over 1 s = {err:.3e} m \
         (at 1 s: {final_err:.3e} m); reference (16 substeps) vs 32 substeps: {reference_err:.3e} m",
        sc.name, sc.control_step, default.substeps, default.solver
    );
    assert!(
        reference_err <= 1e-9,
        "reference not converged: {reference_err:.3e} m"
    );
    assert!(
        err <= 1e-6,
        "payload error {err:.3e} m at the shipped default"
    );
}
