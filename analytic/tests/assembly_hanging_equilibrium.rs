//! The hanging equilibrium stays put: payload level at rest, every cable straight up
//! (q_ij = e₃: each link points down from its vehicle toward the payload), vehicles level,
//! zero moments, and the static thrust distribution.
//!
//! Static balance (cables vertical, so every force is vertical): vehicle i carries its
//! own cable, M_iT g, plus a share sᵢ of the payload weight, fᵢ = M_iT g + sᵢ. Force
//! balance Σsᵢ = m₀g and moment balance about the payload's centre of mass
//! Σ sᵢ (ρᵢ₁, ρᵢ₂) = 0 (the last link masses sit at ρᵢ and are part of M_iT). Three
//! equations: a unique solution for three non-collinear attachments, the least-norm one
//! for more. The printed f_i* = (M_iT + m₀/n) g (thesis §4.2) is the case
//! Σ ρᵢ = 0 with equal shares — right for the symmetric box, wrong for an asymmetric
//! assembly, where it tips the payload (checked here too).

mod assembly_common;

use assembly_common::*;
use nalgebra::{Matrix3, Vector3};
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver};
use slung_geometry::Vec3;
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant};

/// fᵢ of the static thrust distribution (least-norm payload shares).
fn static_thrusts(m: &PayloadAssembly) -> Vec<f64> {
    // A s = b with A = [1 …; ρ₁ …; ρ₂ …], s = Aᵀ(AAᵀ)⁻¹b.
    let rows: Vec<Vector3<f64>> = m
        .carriers
        .iter()
        .map(|c| Vector3::new(1.0, c.attachment.x, c.attachment.y))
        .collect();
    let aat: Matrix3<f64> = rows.iter().map(|r| r * r.transpose()).sum();
    let y = aat.try_inverse().unwrap() * Vector3::new(m.payload.mass * GRAVITY, 0.0, 0.0);
    m.carriers
        .iter()
        .zip(&rows)
        .map(|(c, r)| c.total_mass() * GRAVITY + r.dot(&y))
        .collect()
}

/// Rest to round-off: the thrusts balance the weights only to a few ulp of g
/// (ulp(9.81) = 1.8e-15 m/s²), and a residual acceleration a ≤ 1e-13 m/s² moves the
/// masses by ½at² ≤ 5e-12 m in 10 s (measured: 3.6e-14 m/s², 1.8e-12 m). A wrong mass sum,
/// sign or lever arm leaves a residual of order 1e-3 g or more.
fn at_rest(dx: f64, dv: f64, tilt: f64) -> bool {
    dx < 5e-12 && dv < 1e-12 && tilt < 1e-12
}

fn hanging(m: &PayloadAssembly) -> AssemblyState {
    let mut s = AssemblyState::hanging(m, Vec3::zeros());
    s.t = 0.0;
    s
}

/// (max displacement of any point mass, max speed, max payload tilt ‖R₀ − I‖) over 10 s.
fn drift(m: &PayloadAssembly, thrusts: &[f64], solver: AssemblySolver) -> (f64, f64, f64) {
    let s0 = hanging(m);
    let p0: Vec<Vec<Vec3>> = (0..m.carriers.len())
        .map(|i| {
            let mut v = vec![s0.vehicle_point(m, i).x];
            v.extend(s0.link_points(m, i).iter().map(|p| p.x));
            v
        })
        .collect();
    let inputs: Vec<Input> = thrusts
        .iter()
        .map(|&f| Input {
            f,
            moment: Vec3::zeros(),
        })
        .collect();
    let mut plant = AssemblyAnalyticPlant::new(
        m.clone(),
        s0,
        AssemblyDisturbance::default(),
        AssemblyOptions {
            substeps: 1,
            solver,
        },
    )
    .unwrap();
    let (mut dx, mut dv, mut tilt) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..10_000 {
        plant.step(&inputs, 1e-3).unwrap();
        let s = plant.state_ref();
        dx = dx.max(s.payload.x.norm());
        dv = dv.max(s.payload.v.norm()).max(s.payload.omega.norm());
        tilt = tilt.max((s.payload.r - Matrix3::identity()).norm());
        for (i, start) in p0.iter().enumerate() {
            let veh = s.vehicle_point(m, i);
            dx = dx.max((veh.x - start[0]).norm());
            dv = dv.max(veh.v.norm());
            for (p, p_start) in s.link_points(m, i).iter().zip(&start[1..]) {
                dx = dx.max((p.x - p_start).norm());
                dv = dv.max(p.v.norm());
            }
        }
    }
    (dx, dv, tilt)
}

