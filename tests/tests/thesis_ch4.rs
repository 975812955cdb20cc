//! Thesis Ch. 4, §4.5 (numerical examples): n quadrotors on flexible cables carrying one
//! rigid payload, on the analytic plant (scenarios/ch4-*.toml). The claims of §4.5: the
//! payload is brought to its set point ("transported to a desired position from the
//! ground"; "the proposed controller is able to stabilize the payload and cables at
//! their desired configuration" even from large initial attitude errors): ‖x₀ − x₀d‖,
//! Ψ₀, Ψᵢ and e_q = Σ‖q_ij − e₃‖ go to zero. For the rod under fixed disturbances (no
//! numbers printed, set up as the controller crate's test): the integral terms remove
//! the steady error that the plain controller leaves.
//!
//! Tolerances are the claim, not the measurement: "reached" is 1 cm by a stated time and
//! 2 mm at the end of the run for the boxes (whose slowest payload modes decay at
//! ≈ 0.93 s⁻¹, docs/controllers.md §8.3, so from 4 m the error is millimetres at 10 s);
//! attitude errors "vanish" is 1e-8 (what remains is round-off, measured 1e-11 – 1e-14);
//! the rod's integral must remove at least 99 % of the plain controller's steady error.

use std::path::PathBuf;

use slung_harness::plants::PlantKind;
use slung_harness::recorded_run::{run_recorded, RecordedRun as RecordedAssemblyRun};
use slung_harness::scenario::AssemblyScenario;

