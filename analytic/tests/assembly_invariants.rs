//! Invariants of the analytic assembly plant on the thesis' four-vehicle box (§4.5:
//! four 0.755 kg quadrotors on cables of five 0.01 kg, 0.15 m links, a 0.5 kg box
//! 0.6 × 0.8 × 0.2 m held at ρ = [±0.3, ±0.4, −0.1]).
//!
//! * Manifold: RKMK4 only multiplies R₀, Rᵢ by exponentials of so(3) and rotates q_ij, so
//!   over a violent 10 s open-loop run (tumbling vehicles, unequal thrusts, cables thrown
//!   at 10 rad/s) ‖RᵀR − I‖, |‖q‖ − 1| and |q·ω| stay at round-off (≤ 1e-12) every step.
//! * Energy: dE/dt = P (the power of thrusts, moments, disturbances), so E − E₀ − W = 0
//!   in the continuous system; the plant integrates W with the same stages, so the
//!   residual is pure integrator error and must shrink like h⁴. A wrong term in the
//!   equations leaves an h-independent residual (order → 0).
//! * Order: the payload and vehicle positions after 1 s converge at order 4 against a
//!   reference at h/16.
//!
//! The energy and order runs are a swing of the box with nearly level vehicles (cables
//! tilted up to ~0.7 rad, link rates up to 29 rad/s). With tumbling vehicles the thrust
//! turns sideways and whips the 0.01 kg link masses to ~90 rad/s; there the 1 ms error
//! after 1 s is ~3e-3 m and order 4 is reached only below 0.5 ms (measured while
//! choosing this case), which is what substeps are for.

mod assembly_common;

use assembly_common::*;
use slung_analytic::assembly::{
    assembly_mechanical_energy, AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver,
};
use slung_geometry::{exp_so3, orthogonality_error, project_tangent, unit_norm_error, Vec3};
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant};

fn swing_inputs(model: &PayloadAssembly) -> Vec<Input> {
    let share = model.payload.mass * GRAVITY / model.carriers.len() as f64;
    model
        .carriers
        .iter()
        .enumerate()
        .map(|(i, c)| Input {
            f: (c.total_mass() * GRAVITY + share) * (1.08 + 0.02 * i as f64),
            moment: Vec3::new(1e-3, -2e-3, 5e-4) * (1.0 + i as f64),
        })
        .collect()
}

