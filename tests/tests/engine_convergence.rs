//! Convergence of the rapier plant to the analytic plant on the Ch. 3 open-loop swing
//! (DESIGN.md §4–§5; method and numbers in docs/engine-convergence.md).
//!
//! rapier's integrator is first order, so the engine is compared with a converged
//! analytic reference by the observed order of its error over a ladder of engine steps
//! and by the gap left after Richardson extrapolation to h → 0, never by one tolerance at
//! one step. The analytic plant models the same link inertia as the engine (a point mass
//! has none; the engine needs some), so both simulate one system.

use std::path::PathBuf;

use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_engine::{EngineOptions, RapierPlant};
use slung_geometry::{exp_s2, project_tangent, Vec3};
use slung_harness::control::controller_for;
use slung_harness::scenario::VehicleScenario;
use slung_models::VehicleModel;
use slung_plant::{Input, Plant, State};

/// When the payload is compared, s.
const HORIZON: f64 = 0.5;
/// Engine substeps per control step: the convergence ladder.
const LADDER: [usize; 5] = [1, 2, 4, 8, 16];
/// RKMK4 substeps of the analytic reference at the scenario's control step.
const REFERENCE_SUBSTEPS: usize = 8;
/// Largest extrapolated gap between the plants' payload positions, m.
const GAP_TOLERANCE: f64 = 1e-5;

fn scenario() -> VehicleScenario {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch3-open-loop-swing.toml");
    VehicleScenario::load(&path).expect("the Ch. 3 swing scenario loads")
}

fn steps(s: &VehicleScenario) -> usize {
    (HORIZON / s.control_step).round() as usize
}

/// Runs `plant` over the horizon under the scenario's open-loop schedule; returns the
/// payload position.
fn payload_at_horizon(s: &VehicleScenario, plant: &mut dyn Plant) -> Vec3 {
    let mut control = controller_for(s);
    let dt = s.control_step;
    let mut u = [Input::zero()];
    for k in 0..steps(s) {
        let mut state = plant.state();
        state.set_t(k as f64 * dt);
        control.step(&state, dt, &mut u).expect("open-loop input");
        plant.step(&u, dt).expect("the plant steps");
    }
    let end = plant.state();
    end.link_points(plant.model(), 0).last().expect("a cable").x
}

fn engine(s: &VehicleScenario, substeps: usize) -> RapierPlant {
    RapierPlant::new(
        s.model.clone(),
        s.initial.clone(),
        s.disturbance(),
        EngineOptions {
            substeps,
            link_inertia: s.rapier.link_inertia,
        },
    )
    .expect("the engine builds the Ch. 3 vehicle")
}

/// The model with each link's inertia replaced by what the engine gives it.
fn engine_equivalent(s: &VehicleScenario) -> VehicleModel {
    let principal = engine(s, 1).link_principal_inertia();
    let mut m = s.model.clone();
    for (l, j) in m.cable.iter_mut().zip(principal) {
        l.inertia = j[0];
        l.axial_inertia = j[2];
    }
    m
}

fn analytic(s: &VehicleScenario, model: &VehicleModel, initial: &State, substeps: usize) -> Vec3 {
    let mut p = AnalyticPlant::new(
        model.clone(),
        initial.clone(),
        s.disturbance(),
        AnalyticOptions {
            substeps,
            solver: Solver::Recursive,
        },
    )
    .expect("the analytic plant builds the Ch. 3 vehicle");
    payload_at_horizon(s, &mut p)
}

