//! Closed loop on the analytic plant: the five-link example of thesis §3.5 with and
//! without the integral terms.

mod common;

use common::{ch3_model, run};
use slung_controllers::{FlexibleCableController, Integrated};
use slung_geometry::{link_errors, Vec3};
use slung_plant::{Disturbance, LinkState, State};

/// x(0) = [0.6, −0.7, 0.2], at rest, level; the cable curved in the e₁–e₃ plane with link
/// i at 15°·i from the vertical (the thesis shows a curved cable but gives no numbers).
fn initial() -> State {
    let model = ch3_model();
    let mut s = State::hanging(&model, Vec3::new(0.6, -0.7, 0.2));
    s.links = (1..=5)
        .map(|i| {
            let a = (15.0 * i as f64).to_radians();
            LinkState {
                q: Vec3::new(a.sin(), 0.0, a.cos()),
                omega: Vec3::zeros(),
            }
        })
        .collect();
    s
}

pub struct Ch3Result {
    pub e_x: f64,
    pub e_q: f64,
    pub e_omega: f64,
    pub psi: f64,
    pub e_x_max_last_second: f64,
}

fn five_link(integral: Option<(f64, f64)>, seconds: f64) -> Ch3Result {
    five_link_with(integral, seconds, |_| {})
}

fn five_link_with(
    integral: Option<(f64, f64)>,
    seconds: f64,
    edit: impl Fn(&mut FlexibleCableController),
) -> Ch3Result {
    let model = ch3_model();
    let mut law = FlexibleCableController::thesis_ch3(&model, integral).unwrap();
    edit(&mut law);
    let mut c = Integrated::new(law);
    let dist = Disturbance::fixed(
        Vec3::new(-0.0125, 0.0125, 0.01),
        Vec3::new(0.03, -0.02, 0.01),
    );
    let dt = 1e-3;
    let steps = (seconds / dt).round() as usize;
    let mut max_last: f64 = 0.0;
    let end = run(&model, initial(), dist, &mut c, dt, steps, |s, _, _| {
        if s.t > seconds - 1.0 {
            max_last = max_last.max(s.body.x.norm());
        }
    })
    .unwrap();
    let q: Vec<Vec3> = end.links.iter().map(|l| l.q).collect();
    let w: Vec<Vec3> = end.links.iter().map(|l| l.omega).collect();
    let le = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
    Ch3Result {
        e_x: end.body.x.norm(),
        e_q: le.e_q,
        e_omega: le.e_omega,
        psi: c.last_step().unwrap().diagnostics.attitude.psi,
        e_x_max_last_second: max_last,
    }
}

/// k_z and σ of the position integral (not printed in the thesis): k_zσ = 0.04 N > δ =
/// ‖Δ_x‖_∞ = 0.0125 N, the proof's condition δ < k_zσ.
const INTEGRAL: (f64, f64) = (1.0, 0.04);

#[test]
fn five_link_without_integral_terms_keeps_a_steady_state_error() {
    let r = five_link(None, 10.0);
    println!(
        "without integral terms, t = 10 s: |e_x| = {:.3e} m, e_q = {:.3e}, e_ω = {:.3e} rad/s, Ψ = {:.3e}",
        r.e_x, r.e_q, r.e_omega, r.psi
    );
    // Stable: the links have come down from e_q(0) = 3.76 and stopped swinging.
    assert!(r.e_q < 0.05 && r.e_omega < 0.1);
    // A steady offset from Δ_R (tilt) and Δ_x remains.
    assert!(r.e_x > 0.02 && r.psi > 1e-3);
}

#[test]
fn five_link_with_integral_terms_as_printed() {
    let with = five_link(Some(INTEGRAL), 10.0);
    let without = five_link(None, 10.0);
    println!(
        "with integral terms (k_I = 1.5, k_z = {}, σ = {}), t = 10 s: |e_x| = {:.3e} m, e_q = {:.3e}, \
         e_ω = {:.3e} rad/s, Ψ = {:.3e}; max |e_x| over the last second {:.3e}",
        INTEGRAL.0, INTEGRAL.1, with.e_x, with.e_q, with.e_omega, with.psi, with.e_x_max_last_second
    );
    // What reproduces: stable, links settled.
    assert!(with.e_q < 0.05 && with.e_omega < 0.3);
    // What does not (docs/controllers.md §5.2): the position error does not vanish within
    // 10 s; it stays of the same size as without the integral terms.
    assert!(
        with.e_x > 0.5 * without.e_x,
        "the thesis claim reproduced: update the docs"
    );
}

#[test]
fn lqr_designed_controller_stabilises_another_vehicle() {
    // Three uneven links under a heavier quadrotor, gains from LqrWeights::default().
    use slung_controllers::{CableAttitudeGains, Gain, LqrWeights};
    let model = slung_models::VehicleModel::quadrotor(
        "quadrotor",
        0.8,
        nalgebra::Matrix3::from_diagonal(&Vec3::new(0.01, 0.012, 0.02)),
    )
    .with_cable(&[(0.05, 0.3), (0.2, 0.15), (0.12, 0.4)]);
    let attitude = CableAttitudeGains {
        k_r: Gain::scalar(1.5),
        k_omega: Gain::scalar(0.25),
        k_i: 0.0,
        c2: 0.7,
    };
    let x_d = Vec3::new(0.0, 0.0, -1.0);
    let law =
        FlexibleCableController::lqr(&model, x_d, &LqrWeights::default(), None, attitude).unwrap();
    let mut c = Integrated::new(law);
    let mut s0 = State::hanging(&model, Vec3::new(0.3, 0.2, -0.8));
    s0.links[1].q = Vec3::new(0.3, 0.0, 1.0).normalize();
    let end = run(
        &model,
        s0,
        Disturbance::none(),
        &mut c,
        1e-3,
        10000,
        |_, _, _| {},
    )
    .unwrap();
    let q: Vec<Vec3> = end.links.iter().map(|l| l.q).collect();
    let w: Vec<Vec3> = end.links.iter().map(|l| l.omega).collect();
    let le = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
    let ex = (end.body.x - x_d).norm();
    println!(
        "LQR, 3 uneven links, t = 10 s: |e_x| = {ex:.3e} m, e_q = {:.3e}, e_ω = {:.3e}",
        le.e_q, le.e_omega
    );
    assert!(ex < 1e-3 && le.e_q < 1e-3 && le.e_omega < 1e-3);
}
