//! URDF links and joints read as the thesis' bodies, for both loaders: a rigid body (the
//! quadrotor; an assembly's payload), a cable link (a point mass or an axisymmetric
//! body on the cable axis, thesis Ch. 3 and Ch. 4), and the spherical joints between
//! them. The vehicle loader ([`super::build`]) and the assembly loader
//! ([`super::assembly_build`]) differ in which end of a cable is the root of the joint
//! tree, and so in which way a cable link's frame looks ([`CableFrame`]); what a link or
//! joint must be is written once here, with the message in the terms of that file.

use nalgebra::{Matrix3, Rotation3};
use slung_geometry::frames::convert_inertia;

use super::source::{joint_el, link_el, Index};
use crate::vehicle_model::check_inertia;
use crate::{CableLink, ModelError};

/// Relative tolerance for "zero" offsets and "equal" moments written in decimal.
const REL_TOL: f64 = 1e-9;

/// The inertia tensor of a link about its centre of mass in the link frame (URDF, z up):
/// the `<inertia>` is given in the frame of `<inertial><origin>`, rotated by its rpy.
pub(crate) fn link_frame_inertia(inertial: &urdf_rs::Inertial) -> Matrix3<f64> {
    let i = &inertial.inertia;
    let j = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let [r, p, y] = inertial.origin.rpy.0;
    if r == 0.0 && p == 0.0 && y == 0.0 {
        return j;
    }
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z, i.e.
    // R = Rz(y) Ry(p) Rx(r), which is nalgebra's from_euler_angles(r, p, y).
    let rot = Rotation3::from_euler_angles(r, p, y).into_inner();
    let out = rot * j * rot.transpose();
    // Symmetrise away the round-off of the rotation.
    (out + out.transpose()) * 0.5
}

fn is_zero(v: f64, scale: f64) -> bool {
    v.abs() <= REL_TOL * scale.abs().max(f64::MIN_POSITIVE)
}

/// Whether a point written in decimal is off the z axis (relative to its own size).
fn off_axis([x, y, z]: [f64; 3]) -> bool {
    let scale = x.abs().max(y.abs()).max(z.abs());
    !is_zero(x, scale) || !is_zero(y, scale)
}

/// The inertia of a rigid body (a quadrotor, an assembly's payload) about its centre of
/// mass in the thesis body frame: the URDF body frame (z up) turned by T (b₃ down).
/// Checked as the model checks it, at the line of the `<inertia>`; `problem` words what
/// [`check_inertia`] found for this body.
pub(crate) fn rigid_body_inertia(
    link: &urdf_rs::Link,
    ix: &Index,
    problem: impl FnOnce(&str) -> String,
) -> Result<Matrix3<f64>, ModelError> {
    let el = link_el(&link.name);
    // (+ 0.0 turns the −0 of a sign flip into 0.)
    let inertia = convert_inertia(&link_frame_inertia(&link.inertial)).map(|v| v + 0.0);
    check_inertia(&el, &inertia).map_err(|e| {
        ix.err(
            ix.links.get(&link.name).map(|l| l.inertia),
            &el,
            match e {
                ModelError::BadInertia { problem: p, .. } => problem(&p),
                other => other.to_string(),
            },
        )
    })?;
    Ok(inertia)
}

/// Which way a cable link's URDF frame looks along its cable (models/README.md). A link's
/// frame origin is its joint on the side of the tree's root, parallel to the root's frame
/// at rest; the cable runs from there along the frame's z axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CableFrame {
    /// A vehicle's cable (Ch. 2–3): the quadrotor is the root and each link hangs along
    /// −z from its inboard joint, its mass at (0, 0, −c), the next joint at (0, 0, −l).
    Hanging,
    /// An assembly's cable (Ch. 4): the payload is the root and each link runs up along
    /// +z from its payload-side joint, its mass at (0, 0, s), the joint toward the
    /// vehicle at (0, 0, +l).
    Rising,
}

