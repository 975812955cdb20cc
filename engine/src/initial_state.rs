//! Writing a thesis-frame state into the joint coordinates of a tree (both kinds).
//!
//! The multibody's state is its joint coordinates and generalised velocities. The root
//! (free joint) takes the root body's pose and its twist (linear velocity of its origin =
//! centre of mass, world angular velocity). Each spherical joint takes the rotation of
//! its body relative to its parent, and the body's relative angular velocity expressed in
//! the parent's frame (rapier's joint Jacobian: ω_child = ω_parent + R_parent u).
//!
//! A link direction fixes its rotation only up to a spin about the link; the rotation
//! chosen is the shortest arc from the link's rest axis to q, and ω (tangent to q, as the
//! thesis defines it) gives the link no spin. An axisymmetric link with no spin keeps
//! none, because a spherical joint transmits no moment about the link.

use rapier3d_f64::dynamics::Multibody;
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::{project_tangent, Mat3, Vec3};
use slung_plant::{LinkState, PlantError, RigidBodyState};

use crate::boundary::{rotation_to_engine, vector_to_engine};
use crate::link_frame::LINK_AXIS;
use crate::settings;
use crate::tree::{self, TreeBody};

/// Where one body of a chain is to be: its world rotation and angular velocity (engine
/// frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyMotion {
    /// Its index in the multibody.
    pub id: usize,
    pub rotation: Rotation,
    pub angvel: Vector,
}

impl BodyMotion {
    /// Multibody link `id`, a cable link in `state`.
    pub(crate) fn link(id: usize, state: &LinkState) -> Self {
        let axis = vector_to_engine(&state.q).normalize();
        Self {
            id,
            rotation: Rotation::from_rotation_arc(LINK_AXIS, axis),
            angvel: vector_to_engine(&project_tangent(&state.q, &state.omega)),
        }
    }

    /// Multibody link `id`, a rigid body of rotation `r` and body rate `omega` (thesis);
    /// rapier's angular velocity is inertial: R Ω.
    pub(crate) fn rigid(id: usize, r: &Mat3, omega: &Vec3) -> Self {
        Self {
            id,
            rotation: rotation_to_engine(r),
            angvel: vector_to_engine(&(r * omega)),
        }
    }
}

/// Puts the tree rooted at `root` in the state: `root_state` for the root and, for every
/// chain hanging from it, its bodies' motions in tree order (from the root outward). Call
/// once, on a freshly built world (the joint rotations are composed onto the identity
/// rotations a new joint starts from).
pub(crate) fn write(
    world: &mut PhysicsWorld,
    root: &TreeBody,
    root_state: &RigidBodyState,
    chains: &[Vec<BodyMotion>],
) -> Result<(), PlantError> {
    let lost = || tree::lost(root);
    let b = root_state;
    let pose = Pose::from_parts(vector_to_engine(&b.x), rotation_to_engine(&b.r));
    let linvel = vector_to_engine(&b.v);
    // Ω is a body rate; rapier's is inertial: R Ω.
    let angvel = vector_to_engine(&(b.r * b.omega));

    let rb = world.bodies.get_mut(root.handle).ok_or_else(lost)?;
    rb.set_position(pose, false);
    if chains.iter().all(Vec::is_empty) {
        // A plain body (a bare quadrotor) keeps its velocity itself; a multibody's is in
        // its generalised velocities below.
        rb.set_linvel(linvel, false);
        rb.set_angvel(angvel, false);
        return Ok(());
    }

    let PhysicsWorld {
        bodies,
        multibody_joints,
        ..
    } = world;
    let index = multibody_joints
        .rigid_body_link(root.handle)
        .map(|l| l.multibody)
        .ok_or_else(lost)?;
    let mb = multibody_joints.get_multibody_mut(index).ok_or_else(lost)?;
    // The root joint takes the pose just given to its rigid body.
    mb.forward_kinematics(bodies, true);

    // Pass 1: joint rotations.
    let ndofs = mb.ndofs();
    let mut disp = vec![0.0; ndofs];
    let root_rot = world_rotation(mb, root.id, lost)?;
    for chain in chains {
        let mut parent_rot = root_rot;
        for body in chain {
            let rel = parent_rot.inverse() * body.rotation;
            let a = spherical_dofs(mb, body.id, lost)?;
            disp[a..a + 3].copy_from_slice(&rel.to_scaled_axis().to_array());
            parent_rot = body.rotation;
        }
    }
    mb.apply_displacements(&disp);
    mb.forward_kinematics(bodies, false);
    mb.update_rigid_bodies(bodies, true);

    // Pass 2: generalised velocities, in the frames forward kinematics produced.
    let mut vel = vec![0.0; ndofs];
    vel[0..3].copy_from_slice(&linvel.to_array());
    vel[3..6].copy_from_slice(&angvel.to_array());
    for chain in chains {
        let mut parent = (root.id, angvel);
        for body in chain {
            let u = world_rotation(mb, parent.0, lost)?.inverse() * (body.angvel - parent.1);
            let a = spherical_dofs(mb, body.id, lost)?;
            vel[a..a + 3].copy_from_slice(&u.to_array());
            parent = (body.id, body.angvel);
        }
    }
    mb.generalized_velocity_mut().copy_from_slice(&vel);

    settings::remove_joint_dissipation(mb);
    Ok(())
}

/// World rotation of multibody link `id` from the last forward kinematics.
fn world_rotation(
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
fn spherical_dofs(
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
