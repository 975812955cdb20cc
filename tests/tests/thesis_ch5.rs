//! Thesis Ch. 5, the flights that can be simulated, on the analytic plant: the attitude
//! test on the stand (scenarios/ch5-attitude-test.toml), the Lissajous tracking
//! (ch5-lissajous.toml) and the one-link payload with a plain position controller
//! against the cable controller (ch5-payload-plain.toml, ch5-payload-cable.toml). The
//! thesis reports experiments; docs/thesis-examples.md says what of them a simulation
//! can check.

mod thesis_common;

use thesis_common::*;

#[test]
fn attitude_test_tracks_the_rolling_and_pitching_command() {
    // Thesis: R follows R_d (Figs. QuadPsi, Quadx, QuadW), with the errors of a hardware
    // test. Measured in simulation (no sensor noise, no delay): Ψ(0) = 0.060 (start
    // level, R_d(0) = 20° pitch), max Ψ after 2 s = 2.0e-9, max ‖e_Ω‖ after 2 s =
    // 3.3e-4 rad/s (the zero-order hold of the 1 ms step), rotors 1.99…2.14 N, none
    // saturated.
    let r = analytic(&full_rate(&load("ch5-attitude-test")));
    let psi = series(&r, "Psi");
    let ew = norm3(&r, ["eW1", "eW2", "eW3"]);
    let sat = series(&r, "saturated");
    let late_psi = max_over(&r, &psi, 2.0, 10.0);
    let late_ew = max_over(&r, &ew, 2.0, 10.0);
    println!(
        "attitude test: Ψ(0) = {:.3}, max Ψ on [2, 10] s = {late_psi:.2e}, max ‖e_Ω‖ = {late_ew:.2e} rad/s, \
         saturated steps {}",
        psi[0],
        sat.iter().sum::<f64>()
    );
    assert!(psi[0] > 0.05);
    assert!(late_psi < 1e-6 && late_ew < 1e-3);
    assert_eq!(sat.iter().sum::<f64>(), 0.0);
}

#[test]
fn lissajous_is_tracked_after_the_jump_in_velocity() {
    // Thesis: "position tracking performance shows satisfactory results" (Figs. LJ,
    // Lissajous_xyzz), with a 0.15 s motion-capture delay not modelled here. Measured:
    // ‖e_x‖ ≤ 0.10 m on the straight leg (the start from rest), 0.45 m just after 8 s
    // (x_d's velocity jumps by 1.65 m/s there, as printed), ≤ 7.7e-4 m on [12, 20] s.
    let r = analytic(&load("ch5-lissajous"));
    let e = position_error(&r);
    let (leg, jump, late) = (
        max_over(&r, &e, 0.0, 8.0),
        max_over(&r, &e, 8.0, 9.0),
        max_over(&r, &e, 12.0, 20.0),
    );
    println!("Lissajous: max ‖e_x‖ on [0, 8] s = {leg:.3e}, [8, 9] s = {jump:.3e}, [12, 20] s = {late:.3e} m");
    assert!(leg < 0.2);
    assert!(jump > 0.2, "the velocity jump at 8 s shows");
    assert!(late < 1e-3);
}

#[test]
fn cable_controller_damps_the_payload_swing_that_the_plain_controller_leaves() {
    // Thesis: "the proposed control system reduces the undesired oscillation of the link
    // effectively, compared with the quadrotor position control system" (Figs.
    // expresultsp, expresultsq). Measured from a 30° swing at rest: max deflection on
    // [5, 10] s 18.6° (plain) vs 0.85° (cable controller); on [9, 10] s 12.1° vs 0.03°.
    let run = |name: &str| {
        let r = analytic(&load(name));
        let d: Vec<f64> = series(&r, "defl1").iter().map(|a| a.to_degrees()).collect();
        let v = (max_over(&r, &d, 5.0, 10.0), max_over(&r, &d, 9.0, 10.0));
        println!(
            "{name}: max deflection on [5, 10] s = {:.3}°, on [9, 10] s = {:.3}°",
            v.0, v.1
        );
        v
    };
    let plain = run("ch5-payload-plain");
    let cable = run("ch5-payload-cable");
    assert!(
        plain.1 > 5.0,
        "the plain controller leaves the payload swinging"
    );
    assert!(cable.0 < 0.1 * plain.0 && cable.1 < 0.01 * plain.1);
}

#[test]
fn every_ch5_scenario_runs_its_first_second_on_the_engine() {
    first_second_on_the_engine(
        &[
            "ch5-attitude-test",
            "ch5-lissajous",
            "ch5-payload-plain",
            "ch5-payload-cable",
        ],
        0.01,
    );
}
