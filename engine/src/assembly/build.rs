//! The rapier world of one payload assembly: the payload, the cables and the quadrotors
//! as one multibody tree rooted at the payload. There are no colliders.

use rapier3d_f64::dynamics::{Multibody, RigidBodyHandle, SphericalJointBuilder};
use rapier3d_f64::math::Vector;
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::PlantError;

use super::mass;
use crate::boundary::vector_to_engine;
use crate::{settings, EngineOptions};

/// One body of the tree.
#[derive(Clone, Debug)]
pub(crate) struct TreeBody {
    /// Its rigid body.
    pub handle: RigidBodyHandle,
    /// Its index in the multibody (`Multibody::link`, `body_jacobian`).
    pub id: usize,
    /// The model's name for it (for error messages).
    pub name: String,
}

/// Vehicle i and its cable in the engine.
#[derive(Clone, Debug)]
pub(crate) struct CarrierBodies {
    /// Links j = 1…nᵢ, in model order (vehicle → payload); the tree runs the other way.
    pub links: Vec<TreeBody>,
    /// The quadrotor, the leaf of this cable.
    pub vehicle: TreeBody,
}

/// Where the assembly lives in the rapier world.
#[derive(Clone, Debug)]
pub(crate) struct AssemblyBodies {
    /// The payload: link 0, the root.
    pub payload: TreeBody,
    /// One per vehicle, in model order.
    pub carriers: Vec<CarrierBodies>,
}

impl AssemblyBodies {
    /// The assembly's multibody.
    pub fn multibody<'w>(&self, world: &'w PhysicsWorld) -> Option<&'w Multibody> {
        let link = world
            .multibody_joints
            .rigid_body_link(self.payload.handle)?;
        world.multibody_joints.get_multibody(link.multibody)
    }

    /// The error for a body that is not where it was put.
    pub fn lost(&self) -> PlantError {
        PlantError::Unsupported(format!(
            "{}: the assembly's bodies or multibody are missing from the rapier world",
            self.payload.name
        ))
    }

    /// Every body, payload first, then each carrier's links (model order) and vehicle.
    pub fn all(&self) -> impl Iterator<Item = &TreeBody> {
        std::iter::once(&self.payload).chain(
            self.carriers
                .iter()
                .flat_map(|c| c.links.iter().chain(std::iter::once(&c.vehicle))),
        )
    }
}

/// A rapier world holding `model`, every body at the origin at rest (the initial state
/// is written by `state::write`).
pub(crate) fn build(
    model: &PayloadAssembly,
    options: &EngineOptions,
) -> Result<(PhysicsWorld, AssemblyBodies), PlantError> {
    let mut world = PhysicsWorld::new();
    // Thesis gravity +g e₃.
    world.gravity = vector_to_engine(&Vec3::new(0.0, 0.0, GRAVITY));
    world.integration_parameters = settings::integration_parameters(1e-3);

    let p = &model.payload;
    let payload = world
        .bodies
        .insert(settings::body(crate::mass::rigid_body(p.mass, &p.inertia)).build());
    let body = |handle, name: &str| TreeBody {
        handle,
        id: 0,
        name: name.to_string(),
    };

    let mut carriers = Vec::with_capacity(model.carriers.len());
    for c in &model.carriers {
        let mut parent = (payload, p.name.clone());
        // ρᵢ is a payload body-frame vector, turned by T like any other.
        let mut anchor: Vector = vector_to_engine(&c.attachment);
        let mut links = Vec::with_capacity(c.cable.len());
        for l in c.cable.iter().rev() {
            let handle = world
                .bodies
                .insert(settings::body(mass::link(l, options.link_inertia)).build());
            join(&mut world, parent.0, handle, anchor, &l.name, &parent.1)?;
            links.push(body(handle, &l.name));
            parent = (handle, l.name.clone());
            anchor = mass::vehicle_end(l);
        }
        links.reverse(); // model order
        let q = &c.quadrotor;
        let handle = world
            .bodies
            .insert(settings::body(crate::mass::quadrotor(q)).build());
        join(&mut world, parent.0, handle, anchor, &q.name, &parent.1)?;
        carriers.push(CarrierBodies {
            links,
            vehicle: body(handle, &q.name),
        });
    }

    let mut bodies = AssemblyBodies {
        payload: body(payload, &p.name),
        carriers,
    };
    // Link ids are final once every joint is in; all must share the payload's multibody,
    // with the payload as its root.
    let root = world
        .multibody_joints
        .rigid_body_link(payload)
        .copied()
        .ok_or_else(|| {
            PlantError::Unsupported(format!(
                "{}: not the root of a rapier multibody after the cables were attached",
                p.name
            ))
        })?;
    if root.id != 0 {
        return Err(PlantError::Unsupported(format!(
            "{}: rapier made it link {} of its multibody, not the root",
            p.name, root.id
        )));
    }
    let ids: Vec<Result<usize, PlantError>> = bodies
        .all()
        .map(|b| {
            world
                .multibody_joints
                .rigid_body_link(b.handle)
                .filter(|k| k.multibody == root.multibody)
                .map(|k| k.id)
                .ok_or_else(|| {
                    PlantError::Unsupported(format!(
                        "{}: not in the multibody of {}",
                        b.name, p.name
                    ))
                })
        })
        .collect();
    let mut ids = ids.into_iter();
    let mut next = || ids.next().unwrap_or_else(|| Err(bodies_lost(&p.name)));
    bodies.payload.id = next()?;
    for c in &mut bodies.carriers {
        for l in &mut c.links {
            l.id = next()?;
        }
        c.vehicle.id = next()?;
    }
    Ok((world, bodies))
}

fn bodies_lost(payload: &str) -> PlantError {
    PlantError::Unsupported(format!("{payload}: a body of the assembly was lost"))
}

/// A spherical multibody joint from `parent` (at `anchor`, parent frame) to `child`
/// (at its frame origin).
fn join(
    world: &mut PhysicsWorld,
    parent: RigidBodyHandle,
    child: RigidBodyHandle,
    anchor: Vector,
    child_name: &str,
    parent_name: &str,
) -> Result<(), PlantError> {
    let joint = SphericalJointBuilder::new()
        .local_anchor1(anchor)
        .local_anchor2(Vector::ZERO)
        .contacts_enabled(false)
        .build();
    world
        .multibody_joints
        .insert(parent, child, joint, false)
        .map(|_| ())
        .ok_or_else(|| {
            PlantError::Unsupported(format!(
                "{child_name}: rapier refused the spherical multibody joint to {parent_name}"
            ))
        })
}
