//! Closed loop on the analytic plant: the flip of thesis §2.5 with and without adaptive
//! terms.

mod common;

use common::{flip_model, run};
use slung_controllers::{GeometricController, Integrated, RotorMixer};
use slung_geometry::Vec3;
use slung_plant::{Disturbance, State};

struct FlipResult {
    final_error: f64,
    final_psi: f64,
    max_drop: f64,
    max_saturated_fraction: f64,
    min_psi_before_switch: f64,
    theta_x: Vec3,
    theta_r: Vec3,
}

/// The flip with inertia J·`j_scale`, rotor floor `thrust_min`, and in attitude mode the
/// thrust of eq. `f` (or the hover thrust when `constant`).
fn flip(
    adaptive: Option<(f64, f64, f64)>,
    j_scale: f64,
    thrust_min: f64,
    constant: bool,
) -> FlipResult {
    let mut model = flip_model();
    model.quadrotor.inertia *= j_scale;
    let mut mixer = RotorMixer::new(model.quadrotor.rotors.as_ref().unwrap());
    mixer.thrust_min = thrust_min;
    let mut law = GeometricController::thesis_flip(&model, adaptive);
    if constant {
        use slung_controllers::{
            reference::*, FlightMode, FlightPlan, Phase, SwitchCondition, ThrustPolicy,
        };
        use std::sync::Arc;
        law.plan = FlightPlan::new(vec![
            Phase {
                mode: FlightMode::Attitude {
                    reference: Arc::new(ConstantRateRotation::thesis_flip()),
                    thrust: ThrustPolicy::Constant(0.755 * 9.81),
                },
                until: Some(SwitchCondition::AtTime(0.375)),
            },
            Phase {
                mode: FlightMode::Position {
                    reference: Arc::new(Hover { x: Vec3::zeros() }),
                    heading: Arc::new(FixedHeading(Vec3::x())),
                },
                until: None,
            },
        ])
        .unwrap();
    }
    let mut c = Integrated::new(law).with_mixers(vec![Some(mixer)]);
    let dist = Disturbance::fixed(Vec3::new(0.25, 0.125, 0.2), Vec3::new(0.03, -0.06, 0.09));
    let dt = 1e-3;
    let mut max_drop: f64 = 0.0;
    let mut saturated = 0usize;
    let mut min_psi: f64 = f64::INFINITY;
    let end = run(
        &model,
        State::hanging(&model, Vec3::zeros()),
        dist,
        &mut c,
        dt,
        2000,
        |s, rec, _own| {
            max_drop = max_drop.max(s.body.x.z);
            saturated += rec.saturated[0] as usize;
            if s.t > 0.2 && s.t < 0.375 {
                min_psi = min_psi.min(rec.diagnostics.attitude.psi);
            }
        },
    )
    .unwrap();
    let own = c.own_state();
    let psi = c.last_step().unwrap().diagnostics.attitude.psi;
    FlipResult {
        final_error: end.body.x.norm(),
        final_psi: psi,
        max_drop,
        max_saturated_fraction: saturated as f64 / 2000.0,
        min_psi_before_switch: min_psi,
        theta_x: Vec3::new(own.theta_x[0], own.theta_x[1], own.theta_x[2]),
        theta_r: Vec3::new(own.theta_r[0], own.theta_r[1], own.theta_r[2]),
    }
}

/// γ_x, γ_R, B_θ for the adaptive case (not printed in the thesis). With c₁ = c₂ = 0.1 the
/// adaptive laws put closed-loop zeros at −0.1/s, so within 2 s they can only start to
/// remove the offset; larger γ wind the estimates up during the flip and make the recovery
/// worse (docs/controllers.md §5.1 has the sweep).
const ADAPTIVE: (f64, f64, f64) = (1.0, 0.01, 0.5);

fn report(label: &str, r: &FlipResult) {
    println!(
        "{label}: |e_x(2)| = {:.4} m, Ψ(2) = {:.2e}, max drop {:.3} m, saturated {:.0}% of steps, \
         min Ψ in [0.2, 0.375) s = {:.3}, θ̄_x = {:.3?}, θ̄_R = {:.3?}",
        r.final_error,
        r.final_psi,
        r.max_drop,
        100.0 * r.max_saturated_fraction,
        r.min_psi_before_switch,
        r.theta_x.as_slice(),
        r.theta_r.as_slice()
    );
}

#[test]
fn flip_with_the_printed_inertia_cannot_follow_the_command() {
    // With J as printed (λ_max ≈ 0.0557 kg m²) and 3.2 N rotors, the largest moment about
    // e_r is √2·d·3.2 = 0.765 N m: Ω_d = 4π rad/s takes at least 0.92 s to reach, the
    // flip is over at 0.375 s.
    let model = flip_model();
    let j_er = {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let e = Vec3::new(h, h, 0.0);
        e.dot(&(model.quadrotor.inertia * e))
    };
    let t_min = 4.0 * std::f64::consts::PI * j_er / (2f64.sqrt() * 0.169 * 3.2);
    println!("J_er = {j_er:.4e} kg m², time to reach 4π rad/s ≥ {t_min:.3} s");
    assert!(t_min > 0.375);
    for (label, a, tmin) in [
        ("printed J, rotors [0, 3.2] N, non-adaptive", None, 0.0),
        (
            "printed J, rotors [0, 3.2] N, adaptive",
            Some(ADAPTIVE),
            0.0,
        ),
        (
            "printed J, rotors (−∞, 3.2] N, non-adaptive",
            None,
            f64::NEG_INFINITY,
        ),
        (
            "printed J, rotors (−∞, 3.2] N, adaptive",
            Some(ADAPTIVE),
            f64::NEG_INFINITY,
        ),
    ] {
        let r = flip(a, 1.0, tmin, false);
        report(label, &r);
        // The attitude mode lags by more than 90° throughout the end of the flip.
        assert!(r.min_psi_before_switch > 1.0);
        // …and the vehicle has not recovered to hover within 2 s.
        assert!(r.final_error > 0.5);
    }
}

#[test]
fn flip_with_a_tenth_of_the_printed_inertia_recovers() {
    // J/10 (as if the print's ×10⁻² were ×10⁻³), saturating only above 3.2 N as the
    // thesis states ("any thrust command above the maximum thrust is saturated").
    let plain = flip(None, 0.1, f64::NEG_INFINITY, false);
    let adaptive = flip(Some(ADAPTIVE), 0.1, f64::NEG_INFINITY, false);
    report("J/10, rotors (−∞, 3.2] N, non-adaptive", &plain);
    report("J/10, rotors (−∞, 3.2] N, adaptive", &adaptive);
    for r in [&plain, &adaptive] {
        assert!(r.min_psi_before_switch < 0.1, "the flip is followed");
        assert!(
            r.final_psi < 0.05 && r.final_error < 0.3,
            "recovering toward hover at 2 s"
        );
    }
    assert!(adaptive.final_error < plain.final_error);
    // With rotors that cannot push below 0 N (the physical [0, 3.2] N) the inverted vehicle
    // commands f < 0, all four rotors clamp to 0, the moment vanishes and it falls.
    let floor = flip(None, 0.1, 0.0, false);
    report("J/10, rotors [0, 3.2] N, non-adaptive", &floor);
    assert!(floor.final_error > 1.0);
}
