//! An [`AssemblyState`] (thesis frame) written into the multibody's joint coordinates,
//! and read back from them.
//!
//! Writing, as for the single vehicle (`initial_state`): the root (free joint) takes the
//! payload's pose and twist; every spherical joint takes its body's rotation relative to
//! its parent, and the body's relative angular velocity in the parent's frame (rapier's
//! joint Jacobian: ω_child = ω_parent + R_parent u). A link's rotation is the shortest arc
//! from its rest axis to q_ij, and its angular velocity ω_ij (tangent to q_ij) gives it
//! no spin; the quadrotor's rotation is Rᵢ and its world angular velocity Rᵢ Ωᵢ.
//!
//! Reading: poses from the last forward kinematics, velocities as `body_jacobian · q̇`
//! (DESIGN.md §4). A vehicle's position is not part of the state (it follows from the
//! payload and its cable, eq. `xi`); `energy::points` reads where the engine has it.

use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::project_tangent;
use slung_plant::{AssemblyState, CarrierState, LinkState, PlantError, RigidBodyState};

use super::build::AssemblyTree;
use crate::boundary::{
    rotation_from_engine, rotation_to_engine, vector_from_engine, vector_to_engine,
};
use crate::initial_state::{spherical_dofs, world_rotation};
use crate::link_frame::LINK_AXIS;
use crate::readback::link_twist;
use crate::{settings, tree};

/// Puts the assembly in `state`. Call once, on a freshly built world (the joint rotations
/// are composed onto the identity rotations a new joint starts from).
pub(crate) fn write(
    world: &mut PhysicsWorld,
    bodies: &AssemblyTree,
    state: &AssemblyState,
) -> Result<(), PlantError> {
    let lost = || tree::lost(&bodies.payload);
    let b = &state.payload;
    let pose = Pose::from_parts(vector_to_engine(&b.x), rotation_to_engine(&b.r));
    let linvel = vector_to_engine(&b.v);
    // Ω₀ is a body rate; rapier's is inertial: R₀ Ω₀.
    let angvel = vector_to_engine(&(b.r * b.omega));
    world
        .bodies
        .get_mut(bodies.payload.handle)
        .ok_or_else(lost)?
        .set_position(pose, false);

    let PhysicsWorld {
        bodies: rigid_bodies,
        multibody_joints,
        ..
    } = world;
    let index = multibody_joints
        .rigid_body_link(bodies.payload.handle)
        .map(|l| l.multibody)
        .ok_or_else(lost)?;
    let mb = multibody_joints.get_multibody_mut(index).ok_or_else(lost)?;
    // The root joint takes the pose just given to its rigid body.
    mb.forward_kinematics(rigid_bodies, true);

    // The world rotation and angular velocity (engine frame) of every body of a cable,
    // from the payload outward: links nᵢ … 1, then the vehicle.
    let chain = |c: usize| {
        let cs = &state.carriers[c];
        let links = cs.links.iter().rev().map(|l| {
            let axis = vector_to_engine(&l.q).normalize();
            (
                Rotation::from_rotation_arc(LINK_AXIS, axis),
                vector_to_engine(&project_tangent(&l.q, &l.omega)),
            )
        });
        let vehicle = (
            rotation_to_engine(&cs.r),
            vector_to_engine(&(cs.r * cs.omega)),
        );
        links.chain(std::iter::once(vehicle)).collect::<Vec<_>>()
    };
    let tree_ids = |c: usize| {
        let cb = &bodies.carriers[c];
        cb.links
            .iter()
            .rev()
            .map(|l| l.id)
            .chain(std::iter::once(cb.vehicle.id))
            .collect::<Vec<_>>()
    };

    // Pass 1: joint rotations.
    let ndofs = mb.ndofs();
    let mut disp = vec![0.0; ndofs];
    let payload_rot = world_rotation(mb, bodies.payload.id, lost)?;
    for c in 0..bodies.carriers.len() {
        let mut parent_rot = payload_rot;
        for ((rot, _), id) in chain(c).into_iter().zip(tree_ids(c)) {
            let rel = parent_rot.inverse() * rot;
            let a = spherical_dofs(mb, id, lost)?;
            disp[a..a + 3].copy_from_slice(&rel.to_scaled_axis().to_array());
            parent_rot = rot;
        }
    }
    mb.apply_displacements(&disp);
    mb.forward_kinematics(rigid_bodies, false);
    mb.update_rigid_bodies(rigid_bodies, true);

    // Pass 2: generalised velocities, in the frames forward kinematics produced.
    let mut vel = vec![0.0; ndofs];
    vel[0..3].copy_from_slice(&linvel.to_array());
    vel[3..6].copy_from_slice(&angvel.to_array());
    for c in 0..bodies.carriers.len() {
        let mut parent = (bodies.payload.id, angvel);
        for ((_, w), id) in chain(c).into_iter().zip(tree_ids(c)) {
            let u = world_rotation(mb, parent.0, lost)?.inverse() * (w - parent.1);
            let a = spherical_dofs(mb, id, lost)?;
            vel[a..a + 3].copy_from_slice(&u.to_array());
            parent = (id, w);
        }
    }
    mb.generalized_velocity_mut().copy_from_slice(&vel);

    settings::remove_joint_dissipation(mb);
    Ok(())
}

/// The state of the assembly at time `t`.
pub(crate) fn read(
    world: &PhysicsWorld,
    bodies: &AssemblyTree,
    t: f64,
) -> Result<AssemblyState, PlantError> {
    let lost = || tree::lost(&bodies.payload);
    let mb = bodies.payload.multibody(world).ok_or_else(lost)?;
    let rigid = |id: usize| -> Result<RigidBodyState, PlantError> {
        let (pose, lin, ang): (Pose, Vector, Vector) = link_twist(mb, id, lost)?;
        let r = rotation_from_engine(pose.rotation);
        Ok(RigidBodyState {
            x: vector_from_engine(pose.translation),
            v: vector_from_engine(lin),
            r,
            omega: r.transpose() * vector_from_engine(ang),
        })
    };
    let payload = rigid(bodies.payload.id)?;
    let mut carriers = Vec::with_capacity(bodies.carriers.len());
    for c in &bodies.carriers {
        let vehicle = rigid(c.vehicle.id)?;
        let mut links = Vec::with_capacity(c.links.len());
        for l in &c.links {
            let (pose, _, ang) = link_twist(mb, l.id, lost)?;
            let q = vector_from_engine(pose.rotation * LINK_AXIS).normalize();
            let omega = project_tangent(&q, &vector_from_engine(ang));
            links.push(LinkState { q, omega });
        }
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
