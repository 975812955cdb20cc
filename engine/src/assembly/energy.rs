//! What the engine itself says about the assembly, beyond the state: where it has each
//! body, and the mechanical energy of the system it integrates (the one with the engine's
//! link inertia), both from its own poses and `body_jacobian · q̇` velocities.

use rapier3d_f64::math::Vector;
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::PlantError;

use super::build::AssemblyTree;
use crate::boundary::{rotation_from_engine, vector_from_engine};
use crate::link_frame::{LinkOrigin, LINK_AXIS};
use crate::mass::link_principal_inertia;
use crate::readback::{link_pose, link_twist};
use crate::tree;

/// Points of the engine bodies as rapier places them, thesis frame, m. They come from the
/// engine's poses rather than from x₀ + R₀ρᵢ − Σ l q, so they show whether the joints
/// hold.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyPoints {
    /// The payload's centre of mass x₀.
    pub payload: Vec3,
    /// Each vehicle's centre of mass xᵢ, in model order.
    pub vehicles: Vec<Vec3>,
    /// Each cable's link centres of mass x_ij, j = 1…nᵢ (vehicle → payload).
    pub links: Vec<Vec<Vec3>>,
}

pub(crate) fn points(
    world: &PhysicsWorld,
    assembly: &AssemblyTree,
    model: &PayloadAssembly,
) -> Result<AssemblyPoints, PlantError> {
    let lost = || tree::lost(&assembly.payload);
    let mb = assembly.payload.multibody(world).ok_or_else(lost)?;
    let origin = |id: usize| -> Result<Vec3, PlantError> {
        Ok(vector_from_engine(link_pose(mb, id, lost)?.translation))
    };
    let mut links = Vec::with_capacity(assembly.carriers.len());
    let mut vehicles = Vec::with_capacity(assembly.carriers.len());
    for (cb, c) in assembly.carriers.iter().zip(&model.carriers) {
        vehicles.push(origin(cb.vehicle.id)?);
        let mut cable = Vec::with_capacity(cb.links.len());
        for (lb, l) in cb.links.iter().zip(&c.cable) {
            let pose = link_pose(mb, lb.id, lost)?;
            cable.push(vector_from_engine(
                pose.transform_point(LinkOrigin::PayloadEnd.center_of_mass(l)),
            ));
        }
        links.push(cable);
    }
    Ok(AssemblyPoints {
        payload: origin(assembly.payload.id)?,
        vehicles,
        links,
    })
}

/// T + V of the system the engine integrates, J: translational and rotational kinetic
/// energy of every body (the links with the engine's `link_inertia`) and the
/// gravitational potential −m g e₃ · x of every centre of mass (thesis frame, e₃ down).
pub(crate) fn mechanical_energy(
    world: &PhysicsWorld,
    assembly: &AssemblyTree,
    model: &PayloadAssembly,
    link_inertia: f64,
) -> Result<f64, PlantError> {
    let lost = || tree::lost(&assembly.payload);
    let mb = assembly.payload.multibody(world).ok_or_else(lost)?;
    let potential = |m: f64, x: &Vec3| -m * GRAVITY * x.z;
    // A rigid body whose frame origin is its centre of mass: ½ m v² + ½ Ω·JΩ + V.
    let rigid = |id: usize, m: f64, j: &slung_geometry::Mat3| -> Result<f64, PlantError> {
        let (pose, lin, ang) = link_twist(mb, id, lost)?;
        let r = rotation_from_engine(pose.rotation);
        let omega = r.transpose() * vector_from_engine(ang);
        let x = vector_from_engine(pose.translation);
        Ok(0.5 * m * lin.length_squared() + 0.5 * omega.dot(&(j * omega)) + potential(m, &x))
    };
    let p = &model.payload;
    let mut e = rigid(assembly.payload.id, p.mass, &p.inertia)?;
    for (cb, c) in assembly.carriers.iter().zip(&model.carriers) {
        let q = &c.quadrotor;
        e += rigid(cb.vehicle.id, q.mass, &q.inertia)?;
        for (lb, l) in cb.links.iter().zip(&c.cable) {
            // The Jacobian's linear rows give the velocity of the link's centre of mass.
            let (pose, lin, ang) = link_twist(mb, lb.id, lost)?;
            let axis: Vector = pose.rotation * LINK_AXIS;
            let j = link_principal_inertia(l, link_inertia);
            let spin = ang.dot(axis);
            let swing = ang - axis * spin;
            let x =
                vector_from_engine(pose.transform_point(LinkOrigin::PayloadEnd.center_of_mass(l)));
            e += 0.5 * l.mass * lin.length_squared()
                + 0.5 * (j.x * swing.length_squared() + j.z * spin * spin)
                + potential(l.mass, &x);
        }
    }
    Ok(e)
}
