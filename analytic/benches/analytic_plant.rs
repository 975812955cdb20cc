//! Criterion benchmarks of the analytic plant: one control step and a 10 s run, for
//! n = 1, 5, 20, 100 links of the Ch. 3 vehicle at a 1 ms step (one step with each
//! solver; a 10 s run with the default one).

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, Plant, State};

/// The Ch. 3 vehicle with a cable of n links of 0.1 m sharing the 0.5 kg of §3.5
/// (n = 5 is exactly the thesis' cable). Longer cables keep 0.1 m links so that their
/// fastest chain modes stay resolvable by RK4 at 1 ms.
fn vehicle(n: usize) -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&vec![(0.5 / n as f64, 0.1); n])
}

/// A swinging initial state: links tilted alternately, with rates.
fn swinging(model: &VehicleModel) -> State {
    let mut s = State::hanging(model, Vec3::zeros());
    for (i, l) in s.links.iter_mut().enumerate() {
        let a = 0.1 * ((i as f64) * 0.7).sin();
        l.q = Vec3::new(a.sin(), 0.2 * a.sin(), a.cos()).normalize();
        l.omega = project_tangent(&l.q, &Vec3::new(0.5, -0.4, 0.3));
    }
    s
}

fn plant(n: usize, solver: Solver) -> AnalyticPlant {
    let m = vehicle(n);
    let s = swinging(&m);
    AnalyticPlant::new(
        m,
        s,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver,
        },
    )
    .expect("valid plant")
}

fn hover(n: usize) -> Input {
    Input {
        f: vehicle(n).hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    }
}

fn one_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_step_1ms");
    for n in [1usize, 5, 20, 100] {
        for (name, solver) in [("recursive", Solver::Recursive), ("dense", Solver::Dense)] {
            // Every measured step starts from the same gently swinging state (a plant
            // stepped for the whole measurement would drift into a different regime).
            let p = plant(n, solver);
            let u = hover(n);
            g.throughput(Throughput::Elements(1));
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter_batched_ref(
                    || p.clone(),
                    |p| p.step(&[u], 1e-3).expect("step"),
                    BatchSize::SmallInput,
                )
            });
        }
    }
    g.finish();
}

fn ten_seconds(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_run_10s_1ms");
    g.sample_size(10);
    for n in [1usize, 5, 20, 100] {
        let u = hover(n);
        g.bench_with_input(BenchmarkId::new("recursive", n), &n, |b, &n| {
            b.iter(|| {
                let mut p = plant(n, Solver::Recursive);
                for _ in 0..10_000 {
                    p.step(&[u], 1e-3).expect("step");
                }
                p.state_ref().body.x
            })
        });
    }
    g.finish();
}

criterion_group!(benches, one_step, ten_seconds);
criterion_main!(benches);
