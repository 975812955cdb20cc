//! The adaptive laws of Ch. 2 in isolation: with a constant disturbance and persistent
//! tracking, the estimates converge to the true parameters and the errors vanish.

mod common;

use std::sync::Arc;

use common::{flip_model, run};
use slung_controllers::reference::{FixedAttitude, FixedHeading, Hover, Lissajous};
use slung_controllers::{
    AdaptiveGains, AdaptiveLawX, FlightMode, FlightPlan, Gain, GeometricController, Integrated,
    PositionGains, ThrustPolicy,
};
use slung_geometry::{exp_so3, Vec3};
use slung_plant::{Disturbance, State};

fn adaptive(gamma_x: f64, gamma_r: f64) -> Option<AdaptiveGains> {
    Some(AdaptiveGains {
        x: AdaptiveLawX {
            gamma: gamma_x,
            c1: 0.1,
            bound: 1.0,
        },
        gamma_r,
        c2: 0.1,
    })
}

fn gains() -> PositionGains {
    PositionGains {
        k_x: Gain::scalar(6.0),
        k_v: Gain::scalar(3.0),
    }
}

#[test]
fn attitude_adaptive_law_learns_theta_r() {
    let mut model = flip_model();
    model.quadrotor.inertia *= 0.1;
    let theta_r = Vec3::new(0.03, -0.06, 0.09);
    let rd = exp_so3(&Vec3::new(0.2, -0.1, 0.4));
    let plan = FlightPlan::single(FlightMode::Attitude {
        reference: Arc::new(FixedAttitude(rd)),
        thrust: ThrustPolicy::Constant(0.0),
    });
    let law = GeometricController::new(
        &model,
        gains(),
        Gain::scalar(0.7),
        Gain::scalar(0.12),
        adaptive(0.0, 5.0),
        plan,
    );
    let mut c = Integrated::new(law);
    // Start on the command: only the disturbance drives the error. The adaptive law
    // θ̄̇ = γWᵀ(e_Ω + c₂e_R) puts a closed-loop zero at −c₂, so the error decays like
    // e^{−c₂t} (c₂ = 0.1/s): 80 s are e^{−8}.
    let mut init = State::hanging(&model, Vec3::zeros());
    init.body.r = rd;
    run(
        &model,
        init,
        Disturbance::fixed(Vec3::zeros(), theta_r),
        &mut c,
        1e-3,
        80000,
        |_, _, _| {},
    )
    .unwrap();
    let th = &c.own_state().theta_r;
    let e = c.last_step().unwrap().diagnostics.attitude;
    println!("θ̄_R = {:.5?}, |e_R| = {:.2e}", th.as_slice(), e.e_r.norm());
    assert!((Vec3::new(th[0], th[1], th[2]) - theta_r).norm() < 1e-3);
    assert!(e.e_r.norm() < 1e-4);
}

#[test]
fn position_adaptive_law_learns_theta_x() {
    let model = flip_model();
    let theta_x = Vec3::new(0.25, 0.125, 0.2);
    let theta_r = Vec3::new(0.03, -0.06, 0.09);
    let plan = FlightPlan::hover(Vec3::zeros(), Vec3::x());
    let law = GeometricController::new(
        &model,
        gains(),
        Gain::scalar(0.7),
        Gain::scalar(0.12),
        adaptive(10.0, 5.0),
        plan,
    );
    let mut c = Integrated::new(law);
    let end = run(
        &model,
        State::hanging(&model, Vec3::zeros()),
        Disturbance::fixed(theta_x, theta_r),
        &mut c,
        1e-3,
        80000,
        |_, _, _| {},
    )
    .unwrap();
    let th = &c.own_state().theta_x;
    println!(
        "θ̄_x = {:.5?}, |e_x| = {:.2e}",
        th.as_slice(),
        end.body.x.norm()
    );
    assert!((Vec3::new(th[0], th[1], th[2]) - theta_x).norm() < 1e-3);
    assert!(end.body.x.norm() < 1e-3);
}

