//! Criterion benchmarks of the analytic assembly plant (thesis Ch. 4): one 1 ms control
//! step (one RKMK4 step, four evaluations) on the thesis' four-vehicle box (§4.5), with
//! the structured solve (point masses; with the engine's link inertia, the joint-force
//! cables of the cross-validation reference) and the dense solve, and the growth of the
//! structured step with the number of vehicles n (1, 2, 4, 8; five links each) and of
//! links per cable nᵢ (1, 5, 20; four vehicles).

mod models;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use models::{assembly_plant, ENGINE_LINK_INERTIA};
use slung_analytic::assembly::AssemblySolver;
use slung_plant::Plant;

fn bench_step(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    (n, links, inertia): (usize, usize, f64),
    solver: AssemblySolver,
) {
    // Every measured step starts from the same state (a plant stepped for the whole
    // measurement would drift into a different regime).
    let (p, u) = assembly_plant(n, links, inertia, solver);
    g.throughput(Throughput::Elements(1));
    g.bench_function(id, |b| {
        b.iter_batched_ref(
            || p.clone(),
            |p| p.step(&u, 1e-3).expect("step"),
            BatchSize::SmallInput,
        )
    });
}

fn thesis_box(c: &mut Criterion) {
    let mut g = c.benchmark_group("assembly_step_1ms_box_4x5");
    let structured = AssemblySolver::Structured;
    bench_step(
        &mut g,
        BenchmarkId::new("structured", "4x5"),
        (4, 5, 0.0),
        structured,
    );
    bench_step(
        &mut g,
        BenchmarkId::new("structured_link_inertia", "4x5"),
        (4, 5, ENGINE_LINK_INERTIA),
        structured,
    );
    bench_step(
        &mut g,
        BenchmarkId::new("dense_link_inertia", "4x5"),
        (4, 5, ENGINE_LINK_INERTIA),
        AssemblySolver::Dense,
    );
    g.finish();
}

fn growth(c: &mut Criterion) {
    let structured = AssemblySolver::Structured;
    let mut g = c.benchmark_group("assembly_step_1ms_vehicles");
    for n in [1usize, 2, 4, 8] {
        bench_step(
            &mut g,
            BenchmarkId::new("structured", format!("{n}x5")),
            (n, 5, 0.0),
            structured,
        );
    }
    g.finish();
    let mut g = c.benchmark_group("assembly_step_1ms_links");
    for links in [1usize, 5, 20] {
        bench_step(
            &mut g,
            BenchmarkId::new("structured", format!("4x{links}")),
            (4, links, 0.0),
            structured,
        );
    }
    g.finish();
}

criterion_group!(benches, thesis_box, growth);
criterion_main!(benches);
