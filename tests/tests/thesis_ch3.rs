//! Thesis Ch. 3, §3.5: the five-link cable, with and without the integral terms, on the
//! analytic plant (scenarios/ch3-five-link*.toml). The claims: Ψ keeps a steady error
//! without the integral term, "the error is eliminated" with it; e_q and e_ω "converge
//! to zero nicely", with "a small steady state error in both e_ω and e_q" in the first
//! case; position and links converge to their desired values.

mod thesis_common;

use thesis_common::*;

struct Five {
    e_x: [f64; 2],
    psi: [f64; 2],
    e_q: [f64; 2],
    e_omega: [f64; 2],
    e_q0: f64,
}

/// The metrics at 10 s (the thesis' horizon) and 20 s.
fn five(name: &str) -> Five {
    let r = analytic(&with_duration(&load(name), 20.0));
    let (ex, psi, eq, ew) = (
        position_error(&r),
        series(&r, "Psi"),
        series(&r, "e_q"),
        series(&r, "e_omega"),
    );
    let pick = |v: &[f64]| [at(&r, v, 10.0), at(&r, v, 20.0)];
    let f = Five {
        e_x: pick(&ex),
        psi: pick(&psi),
        e_q: pick(&eq),
        e_omega: pick(&ew),
        e_q0: eq[0],
    };
    println!(
        "{name}: e_q(0) = {:.3}; at 10 s / 20 s: ‖e_x‖ = {:.3e} / {:.3e} m, Ψ = {:.3e} / {:.3e}, \
         e_q = {:.3e} / {:.3e}, e_ω = {:.3e} / {:.3e} rad/s",
        f.e_q0,
        f.e_x[0],
        f.e_x[1],
        f.psi[0],
        f.psi[1],
        f.e_q[0],
        f.e_q[1],
        f.e_omega[0],
        f.e_omega[1]
    );
    f
}

#[test]
fn integral_terms_remove_the_steady_state_error() {
    // Measured (controllers/src/cable.rs as of this test): without the integral terms
    // ‖e_x‖ = 4.10e-2 m at 10 s and 4.29e-2 m at 20 s, Ψ = 1.66e-3 at both (a steady
    // offset); with them ‖e_x‖ = 1.9e-3 m at 10 s, 7.5e-5 m at 20 s, Ψ = 3.9e-6 / 1.7e-10.
    let with = five("ch3-five-link");
    let without = five("ch3-five-link-no-integral");
    // Without: a steady offset in position and attitude.
    assert!(without.e_x[0] > 0.02 && without.e_x[1] > 0.02);
    assert!((without.e_x[1] - without.e_x[0]).abs() < 0.1 * without.e_x[1]);
    assert!(without.psi[1] > 1e-3);
    // With: removed (and still shrinking).
    assert!(with.e_x[0] < 0.1 * without.e_x[0]);
    assert!(with.e_x[1] < 0.01 * without.e_x[1]);
    assert!(with.psi[0] < 0.01 * without.psi[0]);
}

#[test]
fn links_converge_to_the_vertical_in_both_cases() {
    // e_q(0) = 3.76 (the curved cable). Measured e_q, e_ω at 10 s: 9.1e-3, 2.3e-2 with
    // the integral terms, 1.2e-2, 2.5e-2 without; at 20 s: 4.0e-4, 3.7e-4 with,
    // 4.0e-5, 1.9e-4 without. The thesis' "small steady state error in e_q and e_ω"
    // without the integral term does not reproduce: Δ_x acts on the vehicle, and at any
    // equilibrium the links hang vertical, so e_q, e_ω → 0 with or without it.
    for f in [five("ch3-five-link"), five("ch3-five-link-no-integral")] {
        assert!(f.e_q0 > 3.0);
        assert!(f.e_q[0] < 0.02 && f.e_omega[0] < 0.05, "settled by 10 s");
        assert!(
            f.e_q[1] < 1e-3 && f.e_omega[1] < 1e-3,
            "vertical and at rest by 20 s"
        );
    }
}

#[test]
fn every_ch3_scenario_runs_its_first_second_on_the_engine() {
    first_second_on_the_engine(&["ch3-five-link", "ch3-five-link-no-integral"], 0.01);
}
