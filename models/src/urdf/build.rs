//! From the parsed URDF (urdf-rs), the extension and the chain to a [`VehicleModel`] in
//! the thesis frame.

use nalgebra::{Matrix3, Rotation3, Vector3};
use slung_geometry::frames::{convert_inertia, convert_vector};

use super::extension::Extension;
use super::source::{joint_el, link_el, Index};
use super::tree::Chain;
use crate::vehicle_model::check_inertia;
use crate::{CableLink, ModelError, Quadrotor, VehicleModel};

/// Relative tolerance for "zero" offsets and "equal" moments written in decimal.
pub(crate) const REL_TOL: f64 = 1e-9;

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

pub(crate) fn is_zero(v: f64, scale: f64) -> bool {
    v.abs() <= REL_TOL * scale.abs().max(f64::MIN_POSITIVE)
}

pub(crate) fn vehicle_model(
    robot: &urdf_rs::Robot,
    ix: &Index,
    ext: &Extension,
    chain: &Chain,
    fallback_name: &str,
) -> Result<VehicleModel, ModelError> {
    let root = &robot.links[chain.root];
    if let Some((name, line)) = &ext.vehicle {
        if !robot.links.iter().any(|l| &l.name == name) {
            return Err(ix.err(
                Some(*line),
                "<slung:vehicle>",
                format!("link=\"{name}\" does not exist"),
            ));
        }
        if name != &root.name {
            return Err(ix.err(
                Some(*line),
                "<slung:vehicle>",
                format!(
                    "link=\"{name}\" is not the root of the joint tree (the root is \"{}\"): the \
                     quadrotor must be the root with the cable hanging below it",
                    root.name
                ),
            ));
        }
    }
    let lines = ix.links.get(&root.name);
    let el = link_el(&root.name);

    // The quadrotor: URDF body frame (z up) → thesis body frame (b₃ down).
    let j_up = link_frame_inertia(&root.inertial);
    // (+ 0.0 turns the −0 of a sign flip into 0.)
    let inertia = convert_inertia(&j_up).map(|v| v + 0.0);
    check_inertia(&el, &inertia).map_err(|e| {
        ix.err(
            lines.map(|l| l.inertia),
            &el,
            match e {
                ModelError::BadInertia { problem, .. } => format!("inertia {problem}"),
                other => other.to_string(),
            },
        )
    })?;
    let com_up = Vector3::from(root.inertial.origin.xyz.0);
    let mut cable_attachment = Vector3::zeros();
    if let Some(&(j, _)) = chain.steps.first() {
        let joint = &robot.joints[j];
        check_no_rotation(joint, ix)?;
        let at_up = Vector3::from(joint.origin.xyz.0) - com_up;
        cable_attachment = convert_vector(&at_up).map(|v| v + 0.0);
    }

    let quadrotor = Quadrotor {
        name: root.name.clone(),
        mass: root.inertial.mass.value,
        inertia,
        rotors: ext.rotors.as_ref().map(|(r, _)| r.clone()),
        cable_attachment,
    };

    let mut cable = Vec::with_capacity(chain.steps.len());
    for (k, &(_, l)) in chain.steps.iter().enumerate() {
        let link = &robot.links[l];
        let next_joint = chain.steps.get(k + 1).map(|&(j, _)| &robot.joints[j]);
        if let Some(j) = next_joint {
            check_no_rotation(j, ix)?;
        }
        cable.push(cable_link(link, next_joint, ix, ext)?);
    }
    if let Some((name, _, line)) = &ext.cable_end {
        let last = cable.last().map(|c| c.name.as_str());
        if last != Some(name.as_str()) {
            return Err(ix.err(
                Some(*line),
                "<slung:cable_end>",
                match last {
                    Some(last) => format!(
                        "link=\"{name}\" is not the last link of the cable (that is \"{last}\"); \
                         only the last link's length is not given by a joint"
                    ),
                    None => format!("link=\"{name}\": the model has no cable"),
                },
            ));
        }
    }

    let model = VehicleModel {
        name: if robot.name.trim().is_empty() {
            fallback_name.to_string()
        } else {
            robot.name.clone()
        },
        quadrotor,
        cable,
    };
    // Whatever the checks above did not catch, with the element's line where it has one.
    model.validate().map_err(|e| in_file(e, ix))?;
    Ok(model)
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

/// Joint frames are parallel to their parent's: a spherical joint's rest orientation does
/// not change the dynamics, and the convention "links hang along −z" is then one frame.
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

fn cable_link(
    link: &urdf_rs::Link,
    next_joint: Option<&urdf_rs::Joint>,
    ix: &Index,
    ext: &Extension,
) -> Result<CableLink, ModelError> {
    let el = link_el(&link.name);
    let lines = ix.links.get(&link.name);
    let origin_line = lines.map(|l| l.inertial_origin);

    // Centre of mass on the link axis, below the inboard joint: (0, 0, −c).
    let [ox, oy, oz] = link.inertial.origin.xyz.0;
    let scale = ox.abs().max(oy.abs()).max(oz.abs());
    if !is_zero(ox, scale) || !is_zero(oy, scale) {
        return Err(ix.err(
            origin_line,
            &el,
            format!(
                "centre of mass (inertial origin) at ({ox}, {oy}, {oz}) is off the link axis: a \
                 cable link hangs along −z from its inboard joint, so its mass sits at (0, 0, −c)"
            ),
        ));
    }
    if oz > 0.0 {
        return Err(ix.err(
            origin_line,
            &el,
            format!(
                "centre of mass (inertial origin) at z = {oz} is above the inboard joint: a cable \
                 link hangs along −z, so its mass sits at (0, 0, −c) with c ≥ 0"
            ),
        ));
    }
    let center_of_mass = -oz;

    // Length: down to the next joint, or (last link) to its point mass / <slung:cable_end>.
    let length = match next_joint {
        Some(j) => {
            let jl = ix.joints.get(&j.name).map(|l| l.origin);
            let [x, y, z] = j.origin.xyz.0;
            let s = x.abs().max(y.abs()).max(z.abs());
            if !is_zero(x, s) || !is_zero(y, s) {
                return Err(ix.err(
                    jl,
                    joint_el(&j.name),
                    format!(
                        "origin ({x}, {y}, {z}) is off the axis of link \"{}\": the next joint \
                         sits at (0, 0, −l) in the frame of the link above it",
                        link.name
                    ),
                ));
            }
            if z == 0.0 {
                return Err(ix.err(
                    jl,
                    joint_el(&j.name),
                    format!(
                        "link length of zero: this joint sits at the inboard joint of link \"{}\" \
                         (origin z = 0); put it at (0, 0, −l) with l > 0",
                        link.name
                    ),
                ));
            }
            if z > 0.0 {
                return Err(ix.err(
                    jl,
                    joint_el(&j.name),
                    format!(
                        "origin z = {z} is above the inboard joint of link \"{}\": links hang \
                         along −z, so the next joint sits at (0, 0, −l) with l > 0",
                        link.name
                    ),
                ));
            }
            -z
        }
        None => match &ext.cable_end {
            Some((name, l, _)) if name == &link.name => *l,
            _ => {
                if center_of_mass == 0.0 {
                    return Err(ix.err(
                        origin_line,
                        &el,
                        "link length of zero: this last link's length is the depth of its point \
                         mass, which sits at its inboard joint (inertial origin z = 0); put the \
                         mass at (0, 0, −l) or give <slung:cable_end link=… length=…/>",
                    ));
                }
                center_of_mass
            }
        },
    };
    if center_of_mass > length * (1.0 + 1e-12) {
        return Err(ix.err(
            origin_line,
            &el,
            format!(
                "centre of mass {center_of_mass} m below the inboard joint is beyond the link's \
                 outboard end ({length} m)"
            ),
        ));
    }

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
pub(crate) fn axisymmetric_inertia(
    link: &urdf_rs::Link,
    ix: &Index,
) -> Result<(f64, f64), ModelError> {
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