fn load(name: &str) -> AssemblyScenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.toml"));
    AssemblyScenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &AssemblyScenario, kind: PlantKind) -> RecordedAssemblyRun {
    run_recorded(s, kind).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

fn col(r: &RecordedAssemblyRun, name: &str) -> Vec<f64> {
    r.series(name).unwrap_or_else(|| panic!("no column {name}"))
}

fn e_x0(r: &RecordedAssemblyRun) -> Vec<f64> {
    let (a, b, c) = (col(r, "ex1"), col(r, "ex2"), col(r, "ex3"));
    (0..a.len())
        .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
        .collect()
}

/// max over vehicles of Ψᵢ, row by row.
fn psi_i(r: &RecordedAssemblyRun, n: usize) -> Vec<f64> {
    let cols: Vec<Vec<f64>> = (1..=n).map(|i| col(r, &format!("Psi{i}"))).collect();
    (0..cols[0].len())
        .map(|k| cols.iter().map(|c| c[k]).fold(0.0, f64::max))
        .collect()
}

/// The last time `v` exceeds `bound`, s (0 when never).
fn last_above(r: &RecordedAssemblyRun, v: &[f64], bound: f64) -> f64 {
    let t = r.times();
    (0..v.len())
        .rev()
        .find(|&k| v[k] > bound)
        .map(|k| t[k])
        .unwrap_or(0.0)
}

/// Mean of `v` over the last second.
fn tail_mean(r: &RecordedAssemblyRun, v: &[f64]) -> f64 {
    let t = r.times();
    let end = t[t.len() - 1];
    let tail: Vec<f64> = (0..v.len())
        .filter(|&k| t[k] >= end - 1.0)
        .map(|k| v[k])
        .collect();
    tail.iter().sum::<f64>() / tail.len() as f64
}

struct BoxOutcome {
    e_x: f64,
    settle: f64,
    psi0: f64,
    psi_i: f64,
    psi_i_max: f64,
    e_q0: f64,
    e_q: f64,
    f: (f64, f64),
}

fn box_case(name: &str) -> BoxOutcome {
    let s = load(name);
    let r = run(&s, PlantKind::Analytic);
    let n = s.model.vehicle_count();
    let ex = e_x0(&r);
    let last = ex.len() - 1;
    let psi = psi_i(&r, n);
    let eq = col(&r, "e_q");
    let f: Vec<f64> = (1..=n).flat_map(|i| col(&r, &format!("f{i}"))).collect();
    let o = BoxOutcome {
        e_x: ex[last],
        settle: last_above(&r, &ex, 0.01),
        psi0: col(&r, "Psi0")[last],
        psi_i: psi[last],
        psi_i_max: psi.iter().copied().fold(0.0, f64::max),
        e_q0: eq[0],
        e_q: eq[last],
        f: (
            f.iter().copied().fold(f64::INFINITY, f64::min),
            f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ),
    };
    println!(
        "{name} at {} s: ‖e_x0‖ = {:.3e} m (last above 1 cm at {:.2} s), Ψ₀ = {:.3e}, max Ψᵢ = \
         {:.3e} (over the run {:.3}), e_q = {:.3e} (at t = 0: {:.3}), fᵢ ∈ [{:.2}, {:.2}] N",
        s.duration, o.e_x, o.settle, o.psi0, o.psi_i, o.psi_i_max, o.e_q, o.e_q0, o.f.0, o.f.1
    );
    o
}

#[test]
fn box_is_carried_from_the_ground_to_the_set_point() {
    // Measured: ‖e_x0‖(10 s) = 9.6e-4 m, below 1 cm from 5.50 s; Ψ₀ = 2.6e-13, Ψᵢ = 1.6e-14,
    // e_q = 2.0e-3; fᵢ ∈ [8.96, 10.47] N.
    let o = box_case("ch4-box");
    assert!(o.settle < 6.0, "still 1 cm off at {:.2} s", o.settle);
    assert!(o.e_x < 2e-3, "‖e_x0‖ = {:.3e} m at the end", o.e_x);
    assert!(
        o.psi0 < 1e-8 && o.psi_i < 1e-8,
        "Ψ₀ = {:.3e}, Ψᵢ = {:.3e}",
        o.psi0,
        o.psi_i
    );
    assert!(o.e_q < 5e-3, "e_q = {:.3e}", o.e_q);
    // The whole transfer stays a hover-like flight (no saturation-scale commands).
    assert!(
        o.f.0 > 0.0 && o.f.1 < 2.0 * 9.12,
        "fᵢ ∈ [{:.2}, {:.2}] N",
        o.f.0,
        o.f.1
    );
}

#[test]
fn tilted_box_with_curved_cables_is_stabilised() {
    // Measured: e_q(0) = 7.21 (two cables curled 0.25 rad per link), max Ψᵢ over the run
    // 0.51; at 10 s ‖e_x0‖ = 8.8e-4 m (below 1 cm from 5.53 s), Ψ₀ = 1.2e-12, Ψᵢ = 1.2e-11,
    // e_q = 1.7e-3; fᵢ ∈ [5.00, 14.65] N.
    let o = box_case("ch4-box-tilted");
    assert!(
        o.e_q0 > 7.0,
        "the cables do not start curved: e_q(0) = {:.3}",
        o.e_q0
    );
    assert!(
        o.psi_i_max > 0.3,
        "no large vehicle attitude error: {:.3}",
        o.psi_i_max
    );
    assert!(o.settle < 6.0, "still 1 cm off at {:.2} s", o.settle);
    assert!(o.e_x < 2e-3, "‖e_x0‖ = {:.3e} m at the end", o.e_x);
    assert!(
        o.psi0 < 1e-8 && o.psi_i < 1e-8,
        "Ψ₀ = {:.3e}, Ψᵢ = {:.3e}",
        o.psi0,
        o.psi_i
    );
    assert!(o.e_q < 5e-3, "e_q = {:.3e}", o.e_q);
}

struct RodOutcome {
    e_x: f64,
    psi0: f64,
    psi_i: f64,
    e_q: f64,
}

fn rod_case(name: &str) -> RodOutcome {
    let s = load(name);
    let r = run(&s, PlantKind::Analytic);
    let o = RodOutcome {
        e_x: tail_mean(&r, &e_x0(&r)),
        psi0: tail_mean(&r, &col(&r, "Psi0")),
        psi_i: tail_mean(&r, &psi_i(&r, 2)),
        e_q: tail_mean(&r, &col(&r, "e_q")),
    };
    println!(
        "{name}, mean over the last second of {} s: ‖e_x0‖ = {:.3e} m, 1 − b₁·R₀b₁ = {:.3e}, \
         max Ψᵢ = {:.3e}, e_q = {:.3e}",
        s.duration, o.e_x, o.psi0, o.psi_i, o.e_q
    );
    o
}

#[test]
fn rod_integral_terms_remove_the_steady_error_of_fixed_disturbances() {
    // Measured (mean over 19–20 s): without the integral terms ‖e_x0‖ = 7.83e-2 m,
    // Ψᵢ = 7.5e-5, e_q = 0.118 (the links lean against the disturbance forces); with them
    // ‖e_x0‖ = 3.6e-5 m, Ψᵢ = 6.2e-10, e_q = 2.2e-4, rod direction error 3.0e-12.
    let plain = rod_case("ch4-rod-no-integral");
    let with = rod_case("ch4-rod");
    assert!(
        plain.e_x > 2e-2,
        "no steady error without the integral: {:.3e} m",
        plain.e_x
    );
    assert!(
        with.e_x < 1e-2 * plain.e_x,
        "the integral leaves {:.3e} m of the plain {:.3e} m",
        with.e_x,
        plain.e_x
    );
    assert!(
        with.psi_i < 1e-8,
        "Ψᵢ = {:.3e} with the integral",
        with.psi_i
    );
    assert!(
        with.psi0 < 1e-8,
        "rod direction error {:.3e} with the integral",
        with.psi0
    );
    assert!(
        with.e_q < 1e-2 * plain.e_q,
        "links: e_q = {:.3e} with, {:.3e} without the integral",
        with.e_q,
        plain.e_q
    );
}

#[test]
fn every_ch4_scenario_runs_its_first_half_second_on_the_engine() {
    // A divergence check of the engine plant under the same controller (not the
    // cross-validation): finite, and the payload within 1 cm of the analytic run.
    for name in [
        "ch4-box",
        "ch4-box-tilted",
        "ch4-rod",
        "ch4-rod-no-integral",
    ] {
        let s = load(name).with_duration(0.5).unwrap();
        let (e, a) = (run(&s, PlantKind::Rapier), run(&s, PlantKind::Analytic));
        assert!(
            e.trace.iter().flatten().all(|v| v.is_finite()),
            "{name}: non-finite engine values"
        );
        let p = &s.model.payload.name;
        let gap = ["x", "y", "z"]
            .iter()
            .map(|k| {
                let c = format!("{p}.{k}");
                col(&e, &c)
                    .iter()
                    .zip(col(&a, &c))
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        println!(
            "{name}: engine ({} substeps) vs analytic over 0.5 s, max |Δx₀| per axis = {gap:.3e} m",
            s.rapier.substeps
        );
        assert!(gap < 0.01, "{name}: the engine run departs by {gap:.3e} m");
    }
}