#[test]
fn symmetric_box_holds_at_the_printed_hover_thrust() {
    let m = thesis_box_4x5();
    let f = static_thrusts(&m);
    for (fi, c) in f.iter().zip(&m.carriers) {
        let printed = (c.total_mass() + m.payload.mass / 4.0) * GRAVITY;
        assert!((fi - printed).abs() < 1e-12, "{fi} vs printed {printed}");
    }
    for solver in [AssemblySolver::Structured, AssemblySolver::Dense] {
        let (dx, dv, tilt) = drift(&m, &f, solver);
        eprintln!("box 4×5, {solver:?}: 10 s at rest: max displacement {dx:.2e} m, max speed {dv:.2e}, payload tilt {tilt:.2e}");
        assert!(at_rest(dx, dv, tilt), "{dx:.2e} {dv:.2e} {tilt:.2e}");
    }
}

#[test]
fn asymmetric_assembly_holds_at_the_static_distribution_only() {
    let m = asymmetric(0.0);
    let f = static_thrusts(&m);
    eprintln!("asymmetric: static thrusts {f:.6?} N");
    for solver in [AssemblySolver::Structured, AssemblySolver::Dense] {
        let (dx, dv, tilt) = drift(&m, &f, solver);
        eprintln!("asymmetric, {solver:?}: 10 s at rest: max displacement {dx:.2e} m, max speed {dv:.2e}, payload tilt {tilt:.2e}");
        assert!(at_rest(dx, dv, tilt), "{dx:.2e} {dv:.2e} {tilt:.2e}");
    }
    // The printed (M_iT + m₀/n) g: same total, but the moments do not balance.
    let printed: Vec<f64> = m
        .carriers
        .iter()
        .map(|c| (c.total_mass() + m.payload.mass / 3.0) * GRAVITY)
        .collect();
    let total: f64 = printed.iter().sum();
    assert!((total - f.iter().sum::<f64>()).abs() < 1e-12);
    let (dx, _, tilt) = drift(&m, &printed, AssemblySolver::Structured);
    eprintln!("asymmetric at the printed f* = (M_iT + m₀/n) g: max displacement {dx:.2e} m, payload tilt {tilt:.2e}");
    assert!(
        tilt > 1e-3,
        "the printed distribution should tip the payload: {tilt:.2e}"
    );
}

#[test]
fn four_vehicles_off_centre_hold_at_the_least_norm_distribution() {
    let mut m = thesis_box_4x5();
    // Move the attachments off the symmetric corners.
    let offsets = [(0.05, 0.0), (-0.1, 0.05), (0.0, -0.08), (0.07, 0.1)];
    for (c, (dx, dy)) in m.carriers.iter_mut().zip(offsets) {
        c.attachment.x += dx;
        c.attachment.y += dy;
    }
    let f = static_thrusts(&m);
    let (dx, dv, tilt) = drift(&m, &f, AssemblySolver::Structured);
    eprintln!("box with off-centre attachments: thrusts {f:.6?} N; max displacement {dx:.2e} m, speed {dv:.2e}, tilt {tilt:.2e}");
    assert!(at_rest(dx, dv, tilt), "{dx:.2e} {dv:.2e} {tilt:.2e}");
}
