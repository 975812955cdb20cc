//! A Ch. 2–3 [`State`] written into the vehicle's tree and read back from it.
//!
//! The quadrotor is the root: x, v, R, Ω are its pose and twist. The cable is the one
//! chain, link 1 (at the vehicle) first, which is also the thesis order. A bare
//! quadrotor is a plain rigid body.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_plant::{PlantError, State};

use super::build::VehicleTree;
use crate::initial_state::{self, BodyMotion};
use crate::readback::{link_state, plain_body_state, rigid_body_state};
use crate::tree;

/// Puts `vehicle` in `state`. Call once, on a freshly built world.
pub(crate) fn write(
    world: &mut PhysicsWorld,
    vehicle: &VehicleTree,
    state: &State,
) -> Result<(), PlantError> {
    let cable = vehicle
        .links
        .iter()
        .zip(&state.links)
        .map(|(l, s)| BodyMotion::link(l.id, s))
        .collect();
    initial_state::write(world, &vehicle.root, &state.body, &[cable])
}

/// The state of `vehicle` at time `t`.
pub(crate) fn read(
    world: &PhysicsWorld,
    vehicle: &VehicleTree,
    t: f64,
) -> Result<State, PlantError> {
    let Some(mb) = vehicle.root.multibody(world) else {
        return Ok(State {
            t,
            body: plain_body_state(world, &vehicle.root)?,
            links: Vec::new(),
        });
    };
    let lost = || tree::lost(&vehicle.root);
    let body = rigid_body_state(mb, vehicle.root.id, lost)?;
    let links = vehicle
        .links
        .iter()
        .map(|l| link_state(mb, l.id, lost))
        .collect::<Result<_, _>>()?;
    Ok(State { t, body, links })
}
