//! An [`AssemblyState`] (thesis frame) written into the assembly's tree, and read back.
//!
//! The payload is the root: x₀, v₀, R₀, Ω₀ are its pose and twist. Cable i is a chain
//! from the payload outward: links nᵢ … 1 (the reverse of the thesis order), then
//! quadrotor i, whose rotation is Rᵢ and whose world angular velocity is Rᵢ Ωᵢ. A
//! vehicle's position is not part of the state (it follows from the payload and its
//! cable, eq. `xi`); `energy::points` reads where the engine has it.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_plant::{AssemblyState, CarrierState, PlantError};

use super::build::AssemblyTree;
use crate::initial_state::{self, BodyMotion};
use crate::readback::{link_state, rigid_body_state};
use crate::tree;

/// Puts the assembly in `state`. Call once, on a freshly built world.
pub(crate) fn write(
    world: &mut PhysicsWorld,
    assembly: &AssemblyTree,
    state: &AssemblyState,
) -> Result<(), PlantError> {
    let chains: Vec<Vec<BodyMotion>> = assembly
        .carriers
        .iter()
        .zip(&state.carriers)
        .map(|(cb, cs)| {
            let links = cb.links.iter().zip(&cs.links).rev();
            links
                .map(|(l, s)| BodyMotion::link(l.id, s))
                .chain(std::iter::once(BodyMotion::rigid(
                    cb.vehicle.id,
                    &cs.r,
                    &cs.omega,
                )))
                .collect()
        })
        .collect();
    initial_state::write(world, &assembly.payload, &state.payload, &chains)
}

/// The state of the assembly at time `t`.
pub(crate) fn read(
    world: &PhysicsWorld,
    assembly: &AssemblyTree,
    t: f64,
) -> Result<AssemblyState, PlantError> {
    let lost = || tree::lost(&assembly.payload);
    let mb = assembly.payload.multibody(world).ok_or_else(lost)?;
    let payload = rigid_body_state(mb, assembly.payload.id, lost)?;
    let mut carriers = Vec::with_capacity(assembly.carriers.len());
    for c in &assembly.carriers {
        let vehicle = rigid_body_state(mb, c.vehicle.id, lost)?;
        let links = c
            .links
            .iter()
            .map(|l| link_state(mb, l.id, lost))
            .collect::<Result<_, _>>()?;
        carriers.push(CarrierState {
            r: vehicle.r,
            omega: vehicle.omega,
            links,
        });
    }
    Ok(AssemblyState {
        t,
        payload,
        carriers,
    })
}
