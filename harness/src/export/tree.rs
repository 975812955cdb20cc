//! The system as the exported files describe it: one rooted tree of rigid bodies in the
//! URDF / engine frame (z up), each with its joint to its parent, mass, centre of mass and
//! inertia — the tree the rapier plant builds (DESIGN.md §4), so that every exported
//! engine simulates the system the rapier plant simulates.
//!
//! The frames are the engine's: a quadrotor's or a rigid payload's origin is its centre
//! of mass and its axes are the thesis body axes turned by T = diag(1, −1, −1)
//! (`slung_geometry::frames`); a cable link's origin is its joint to its parent in the
//! tree and its axis is −z (`slung_engine::link_frame`). Every joint's frame is parallel
//! to its parent's at rest, so a joint rotation of identity hangs a link straight down
//! under a level parent.

use slung_engine::link_frame::{LinkOrigin, LINK_AXIS};
use slung_geometry::{frames, Mat3, Vec3};
use slung_models::{CableLink, Quadrotor, Rotors, System};

/// What a body is in the thesis' terms.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyRole {
    /// Quadrotor `index` (model order), which takes one input (f, M); its rotor data
    /// when the model has it.
    Vehicle {
        index: usize,
        rotors: Option<Rotors>,
    },
    /// A cable link (a rod with a point mass): `far_end` is where the next body of the
    /// tree joins, in the link's frame.
    Link { far_end: [f64; 3] },
    /// The rigid payload of a Ch. 4 assembly.
    Payload,
}

/// One body of the exported tree.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportBody {
    /// The model's name (the URDF link name and trace prefix).
    pub name: String,
    /// The index of its parent in [`ExportTree::bodies`]; `None` for the root, which
    /// floats freely (6 DoF).
    pub parent: Option<usize>,
    /// Its frame origin (= its spherical joint to its parent) in the parent's frame, m.
    pub joint: [f64; 3],
    /// Its centre of mass in its own frame, m.
    pub center_of_mass: [f64; 3],
    /// m, kg.
    pub mass: f64,
    /// Inertia about the centre of mass, kg m², in the body's own (z-up) axes.
    pub inertia: Mat3,
    /// What it is.
    pub role: BodyRole,
}

/// The tree, parent before child (depth first, in model order).
#[derive(Clone, Debug, PartialEq)]
pub struct ExportTree {
    /// The model's name.
    pub name: String,
    /// The thesis' kind (`quadrotor`, `quadrotor_cable`, `multi_quad_payload`).
    pub kind: &'static str,
    /// Every body.
    pub bodies: Vec<ExportBody>,
    /// The moment of inertia given to point-mass links, kg m² (the rapier plant's
    /// `link_inertia`), for the files' comments.
    pub link_inertia: f64,
}