#[test]
fn engine_converges_to_the_analytic_plant_at_first_order_with_no_gap() {
    let s = scenario();
    let model = engine_equivalent(&s);

    // The reference must be converged far below the engine's errors.
    let reference = analytic(&s, &model, &s.initial, REFERENCE_SUBSTEPS);
    let coarser = analytic(&s, &model, &s.initial, REFERENCE_SUBSTEPS / 2);
    let reference_error = (coarser - reference).norm();
    assert!(
        reference_error < 1e-9,
        "analytic reference not converged: {reference_error:.3e} m between {} and {} substeps",
        REFERENCE_SUBSTEPS / 2,
        REFERENCE_SUBSTEPS
    );

    let runs: Vec<(usize, Vec3)> = LADDER
        .iter()
        .map(|&n| (n, payload_at_horizon(&s, &mut engine(&s, n))))
        .collect();
    let errors: Vec<f64> = runs.iter().map(|(_, p)| (p - reference).norm()).collect();

    println!(
        "payload at t = {HORIZON} s, link inertia {:e} kg m², reference change {reference_error:.2e} m",
        s.rapier.link_inertia
    );
    println!("| substeps | h (s) | payload error (m) | observed order |");
    println!("|---:|---:|---:|---:|");
    for (k, ((n, _), e)) in runs.iter().zip(&errors).enumerate() {
        let order = if k == 0 {
            "–".to_string()
        } else {
            format!("{:.3}", (errors[k - 1] / e).log2())
        };
        println!(
            "| {n} | {:.4e} | {e:.3e} | {order} |",
            s.control_step / *n as f64
        );
    }

    // First order: each halving of h halves the error. The coarsest pair may still carry
    // higher-order terms; every finer pair must show the order.
    for k in 2..errors.len() {
        let order = (errors[k - 1] / errors[k]).log2();
        assert!(
            (0.7..1.3).contains(&order),
            "observed order {order:.3} between {} and {} substeps",
            LADDER[k - 1],
            LADDER[k]
        );
    }

    // Richardson: with e(h) = C h + O(h²), 2 p(h/2) − p(h) is O(h²) from the limit.
    let (p_h, p_h2) = (runs[runs.len() - 2].1, runs[runs.len() - 1].1);
    let extrapolated = p_h2 * 2.0 - p_h;
    let gap = (extrapolated - reference).norm();
    let gaps: Vec<f64> = runs
        .windows(2)
        .map(|w| (w[1].1 * 2.0 - w[0].1 - reference).norm())
        .collect();
    let shown: Vec<String> = gaps.iter().map(|g| format!("{g:.3e}")).collect();
    println!(
        "Richardson gaps from successive pairs (m): {}",
        shown.join(", ")
    );
    println!("extrapolated gap from the two finest runs: {gap:.3e} m");
    // Second level (three finest runs), removing the h² term as well: how small the
    // remaining difference between the plants really is.
    let n = runs.len();
    let r1 = |a: Vec3, b: Vec3| b * 2.0 - a;
    let level2 = (r1(runs[n - 2].1, runs[n - 1].1) * 4.0 - r1(runs[n - 3].1, runs[n - 2].1)) / 3.0;
    println!(
        "second-level extrapolated gap from the three finest runs: {:.3e} m",
        (level2 - reference).norm()
    );
    assert!(
        gap <= GAP_TOLERANCE,
        "extrapolated gap {gap:.3e} m exceeds {GAP_TOLERANCE:e} m"
    );
    // The gap itself must shrink like h² (no hidden offset between the plants).
    for w in gaps.windows(2).skip(1) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 1.5, "Richardson gaps {shown:?} do not fall like h²");
    }
}

#[test]
fn reference_sensitivity_is_below_the_gap_tolerance_at_the_horizon() {
    // DESIGN.md §5: compare only over horizons where the reference's own sensitivity is
    // below the tolerance. Perturb the link inertia by ±10 % and tilt the last link by
    // 1e-9 rad, and see how far the payload moves at the horizon.
    let s = scenario();
    let model = engine_equivalent(&s);
    let base = analytic(&s, &model, &s.initial, REFERENCE_SUBSTEPS);
    let with_links = |factor: f64| {
        let mut m = model.clone();
        for l in &mut m.cable {
            l.inertia *= factor;
            l.axial_inertia *= factor;
        }
        (analytic(&s, &m, &s.initial, REFERENCE_SUBSTEPS) - base).norm()
    };

    let ten_percent = [0.9, 1.1].map(|f| {
        let d = with_links(f);
        println!("link inertia ×{f}: payload moves {d:.3e} m at t = {HORIZON} s");
        d
    });
    let point_masses = with_links(0.0);
    println!("link inertia removed (thesis point masses): payload moves {point_masses:.3e} m");

    let mut tilted = s.initial.clone();
    let last = tilted.links.last_mut().expect("the scenario has a cable");
    let axis = last.q.cross(&Vec3::x()).normalize() * 1e-9;
    last.q = exp_s2(&axis, &last.q);
    last.omega = project_tangent(&last.q, &last.omega);
    let tilt = (analytic(&s, &model, &tilted, REFERENCE_SUBSTEPS) - base).norm();
    println!("last link tilted 1e-9 rad: payload moves {tilt:.3e} m at t = {HORIZON} s");

    // The horizon is short enough: round-off-sized changes of the state stay far below
    // the tolerance, and knowing the engine's link inertia to 10 % is enough.
    assert!(
        tilt < GAP_TOLERANCE * 1e-3,
        "a 1e-9 rad tilt moves the payload {tilt:.3e} m: horizon too long for {GAP_TOLERANCE:e} m"
    );
    for d in ten_percent {
        assert!(
            d < GAP_TOLERANCE,
            "±10 % of link inertia moves the payload {d:.3e} m, more than {GAP_TOLERANCE:e} m"
        );
    }
    // But the inertia cannot be left out: the thesis' point masses are a different
    // system at this tolerance, which is why the reference models the engine's value.
    assert!(
        point_masses > GAP_TOLERANCE,
        "removing the link inertia moved the payload only {point_masses:.3e} m"
    );
}
