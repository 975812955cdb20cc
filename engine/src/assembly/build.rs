//! The rapier world of one payload assembly (thesis Ch. 4): the tree rooted at the
//! payload.
//!
//! Cable i hangs from the payload by a spherical joint at ρᵢ: link nᵢ first, then link
//! nᵢ − 1 from the vehicle end of link nᵢ, …, link 1; each link's frame origin is its
//! payload end (`link_frame`). Quadrotor i is the leaf, joined to the vehicle end of link
//! 1 at its centre of mass (eq. `xi`).

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_models::PayloadAssembly;
use slung_plant::PlantError;

use crate::boundary::vector_to_engine;
use crate::link_frame::LinkOrigin;
use crate::tree::{self, TreeBody};
use crate::{mass, EngineOptions};

/// Vehicle i and its cable in the engine.
#[derive(Clone, Debug)]
pub struct CarrierBodies {
    /// Links j = 1…nᵢ, in model order (vehicle → payload); the tree runs the other way.
    pub links: Vec<TreeBody>,
    /// The quadrotor, the leaf of this cable.
    pub vehicle: TreeBody,
}

/// Where the assembly lives in the rapier world.
#[derive(Clone, Debug)]
pub struct AssemblyTree {
    /// The payload: link 0, the root.
    pub payload: TreeBody,
    /// One per vehicle, in model order.
    pub carriers: Vec<CarrierBodies>,
}

/// A rapier world holding `model`, every body at the origin at rest (the initial state
/// is written by `state::write`).
pub(crate) fn build(
    model: &PayloadAssembly,
    options: &EngineOptions,
) -> Result<(PhysicsWorld, AssemblyTree), PlantError> {
    let mut world = tree::world();
    let p = &model.payload;
    let payload = tree::insert(&mut world, mass::rigid_body(p.mass, &p.inertia), &p.name);
    let mut carriers = Vec::with_capacity(model.carriers.len());
    for c in &model.carriers {
        // ρᵢ is a payload body-frame vector, turned by T like any other.
        let (mut links, anchor) = tree::hang_cable(
            &mut world,
            &payload,
            vector_to_engine(&c.attachment),
            c.cable.iter().rev(),
            LinkOrigin::PayloadEnd,
            options.link_inertia,
        )?;
        let q = &c.quadrotor;
        let vehicle = tree::insert(&mut world, mass::quadrotor(q), &q.name);
        tree::join(
            &mut world,
            links.last().unwrap_or(&payload),
            anchor,
            &vehicle,
        )?;
        links.reverse(); // model order
        carriers.push(CarrierBodies { links, vehicle });
    }
    let mut assembly = AssemblyTree { payload, carriers };
    tree::number(
        &world,
        std::iter::once(&mut assembly.payload).chain(
            assembly
                .carriers
                .iter_mut()
                .flat_map(|c| c.links.iter_mut().chain(std::iter::once(&mut c.vehicle))),
        ),
    )?;
    Ok((world, assembly))
}