fn arr(v: Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn up(v: &Vec3) -> [f64; 3] {
    arr(frames::convert_vector(v))
}

fn glam(v: rapier3d_f64::math::Vector) -> [f64; 3] {
    v.to_array()
}

/// A rigid body's inertia in its z-up axes: T J T.
fn rigid_inertia(j: &Mat3) -> Mat3 {
    frames::convert_inertia(j)
}

/// A link's principal inertia (perpendicular, perpendicular, axial) about its own axes;
/// the axis is z, so the tensor is diagonal in the link frame.
fn link_inertia(l: &CableLink) -> Mat3 {
    // `l` is already the engine-equivalent link: its zeros replaced by link_inertia.
    const { assert!(LINK_AXIS.z != 0.0 && LINK_AXIS.x == 0.0 && LINK_AXIS.y == 0.0) };
    Mat3::from_diagonal(&Vec3::new(l.inertia, l.inertia, l.axial_inertia))
}

fn vehicle_body(q: &Quadrotor, index: usize, parent: Option<usize>, joint: [f64; 3]) -> ExportBody {
    ExportBody {
        name: q.name.clone(),
        parent,
        joint,
        center_of_mass: [0.0; 3],
        mass: q.mass,
        inertia: rigid_inertia(&q.inertia),
        role: BodyRole::Vehicle {
            index,
            rotors: q.rotors.clone(),
        },
    }
}

fn link_body(l: &CableLink, origin: LinkOrigin, parent: usize, joint: [f64; 3]) -> ExportBody {
    ExportBody {
        name: l.name.clone(),
        parent: Some(parent),
        joint,
        center_of_mass: glam(origin.center_of_mass(l)),
        mass: l.mass,
        inertia: link_inertia(l),
        role: BodyRole::Link {
            far_end: glam(origin.far_end(l)),
        },
    }
}

impl ExportTree {
    /// The tree of `system` with every point-mass link given `link_inertia` kg m² about
    /// each principal axis, exactly as the rapier plant gives it
    /// (`slung_engine::engine_equivalent_model`, DESIGN.md §4).
    pub fn new(system: &System, link_inertia: f64) -> Self {
        let mut bodies = Vec::new();
        match system {
            System::Vehicle(m) => {
                let m = slung_engine::engine_equivalent_model(m, link_inertia);
                let q = &m.quadrotor;
                bodies.push(vehicle_body(q, 0, None, [0.0; 3]));
                // The cable attachment is a body-frame vector, turned by T like any other.
                let mut joint = up(&q.cable_attachment);
                for l in &m.cable {
                    let parent = bodies.len() - 1;
                    let b = link_body(l, LinkOrigin::VehicleEnd, parent, joint);
                    if let BodyRole::Link { far_end } = b.role {
                        joint = far_end;
                    }
                    bodies.push(b);
                }
            }
            System::Assembly(a) => {
                let a = slung_engine::engine_equivalent_assembly(a, link_inertia);
                let p = &a.payload;
                bodies.push(ExportBody {
                    name: p.name.clone(),
                    parent: None,
                    joint: [0.0; 3],
                    center_of_mass: [0.0; 3],
                    mass: p.mass,
                    inertia: rigid_inertia(&p.inertia),
                    role: BodyRole::Payload,
                });
                for (i, c) in a.carriers.iter().enumerate() {
                    // Cable i grows from ρᵢ on the payload: link nᵢ first, quadrotor last
                    // (thesis eq. `xij`; engine/src/assembly/build.rs).
                    let mut parent = 0;
                    let mut joint = up(&c.attachment);
                    for l in c.cable.iter().rev() {
                        let b = link_body(l, LinkOrigin::PayloadEnd, parent, joint);
                        if let BodyRole::Link { far_end } = b.role {
                            joint = far_end;
                        }
                        parent = bodies.len();
                        bodies.push(b);
                    }
                    bodies.push(vehicle_body(&c.quadrotor, i, Some(parent), joint));
                }
            }
        }
        Self {
            name: system.name().to_string(),
            kind: system.kind(),
            bodies,
            link_inertia,
        }
    }

    /// The vehicles, in model order.
    pub fn vehicles(&self) -> impl Iterator<Item = &ExportBody> {
        let mut v: Vec<&ExportBody> = self
            .bodies
            .iter()
            .filter(|b| matches!(b.role, BodyRole::Vehicle { .. }))
            .collect();
        v.sort_by_key(|b| match b.role {
            BodyRole::Vehicle { index, .. } => index,
            _ => usize::MAX,
        });
        v.into_iter()
    }

    /// The children of body `i`, in order.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.bodies.len()).filter(move |&k| self.bodies[k].parent == Some(i))
    }
}

/// The positions of rotors 1…4 in the vehicle's z-up body frame (thesis §2.1: on +b₁,
/// +b₂, −b₁, −b₂ at distance d; b₂ = −y), with the sign of each rotor's reaction torque
/// about +z: τᵢ = (−1)ⁱ c_τf fᵢ about b₃ = −z.
pub fn rotor_layout(r: &Rotors) -> [([f64; 3], f64); 4] {
    let d = r.arm_length;
    [
        ([d, 0.0, 0.0], 1.0),
        ([0.0, -d, 0.0], -1.0),
        ([-d, 0.0, 0.0], 1.0),
        ([0.0, d, 0.0], -1.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use slung_models::VehicleModel;

    #[test]
    fn a_vehicle_tree_hangs_each_link_from_the_far_end_of_the_one_before() {
        let m = VehicleModel::quadrotor("quad", 0.5, Matrix3::identity() * 0.01)
            .with_cable(&[(0.1, 0.2), (0.3, 0.4)]);
        let t = ExportTree::new(&System::from(m), 1e-7);
        assert_eq!(t.bodies.len(), 3);
        assert_eq!(t.bodies[1].joint, [0.0; 3]);
        assert_eq!(t.bodies[1].center_of_mass, [0.0, 0.0, -0.2]);
        assert_eq!(t.bodies[2].parent, Some(1));
        assert_eq!(t.bodies[2].joint, [0.0, 0.0, -0.2]);
        assert_eq!(t.bodies[2].center_of_mass, [0.0, 0.0, -0.4]);
        // The point mass gets the engine's link inertia on every axis.
        assert_eq!(t.bodies[2].inertia, Matrix3::identity() * 1e-7);
    }

    #[test]
    fn the_rotor_torque_signs_follow_the_thesis_layout() {
        // τ₁ = −c f₁ about b₃ (down) is +c f₁ about +z.
        let r = Rotors {
            arm_length: 0.2,
            torque_coefficient: 0.01,
            thrust_min: 0.0,
            thrust_max: 3.0,
        };
        let l = rotor_layout(&r);
        assert_eq!(l[0], ([0.2, 0.0, 0.0], 1.0));
        assert_eq!(l[1], ([0.0, -0.2, 0.0], -1.0));
    }
}
