//! Criterion benchmarks of the analytic plant: one control step and a 10 s run, for
//! n = 1, 5, 20, 100 links of the Ch. 3 vehicle at a 1 ms step: the O(n) solve for point
//! masses (the tension solve) and with the engine's link inertia (the joint-force solve,
//! the cross-validation reference), and the thesis' dense ELwm solve.

mod models;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use models::{hover, vehicle_plant, ENGINE_LINK_INERTIA};
use slung_analytic::Solver;
use slung_plant::Plant;

fn one_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_step_1ms");
    for n in [1usize, 5, 20, 100] {
        for (name, inertia, solver) in [
            ("recursive", 0.0, Solver::Recursive),
            ("joint_force", ENGINE_LINK_INERTIA, Solver::Recursive),
            ("dense", 0.0, Solver::Dense),
        ] {
            // Every measured step starts from the same gently swinging state (a plant
            // stepped for the whole measurement would drift into a different regime).
            let p = vehicle_plant(n, inertia, solver);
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
                let mut p = vehicle_plant(n, 0.0, Solver::Recursive);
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
