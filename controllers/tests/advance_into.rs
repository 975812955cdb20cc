//! `ControlLaw::advance_into` writes the same ζ_{k+1} as `advance` whatever the own state
//! it is given to write into held: `Integrated` passes the own state of two steps ago,
//! and a law that left a part of it as it was, or kept its old length, would carry an old
//! estimate into the next step. Each thesis law is checked from an own state that has
//! moved (two evaluations at perturbed states, the momentum samples of Ch. 3 and 4
//! present) into a stale own state of other lengths and values, each part of it unlike
//! the blank initial state `advance` starts from (so a part left unwritten shows).

#[path = "common/assembly.rs"]
mod assembly_models;
mod common;

use nalgebra::DVector;
use slung_controllers::cable::MomentumSample;
use slung_controllers::{
    AssemblyControllerState, CableState, ControlLaw, FlexibleCableController, GeometricController,
    ResidualSample,
};
use slung_geometry::{exp_so3, Vec3};
use slung_plant::{AssemblyState, State};

/// ζ₁ = advance(ζ₀, ζ̇(ζ₀, s₀)), then `advance` and `advance_into(stale)` from ζ₁ with
/// ζ̇(ζ₁, s₁): the same to the bit (their Debug texts, which show a zero's sign).
fn check<L: ControlLaw>(law: &L, s0: &L::Measured, s1: &L::Measured, mut stale: L::Own) {
    let dt = 1e-3;
    let own0 = law.initial_state();
    let rate0 = law.evaluate(&own0, s0).expect("the law evaluates").rate;
    let own1 = law.advance(&own0, &rate0, 0.05);
    let rate1 = law.evaluate(&own1, s1).expect("the law evaluates").rate;
    let expected = law.advance(&own1, &rate1, dt);
    law.advance_into(&own1, &rate1, dt, &mut stale);
    assert_eq!(
        format!("{stale:?}"),
        format!("{expected:?}"),
        "{}: advance_into left something of the stale state",
        law.name()
    );
    assert_ne!(
        format!("{own1:?}"),
        format!("{expected:?}"),
        "{}: the check needs an own state that moves",
        law.name()
    );
}

fn tilted(state: &mut State, t: f64, k: f64) {
    state.t = t;
    state.body.v = Vec3::new(0.2, -0.1, 0.05) * k;
    state.body.omega = Vec3::new(0.3, 0.1, -0.2) * k;
    state.body.r = exp_so3(&Vec3::new(0.1, -0.05, 0.02));
    for (i, l) in state.links.iter_mut().enumerate() {
        l.q = exp_so3(&Vec3::new(0.1 * k, -0.05 * i as f64, 0.0)) * Vec3::z();
        let w = Vec3::new(0.2, 0.1 * k, 0.0);
        l.omega = w - l.q * l.q.dot(&w);
    }
}

#[test]
fn the_geometric_law_writes_all_of_its_own_state() {
    let model = common::flip_model();
    let law = GeometricController::thesis_flip(&model, Some((1.0, 0.01, 0.5)));
    let mut s0 = State::hanging(&model, Vec3::new(0.5, -0.3, 0.2));
    tilted(&mut s0, 0.0, 1.0);
    let mut s1 = s0.clone();
    tilted(&mut s1, 1e-3, 1.5);
    let stale = slung_controllers::geometric::GeometricState {
        theta_x: DVector::from_element(5, 9.0),
        theta_r: DVector::zeros(0),
        phase: 7,
    };
    check(&law, &s0, &s1, stale);
}

#[test]
fn the_cable_law_writes_all_of_its_own_state() {
    let model = common::ch3_model();
    let law = FlexibleCableController::thesis_ch3(&model, Some((1.0, 0.04))).unwrap();
    let mut s0 = State::hanging(&model, Vec3::new(0.6, -0.7, 0.2));
    tilted(&mut s0, 0.0, 1.0);
    let mut s1 = s0.clone();
    tilted(&mut s1, 1e-3, 1.5);
    let stale = CableState {
        e_x: DVector::from_element(2, 7.0),
        e_i: Vec3::new(1.0, 2.0, 3.0),
        momentum: Some(MomentumSample {
            t: -1.0,
            p: Vec3::x(),
            f: 4.0,
            b3: Vec3::y(),
            delta: Vec3::z(),
        }),
    };
    check(&law, &s0, &s1, stale);
}

#[test]
fn the_assembly_law_writes_all_of_its_own_state() {
    let model = assembly_models::rod();
    let x0_d = Vec3::new(0.3, -0.2, -0.4);
    let law = assembly_models::rod_controller(x0_d, true);
    let moved = |t: f64, k: f64| {
        let mut s = AssemblyState::hanging(&model, Vec3::zeros());
        s.t = t;
        s.payload.v = Vec3::new(0.1, 0.2, -0.1) * k;
        s.payload.omega = Vec3::new(0.0, 0.2, 0.1) * k;
        for c in &mut s.carriers {
            c.omega = Vec3::new(0.1, -0.1, 0.0) * k;
            for l in &mut c.links {
                l.q = exp_so3(&Vec3::new(0.05 * k, 0.02, 0.0)) * Vec3::z();
                let w = Vec3::new(0.1, 0.2 * k, 0.0);
                l.omega = w - l.q * l.q.dot(&w);
            }
        }
        s
    };
    let stale = AssemblyControllerState {
        e_u: DVector::from_element(1, 5.0),
        e_i: vec![Vec3::new(1.0, 1.0, 1.0); 7],
        sample: Some(ResidualSample {
            t: -3.0,
            x_dot: DVector::from_element(3, 1.0),
            minv_g_x: DVector::zeros(0),
            f: vec![2.0; 5],
            b3: vec![Vec3::x(); 1],
            minv_d_hat: DVector::from_element(40, -1.0),
        }),
    };
    check(&law, &moved(0.0, 1.0), &moved(1e-3, 1.5), stale);
}
