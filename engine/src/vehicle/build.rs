//! The rapier world of one vehicle (thesis Ch. 2–3): the tree rooted at the quadrotor.
//!
//! Link 1 hangs from the quadrotor by a spherical joint at the cable attachment (the
//! centre of mass in the thesis), and link i + 1 from the payload end of link i; each
//! link's frame origin is its vehicle end (`link_frame`). A bare quadrotor is a plain
//! rigid body (`tree`).

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_models::VehicleModel;
use slung_plant::PlantError;

use crate::boundary::vector_to_engine;
use crate::link_frame::LinkOrigin;
use crate::tree::{self, TreeBody};
use crate::{mass, EngineOptions};

/// Where the vehicle lives in the rapier world.
#[derive(Clone, Debug)]
pub struct VehicleTree {
    /// The quadrotor: the root of the multibody (or the only body).
    pub root: TreeBody,
    /// The cable links, vehicle to payload.
    pub links: Vec<TreeBody>,
}

/// A rapier world holding `model`, every body at the origin at rest (the initial state
/// is written by `state::write`).
pub(crate) fn build(
    model: &VehicleModel,
    options: &EngineOptions,
) -> Result<(PhysicsWorld, VehicleTree), PlantError> {
    let mut world = tree::world();
    let q = &model.quadrotor;
    let root = tree::insert(&mut world, mass::quadrotor(q), &q.name);
    // The cable attachment is a body-frame vector, turned by T like any other.
    let (links, _) = tree::hang_cable(
        &mut world,
        &root,
        vector_to_engine(&q.cable_attachment),
        &model.cable,
        LinkOrigin::VehicleEnd,
        options.link_inertia,
    )?;
    let mut vehicle = VehicleTree { root, links };
    tree::number(
        &world,
        std::iter::once(&mut vehicle.root).chain(&mut vehicle.links),
    )?;
    Ok((world, vehicle))
}
