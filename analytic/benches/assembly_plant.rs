//! Criterion benchmarks of the analytic assembly plant (thesis Ch. 4): one 1 ms control
//! step (one RKMK4 step, four evaluations) on the thesis' four-vehicle box (§4.5), with
//! the structured and the dense solve, and the growth of the structured step with the
//! number of vehicles n (1, 2, 4, 8; five links each) and of links per cable nᵢ (1, 5,
//! 20; four vehicles).

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use nalgebra::Matrix3;
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver};
use slung_geometry::{project_tangent, Vec3};
use slung_models::{CableLink, Carrier, Payload, PayloadAssembly, Quadrotor, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant};

/// The §4.5 quadrotor: 0.755 kg, J = diag[0.557, 0.557, 1.05]·1e-2 kg m².
fn quadrotor(name: &str) -> Quadrotor {
    Quadrotor {
        name: name.into(),
        mass: 0.755,
        inertia: Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
        rotors: None,
        cable_attachment: Vec3::zeros(),
    }
}

/// The 0.5 kg, 0.6 × 0.8 × 0.2 m box of §4.5 carried by `n` vehicles on cables of
/// `links` links of 0.01 kg, 0.15 m. n = 4 holds it at the thesis' ρ = [±0.3, ±0.4, −0.1];
/// other n at evenly spaced points of the ellipse through those corners.
fn assembly(n: usize, links: usize) -> PayloadAssembly {
    let (a, b, c) = (0.6, 0.8, 0.2);
    let m0 = 0.5;
    let attachment = |i: usize| {
        if n == 4 {
            let s = [(0.3, 0.4), (0.3, -0.4), (-0.3, -0.4), (-0.3, 0.4)][i];
            Vec3::new(s.0, s.1, -0.1)
        } else {
            let t = std::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
            Vec3::new(0.3 * t.cos(), 0.4 * t.sin(), -0.1)
        }
    };
    PayloadAssembly {
        name: format!("box-{n}x{links}"),
        payload: Payload {
            name: "payload".into(),
            mass: m0,
            inertia: Matrix3::from_diagonal(&Vec3::new(
                b * b + c * c,
                a * a + c * c,
                a * a + b * b,
            )) * (m0 / 12.0),
        },
        carriers: (0..n)
            .map(|i| {
                let name = format!("quad{}", i + 1);
                Carrier {
                    quadrotor: quadrotor(&name),
                    cable: (0..links)
                        .map(|k| CableLink {
                            name: format!("{name}_link{}", k + 1),
                            mass: 0.01,
                            length: 0.15,
                            inertia: 0.0,
                            axial_inertia: 0.0,
                            center_of_mass: 0.15,
                        })
                        .collect(),
                    attachment: attachment(i),
                }
            })
            .collect(),
    }
}

/// A gently swinging state: cables tilted alternately, with rates.
fn swinging(m: &PayloadAssembly) -> AssemblyState {
    let mut s = AssemblyState::hanging(m, Vec3::zeros());
    s.payload.omega = Vec3::new(0.1, -0.05, 0.2);
    for (i, c) in s.carriers.iter_mut().enumerate() {
        for (k, l) in c.links.iter_mut().enumerate() {
            let a = 0.1 * ((k as f64) * 0.7 + i as f64).sin();
            l.q = Vec3::new(a.sin(), 0.2 * a.sin(), a.cos()).normalize();
            l.omega = project_tangent(&l.q, &Vec3::new(0.5, -0.4, 0.3));
        }
    }
    s
}

fn setup(n: usize, links: usize, solver: AssemblySolver) -> (AssemblyAnalyticPlant, Vec<Input>) {
    let m = assembly(n, links);
    let share = m.payload.mass * GRAVITY / n as f64;
    let inputs = m
        .carriers
        .iter()
        .map(|c| Input {
            f: c.total_mass() * GRAVITY + share,
            moment: Vec3::new(1e-3, -2e-3, 5e-4),
        })
        .collect();
    let s = swinging(&m);
    let p = AssemblyAnalyticPlant::new(
        m,
        s,
        AssemblyDisturbance::default(),
        AssemblyOptions {
            substeps: 1,
            solver,
        },
    )
    .expect("valid plant");
    (p, inputs)
}

fn bench_step(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    n: usize,
    links: usize,
    solver: AssemblySolver,
) {
    // Every measured step starts from the same state (a plant stepped for the whole
    // measurement would drift into a different regime).
    let (p, u) = setup(n, links, solver);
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
    bench_step(
        &mut g,
        BenchmarkId::new("structured", "4x5"),
        4,
        5,
        AssemblySolver::Structured,
    );
    bench_step(
        &mut g,
        BenchmarkId::new("dense", "4x5"),
        4,
        5,
        AssemblySolver::Dense,
    );
    g.finish();
}

fn growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("assembly_step_1ms_vehicles");
    for n in [1usize, 2, 4, 8] {
        bench_step(
            &mut g,
            BenchmarkId::new("structured", format!("{n}x5")),
            n,
            5,
            AssemblySolver::Structured,
        );
    }
    g.finish();
    let mut g = c.benchmark_group("assembly_step_1ms_links");
    for links in [1usize, 5, 20] {
        bench_step(
            &mut g,
            BenchmarkId::new("structured", format!("4x{links}")),
            4,
            links,
            AssemblySolver::Structured,
        );
    }
    g.finish();
}

criterion_group!(benches, thesis_box, growth);
criterion_main!(benches);
