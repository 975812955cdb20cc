//! The rapier world of one vehicle: the quadrotor and its cable as one multibody tree.
//!
//! DESIGN.md §4: the whole vehicle is ONE multibody in reduced coordinates, so the cable
//! constraints hold exactly by construction (no joint drift, no constraint solver): the
//! quadrotor is the dynamic, free-floating root (6 DoF); link 1 hangs from it by a
//! spherical joint at the cable attachment (the centre of mass in the thesis), and link
//! i + 1 from the outboard end of link i (3 DoF each). There are no colliders, so no
//! density, contact or broad-phase proxy can touch the dynamics.
//!
//! A bare quadrotor (thesis Ch. 2, no link) is a plain dynamic rigid body: rapier has no
//! multibody without a joint, and a single free body is exactly what the free root of a
//! multibody would be.

use rapier3d_f64::dynamics::{Multibody, RigidBodyHandle, SphericalJointBuilder};
use rapier3d_f64::math::{Real, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::PlantError;

use crate::boundary::vector_to_engine;
use crate::mass::{self, LINK_AXIS};
use crate::settings;
use crate::EngineOptions;

/// One cable link in the engine.
#[derive(Clone, Debug)]
pub(crate) struct LinkBody {
    /// Its rigid body.
    pub handle: RigidBodyHandle,
    /// Its index in the multibody (`Multibody::link`, `body_jacobian`).
    pub id: usize,
    /// Distance of its centre of mass from its joint along [`LINK_AXIS`], m.
    pub center_of_mass: Real,
    /// The model's name for it (for error messages).
    pub name: String,
}

/// Where the vehicle lives in the rapier world.
#[derive(Clone, Debug)]
pub(crate) struct Vehicle {
    /// The quadrotor: the root of the multibody (or the only body).
    pub root: RigidBodyHandle,
    /// The quadrotor's name.
    pub root_name: String,
    /// The cable links, vehicle to payload.
    pub links: Vec<LinkBody>,
}

impl Vehicle {
    /// The vehicle's multibody; `None` for a bare quadrotor.
    pub fn multibody<'w>(&self, world: &'w PhysicsWorld) -> Option<&'w Multibody> {
        let link = world.multibody_joints.rigid_body_link(self.root)?;
        world.multibody_joints.get_multibody(link.multibody)
    }
}

/// A rapier world holding `model`, every body at the origin at rest (the initial state
/// is written by `initial_state::write`).
pub(crate) fn build(
    model: &VehicleModel,
    options: &EngineOptions,
) -> Result<(PhysicsWorld, Vehicle), PlantError> {
    let mut world = PhysicsWorld::new();
    // Thesis gravity +g e₃.
    world.gravity = vector_to_engine(&Vec3::new(0.0, 0.0, GRAVITY));
    world.integration_parameters = settings::integration_parameters(1e-3);

    let q = &model.quadrotor;
    let root = world
        .bodies
        .insert(settings::body(mass::quadrotor(q)).build());

    let mut links = Vec::with_capacity(model.link_count());
    let mut parent = root;
    // Link 1 hangs from the cable attachment (a body-frame vector, turned by T like any
    // other); link i + 1 from the outboard end of link i.
    let mut anchor: Vector = vector_to_engine(&q.cable_attachment);
    let mut parent_name = q.name.clone();
    for link in &model.cable {
        let handle = world
            .bodies
            .insert(settings::body(mass::link(link, options.link_inertia)).build());
        let joint = SphericalJointBuilder::new()
            .local_anchor1(anchor)
            .local_anchor2(Vector::ZERO)
            .contacts_enabled(false)
            .build();
        world
            .multibody_joints
            .insert(parent, handle, joint, false)
            .ok_or_else(|| {
                PlantError::Unsupported(format!(
                    "{}: rapier refused the spherical multibody joint to {}",
                    link.name, parent_name
                ))
            })?;
        links.push(LinkBody {
            handle,
            id: 0,
            center_of_mass: link.center_of_mass,
            name: link.name.clone(),
        });
        parent = handle;
        parent_name = link.name.clone();
        anchor = LINK_AXIS * link.length;
    }

    // Link ids are final once every joint is in; all must share the root's multibody.
    if !links.is_empty() {
        let root_link = world
            .multibody_joints
            .rigid_body_link(root)
            .copied()
            .ok_or_else(|| {
                PlantError::Unsupported(format!(
                    "{}: not the root of a rapier multibody after the cable was attached",
                    q.name
                ))
            })?;
        if root_link.id != 0 {
            return Err(PlantError::Unsupported(format!(
                "{}: rapier made it link {} of its multibody, not the root",
                q.name, root_link.id
            )));
        }
        for l in &mut links {
            let id = world
                .multibody_joints
                .rigid_body_link(l.handle)
                .copied()
                .filter(|k| k.multibody == root_link.multibody)
                .ok_or_else(|| {
                    PlantError::Unsupported(format!(
                        "{}: not in the multibody of {}",
                        l.name, q.name
                    ))
                })?;
            l.id = id.id;
        }
    }

    Ok((
        world,
        Vehicle {
            root,
            root_name: q.name.clone(),
            links,
        },
    ))
}
