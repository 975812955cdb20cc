//! Thesis Ch. 2, §2.5: the flip, with and without the adaptive terms, on the analytic
//! plant (scenarios/ch2-flip*.toml). The claims (§2.5, last paragraph): "the adaptive
//! terms eliminate the steady state error" and "the altitude drop during the flipping
//! maneuver is reduced noticeably". docs/thesis-examples.md puts these numbers next to
//! the thesis' figures.

mod thesis_common;

use thesis_common::*;

struct Flip {
    min_psi_flip: f64,
    e_x_end: f64,
    drop: f64,
    psi_end: f64,
}

fn flip(name: &str) -> Flip {
    let s = full_rate(&load(name));
    let r = analytic(&s);
    let psi = series(&r, "Psi");
    let z = series(&r, "quadrotor.z");
    let e_x = norm3(&r, ["quadrotor.x", "quadrotor.y", "quadrotor.z"]);
    let f = Flip {
        // The end of attitude mode (0.375 s excluded: that step is in position mode).
        min_psi_flip: min_over(&r, &psi, 0.2, 0.374),
        e_x_end: *e_x.last().unwrap(),
        // e₃ points down: the drop is the largest z (the flip starts at z = 0).
        drop: z.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        psi_end: *psi.last().unwrap(),
    };
    println!(
        "{name}: min Ψ on [0.2, 0.375) s = {:.3}, ‖e_x(2)‖ = {:.4} m, max drop {:.4} m, Ψ(2) = {:.3e}",
        f.min_psi_flip, f.e_x_end, f.drop, f.psi_end
    );
    f
}

#[test]
fn flip_with_the_printed_inertia_cannot_follow_the_command() {
    // Thesis: the flip is tracked and the vehicle recovers to hover within 2 s (Figs.
    // sim_WO, sim_W). Measured with the printed J (λ ≈ 0.056 kg m² about e_r): the
    // largest moment about e_r is √2·d·3.2 N = 0.765 N m, so Ω_d = 4π rad/s needs
    // ≥ 0.93 s, and attitude mode ends at 0.375 s. min Ψ before the switch: 1.521 in
    // both cases; ‖e_x(2)‖ = 0.962 (adaptive) / 1.601 m; max drop 1.326 / 1.370 m.
    let adaptive = flip("ch2-flip");
    let plain = flip("ch2-flip-nonadaptive");
    for f in [&adaptive, &plain] {
        assert!(f.min_psi_flip > 1.0, "the attitude lags by more than 90°");
        assert!(f.e_x_end > 0.5, "not back at hover after 2 s");
    }
    // What does come out in favour of the adaptive terms, and by how much.
    assert!(adaptive.e_x_end < 0.7 * plain.e_x_end);
    assert!(adaptive.drop < plain.drop);
    println!(
        "adaptive / non-adaptive: ‖e_x(2)‖ × {:.3}, drop × {:.3}",
        adaptive.e_x_end / plain.e_x_end,
        adaptive.drop / plain.drop
    );
}

#[test]
fn flip_with_a_tenth_of_the_inertia_is_followed_and_recovers() {
    // J/10 (ch2-flip-tenth-inertia*.toml): the flip is followed (Ψ < 0.02 before the
    // switch) and both cases are close to hover at 2 s. Thesis: the altitude drop "is
    // reduced noticeably" by the adaptive terms. Measured: 0.776 m with, 0.791 m without
    // (−2 %); ‖e_x(2)‖ = 0.150 m with, 0.167 m without (−10 %).
    let adaptive = flip("ch2-flip-tenth-inertia");
    let plain = flip("ch2-flip-tenth-inertia-nonadaptive");
    for f in [&adaptive, &plain] {
        assert!(f.min_psi_flip < 0.05, "the flip is followed");
        assert!(f.psi_end < 0.05 && f.e_x_end < 0.3, "near hover at 2 s");
    }
    assert!(adaptive.e_x_end < plain.e_x_end);
    assert!(adaptive.drop < plain.drop);
    // "Noticeably" does not reproduce: the drop shrinks by less than 5 %.
    assert!(adaptive.drop > 0.95 * plain.drop);
}

#[test]
fn adaptive_terms_remove_the_steady_state_error_but_slowly() {
    // Thesis: "the adaptive terms eliminate the steady state error" (within the 2 s
    // shown). Measured over 60 s (J/10): without them the error settles at
    // ‖e_x‖ = 0.2022 m (θ_x/k_x plus the tilt that θ_R/k_R causes) and Ψ = 1.58e-2;
    // with them it decays, 0.150 m at 2 s, 0.118 m at 20 s, 0.063 m at 40 s, 0.031 m
    // at 60 s: the adaptive laws' zero at −c₁ = −0.1/s (γ_x = 1, γ_R = 0.01) makes this
    // take minutes, not 2 s.
    let run = |name: &str| {
        let r = analytic(&with_duration(&load(name), 60.0));
        let e = norm3(&r, ["quadrotor.x", "quadrotor.y", "quadrotor.z"]);
        let v: Vec<f64> = [2.0, 20.0, 40.0, 60.0]
            .iter()
            .map(|t| at(&r, &e, *t))
            .collect();
        println!(
            "{name}: ‖e_x‖ at 2, 20, 40, 60 s = {:.4}, {:.4}, {:.4}, {:.4} m; Ψ(60) = {:.3e}",
            v[0],
            v[1],
            v[2],
            v[3],
            series(&r, "Psi").last().unwrap()
        );
        v
    };
    let plain = run("ch2-flip-tenth-inertia-nonadaptive");
    let adaptive = run("ch2-flip-tenth-inertia");
    // Without: a steady error that does not change after 20 s.
    assert!(plain[1] > 0.1 && (plain[3] - plain[1]).abs() < 1e-3);
    // With: decreasing, well below the non-adaptive offset at 60 s, not yet zero.
    assert!(adaptive[3] < adaptive[2] && adaptive[2] < adaptive[1]);
    assert!(adaptive[3] < 0.2 * plain[3]);
    assert!(
        adaptive[3] > 0.01,
        "converged faster than measured: update the docs"
    );
}

#[test]
fn every_ch2_scenario_runs_its_first_second_on_the_engine() {
    first_second_on_the_engine(
        &[
            "ch2-flip",
            "ch2-flip-nonadaptive",
            "ch2-flip-tenth-inertia",
            "ch2-flip-tenth-inertia-nonadaptive",
        ],
        0.01,
    );
}