#[test]
fn lissajous_tracking_without_disturbance_converges() {
    // Exercises Ω_c, Ω̇_c from the analytic derivatives along a moving reference.
    let model = flip_model();
    let plan = FlightPlan::single(FlightMode::Position {
        reference: Arc::new(Lissajous {
            center: Vec3::new(0.0, 0.0, -1.0),
            amplitude: Vec3::new(1.0, 0.8, 0.2),
            frequency: Vec3::new(1.0, 2.0, 1.5),
            phase: Vec3::new(0.0, 0.5, 0.0),
        }),
        heading: Arc::new(FixedHeading(Vec3::x())),
    });
    let law = GeometricController::new(
        &model,
        gains(),
        Gain::scalar(0.7),
        Gain::scalar(0.12),
        None,
        plan,
    );
    let mut c = Integrated::new(law);
    let mut last = (0.0, 0.0);
    run(
        &model,
        State::hanging(&model, Vec3::new(0.0, 0.0, -1.0)),
        Disturbance::none(),
        &mut c,
        1e-3,
        15000,
        |s, rec, _own| {
            if s.t > 14.0 {
                last.0 = f64::max(last.0, rec.diagnostics.e_x.unwrap().norm());
                last.1 = f64::max(last.1, rec.diagnostics.attitude.psi);
            }
        },
    )
    .unwrap();
    println!(
        "Lissajous, t in [14, 15] s: max |e_x| = {:.2e} m, max Ψ = {:.2e}",
        last.0, last.1
    );
    assert!(last.0 < 1e-3 && last.1 < 1e-5);
    let _ = Hover { x: Vec3::zeros() };
}

#[test]
fn thrust_derivatives_match_finite_differences_along_the_closed_loop() {
    // Ȧ, Ä of eq. `Rd3` from the model-predicted ẍ, x⃛ against central differences of A
    // along the plant's own closed-loop trajectory (dt = 1e-5 s, so the input hold
    // changes ẍ by O(ḟ dt)).
    use nalgebra::{DMatrix, DVector};
    use slung_controllers::reference::PositionReference;
    use slung_controllers::translational_command;
    let model = flip_model();
    let lj = Lissajous {
        center: Vec3::new(0.0, 0.0, -1.0),
        amplitude: Vec3::new(1.0, 0.8, 0.2),
        frequency: Vec3::new(1.0, 2.0, 1.5),
        phase: Vec3::new(0.0, 0.5, 0.0),
    };
    let plan = FlightPlan::single(FlightMode::Position {
        reference: Arc::new(lj),
        heading: Arc::new(FixedHeading(Vec3::x())),
    });
    let law = GeometricController::new(
        &model,
        gains(),
        Gain::scalar(0.7),
        Gain::scalar(0.12),
        None,
        plan,
    );
    let mut c = Integrated::new(law);
    let mut init = State::hanging(&model, Vec3::new(0.2, -0.1, -0.8));
    init.body.r = exp_so3(&Vec3::new(0.1, -0.2, 0.3));
    init.body.omega = Vec3::new(0.5, -0.3, 0.2);
    let mut jets = Vec::new();
    run(
        &model,
        init,
        Disturbance::none(),
        &mut c,
        1e-5,
        4001,
        |s, _, _| {
            let tc = translational_command(
                0.755,
                &gains(),
                None,
                &DMatrix::identity(3, 3),
                &DVector::zeros(3),
                &lj.sample(s.t),
                &s.body,
            );
            jets.push(tc.a);
        },
    )
    .unwrap();
    let h = 1e-5 * 1000.0;
    let (m, c0, p) = (jets[1000], jets[2000], jets[3000]);
    let d1 = (p.v - m.v) / (2.0 * h);
    let d2 = (p.v - c0.v * 2.0 + m.v) / (h * h);
    println!(
        "Ȧ = {:.5?}, FD {:.5?}; Ä = {:.4?}, FD {:.4?}",
        c0.d1.as_slice(),
        d1.as_slice(),
        c0.d2.as_slice(),
        d2.as_slice()
    );
    assert!((d1 - c0.d1).norm() < 2e-3 * (1.0 + c0.d1.norm()));
    assert!((d2 - c0.d2).norm() < 2e-2 * (1.0 + c0.d2.norm()));
}
