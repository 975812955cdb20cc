//! The hanging equilibrium is an equilibrium of the plant to round-off: a level
//! vehicle (R = I, Ω = 0, M = 0) with every link straight down (qᵢ = e₃, ωᵢ = 0) under
//! thrust equal to the total weight, f = (m + Σmᵢ) g, stays at rest. Pins that the
//! gravity, tension and thrust terms balance exactly in both translational solves: a
//! wrong hanging-mass sum (Σ_{a≥i} m_a) or a wrong sign leaves a residual acceleration,
//! which over 10 s moves the masses by ½at² ≫ 1e-12 m.

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::Vec3;
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, Plant, State};

fn rest_drift(model: VehicleModel, solver: Solver) -> (f64, f64) {
    // At the origin, so that displacements are resolved to ~1e-17 m, not to ulp(x).
    let x0 = Vec3::zeros();
    let initial = State::hanging(&model, x0);
    let p0 = {
        let mut p = vec![x0];
        p.extend(initial.link_positions(&model));
        p
    };
    let input = Input {
        f: model.hover_thrust(),
        moment: Vec3::zeros(),
    };
    let mut plant = AnalyticPlant::new(
        model.clone(),
        initial,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver,
        },
    )
    .unwrap();
    let (mut dx, mut dv) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        plant.step(&[input], 1e-3).unwrap();
        let s = plant.state_ref();
        let mut p = vec![s.body.x];
        p.extend(s.link_positions(&model));
        for (a, b) in p.iter().zip(&p0) {
            dx = dx.max((a - b).norm());
        }
        let mut v = vec![s.body.v];
        v.extend(s.link_velocities(&model));
        dv = v.iter().map(|v| v.norm()).fold(dv, f64::max);
        dv = dv.max(s.body.omega.norm());
        assert!((s.body.r - Matrix3::identity()).norm() <= 1e-15);
    }
    (dx, dv)
}

fn ch3_vehicle() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5])
}

/// Unequal masses and lengths, so that every hanging-mass sum differs.
fn uneven_vehicle() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.755,
        Matrix3::from_diagonal(&Vec3::new(0.0557, 0.0557, 0.105)),
    )
    .with_cable(&[(0.03, 0.2), (0.11, 0.05), (0.07, 0.31), (0.2, 0.12)])
}

#[test]
fn hanging_chain_under_hover_thrust_stays_at_rest_for_ten_seconds() {
    for (name, model) in [
        ("Ch. 3 five-link", ch3_vehicle()),
        ("uneven four-link", uneven_vehicle()),
    ] {
        for solver in [Solver::Recursive, Solver::Dense] {
            let (dx, dv) = rest_drift(model.clone(), solver);
            eprintln!(
                "{name}, {solver:?}: over 10 s max point-mass displacement {dx:.3e} m, max speed {dv:.3e}"
            );
            assert!(dx <= 1e-12, "{name}, {solver:?}: moved {dx:.3e} m");
        }
    }
}
