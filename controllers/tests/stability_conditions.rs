//! The conditions of Props. 2.2 and 2.3 for the §2.5 gains, with their numbers.

mod common;

use common::flip_model;
use slung_controllers::stability::{
    all_hold, prop_2_2, prop_2_3, AttitudeModeData, PositionModeData,
};
use slung_models::GRAVITY;

fn attitude(j_scale: f64) -> AttitudeModeData {
    AttitudeModeData {
        inertia: flip_model().quadrotor.inertia * j_scale,
        k_r: 0.7,
        k_omega: 0.12,
        c2: 0.1,
        omega_d_max: 4.0 * std::f64::consts::PI,
        psi2: 1.9,
    }
}

#[test]
fn prop_2_2_for_the_flip_gains() {
    for js in [1.0, 0.1] {
        let c = prop_2_2(&attitude(js));
        println!("Prop. 2.2, J×{js}, B₂ = {:.4}:", attitude(js).b2());
        for x in &c {
            println!("  {x}");
        }
        assert_eq!(c.len(), 6);
    }
    // The printed J: c₂ = 0.1 is inside both bounds of eq. c2 and W₂ > 0.
    let c = prop_2_2(&attitude(1.0));
    assert!(all_hold(&c));
    // B₂ = ‖2J − tr(J)I‖ ‖Ω_d‖: for the symmetrised J the largest |eigenvalue| of 2J − tr J I
    // is tr J − 2λ_min.
    let j = flip_model().quadrotor.inertia;
    let lmin = j.symmetric_eigenvalues().min();
    let b2 = (j.trace() - 2.0 * lmin) * 4.0 * std::f64::consts::PI;
    assert!((attitude(1.0).b2() - b2).abs() < 1e-12);
}

#[test]
fn prop_2_3_for_the_flip_gains_at_hover() {
    for js in [1.0, 0.1] {
        let d = PositionModeData {
            attitude: attitude(js),
            mass: 0.755,
            k_x: 6.0,
            k_v: 3.0,
            c1: 0.1,
            psi1: 0.5,
            b1: 1.01 * 0.755 * GRAVITY,
            bw_btheta: 0.5,
            ex_max: 1.0,
        };
        let c = prop_2_3(&d);
        println!("Prop. 2.3, J×{js}, α = {:.4}:", d.alpha());
        for x in &c {
            println!("  {x}");
        }
        assert!(c.iter().any(|x| x.name.contains("kRkWb")));
    }
}
