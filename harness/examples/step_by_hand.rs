//! Stepping a plant in your own loop: load a vehicle from URDF, build both plants at one
//! start, and step them with a held hover input, reading the state every step. The
//! cable starts tilted 20° and swings; the vehicle's thrust balances the weight and no
//! moment acts, so the system's centre of mass must stay where it started, and the
//! example checks that it does on both plants. Then the same loop with what a scenario
//! file gives: its plant of either kind and its controller (`scenarios/ch3-five-link.toml`,
//! the thesis' §3.5 closed loop), stepped by hand for 0.3 s.
//!
//! ```sh
//! cargo run --release -p slung-harness --example step_by_hand
//! ```

use std::error::Error;
use std::path::Path;

use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_engine::{EngineOptions, RapierPlant};
use slung_geometry::Vec3;
use slung_harness::plants::PlantKind;
use slung_models::System;
use slung_plant::{Disturbance, Input, Plant, State, SystemState};

/// The centre of mass of the vehicle and its cable's point masses, m.
fn centre_of_mass(system: &System, s: &SystemState) -> Vec3 {
    let (Some(q), cable) = (system.quadrotor(0), system.cable(0)) else {
        return Vec3::repeat(f64::NAN);
    };
    let mut moment = q.mass * s.vehicle(system, 0).x;
    for (link, p) in cable.iter().zip(s.link_points(system, 0)) {
        moment += link.mass * p.x;
    }
    moment / system.total_mass()
}

pub fn main() -> Result<(), Box<dyn Error>> {
    // ANCHOR: load
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/ch3-five-link.urdf");
    let system = System::load_urdf(&path)?;
    let model = system
        .as_vehicle()
        .ok_or("expected one vehicle with its cable")?;
    // At rest, level, at the origin, every link 20° from the vertical in the e₁–e₃ plane.
    let mut start = State::hanging(model, Vec3::zeros());
    let tilt = 20f64.to_radians();
    for link in &mut start.links {
        link.q = Vec3::new(tilt.sin(), 0.0, tilt.cos());
    }
    let analytic = AnalyticPlant::new(
        model.clone(),
        start.clone(),
        Disturbance::none(),
        AnalyticOptions::default(),
    )?;
    let rapier = RapierPlant::new(
        model.clone(),
        start.clone(),
        Disturbance::none(),
        EngineOptions::default(),
    )?;
    // ANCHOR_END: load

    // ANCHOR: loop
    let hover = [Input {
        f: system.hover_thrust(),
        moment: Vec3::zeros(),
    }];
    let dt = 1e-3;
    let plants: [Box<dyn Plant>; 2] = [Box::new(analytic), Box::new(rapier)];
    for mut plant in plants {
        let mut state = plant.state();
        let com0 = centre_of_mass(&system, &state);
        let mut drift = 0.0_f64;
        println!(
            "{}: t (s), vehicle x (m), payload x (m), payload swing speed (m/s)",
            plant.name()
        );
        for k in 0..=500 {
            plant.read_state(&mut state);
            drift = drift.max((centre_of_mass(&system, &state) - com0).norm());
            if k % 100 == 0 {
                let vehicle = state.vehicle(&system, 0);
                let points = state.link_points(&system, 0);
                let payload = points.last().ok_or("the vehicle has no cable")?;
                println!(
                    "  {:.1}  {:+.5}  {:+.5}  {:.5}",
                    state.t(),
                    vehicle.x.x,
                    payload.x.x,
                    payload.v.norm()
                );
            }
            if k < 500 {
                plant.step(&hover, dt)?;
            }
        }
        println!("  the centre of mass moved at most {drift:.2e} m");
        // RKMK4 keeps it to round-off; rapier's first-order steps move it by ~1e-5 m.
        let bound = if plant.name() == "analytic" {
            1e-9
        } else {
            1e-4
        };
        if drift > bound {
            return Err(format!(
                "{}: the centre of mass drifted by {drift:.2e} m",
                plant.name()
            )
            .into());
        }
    }
    // ANCHOR_END: loop
    from_scenario()
}

/// A scenario's plant (either kind) and controller, stepped in the user's loop.
fn from_scenario() -> Result<(), Box<dyn Error>> {
    // ANCHOR: scenario
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch3-five-link.toml");
    let scenario = slung_harness::load_scenario(&path)?;
    let system = scenario.system();
    let dt = scenario.grid().control_step;
    for kind in [PlantKind::Analytic, PlantKind::Rapier] {
        let mut plant = scenario.build_plant(kind)?;
        let mut controller = scenario.controller();
        let mut inputs = vec![Input::zero(); system.vehicle_count()];
        let mut state = plant.state();
        for _ in 0..300 {
            plant.read_state(&mut state);
            controller.step(&state, dt, &mut inputs)?;
            plant.step(&inputs, dt)?;
        }
        plant.read_state(&mut state);
        let x = state.vehicle(system, 0).x;
        println!(
            "{} on {}: at t = {:.3} s the vehicle is at [{:+.4}, {:+.4}, {:+.4}] m, f = {:.3} N",
            scenario.name(),
            plant.name(),
            state.t(),
            x.x,
            x.y,
            x.z,
            inputs[0].f
        );
    }
    // ANCHOR_END: scenario
    Ok(())
}
