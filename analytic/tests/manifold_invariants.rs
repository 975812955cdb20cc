//! The RKMK4 integrator keeps the state on SO(3) × ℝ³ × (S²)ⁿ by construction
//! (lie_rk4.rs): R is only ever multiplied by exponentials of so(3), qᵢ only ever
//! rotated, and ωᵢ projected on the tangent plane after each step. This file proves that
//! the claim holds to round-off on a violent case, where a method that integrated R and
//! qᵢ in ℝ⁹ and ℝ³ would drift visibly: a tumbling vehicle (‖Ω‖ ≈ 16 rad/s) with a
//! five-link cable thrown hard (link rates up to 25 rad/s), 10 s at a 1 ms step.
//!
//! Checked at every step: ‖RᵀR − I‖_F ≤ 1e-12, det R > 0, |‖qᵢ‖ − 1| ≤ 1e-12 and
//! |qᵢ·ωᵢ| ≤ 1e-12 (1 + ‖ωᵢ‖).

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{exp_so3, orthogonality_error, project_tangent, unit_norm_error, Vec3};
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

/// A tumbling vehicle and a cable bent in 3-D, thrown with large link rates.
fn violent_state(model: &VehicleModel) -> State {
    let dirs = [
        Vec3::new(0.3, -0.2, 1.0),
        Vec3::new(-0.5, 0.4, 0.6),
        Vec3::new(0.7, 0.7, 0.2),
        Vec3::new(-0.2, -0.9, 0.4),
        Vec3::new(0.6, -0.1, -0.3),
    ];
    let rates = [
        Vec3::new(12.0, -8.0, 5.0),
        Vec3::new(-15.0, 20.0, 3.0),
        Vec3::new(9.0, -25.0, 14.0),
        Vec3::new(-18.0, 6.0, -22.0),
        Vec3::new(25.0, 10.0, -12.0),
    ];
    let mut s = State::hanging(model, Vec3::zeros());
    s.body = RigidBodyState {
        x: Vec3::new(0.1, -0.2, 0.3),
        v: Vec3::new(1.5, -2.0, 0.8),
        r: exp_so3(&Vec3::new(0.9, -1.7, 2.4)),
        omega: Vec3::new(8.0, -6.0, 12.0),
    };
    for (l, (d, w)) in s.links.iter_mut().zip(dirs.iter().zip(&rates)) {
        let q = d.normalize();
        *l = LinkState {
            q,
            omega: project_tangent(&q, w),
        };
    }
    s
}

#[test]
fn state_stays_on_so3_and_s2_to_round_off_through_a_ten_second_violent_swing() {
    let model = ch3_vehicle();
    let initial = violent_state(&model);
    let input = Input {
        f: model.hover_thrust(),
        moment: Vec3::new(0.02, -0.03, 0.01),
    };
    let mut plant = AnalyticPlant::new(
        model,
        initial,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .unwrap();
    let dt = 1e-3;
    let (mut worst_r, mut worst_q, mut worst_tangent) = (0.0f64, 0.0f64, 0.0f64);
    let mut max_link_rate = 0.0f64;
    let mut max_body_rate = 0.0f64;
    for _ in 0..10_000 {
        plant.step(&[input], dt).unwrap();
        let s = plant.state_ref();
        assert!(s.body.r.determinant() > 0.0, "det R ≤ 0 at t = {}", s.t);
        worst_r = worst_r.max(orthogonality_error(&s.body.r));
        max_body_rate = max_body_rate.max(s.body.omega.norm());
        for l in &s.links {
            worst_q = worst_q.max(unit_norm_error(&l.q));
            worst_tangent = worst_tangent.max(l.q.dot(&l.omega).abs() / (1.0 + l.omega.norm()));
            max_link_rate = max_link_rate.max(l.omega.norm());
        }
    }
    eprintln!(
        "10 s, 10 000 steps: max ‖RᵀR − I‖ = {worst_r:.3e}, max |‖qᵢ‖ − 1| = {worst_q:.3e}, \
         max |qᵢ·ωᵢ|/(1 + ‖ωᵢ‖) = {worst_tangent:.3e}; max ‖Ω‖ = {max_body_rate:.1} rad/s, \
         max ‖ωᵢ‖ = {max_link_rate:.1} rad/s"
    );
    // The case is violent, or the test proves nothing.
    assert!(max_body_rate > 10.0 && max_link_rate > 20.0);
    assert!(worst_r <= 1e-12, "‖RᵀR − I‖ reached {worst_r:.3e}");
    assert!(worst_q <= 1e-12, "|‖qᵢ‖ − 1| reached {worst_q:.3e}");
    assert!(
        worst_tangent <= 1e-12,
        "|qᵢ·ωᵢ| reached {worst_tangent:.3e} (1 + ‖ωᵢ‖)"
    );
}
