//! The engine's configuration read back in the thesis frame, body by body (both kinds).
//!
//! Velocities of multibody links are computed as `body_jacobian(link) *
//! generalized_velocity()` (DESIGN.md §4): rapier refreshes a link's rigid-body velocity
//! field only at the start of its internal substeps, so after a step it belongs to the
//! previous configuration. The Jacobians are rebuilt by the forward kinematics that ends
//! every step, so they and the generalised velocities describe the same instant. A
//! Jacobian row block gives the linear velocity of the link's centre of mass and its
//! world angular velocity.
//!
//! - a rigid body (quadrotor, payload): x, v of its centre of mass (its frame origin),
//!   its rotation R and body rate Ω;
//! - a cable link: q, its axis in the world (the unit vector from its vehicle end toward
//!   its payload end), and ω, its world angular velocity without its (zero) spin about q,
//!   as the thesis defines it (q · ω = 0).

use rapier3d_f64::dynamics::Multibody;
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::{project_tangent, Mat3, Vec3};
use slung_plant::{LinkState, PlantError, RigidBodyState};

use crate::boundary::{rotation_from_engine, vector_from_engine};
use crate::link_frame::LINK_AXIS;
use crate::tree::{self, TreeBody};

/// The state of the rigid body that is multibody link `id`; `lost` is the error when the
/// link does not exist.
pub(crate) fn rigid_body_state(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<RigidBodyState, PlantError> {
    let (pose, lin, ang) = link_twist(mb, id, lost)?;
    let r = rotation_from_engine(pose.rotation);
    Ok(RigidBodyState {
        x: vector_from_engine(pose.translation),
        v: vector_from_engine(lin),
        r,
        omega: r.transpose() * vector_from_engine(ang),
    })
}

/// The state of the cable link that is multibody link `id`.
pub(crate) fn link_state(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<LinkState, PlantError> {
    let (pose, _, ang) = link_twist(mb, id, lost)?;
    let q = vector_from_engine(pose.rotation * LINK_AXIS).normalize();
    let omega = project_tangent(&q, &vector_from_engine(ang));
    Ok(LinkState { q, omega })
}

/// The state of a plain rigid body (a bare quadrotor, no multibody), whose velocity
/// fields rapier writes back at the end of every step.
pub(crate) fn plain_body_state(
    world: &PhysicsWorld,
    body: &TreeBody,
) -> Result<RigidBodyState, PlantError> {
    let rb = world
        .bodies
        .get(body.handle)
        .ok_or_else(|| tree::lost(body))?;
    let r = rotation_from_engine(*rb.rotation());
    Ok(RigidBodyState {
        x: vector_from_engine(rb.translation()),
        v: vector_from_engine(rb.linvel()),
        r,
        omega: r.transpose() * vector_from_engine(rb.angvel()),
    })
}

/// The world pose of multibody link `id` from the last forward kinematics.
pub(crate) fn link_pose(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<Pose, PlantError> {
    mb.link(id).map(|l| *l.local_to_world()).ok_or_else(lost)
}

/// Pose, centre-of-mass velocity and angular velocity of multibody link `id`.
pub(crate) fn link_twist(
    mb: &Multibody,
    id: usize,
    lost: impl Fn() -> PlantError,
) -> Result<(Pose, Vector, Vector), PlantError> {
    let p = link_pose(mb, id, lost)?;
    let j = mb.body_jacobian(id);
    let gv = mb.generalized_velocity();
    if j.ncols() != gv.len() {
        return Err(PlantError::Unsupported(format!(
            "multibody link {id}: Jacobian has {} columns for {} generalised velocities",
            j.ncols(),
            gv.len()
        )));
    }
    let t = j * gv;
    Ok((
        p,
        Vector::new(t[0], t[1], t[2]),
        Vector::new(t[3], t[4], t[5]),
    ))
}

/// A rigid-body state of NaNs (what a read that cannot fail reports if it ever does, the
/// way a diverged step would).
pub(crate) fn nan_rigid_body() -> RigidBodyState {
    let nan = Vec3::repeat(f64::NAN);
    RigidBodyState {
        x: nan,
        v: nan,
        r: Mat3::repeat(f64::NAN),
        omega: nan,
    }
}

/// A link state of NaNs.
pub(crate) fn nan_link() -> LinkState {
    let nan = Vec3::repeat(f64::NAN);
    LinkState { q: nan, omega: nan }
}