#[test]
fn violent_ten_seconds_stay_on_the_manifold() {
    let model = thesis_box_4x5();
    let mut s = lively_state(&model, 1.2, 10.0);
    s.payload.omega = Vec3::new(2.0, -3.0, 4.0);
    for (i, c) in s.carriers.iter_mut().enumerate() {
        c.omega = Vec3::new(8.0, -6.0, 12.0) * (1.0 - 0.3 * i as f64);
        c.r = exp_so3(&Vec3::new(0.4, -0.3 * i as f64, 0.2));
    }
    let inputs: Vec<Input> = (0..4)
        .map(|i| Input {
            f: [6.0, 12.0, 9.0, 3.0][i],
            moment: Vec3::new(0.01, -0.015, 0.02) * (i as f64 - 1.5),
        })
        .collect();
    let mut plant = AssemblyAnalyticPlant::new(
        model,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap();
    let (mut so3, mut s2, mut tangent) = (0.0f64, 0.0f64, 0.0f64);
    let mut fastest: f64 = 0.0;
    for _ in 0..10_000 {
        plant.step(&inputs, 1e-3).unwrap();
        let st = plant.state_ref();
        so3 = so3.max(orthogonality_error(&st.payload.r));
        assert!(st.payload.r.determinant() > 0.0);
        for c in &st.carriers {
            so3 = so3.max(orthogonality_error(&c.r));
            assert!(c.r.determinant() > 0.0);
            fastest = fastest.max(c.omega.norm());
            for l in &c.links {
                s2 = s2.max(unit_norm_error(&l.q));
                tangent = tangent.max(l.q.dot(&l.omega).abs() / (1.0 + l.omega.norm()));
                fastest = fastest.max(l.omega.norm());
            }
        }
    }
    eprintln!(
        "10 s violent run: max ‖RᵀR − I‖ {so3:.2e}, max |‖q‖ − 1| {s2:.2e}, max |q·ω|/(1+‖ω‖) \
         {tangent:.2e}; fastest rate {fastest:.1} rad/s"
    );
    assert!(fastest > 10.0, "the run is not violent: {fastest}");
    assert!(so3 < 1e-12 && s2 < 1e-12 && tangent < 1e-12);
}

/// E(1 s) − E(0) − W(1 s) and W at step h.
fn balance(
    model: &PayloadAssembly,
    d: &AssemblyDisturbance,
    solver: AssemblySolver,
    h: f64,
) -> (f64, f64) {
    let s = swing_state(model, 0.4, 3.0);
    let mut plant = AssemblyAnalyticPlant::new(
        model.clone(),
        s,
        d.clone(),
        AssemblyOptions {
            substeps: 1,
            solver,
        },
    )
    .unwrap();
    let e0 = plant.energy();
    let inputs = swing_inputs(model);
    for _ in 0..(1.0 / h).round() as usize {
        plant.step(&inputs, h).unwrap();
    }
    assert!((plant.energy() - assembly_mechanical_energy(model, plant.state_ref())).abs() < 1e-12);
    (plant.energy() - e0 - plant.work(), plant.work())
}

fn energy_study(
    label: &str,
    model: &PayloadAssembly,
    d: &AssemblyDisturbance,
    solver: AssemblySolver,
) {
    let hs = [2e-3, 1e-3, 5e-4, 2.5e-4];
    let r: Vec<(f64, f64)> = hs.iter().map(|&h| balance(model, d, solver, h)).collect();
    let orders: Vec<f64> = (0..3).map(|k| (r[k].0 / r[k + 1].0).abs().log2()).collect();
    let work = r[3].1;
    eprintln!(
        "{label}: W(1 s) = {work:.4} J; E − E₀ − W at h = 2, 1, 0.5, 0.25 ms: {:.3e}, {:.3e}, {:.3e}, {:.3e} J; orders {orders:.2?}",
        r[0].0, r[1].0, r[2].0, r[3].0
    );
    assert!(work.abs() > 1.0, "the inputs do real work: W = {work}");
    for p in orders {
        assert!((3.5..=4.6).contains(&p), "{label}: observed order {p:.2}");
    }
    // At 0.25 ms the balance closes to ~1e-8 of the work done (measured 6.3e-9 to 7.2e-9).
    assert!(
        r[3].0.abs() < 3e-8 * work.abs(),
        "{label}: E − E₀ − W = {:.3e} J",
        r[3].0
    );
}

#[test]
fn energy_minus_work_converges_at_fourth_order() {
    energy_study(
        "box 4×5, no disturbance",
        &thesis_box_4x5(),
        &AssemblyDisturbance::default(),
        AssemblySolver::Auto,
    );
}

#[test]
fn energy_balance_counts_disturbances_and_link_inertia() {
    let d = AssemblyDisturbance {
        vehicle_force: (0..4)
            .map(|i| Vec3::new(0.25, -0.125, 0.2) * (1.0 - 0.4 * i as f64))
            .collect(),
        vehicle_moment: (0..4)
            .map(|i| Vec3::new(3e-4, -6e-4, 9e-4) * (i as f64 - 1.0))
            .collect(),
    };
    energy_study(
        "box 4×5, Δ_x, Δ_R",
        &thesis_box_4x5(),
        &d,
        AssemblySolver::Auto,
    );
    energy_study(
        "box 4×5, j = 1e-6 kg m² (dense solve)",
        &thesis_box(5, 0.01, 0.15, 1e-6),
        &AssemblyDisturbance::default(),
        AssemblySolver::Auto,
    );
}

fn final_state(model: &PayloadAssembly, solver: AssemblySolver, h: f64) -> AssemblyState {
    let s = swing_state(model, 0.4, 3.0);
    let mut plant = AssemblyAnalyticPlant::new(
        model.clone(),
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions {
            substeps: 1,
            solver,
        },
    )
    .unwrap();
    let inputs = swing_inputs(model);
    for _ in 0..(1.0 / h).round() as usize {
        plant.step(&inputs, h).unwrap();
    }
    plant.assembly_state()
}

#[test]
fn trajectory_converges_at_fourth_order() {
    let model = thesis_box_4x5();
    for solver in [AssemblySolver::Structured, AssemblySolver::Dense] {
        let reference = final_state(&model, solver, 5e-4 / 16.0);
        let hs = [2e-3, 1e-3, 5e-4];
        let mut e = [0.0; 3];
        for (k, &h) in hs.iter().enumerate() {
            let s = final_state(&model, solver, h);
            let mut worst = (s.payload.x - reference.payload.x).norm();
            for i in 0..4 {
                worst = worst.max(
                    (s.vehicle_point(&model, i).x - reference.vehicle_point(&model, i).x).norm(),
                );
            }
            e[k] = worst;
        }
        let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
        eprintln!(
            "{solver:?}: max position error after 1 s at h = 2, 1, 0.5 ms: {:.3e}, {:.3e}, {:.3e} m; orders {:.2}, {:.2}",
            e[0], e[1], e[2], orders[0], orders[1]
        );
        for p in orders {
            assert!(
                (3.5..=4.6).contains(&p),
                "{solver:?}: observed order {p:.2}"
            );
        }
        // The default 1 ms step is accurate for the thesis box: measured 9.7e-6 m after
        // 1 s of this swing (link rates up to 29 rad/s).
        assert!(e[1] < 2e-5, "1 ms error {:.3e} m", e[1]);
    }
}

#[test]
fn tangent_rates_are_kept_after_a_step() {
    // A link rate with a component along q is accepted only within the check tolerance;
    // after a step the plant's rates are tangent to round-off.
    let model = thesis_box_4x5();
    let mut s = lively_state(&model, 0.3, 2.0);
    for c in &mut s.carriers {
        for l in &mut c.links {
            l.omega = project_tangent(&l.q, &l.omega);
        }
    }
    let mut plant = AssemblyAnalyticPlant::new(
        model.clone(),
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap();
    plant.step(&swing_inputs(&model), 1e-3).unwrap();
    for c in &plant.state_ref().carriers {
        for l in &c.links {
            assert!(l.q.dot(&l.omega).abs() < 1e-14 * (1.0 + l.omega.norm()));
        }
    }
}
