//! Speed of the engine plant against the analytic plant on the Ch. 3 vehicle (five
//! 0.1 kg / 0.1 m links under a 0.5 kg quadrotor), one 1 ms control step each.
//!
//! The engine runs at the substep count that keeps its payload within 1e-4 m of the
//! converged analytic trajectory over 1 s of the Ch. 3 open-loop swing (measured:
//! `ENGINE_SUBSTEPS`, docs/engine-convergence.md); the analytic plant at its usual one
//! RKMK4 step per 1 ms, which is already far more accurate than that; and the engine at
//! the scenarios' default 16 substeps. Real-time factor = 1 ms / time per step; results
//! in docs/engine-convergence.md and docs/performance.md.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_engine::{EngineOptions, RapierPlant};
use slung_geometry::{project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, LinkState, Plant, State};

/// Engine substeps per 1 ms step for ≤ 1e-4 m payload error over 1 s (measured).
const ENGINE_SUBSTEPS: usize = 73;
/// The engine's link inertia, modelled on the analytic side too.
const LINK_INERTIA: f64 = 1e-7;
const DT: f64 = 1e-3;

fn vehicle() -> VehicleModel {
    let mut m = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5]);
    for l in &mut m.cable {
        l.inertia = LINK_INERTIA;
        l.axial_inertia = LINK_INERTIA;
    }
    m
}

/// The initial state of scenarios/ch3-open-loop-swing.toml.
fn swinging(m: &VehicleModel) -> State {
    let mut s = State::hanging(m, Vec3::zeros());
    s.body.v = Vec3::new(0.1, -0.2, 0.05);
    s.body.omega = Vec3::new(0.2, -0.1, 0.3);
    let q = [
        [0.0, 0.6, 0.8],
        [0.6, 0.0, 0.8],
        [0.36, 0.48, 0.8],
        [-0.48, 0.36, 0.8],
        [0.0, -0.6, 0.8],
    ];
    let w = [
        [1.0, 0.8, -0.6],
        [0.8, -1.5, -0.6],
        [0.8, -0.6, 0.0],
        [0.6, 0.8, 0.0],
        [0.5, 0.8, 0.6],
    ];
    s.links = q
        .iter()
        .zip(&w)
        .map(|(q, w)| {
            let q = Vec3::from(*q);
            LinkState {
                q,
                omega: project_tangent(&q, &Vec3::from(*w)),
            }
        })
        .collect();
    s
}

fn control_step(c: &mut Criterion) {
    let m = vehicle();
    let s0 = swinging(&m);
    let u = Input {
        f: m.hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    };
    let mut g = c.benchmark_group("ch3_control_step_1ms");
    g.sample_size(20);
    g.throughput(Throughput::Elements(1));

    // ENGINE_SUBSTEPS, and the scenarios' `[plant.rapier]` default (16), where
    // docs/performance.md splits a step between rapier and slung (callgrind).
    for substeps in [ENGINE_SUBSTEPS, EngineOptions::default().substeps] {
        let mut engine = RapierPlant::new(
            m.clone(),
            s0.clone(),
            Disturbance::none(),
            EngineOptions {
                substeps,
                link_inertia: LINK_INERTIA,
            },
        )
        .expect("engine plant");
        // Through `dyn Plant`, so that the step stays one symbol a profiler can count
        // (docs/performance.md, "Engine plant").
        let plant: &mut dyn Plant = black_box(&mut engine);
        g.bench_function(format!("rapier_{substeps}_substeps"), |b| {
            b.iter(|| plant.step(&[u], DT).expect("engine step"))
        });
    }

    let mut analytic = AnalyticPlant::new(
        m,
        s0,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .expect("analytic plant");
    g.bench_function("analytic_rkmk4_1_substep", |b| {
        b.iter(|| analytic.step(&[u], DT).expect("analytic step"))
    });
    g.finish();
}

criterion_group!(benches, control_step);
criterion_main!(benches);