impl CableFrame {
    /// The z of the point mass (`<inertial><origin>`) of `link`, which must be on the link
    /// axis; where along the axis it may be is the caller's rule.
    pub fn mass_z(self, link: &urdf_rs::Link, ix: &Index) -> Result<f64, ModelError> {
        let [ox, oy, oz] = link.inertial.origin.xyz.0;
        if off_axis([ox, oy, oz]) {
            let why = match self {
                Self::Hanging => {
                    "a cable link hangs along −z from its inboard joint, so its mass sits at \
                     (0, 0, −c)"
                }
                Self::Rising => {
                    "an assembly's cable link runs along +z from its payload-side joint, so \
                     its mass sits at (0, 0, s)"
                }
            };
            return Err(ix.err(
                ix.links.get(&link.name).map(|l| l.inertial_origin),
                link_el(&link.name),
                format!(
                    "centre of mass (inertial origin) at ({ox}, {oy}, {oz}) is off the link \
                     axis: {why}"
                ),
            ));
        }
        Ok(oz)
    }

    /// The length of `link`: the distance to `next`, the joint at its far end from the
    /// root, which must be on the link axis and away from the root (l > 0).
    pub fn length(
        self,
        link: &urdf_rs::Link,
        next: &urdf_rs::Joint,
        ix: &Index,
    ) -> Result<f64, ModelError> {
        let [x, y, z] = next.origin.xyz.0;
        let at_next = |problem: String| {
            ix.err(
                ix.joints.get(&next.name).map(|l| l.origin),
                joint_el(&next.name),
                problem,
            )
        };
        let name = &link.name;
        if off_axis([x, y, z]) {
            return Err(at_next(match self {
                Self::Hanging => format!(
                    "origin ({x}, {y}, {z}) is off the axis of link \"{name}\": the next joint \
                     sits at (0, 0, −l) in the frame of the link above it"
                ),
                Self::Rising => format!(
                    "origin ({x}, {y}, {z}) is off the axis of link \"{name}\": toward the \
                     vehicle, the next joint sits at (0, 0, +l) in the frame of the cable link \
                     below it"
                ),
            }));
        }
        if z == 0.0 {
            return Err(at_next(match self {
                Self::Hanging => format!(
                    "link length of zero: this joint sits at the inboard joint of link \
                     \"{name}\" (origin z = 0); put it at (0, 0, −l) with l > 0"
                ),
                Self::Rising => format!(
                    "link length of zero: this joint sits at the payload-side joint of link \
                     \"{name}\" (origin z = 0); put it at (0, 0, +l) with l > 0"
                ),
            }));
        }
        match self {
            Self::Hanging if z > 0.0 => Err(at_next(format!(
                "origin z = {z} is above the inboard joint of link \"{name}\": links hang \
                 along −z, so the next joint sits at (0, 0, −l) with l > 0"
            ))),
            Self::Rising if z < 0.0 => Err(at_next(format!(
                "origin z = {z} is below the payload-side joint of link \"{name}\": in an \
                 assembly the cable goes up from the payload to the vehicle, so the next joint \
                 sits at (0, 0, +l) with l > 0"
            ))),
            Self::Hanging => Ok(-z),
            Self::Rising => Ok(z),
        }
    }
}

/// The cable link of `link` once its `length` and `center_of_mass` (from its vehicle
/// end, as the model measures it) are known: its inertia must be axisymmetric.
pub(crate) fn cable_link(
    link: &urdf_rs::Link,
    ix: &Index,
    length: f64,
    center_of_mass: f64,
) -> Result<CableLink, ModelError> {
    let (perp, axial) = axisymmetric_inertia(link, ix)?;
    Ok(CableLink {
        name: link.name.clone(),
        mass: link.inertial.mass.value,
        length,
        inertia: perp,
        axial_inertia: axial,
        center_of_mass,
    })
}

