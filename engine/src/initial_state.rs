//! Writing a thesis-frame initial state into the engine's coordinates.
//!
//! The multibody's state is its joint coordinates and generalised velocities. The root
//! (free joint) takes the quadrotor's pose and its twist (linear velocity of its origin =
//! centre of mass, world angular velocity). Each spherical joint takes the rotation of
//! its link relative to its parent, and the link's relative angular velocity expressed in
//! the parent's frame (rapier's joint Jacobian: ω_link = ω_parent + R_parent u).
//!
//! A link direction fixes its rotation only up to a spin about the link; the rotation
//! chosen is the shortest arc from the link's rest axis to qᵢ, and ωᵢ (tangent to qᵢ, as
//! the thesis defines it) gives the link no spin. An axisymmetric link with no spin keeps
//! none, because a spherical joint transmits no moment about the link.

use rapier3d_f64::dynamics::Multibody;
use rapier3d_f64::math::{Pose, Rotation};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::project_tangent;
use slung_plant::{PlantError, State};

use crate::boundary::{rotation_to_engine, vector_to_engine};
use crate::build::Vehicle;
use crate::link_frame::LINK_AXIS;
use crate::settings;

/// Puts `vehicle` in `state`. Call once, on a freshly built world (the joint rotations
/// are composed onto the identity rotations a new joint starts from).
pub(crate) fn write(
    world: &mut PhysicsWorld,
    vehicle: &Vehicle,
    state: &State,
) -> Result<(), PlantError> {
    let b = &state.body;
    let pose = Pose::from_parts(vector_to_engine(&b.x), rotation_to_engine(&b.r));
    let linvel = vector_to_engine(&b.v);
    // Ω is a body rate; rapier's is inertial: R Ω.
    let angvel = vector_to_engine(&(b.r * b.omega));

    let root = world
        .bodies
        .get_mut(vehicle.root.handle)
        .ok_or_else(|| missing(vehicle))?;
    root.set_position(pose, false);
    // The velocity of a plain body (bare quadrotor); a multibody's comes from its
    // generalised velocities below.
    root.set_linvel(linvel, false);
    root.set_angvel(angvel, false);
    if vehicle.links.is_empty() {
        return Ok(());
    }

    let PhysicsWorld {
        bodies,
        multibody_joints,
        ..
    } = world;
    let index = multibody_joints
        .rigid_body_link(vehicle.root.handle)
        .map(|l| l.multibody)
        .ok_or_else(|| missing(vehicle))?;
    let mb = multibody_joints
        .get_multibody_mut(index)
        .ok_or_else(|| missing(vehicle))?;
    // The root joint takes the pose just given to its rigid body.
    mb.forward_kinematics(bodies, true);

    // Pass 1: joint rotations, from the link directions.
    let ndofs = mb.ndofs();
    let mut disp = vec![0.0; ndofs];
    let mut parent_rot = link_rotation(mb, 0, vehicle)?;
    for (link, ls) in vehicle.links.iter().zip(&state.links) {
        let axis = vector_to_engine(&ls.q).normalize();
        let rot = Rotation::from_rotation_arc(LINK_AXIS, axis);
        let rel = parent_rot.inverse() * rot;
        let a = assembly(mb, link.id, vehicle)?;
        disp[a..a + 3].copy_from_slice(&rel.to_scaled_axis().to_array());
        parent_rot = rot;
    }
    mb.apply_displacements(&disp);
    mb.forward_kinematics(bodies, false);
    mb.update_rigid_bodies(bodies, true);

    // Pass 2: generalised velocities, in the frames forward kinematics produced.
    let mut vel = vec![0.0; ndofs];
    vel[0..3].copy_from_slice(&linvel.to_array());
    vel[3..6].copy_from_slice(&angvel.to_array());
    let mut parent_angvel = angvel;
    let mut parent_id = 0;
    for (link, ls) in vehicle.links.iter().zip(&state.links) {
        let w = vector_to_engine(&project_tangent(&ls.q, &ls.omega));
        let u = link_rotation(mb, parent_id, vehicle)?.inverse() * (w - parent_angvel);
        let a = assembly(mb, link.id, vehicle)?;
        vel[a..a + 3].copy_from_slice(&u.to_array());
        parent_angvel = w;
        parent_id = link.id;
    }
    mb.generalized_velocity_mut().copy_from_slice(&vel);

    settings::remove_joint_dissipation(mb);
    Ok(())
}

fn missing(vehicle: &Vehicle) -> PlantError {
    PlantError::Unsupported(format!(
        "{}: its body or multibody is missing from the rapier world",
        vehicle.root.name
    ))
}

/// World rotation of multibody link `id` from the last forward kinematics.
fn link_rotation(mb: &Multibody, id: usize, vehicle: &Vehicle) -> Result<Rotation, PlantError> {
    world_rotation(mb, id, || missing(vehicle))
}

fn assembly(mb: &Multibody, id: usize, vehicle: &Vehicle) -> Result<usize, PlantError> {
    spherical_dofs(mb, id, || missing(vehicle))
}

/// World rotation of multibody link `id` from the last forward kinematics; `lost` is the
/// error when the link does not exist.
pub(crate) fn world_rotation(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<Rotation, PlantError> {
    mb.link(id)
        .map(|l| l.local_to_world().rotation)
        .ok_or_else(lost)
}

/// Where link `id`'s degrees of freedom start in the generalised vectors; a spherical
/// joint has three, all angular.
pub(crate) fn spherical_dofs(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<usize, PlantError> {
    let link = mb.link(id).ok_or_else(lost)?;
    let ndofs = link.joint().ndofs();
    if ndofs != 3 {
        return Err(PlantError::Unsupported(format!(
            "multibody link {id} has {ndofs} degrees of freedom, a spherical joint has 3"
        )));
    }
    Ok(link.assembly_id())
}
