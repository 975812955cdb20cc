//! How much the reference itself moves under perturbations far below what any plant
//! comparison can resolve (DESIGN.md §5: a swinging chain is chaotic). Comparisons are
//! only meaningful over horizons where this stays below the tolerance.

use slung_geometry::{exp_so3, project_tangent, Vec3};

use slung_models::PayloadAssembly;

use super::quantities::{compare, Sample};
use crate::plants::engine_equivalent_assembly;
use crate::scenario::AssemblyScenario;
use crate::scenario::VehicleScenario;

/// Initial tilt of the last link, rad.
pub const TILT: f64 = 1e-9;
/// Relative change of every link inertia.
pub const INERTIA_CHANGE: f64 = 0.01;

/// The reference's sensitivity: per sample, per quantity, the largest distance between
/// the nominal run and a perturbed one.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    /// \[sample\]\[quantity\].
    pub distance: Vec<Vec<f64>>,
    /// What was perturbed.
    pub perturbations: Vec<String>,
}

/// The perturbed copies of a vehicle scenario: the vehicle's attitude rotated by
/// [`TILT`] about b₁ (a closed loop that tumbles or saturates can be as sensitive to it as
/// a chain is to its last link), the last link tilted by [`TILT`], and every link inertia
/// (as the engine has it) changed by [`INERTIA_CHANGE`].
pub fn vehicle_variants(scenario: &VehicleScenario) -> Vec<(String, VehicleScenario)> {
    let mut variants: Vec<(String, VehicleScenario)> = Vec::new();
    {
        let mut s = scenario.clone();
        s.initial.body.r *= exp_so3(&(Vec3::x() * TILT));
        variants.push((
            format!("vehicle attitude rotated by {TILT:e} rad about b₁"),
            s,
        ));
    }
    if let Some(last) = scenario.initial.links.last() {
        let mut s = scenario.clone();
        let nq = tilt(&last.q);
        let l = s.initial.links.last_mut().expect("a link");
        l.q = nq;
        l.omega = project_tangent(&nq, &l.omega);
        variants.push((format!("last link tilted by {TILT:e} rad"), s));
    }
    if !scenario.model.cable.is_empty() {
        // The inertia the compared system really has: the engine's rule applied first
        // (a point-mass link gets the engine's small inertia), then changed.
        let mut s = scenario.clone();
        s.model = crate::plants::engine_equivalent_model(&scenario.model, &scenario.rapier);
        for l in &mut s.model.cable {
            l.inertia *= 1.0 + INERTIA_CHANGE;
            l.axial_inertia *= 1.0 + INERTIA_CHANGE;
        }
        s.system = slung_models::System::Vehicle(s.model.clone());
        variants.push((format!("link inertias × {}", 1.0 + INERTIA_CHANGE), s));
    }
    variants
}

/// The perturbed copies of an assembly scenario, each with the model its reference
/// simulates (the engine's, [`engine_equivalent`](crate::plants::engine_equivalent_assembly)): the payload's attitude and vehicle
/// 1's rotated by [`TILT`] about b₁, the link at vehicle 1 (the free end of its cable)
/// tilted by [`TILT`], and every link inertia (as the engine has it) changed by
/// [`INERTIA_CHANGE`] — in the reference's model only: the controller stays the one
/// designed on the scenario's.
pub fn assembly_variants(
    scenario: &AssemblyScenario,
) -> Vec<(String, AssemblyScenario, PayloadAssembly)> {
    let mut variants = Vec::new();
    let mut s = scenario.clone();
    s.initial.payload.r *= exp_so3(&(Vec3::x() * TILT));
    let model = engine_equivalent_assembly(&s.model, &s.rapier);
    variants.push((
        format!("payload attitude rotated by {TILT:e} rad about b₁"),
        s,
        model,
    ));
    let mut s = scenario.clone();
    s.initial.carriers[0].r *= exp_so3(&(Vec3::x() * TILT));
    let model = engine_equivalent_assembly(&s.model, &s.rapier);
    variants.push((
        format!("vehicle 1 attitude rotated by {TILT:e} rad about b₁"),
        s,
        model,
    ));
    let mut s = scenario.clone();
    if let Some(l) = s.initial.carriers[0].links.first_mut() {
        l.q = tilt(&l.q);
        l.omega = project_tangent(&l.q, &l.omega);
        let model = engine_equivalent_assembly(&s.model, &s.rapier);
        variants.push((
            format!("link 1 of cable 1 tilted by {TILT:e} rad"),
            s,
            model,
        ));
    }
    let mut model = engine_equivalent_assembly(&scenario.model, &scenario.rapier);
    for c in &mut model.carriers {
        for l in &mut c.cable {
            l.inertia *= 1.0 + INERTIA_CHANGE;
            l.axial_inertia *= 1.0 + INERTIA_CHANGE;
        }
    }
    variants.push((
        format!("link inertias × {}", 1.0 + INERTIA_CHANGE),
        scenario.clone(),
        model,
    ));
    variants
}

/// `q` tilted by [`TILT`] about an axis perpendicular to it.
pub fn tilt(q: &Vec3) -> Vec3 {
    let axis = q
        .cross(&if q.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        })
        .normalize();
    exp_so3(&(axis * TILT)) * q
}

/// The sensitivity of `nominal` to the `perturbed` runs (labelled), with `nq` quantities.
pub fn sensitivity(
    nominal: &[Sample],
    perturbed: &[(String, Vec<Sample>)],
    nq: usize,
) -> Sensitivity {
    let mut distance = vec![vec![0.0_f64; nq]; nominal.len()];
    let mut buf = Vec::new();
    for (_, run) in perturbed {
        for (k, (a, b)) in nominal.iter().zip(run).enumerate() {
            compare(a, b, &mut buf);
            for (d, x) in distance[k].iter_mut().zip(&buf) {
                *d = d.max(*x);
            }
        }
    }
    Sensitivity {
        distance,
        perturbations: perturbed.iter().map(|(n, _)| n.clone()).collect(),
    }
}
