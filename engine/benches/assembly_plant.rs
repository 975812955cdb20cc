//! Speed of the rapier assembly plant on the thesis §4.5 box (four 0.755 kg quadrotors on
//! five-link cables, 0.5 kg box): one 1 ms control step at the default 16 engine
//! substeps, from the tilted, curved-cable state of the second §4.5 case, at the static
//! hover thrusts. Real-time factor = 1 ms / time per step.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use slung_engine::{EngineOptions, RapierAssemblyPlant};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::thesis_ch4::ch4_box;
use slung_models::GRAVITY;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 16;

fn control_step(c: &mut Criterion) {
    let model = ch4_box();
    let mut s0 = AssemblyState::hanging(&model, Vec3::new(2.4, 0.8, -1.0));
    s0.payload.r = exp_so3(&(Vec3::x() * 30f64.to_radians()));
    for (i, cs) in s0.carriers.iter_mut().enumerate() {
        if i % 2 == 0 {
            cs.r = exp_so3(&(Vec3::y() * (-35f64).to_radians()));
            for (j, l) in cs.links.iter_mut().enumerate() {
                let a = 0.25 * (j as f64 - 2.0);
                l.q = Vec3::new(a.sin(), 0.0, a.cos());
                l.omega = project_tangent(&l.q, &Vec3::new(0.0, 0.3, 0.0));
            }
        }
    }
    // Each vehicle lifts its own cable and a quarter of the box.
    let u: Vec<Input> = model
        .carriers
        .iter()
        .map(|c| Input {
            f: (c.total_mass() + model.payload.mass / 4.0) * GRAVITY,
            moment: Vec3::new(1e-3, -2e-3, 5e-4),
        })
        .collect();
    let mut plant = RapierAssemblyPlant::new(
        model,
        s0,
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps: SUBSTEPS,
            link_inertia: 1e-7,
        },
    )
    .expect("engine plant");
    let mut g = c.benchmark_group("ch4_box_control_step_1ms");
    g.sample_size(20);
    g.throughput(Throughput::Elements(1));
    // Through `dyn Plant`, so that the step stays one symbol a profiler can count
    // (docs/performance.md, "Engine plant").
    let plant: &mut dyn Plant = black_box(&mut plant);
    g.bench_function(format!("rapier_{SUBSTEPS}_substeps"), |b| {
        b.iter(|| plant.step(&u, DT).expect("engine step"))
    });
    g.finish();
}

criterion_group!(benches, control_step);
criterion_main!(benches);
