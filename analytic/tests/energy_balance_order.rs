//! Energy balance of the analytic plant and its order of convergence.
//!
//! In the continuous system dE/dt = P, with E = T + V of the Ch. 3 Lagrangian (eqs. KE,
//! PE) and P the power of the thrust, the moment and the disturbances; so
//! E(t) − E(0) − W(t) = 0 with W = ∫P dt. The plant integrates W with the same RK4
//! stages as the state, so the discrete residual is pure integrator error: it must be
//! small and must shrink like h⁴ (RKMK4 is order 4). A missing or wrong term in the
//! equations of motion (a wrong Mᵢⱼ, a dropped ‖q̇ⱼ‖² term, a thrust or disturbance
//! applied in the wrong frame) leaves an h-independent residual, and the observed order
//! collapses towards 0; a first- or second-order slip in the integrator shows as order
//! 1 or 2.
//!
//! Runs at h = 2, 1, 0.5 ms over 1 s of a 3-D swing of the Ch. 3 five-link vehicle
//! (thrust 10 % above hover, a small constant moment, link rates of several rad/s).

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

/// The bent cable of scenarios/ch3-open-loop-swing.toml with every rate ×5 and a tilted
/// vehicle: a lively 3-D swing.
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

/// E(T) − E(0) − W(T) and W(T) after `t_end` s at step `h`.
fn residual(disturbance: &Disturbance, h: f64, t_end: f64) -> (f64, f64) {
    let model = ch3_vehicle();
    let input = Input {
        f: 1.1 * model.hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    };
    let initial = swing_state(&model);
    let mut plant = AnalyticPlant::new(
        model,
        initial,
        disturbance.clone(),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .unwrap();
    let e0 = plant.energy();
    let steps = (t_end / h).round() as usize;
    for _ in 0..steps {
        plant.step(&[input], h).unwrap();
    }
    (plant.energy() - e0 - plant.work(), plant.work())
}

/// Residuals at h, h/2, h/4 and the two observed orders log₂(eₖ/eₖ₊₁).
fn study(disturbance: &Disturbance, label: &str) -> ([f64; 3], [f64; 2], f64) {
    let hs = [2e-3, 1e-3, 5e-4];
    let mut e = [0.0; 3];
    let mut work = 0.0;
    for (k, &h) in hs.iter().enumerate() {
        let (r, w) = residual(disturbance, h, 1.0);
        e[k] = r;
        work = w;
    }
    let orders = [(e[0] / e[1]).abs().log2(), (e[1] / e[2]).abs().log2()];
    eprintln!(
        "{label}: W(1 s) = {work:.6} J; E − E₀ − W at h = 2, 1, 0.5 ms: \
         {:.3e}, {:.3e}, {:.3e} J; observed orders {:.2}, {:.2}",
        e[0], e[1], e[2], orders[0], orders[1]
    );
    (e, orders, work)
}

#[test]
fn energy_minus_input_work_converges_to_zero_at_fourth_order() {
    let (e, orders, work) = study(&Disturbance::none(), "no disturbance");
    // The inputs do real work, so the balance is not trivially 0 = 0.
    assert!(work.abs() > 1.0, "W = {work}");
    for p in orders {
        assert!((3.5..=4.6).contains(&p), "observed order {p:.2}");
    }
    // At 0.5 ms the balance closes to far below the energy exchanged.
    assert!(e[2].abs() < 1e-7, "E − E₀ − W = {:.3e} J at 0.5 ms", e[2]);
}

#[test]
fn energy_balance_counts_the_work_of_the_disturbances() {
    // Δ_x (inertial force on the vehicle) and Δ_R (body moment) of the size the thesis
    // uses (§2.5, §3.5); their power enters W.
    let d = Disturbance::fixed(Vec3::new(0.25, -0.125, 0.2), Vec3::new(0.03, -0.06, 0.09));
    let (e, orders, _) = study(&d, "fixed Δ_x, Δ_R");
    for p in orders {
        assert!((3.5..=4.6).contains(&p), "observed order {p:.2}");
    }
    assert!(e[2].abs() < 1e-7, "E − E₀ − W = {:.3e} J at 0.5 ms", e[2]);
}
