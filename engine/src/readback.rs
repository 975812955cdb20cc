//! The engine's configuration read back as a thesis-frame state.
//!
//! Velocities of multibody links are computed as `body_jacobian(link) *
//! generalized_velocity()` (DESIGN.md §4): rapier refreshes a link's rigid-body velocity
//! field only at the start of its internal substeps, so after a step it belongs to the
//! previous configuration. The Jacobians are rebuilt by the forward kinematics that ends
//! every step, so they and the generalised velocities describe the same instant. A
//! Jacobian row block gives the linear velocity of the link's centre of mass and its
//! world angular velocity.
//!
//! - x, v: the quadrotor's centre of mass (its frame origin);
//! - R, Ω: its rotation and body rate;
//! - qᵢ: link i's axis in the world, which is the unit vector from joint i to joint i + 1
//!   (and to the centre of mass of the last link);
//! - ωᵢ: link i's world angular velocity without its (zero) spin about qᵢ, as the thesis
//!   defines it (qᵢ · ωᵢ = 0).

use rapier3d_f64::dynamics::Multibody;
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::{project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{LinkState, PlantError, RigidBodyState, State};

use crate::boundary::{rotation_from_engine, vector_from_engine};
use crate::build::Vehicle;
use crate::link_frame::{LinkOrigin, LINK_AXIS};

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

/// The state of `vehicle` at time `t`.
pub(crate) fn read(world: &PhysicsWorld, vehicle: &Vehicle, t: f64) -> Result<State, PlantError> {
    let Some(mb) = vehicle.root.multibody(world) else {
        return read_plain(world, vehicle, t);
    };
    let (root_pose, root_lin, root_ang) = twist(mb, 0, vehicle)?;
    let r = rotation_from_engine(root_pose.rotation);
    let body = RigidBodyState {
        x: vector_from_engine(root_pose.translation),
        v: vector_from_engine(root_lin),
        r,
        omega: r.transpose() * vector_from_engine(root_ang),
    };
    let mut links = Vec::with_capacity(vehicle.links.len());
    for link in &vehicle.links {
        let (pose, _, ang) = twist(mb, link.id, vehicle)?;
        let q = vector_from_engine(pose.rotation * LINK_AXIS).normalize();
        let omega = project_tangent(&q, &vector_from_engine(ang));
        links.push(LinkState { q, omega });
    }
    Ok(State { t, body, links })
}

/// The points of [`BodyPoints`].
pub(crate) fn points(
    world: &PhysicsWorld,
    vehicle: &Vehicle,
    model: &VehicleModel,
) -> Result<BodyPoints, PlantError> {
    let Some(mb) = vehicle.root.multibody(world) else {
        let rb = world
            .bodies
            .get(vehicle.root.handle)
            .ok_or_else(|| lost(vehicle))?;
        return Ok(BodyPoints {
            vehicle: vector_from_engine(rb.translation()),
            joints: Vec::new(),
            centers_of_mass: Vec::new(),
        });
    };
    let root = pose(mb, 0, vehicle)?;
    let mut joints = Vec::with_capacity(vehicle.links.len());
    let mut centers_of_mass = Vec::with_capacity(vehicle.links.len());
    for (link, l) in vehicle.links.iter().zip(&model.cable) {
        let p = pose(mb, link.id, vehicle)?;
        joints.push(vector_from_engine(p.translation));
        centers_of_mass.push(vector_from_engine(
            p.transform_point(LinkOrigin::VehicleEnd.center_of_mass(l)),
        ));
    }
    Ok(BodyPoints {
        vehicle: vector_from_engine(root.translation),
        joints,
        centers_of_mass,
    })
}

/// A bare quadrotor: a plain rigid body, whose velocity fields rapier writes back at the
/// end of every step.
fn read_plain(world: &PhysicsWorld, vehicle: &Vehicle, t: f64) -> Result<State, PlantError> {
    let rb = world
        .bodies
        .get(vehicle.root.handle)
        .ok_or_else(|| lost(vehicle))?;
    let r = rotation_from_engine(*rb.rotation());
    Ok(State {
        t,
        body: RigidBodyState {
            x: vector_from_engine(rb.translation()),
            v: vector_from_engine(rb.linvel()),
            r,
            omega: r.transpose() * vector_from_engine(rb.angvel()),
        },
        links: Vec::new(),
    })
}

fn lost(vehicle: &Vehicle) -> PlantError {
    PlantError::Unsupported(format!(
        "{}: its body or multibody is missing from the rapier world",
        vehicle.root.name
    ))
}

fn pose(mb: &Multibody, id: usize, vehicle: &Vehicle) -> Result<Pose, PlantError> {
    link_pose(mb, id, || lost(vehicle))
}

fn twist(
    mb: &Multibody,
    id: usize,
    vehicle: &Vehicle,
) -> Result<(Pose, Vector, Vector), PlantError> {
    link_twist(mb, id, || lost(vehicle))
}

/// The world pose of multibody link `id` from the last forward kinematics; `lost` is the
/// error when the link does not exist.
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
