//! Where the engine has the vehicle's bodies: the quadrotor, every cable joint and every
//! link's point mass, from its own poses.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::VehicleModel;
use slung_plant::PlantError;

use super::build::VehicleTree;
use crate::boundary::vector_from_engine;
use crate::link_frame::LinkOrigin;
use crate::readback::link_pose;
use crate::tree;

/// Points of the engine bodies as rapier places them, thesis frame, m. These come from
/// the engine's own poses rather than from x + Σ lᵢ qᵢ, so they show whether the joints
/// hold.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPoints {
    /// The quadrotor's centre of mass.
    pub vehicle: Vec3,
    /// Joint i, where link i hangs from its parent, for every link.
    pub joints: Vec<Vec3>,
    /// The centre of mass (point mass) of every link.
    pub centers_of_mass: Vec<Vec3>,
}

/// The points of [`BodyPoints`].
pub(crate) fn points(
    world: &PhysicsWorld,
    vehicle: &VehicleTree,
    model: &VehicleModel,
) -> Result<BodyPoints, PlantError> {
    let lost = || tree::lost(&vehicle.root);
    let Some(mb) = vehicle.root.multibody(world) else {
        let rb = world.bodies.get(vehicle.root.handle).ok_or_else(lost)?;
        return Ok(BodyPoints {
            vehicle: vector_from_engine(rb.translation()),
            joints: Vec::new(),
            centers_of_mass: Vec::new(),
        });
    };
    let root = link_pose(mb, vehicle.root.id, lost)?;
    let mut joints = Vec::with_capacity(vehicle.links.len());
    let mut centers_of_mass = Vec::with_capacity(vehicle.links.len());
    for (body, link) in vehicle.links.iter().zip(&model.cable) {
        let p = link_pose(mb, body.id, lost)?;
        joints.push(vector_from_engine(p.translation));
        centers_of_mass.push(vector_from_engine(
            p.transform_point(LinkOrigin::VehicleEnd.center_of_mass(link)),
        ));
    }
    Ok(BodyPoints {
        vehicle: vector_from_engine(root.translation),
        joints,
        centers_of_mass,
    })
}
