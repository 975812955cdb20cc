//! Energy of the rapier assembly plant with no input and no damping: the only change in
//! T + V is the integrator's, and it must fall like h (rapier's integrator is first
//! order, DESIGN.md §4). A joint damping left on, a force applied twice or a missing
//! gravity term would show as a drift that does not shrink with h.

mod assembly_common;

use slung_engine::{EngineOptions, RapierAssemblyPlant};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::thesis_ch4::{ch4_box, ch4_rod};
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, LinkState, Plant};

const DT: f64 = 1e-3;

/// Three vehicles on cables of 2, 3 and 1 links of a tilted plate.
fn three() -> PayloadAssembly {
    assembly_common::asymmetric()
}

/// Curved cables, a tilted payload and tilted vehicles, everything moving.
fn swinging(model: &PayloadAssembly) -> AssemblyState {
    let mut s = AssemblyState::hanging(model, Vec3::new(0.0, 0.0, -2.0));
    s.payload.r = exp_so3(&Vec3::new(0.3, -0.2, 0.1));
    s.payload.v = Vec3::new(0.2, -0.1, 0.1);
    s.payload.omega = Vec3::new(0.5, -0.4, 0.3);
    for (i, c) in s.carriers.iter_mut().enumerate() {
        c.r = exp_so3(&Vec3::new(0.2 * i as f64, -0.3, 0.1));
        c.omega = Vec3::new(1.0, -0.5, 0.2 * i as f64);
        for (j, l) in c.links.iter_mut().enumerate() {
            let q = Vec3::new(0.3 * (j as f64 - 1.0), 0.2 * (i as f64 - 1.0), 1.0).normalize();
            *l = LinkState {
                q,
                omega: project_tangent(&q, &Vec3::new(1.5, -1.0 + j as f64, 0.5)),
            };
        }
    }
    s
}

/// Kinetic energy about the centre of mass of the whole assembly, J, from the thesis
/// state alone (velocities of the point masses and vehicles by eqs. `xi`, `xij`; the
/// links' rotational energy with the engine's inertia, no spin). In uniform gravity with
/// no input, gravity moves only the centre of mass, so this is conserved exactly by the
/// mechanics and what changes is the integrator's error of the internal motion (the
/// free fall of the centre of mass, which dominates T + V, drops out).
fn internal_kinetic_energy(model: &PayloadAssembly, s: &AssemblyState, link_inertia: f64) -> f64 {
    let p = &model.payload;
    let mut points = vec![(p.mass, s.payload.v)];
    let mut rotational = 0.5 * s.payload.omega.dot(&(p.inertia * s.payload.omega));
    for (i, (c, cs)) in model.carriers.iter().zip(&s.carriers).enumerate() {
        points.push((c.quadrotor.mass, s.vehicle_point(model, i).v));
        rotational += 0.5 * cs.omega.dot(&(c.quadrotor.inertia * cs.omega));
        for ((l, ls), pt) in c.cable.iter().zip(&cs.links).zip(s.link_points(model, i)) {
            points.push((l.mass, pt.v));
            rotational += 0.5 * link_inertia * ls.omega.norm_squared();
        }
    }
    let m: f64 = points.iter().map(|(m, _)| m).sum();
    let momentum: Vec3 = points.iter().map(|(m, v)| v * *m).sum();
    let kinetic: f64 = points.iter().map(|(m, v)| 0.5 * m * v.norm_squared()).sum();
    kinetic - 0.5 * momentum.norm_squared() / m + rotational
}

/// max |E_int(t) − E_int(0)| of [`internal_kinetic_energy`], J.
fn internal_drift(
    model: &PayloadAssembly,
    s0: &AssemblyState,
    substeps: usize,
    steps: usize,
) -> f64 {
    let link_inertia = 1e-7;
    let mut p = RapierAssemblyPlant::new(
        model.clone(),
        s0.clone(),
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps,
            link_inertia,
        },
    )
    .unwrap();
    let u = vec![Input::zero(); model.vehicle_count()];
    let e0 = internal_kinetic_energy(model, &p.assembly_state(), link_inertia);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        p.step(&u, DT).unwrap();
        worst = worst
            .max((internal_kinetic_energy(model, &p.assembly_state(), link_inertia) - e0).abs());
    }
    worst
}

/// max |E(t) − E(0)| over `steps` control steps of zero input, J.
fn drift(model: &PayloadAssembly, s0: &AssemblyState, substeps: usize, steps: usize) -> f64 {
    let mut p = RapierAssemblyPlant::new(
        model.clone(),
        s0.clone(),
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps,
            link_inertia: 1e-7,
        },
    )
    .unwrap();
    let u = vec![Input::zero(); model.vehicle_count()];
    let e0 = p.mechanical_energy().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        p.step(&u, DT).unwrap();
        worst = worst.max((p.mechanical_energy().unwrap() - e0).abs());
    }
    worst
}

type Drift = fn(&PayloadAssembly, &AssemblyState, usize, usize) -> f64;

fn check_first_order(
    name: &str,
    drift: Drift,
    model: &PayloadAssembly,
    s0: &AssemblyState,
    steps: usize,
) {
    check_first_order_at(name, drift, model, s0, steps, &[1, 2, 4, 8, 16]);
}

fn check_first_order_at(
    name: &str,
    drift: Drift,
    model: &PayloadAssembly,
    s0: &AssemblyState,
    steps: usize,
    levels: &[usize],
) {
    let d: Vec<f64> = levels.iter().map(|&n| drift(model, s0, n, steps)).collect();
    for (n, e) in levels.iter().zip(&d) {
        println!("{name}: {n:>2} substeps: max |E - E0| = {e:.4e} J");
    }
    for (k, w) in d.windows(2).enumerate() {
        let ratio = w[0] / w[1];
        println!(
            "{name}: ratio {} -> {} substeps: {ratio:.3}",
            levels[k],
            levels[k + 1]
        );
        // First order: halving h halves the drift (ratio 2; 1.6–2.5 allows for the
        // leading term not yet dominating at one substep).
        assert!(
            (1.6..2.5).contains(&ratio),
            "{name}: drift ratio {ratio:.3} between {} and {} substeps is not first order ({d:?})",
            levels[k],
            levels[k + 1]
        );
    }
}

#[test]
fn mechanical_energy_drift_of_a_swinging_three_vehicle_assembly_is_first_order_in_h() {
    let model = three();
    check_first_order("three T+V", drift, &model, &swinging(&model), 300);
}

#[test]
fn internal_energy_drift_of_a_swinging_three_vehicle_assembly_is_first_order_in_h() {
    let model = three();
    check_first_order(
        "three internal",
        internal_drift,
        &model,
        &swinging(&model),
        300,
    );
}

#[test]
fn energy_drift_of_the_rod_is_first_order_in_h() {
    let model = ch4_rod();
    let s0 = swinging(&model);
    check_first_order("rod T+V", drift, &model, &s0, 500);
    check_first_order("rod internal", internal_drift, &model, &s0, 500);
}

#[test]
fn internal_energy_drift_of_the_thesis_box_is_first_order_in_h() {
    let model = ch4_box();
    check_first_order_at(
        "box internal",
        internal_drift,
        &model,
        &swinging(&model),
        150,
        &[1, 2, 4, 8],
    );
}
