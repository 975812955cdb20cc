//! The analytic plant's integrator (RKMK4) is of order 4 on the trajectory itself.
//!
//! The payload position after 1 s of a 3-D swing of the Ch. 3 five-link vehicle is
//! computed at h = 2, 1, 0.5 ms and compared with a reference at h = 31.25 µs (16×
//! finer than the finest run, so its own error is ~16⁴ ≈ 6.5e4 times smaller). The
//! observed order log₂(e(h)/e(h/2)) must be near 4: 3.5–4.6. The vehicle position and
//! attitude are reported alongside. Both translational solves are checked, so a
//! low-order slip in either (e.g. a stage evaluated at the wrong state) would show.

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, LinkState, Plant, RigidBodyState, State};

/// The Ch. 3 vehicle (§3.5): 0.5 kg, five links of 0.1 kg and 0.1 m.
fn ch3_vehicle() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5])
}

/// The bent cable of scenarios/ch3-open-loop-swing.toml with every rate ×5 and a tilted,
/// turning vehicle.
fn swing_state(model: &VehicleModel) -> State {
    let dirs = [
        Vec3::new(0.0, 0.6, 0.8),
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(0.36, 0.48, 0.8),
        Vec3::new(-0.48, 0.36, 0.8),
        Vec3::new(0.0, -0.6, 0.8),
    ];
    let rates = [
        Vec3::new(1.0, 0.8, -0.6),
        Vec3::new(0.8, -1.5, -0.6),
        Vec3::new(0.8, -0.6, 0.0),
        Vec3::new(0.6, 0.8, 0.0),
        Vec3::new(0.5, 0.8, 0.6),
    ];
    let mut s = State::hanging(model, Vec3::zeros());
    s.body = RigidBodyState {
        x: Vec3::zeros(),
        v: Vec3::new(0.1, -0.2, 0.05),
        r: exp_so3(&Vec3::new(0.1, -0.2, 0.05)),
        omega: Vec3::new(1.0, -0.5, 1.5),
    };
    for (l, (d, w)) in s.links.iter_mut().zip(dirs.iter().zip(&rates)) {
        let q = d.normalize();
        *l = LinkState {
            q,
            omega: project_tangent(&q, &(w * 5.0)),
        };
    }
    s
}

/// The state after 1 s at step `h`.
fn run(solver: Solver, h: f64) -> State {
    let model = ch3_vehicle();
    let input = Input {
        f: 1.1 * model.hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    };
    let initial = swing_state(&model);
    let mut plant = AnalyticPlant::new(
        model,
        initial,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver,
        },
    )
    .unwrap();
    let steps = (1.0 / h).round() as usize;
    for _ in 0..steps {
        plant.step(&[input], h).unwrap();
    }
    plant.vehicle_state()
}

fn observed_order(solver: Solver) {
    let model = ch3_vehicle();
    let reference = run(solver, 5e-4 / 16.0);
    let hs = [2e-3, 1e-3, 5e-4];
    let mut payload = [0.0; 3];
    let mut vehicle = [0.0; 3];
    let mut attitude = [0.0; 3];
    for (k, &h) in hs.iter().enumerate() {
        let s = run(solver, h);
        payload[k] = (s.payload_position(&model) - reference.payload_position(&model)).norm();
        vehicle[k] = (s.body.x - reference.body.x).norm();
        attitude[k] = (s.body.r - reference.body.r).norm();
    }
    let order = |e: &[f64; 3]| [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    let p = order(&payload);
    // The attitude does not depend on the cable (EL4 is decoupled) and is integrated to
    // ~1e-12 already at 2 ms, so its error is reported for the record only.
    eprintln!(
        "{solver:?}: payload error at h = 2, 1, 0.5 ms: {:.3e}, {:.3e}, {:.3e} m, orders {:.2}, {:.2}; \
         vehicle {:.3e}, {:.3e}, {:.3e} m, orders {:.2?}; ‖R − R_ref‖ {:.1e}, {:.1e}, {:.1e} (round-off floor)",
        payload[0], payload[1], payload[2], p[0], p[1],
        vehicle[0], vehicle[1], vehicle[2], order(&vehicle),
        attitude[0], attitude[1], attitude[2],
    );
    for o in p {
        assert!((3.5..=4.6).contains(&o), "payload: observed order {o:.2}");
    }
    for o in order(&vehicle) {
        assert!((3.5..=4.6).contains(&o), "vehicle: observed order {o:.2}");
    }
}

#[test]
fn payload_position_converges_at_fourth_order_with_the_recursive_solve() {
    observed_order(Solver::Recursive);
}

#[test]
fn payload_position_converges_at_fourth_order_with_the_dense_solve() {
    observed_order(Solver::Dense);
}
