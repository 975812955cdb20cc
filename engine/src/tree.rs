//! The multibody tree of a system in the rapier world, and the steps that build it.
//!
//! Every system the thesis treats is one rooted tree (DESIGN.md §4): the quadrotor is the
//! root of a Ch. 2–3 vehicle, the rigid payload the root of a Ch. 4 assembly. The whole
//! tree is ONE rapier multibody in reduced coordinates, so the cable constraints hold
//! exactly by construction (no joint drift, no constraint solver): the root is a dynamic,
//! free-floating body (6 DoF), and every other body hangs from its parent by a spherical
//! joint (3 DoF). There are no colliders, so no density, contact or broad-phase proxy can
//! touch the dynamics.
//!
//! A tree of one body (a bare quadrotor, thesis Ch. 2) is a plain dynamic rigid body:
//! rapier has no multibody without a joint, and a single free body is exactly what the
//! free root of a multibody would be.

use rapier3d_f64::dynamics::{Multibody, RigidBodyHandle, SphericalJointBuilder};
use rapier3d_f64::math::{Real, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use rapier3d_f64::prelude::MassProperties;
use slung_geometry::Vec3;
use slung_models::{CableLink, GRAVITY};
use slung_plant::PlantError;

use crate::boundary::vector_to_engine;
use crate::link_frame::LinkOrigin;
use crate::{mass, settings};

/// One body of the tree.
#[derive(Clone, Debug)]
pub struct TreeBody {
    /// Its rigid body.
    pub handle: RigidBodyHandle,
    /// Its index in the multibody (`Multibody::link`, `body_jacobian`); 0 for the root.
    pub id: usize,
    /// The model's name for it (for error messages).
    pub name: String,
}

impl TreeBody {
    /// The multibody this body is part of; `None` for a tree of one body.
    pub(crate) fn multibody<'w>(&self, world: &'w PhysicsWorld) -> Option<&'w Multibody> {
        let link = world.multibody_joints.rigid_body_link(self.handle)?;
        world.multibody_joints.get_multibody(link.multibody)
    }
}

/// The error for a body or multibody of the tree rooted at `root` that is not where it
/// was put. No handle is ever removed, so it means the plant's own bookkeeping is wrong.
pub(crate) fn lost(root: &TreeBody) -> PlantError {
    PlantError::Unsupported(format!(
        "{}: a body or the multibody of its tree is missing from the rapier world",
        root.name
    ))
}

/// A world with the thesis gravity +g e₃ and no body yet.
pub(crate) fn world() -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = vector_to_engine(&Vec3::new(0.0, 0.0, GRAVITY));
    world.integration_parameters = settings::integration_parameters(1e-3);
    world
}

/// A new body of `mass` at the origin at rest, joined to nothing yet.
pub(crate) fn insert(world: &mut PhysicsWorld, mass: MassProperties, name: &str) -> TreeBody {
    TreeBody {
        handle: world.bodies.insert(settings::body(mass).build()),
        id: 0,
        name: name.to_string(),
    }
}

/// Hangs `child` from `parent` by a spherical multibody joint at `anchor` (parent frame)
/// and the child's frame origin.
pub(crate) fn join(
    world: &mut PhysicsWorld,
    parent: &TreeBody,
    anchor: Vector,
    child: &TreeBody,
) -> Result<(), PlantError> {
    let joint = SphericalJointBuilder::new()
        .local_anchor1(anchor)
        .local_anchor2(Vector::ZERO)
        .contacts_enabled(false)
        .build();
    world
        .multibody_joints
        .insert(parent.handle, child.handle, joint, false)
        .map(|_| ())
        .ok_or_else(|| {
            PlantError::Unsupported(format!(
                "{}: rapier refused the spherical multibody joint to {}",
                child.name, parent.name
            ))
        })
}

/// Hangs a cable from `parent` at `anchor` (parent frame): each of `links`, in tree order
/// (from `parent` outward), a body whose frame origin is its `origin` end, joined to the
/// one before at that one's far end. Returns the link bodies, in tree order, and where on
/// the last of them (or on `parent`, for no link) the next body would hang.
pub(crate) fn hang_cable<'l>(
    world: &mut PhysicsWorld,
    parent: &TreeBody,
    anchor: Vector,
    links: impl IntoIterator<Item = &'l CableLink>,
    origin: LinkOrigin,
    link_inertia: Real,
) -> Result<(Vec<TreeBody>, Vector), PlantError> {
    let mut bodies: Vec<TreeBody> = Vec::new();
    let mut anchor = anchor;
    for link in links {
        let body = insert(world, mass::link(link, origin, link_inertia), &link.name);
        join(world, bodies.last().unwrap_or(parent), anchor, &body)?;
        anchor = origin.far_end(link);
        bodies.push(body);
    }
    Ok((bodies, anchor))
}

/// Gives every body its index in the multibody, the root first. The indices are final
/// only once every joint is in; all bodies must share the root's multibody, with the
/// root as its link 0. A root alone keeps index 0: it is a plain rigid body.
pub(crate) fn number<'b>(
    world: &PhysicsWorld,
    root_first: impl IntoIterator<Item = &'b mut TreeBody>,
) -> Result<(), PlantError> {
    let mut bodies = root_first.into_iter();
    let Some(root) = bodies.next() else {
        return Ok(());
    };
    let mut others = bodies.peekable();
    if others.peek().is_none() {
        return Ok(());
    }
    let links = &world.multibody_joints;
    let root_link = links.rigid_body_link(root.handle).copied().ok_or_else(|| {
        PlantError::Unsupported(format!(
            "{}: not the root of a rapier multibody after its cables were attached",
            root.name
        ))
    })?;
    if root_link.id != 0 {
        return Err(PlantError::Unsupported(format!(
            "{}: rapier made it link {} of its multibody, not the root",
            root.name, root_link.id
        )));
    }
    root.id = root_link.id;
    for b in others {
        b.id = links
            .rigid_body_link(b.handle)
            .filter(|k| k.multibody == root_link.multibody)
            .map(|k| k.id)
            .ok_or_else(|| {
                PlantError::Unsupported(format!(
                    "{}: not in the multibody of {}",
                    b.name, root.name
                ))
            })?;
    }
    Ok(())
}