/// The (perpendicular, axial) moments of a cable link about its centre of mass.
fn axisymmetric_inertia(link: &urdf_rs::Link, ix: &Index) -> Result<(f64, f64), ModelError> {
    let el = link_el(&link.name);
    let inertia_line = ix.links.get(&link.name).map(|l| l.inertia);
    // Inertia about the centre of mass: symmetric about the link axis (z), positive
    // semi-definite (zero is a point mass), principal moments obeying the triangle
    // inequality.
    let j = link_frame_inertia(&link.inertial);
    let scale = j.abs().max();
    let off = [j[(0, 1)], j[(0, 2)], j[(1, 2)]];
    if off.iter().any(|&v| !is_zero(v, scale)) || !is_zero(j[(0, 0)] - j[(1, 1)], scale) {
        return Err(ix.err(
            inertia_line,
            &el,
            format!(
                "inertia (ixx {}, iyy {}, izz {}, ixy {}, ixz {}, iyz {}) is not symmetric about \
                 the link axis: a cable link needs ixx = iyy and no products of inertia (its \
                 model has one perpendicular and one axial moment)",
                j[(0, 0)],
                j[(1, 1)],
                j[(2, 2)],
                off[0],
                off[1],
                off[2]
            ),
        ));
    }
    let (perp, axial) = (j[(0, 0)], j[(2, 2)]);
    if perp < 0.0 || axial < 0.0 {
        return Err(ix.err(
            inertia_line,
            &el,
            format!(
                "inertia is not positive semi-definite: principal moments {perp}, {perp}, {axial} \
                 kg m² (a point mass has all zero; a rod has ixx = iyy > 0)"
            ),
        ));
    }
    if axial > 2.0 * perp * (1.0 + 1e-12) {
        return Err(ix.err(
            inertia_line,
            &el,
            format!(
                "inertia violates the triangle inequality: izz = {axial} > ixx + iyy = {} kg m²",
                2.0 * perp
            ),
        ));
    }
    Ok((perp, axial))
}

/// Joint frames are parallel to their parent's: a spherical joint's rest orientation does
/// not change the dynamics, and the convention "links run along ∓z" is then one frame.
pub(crate) fn check_no_rotation(joint: &urdf_rs::Joint, ix: &Index) -> Result<(), ModelError> {
    let rpy = joint.origin.rpy.0;
    if rpy.iter().any(|&a| a != 0.0) {
        return Err(ix.err(
            ix.joints.get(&joint.name).map(|j| j.origin),
            joint_el(&joint.name),
            format!(
                "origin rpy=\"{} {} {}\" must be \"0 0 0\": slung cable frames are parallel to the \
                 vehicle body frame at rest (a spherical joint's rest orientation carries no \
                 information)",
                rpy[0], rpy[1], rpy[2]
            ),
        ));
    }
    Ok(())
}

/// What the extension calls the root link of a file's joint tree: `attr` of `element`,
/// and `why` the link it names must be the root.
pub(crate) struct NamedRoot {
    pub element: &'static str,
    pub attr: &'static str,
    pub why: &'static str,
}

/// Checks that the link the extension names as the root (`name`, on `line`; see
/// [`NamedRoot`]) is `root`, the root of the joint tree.
pub(crate) fn check_named_root(
    robot: &urdf_rs::Robot,
    ix: &Index,
    root: &str,
    (name, line): &(String, u32),
    rule: &NamedRoot,
) -> Result<(), ModelError> {
    if name == root {
        return Ok(());
    }
    let NamedRoot { element, attr, why } = rule;
    let problem = if robot.links.iter().any(|l| &l.name == name) {
        format!(
            "{attr}=\"{name}\" is not the root of the joint tree (the root is \"{root}\"): {why}"
        )
    } else {
        format!("{attr}=\"{name}\" does not exist")
    };
    Err(ix.err(Some(*line), *element, problem))
}

/// The model's name: `<robot name>`, or `fallback` (the file) when it has none.
pub(crate) fn model_name(robot: &urdf_rs::Robot, fallback: &str) -> String {
    if robot.name.trim().is_empty() {
        fallback.to_string()
    } else {
        robot.name.clone()
    }
}

/// A model error placed in the file: at the line of the link it names.
pub(crate) fn in_file(e: ModelError, ix: &Index) -> ModelError {
    let (element, problem) = match &e {
        ModelError::NotPositive { element, .. }
        | ModelError::BadInertia { element, .. }
        | ModelError::Invalid { element, .. } => {
            let msg = e.to_string();
            let problem = msg
                .strip_prefix(&format!("{element}: "))
                .unwrap_or(&msg)
                .to_string();
            (element.clone(), problem)
        }
        other => (String::new(), other.to_string()),
    };
    ix.err(ix.link_line(&element), link_el(&element), problem)
}
