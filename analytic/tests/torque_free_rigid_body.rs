//! A torque-free quadrotor (M = 0, no disturbance) with the full, non-diagonal Ch. 2
//! inertia (§2.5; the printed off-diagonal pairs averaged, as in
//! scenarios/ch2-open-loop-tumble.toml) conserves its spatial angular momentum
//! π = R J Ω (all three components, not only ‖JΩ‖) and its rotational kinetic energy
//! ½ ΩᵀJΩ. Pins EL3–EL4 (Ṙ = RΩ̂, J Ω̇ + Ω × JΩ = M) with the off-diagonal terms, the
//! body-frame convention of Ω (a spatial Ω would not conserve R J Ω), and the RKMK4
//! attitude update: the drifts must be small at a 1 ms step over 10 s and shrink at
//! about 4th order when the step halves.

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{exp_so3, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, Plant, RigidBodyState, State};

fn ch2_inertia() -> Matrix3<f64> {
    Matrix3::new(
        5.5711, 0.061785, -0.02506, //
        0.061785, 5.5757, 0.010085, //
        -0.02506, 0.010085, 1.05053,
    ) * 1e-2
}

/// (max ‖π − π₀‖/‖π₀‖, max |K − K₀|/K₀, max ‖Ω(t) − Ω₀‖) over 10 s at step h.
fn drift(h: f64) -> (f64, f64, f64) {
    let j = ch2_inertia();
    let model = VehicleModel::quadrotor("quadrotor", 0.755, j);
    let omega0 = Vec3::new(2.0, -1.5, 4.0);
    let mut initial = State::hanging(&model, Vec3::zeros());
    initial.body = RigidBodyState {
        x: Vec3::zeros(),
        v: Vec3::zeros(),
        r: exp_so3(&Vec3::new(0.4, 0.9, -1.3)),
        omega: omega0,
    };
    let pi = |s: &State| s.body.r * (j * s.body.omega);
    let ke = |s: &State| 0.5 * s.body.omega.dot(&(j * s.body.omega));
    let (pi0, k0) = (pi(&initial), ke(&initial));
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
    // Thrust does not enter the rotation; hover-size thrust keeps it realistic.
    let input = Input {
        f: 0.755 * 9.81,
        moment: Vec3::zeros(),
    };
    let (mut dpi, mut dk, mut swing) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..(10.0 / h).round() as usize {
        plant.step(&[input], h).unwrap();
        let s = plant.state_ref();
        dpi = dpi.max((pi(s) - pi0).norm() / pi0.norm());
        dk = dk.max((ke(s) - k0).abs() / k0);
        swing = swing.max((s.body.omega - omega0).norm());
    }
    (dpi, dk, swing)
}

#[test]
fn torque_free_quadrotor_conserves_spatial_angular_momentum_and_rotational_energy() {
    let (pi2, k2, _) = drift(2e-3);
    let (pi1, k1, swing) = drift(1e-3);
    let (opi, ok) = ((pi2 / pi1).log2(), (k2 / k1).log2());
    eprintln!(
        "10 s, h = 2 ms / 1 ms: max ‖RJΩ − π₀‖/‖π₀‖ = {pi2:.3e} / {pi1:.3e} (order {opi:.2}); \
         max |½ΩᵀJΩ − K₀|/K₀ = {k2:.3e} / {k1:.3e} (order {ok:.2}); \
         Ω itself wanders by up to {swing:.2} rad/s"
    );
    // The body rate really changes (the off-diagonal J and the tumble matter).
    assert!(swing > 0.5, "Ω moved only {swing:.3e} rad/s");
    assert!(
        pi1 <= 1e-9,
        "spatial angular momentum drifted by {pi1:.3e} (relative)"
    );
    assert!(
        k1 <= 1e-9,
        "rotational energy drifted by {k1:.3e} (relative)"
    );
    for (what, o) in [("angular momentum", opi), ("energy", ok)] {
        assert!(o >= 3.5, "{what} drift shrinks only at order {o:.2}");
    }
}
