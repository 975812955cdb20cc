//! A new Ch. 4 system in a few lines: three quadrotors, 120° apart, each on a cable of
//! two links, carrying a plate. The generator writes it as URDF (what
//! `slung model --vehicles 3 …` does), it is loaded back as a [`System`], flown open
//! loop at the hover thrusts of its static balance on the analytic plant, and its trace
//! is written to the temporary directory.
//!
//! ```sh
//! cargo run --release -p slung-harness --example new_assembly
//! ```

use std::error::Error;

use nalgebra::Vector3;
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions};
use slung_controllers::{EquilibriumThrust, OpenLoopSchedule};
use slung_geometry::Vec3;
use slung_harness::run::{simulate, RunGrid};
use slung_harness::trace::TraceWriter;
use slung_models::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec};
use slung_models::thesis_ch4::ch4_quadrotor;
use slung_models::System;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input};

pub fn main() -> Result<(), Box<dyn Error>> {
    // ANCHOR: generate
    // The Ch. 4 quadrotor (0.755 kg) three times, each on two 0.02 kg / 0.3 m links,
    // attached 0.2 m from the centre of a 0.4 kg plate (thesis frame: b₃ down, so the
    // attachments sit 1 cm above the centre).
    let plate = PayloadShape::Box {
        b1: 0.5,
        b2: 0.5,
        b3: 0.02,
    };
    let mut spec = AssemblySpec::new("three-on-a-plate", PayloadSpec::solid("plate", 0.4, plate));
    for i in 0..3 {
        let a = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
        let rho = Vector3::new(0.2 * a.cos(), 0.2 * a.sin(), -0.01);
        spec = spec.with_carrier(
            ch4_quadrotor(),
            vec![LinkSpec::point_mass(0.02, 0.3); 2],
            rho,
        );
    }
    spec.notes
        .push("Written by the new_assembly example of slung-harness.".into());
    let dir = std::env::temp_dir().join("slung-example-new-assembly");
    std::fs::create_dir_all(&dir)?;
    let urdf = dir.join("three-on-a-plate.urdf");
    std::fs::write(&urdf, spec.to_urdf()?)?;
    let system = System::load_urdf(&urdf)?;
    // ANCHOR_END: generate
    let assembly = system.as_assembly().ok_or("expected an assembly")?;
    println!(
        "{}: {} ({} vehicles, {} links, {:.3} kg, hover thrust {:.3} N)",
        urdf.display(),
        system.kind(),
        system.vehicle_count(),
        system.link_count(),
        system.total_mass(),
        system.hover_thrust()
    );

    // ANCHOR: simulate
    // fᵢ = M_iT g + tᵢ with the payload's static balance tᵢ, no moment.
    let hover = EquilibriumThrust::minimum_norm(assembly)?;
    let inputs: Vec<Input> = hover
        .thrust
        .iter()
        .map(|&f| Input {
            f,
            moment: Vec3::zeros(),
        })
        .collect();
    let start = AssemblyState::hanging(assembly, Vec3::zeros());
    let mut plant = AssemblyAnalyticPlant::new(
        assembly.clone(),
        start,
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )?;
    let mut controller = OpenLoopSchedule::constant(inputs);
    let grid = RunGrid {
        name: system.name().into(),
        steps: 1000,
        control_step: 1e-3,
        output_every: 10,
    };
    let mut trace = TraceWriter::create(&dir.join("trace.csv"), &system)?;
    let outcome = simulate(
        &grid,
        &mut plant,
        &mut controller,
        false,
        |state, inputs, _| trace.write(state, inputs),
    )?;
    let rows = trace.rows();
    let written = trace.finish()?;
    // ANCHOR_END: simulate

    let payload = outcome.final_state.rigid_payload().ok_or("no payload")?;
    println!(
        "hover thrusts [{}] N; after {} s the plate is {:.2e} m from where it started",
        hover
            .thrust
            .iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        outcome.final_state.t(),
        payload.x.norm()
    );
    println!("trace: {} ({rows} rows)", written.display());
    if payload.x.norm() > 1e-6 {
        return Err("the hover thrusts did not hold the assembly at rest".into());
    }
    Ok(())
}
