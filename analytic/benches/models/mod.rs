//! The models and states every analytic benchmark steps: the Ch. 3 vehicle with a cable
//! of n links, and the Ch. 4 box carried by n vehicles, each from a fixed gently swinging
//! state, with optional link inertia (the engine-equivalent model cross-validation uses).

#![allow(dead_code)] // each bench uses part of this module

use nalgebra::Matrix3;
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver};
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{project_tangent, Vec3};
use slung_models::{
    CableLink, Carrier, Payload, PayloadAssembly, Quadrotor, VehicleModel, GRAVITY,
};
use slung_plant::{AssemblyDisturbance, AssemblyState, Disturbance, Input, State};

/// The link inertia the engine gives a point-mass link by default, kg m²
/// (`EngineOptions::link_inertia`).
pub const ENGINE_LINK_INERTIA: f64 = 1e-7;

/// The Ch. 3 vehicle with a cable of n links of 0.1 m sharing the 0.5 kg of §3.5 (n = 5
/// is exactly the thesis' cable), each with inertia `inertia`. Longer cables keep 0.1 m
/// links so that their fastest chain modes stay resolvable by RK4 at 1 ms.
pub fn vehicle(n: usize, inertia: f64) -> VehicleModel {
    let mut m = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&vec![(0.5 / n as f64, 0.1); n]);
    for l in &mut m.cable {
        l.inertia = inertia;
    }
    m
}

/// A swinging initial state: links tilted alternately, with rates.
pub fn swinging(model: &VehicleModel) -> State {
    let mut s = State::hanging(model, Vec3::zeros());
    for (i, l) in s.links.iter_mut().enumerate() {
        let a = 0.1 * ((i as f64) * 0.7).sin();
        l.q = Vec3::new(a.sin(), 0.2 * a.sin(), a.cos()).normalize();
        l.omega = project_tangent(&l.q, &Vec3::new(0.5, -0.4, 0.3));
    }
    s
}

/// The Ch. 3 plant of [`vehicle`] at [`swinging`], one RKMK4 step per control step.
pub fn vehicle_plant(n: usize, inertia: f64, solver: Solver) -> AnalyticPlant {
    let m = vehicle(n, inertia);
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

/// Hover thrust and a small moment for [`vehicle`].
pub fn hover(n: usize) -> Input {
    Input {
        f: vehicle(n, 0.0).hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    }
}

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
/// `links` links of 0.01 kg, 0.15 m with inertia `inertia`. n = 4 holds it at the
/// thesis' ρ = [±0.3, ±0.4, −0.1]; other n at evenly spaced points of the ellipse
/// through those corners.
pub fn assembly(n: usize, links: usize, inertia: f64) -> PayloadAssembly {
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
                            inertia,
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
pub fn swinging_assembly(m: &PayloadAssembly) -> AssemblyState {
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

/// The Ch. 4 plant of [`assembly`] at [`swinging_assembly`] with hover inputs.
pub fn assembly_plant(
    n: usize,
    links: usize,
    inertia: f64,
    solver: AssemblySolver,
) -> (AssemblyAnalyticPlant, Vec<Input>) {
    let m = assembly(n, links, inertia);
    let share = m.payload.mass * GRAVITY / n as f64;
    let inputs = m
        .carriers
        .iter()
        .map(|c| Input {
            f: c.total_mass() * GRAVITY + share,
            moment: Vec3::new(1e-3, -2e-3, 5e-4),
        })
        .collect();
    let s = swinging_assembly(&m);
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
