//! A vehicle (thesis Ch. 2–3): from the parsed URDF (urdf-rs), the extension and the
//! chain to a [`VehicleModel`] in the thesis frame. How each link and joint is read as a
//! body is shared with the assembly loader (`bodies`); what is the vehicle's own is here:
//! the quadrotor at the root, where the cable is attached to it, and the last link,
//! whose length no joint gives.

use nalgebra::Vector3;
use slung_geometry::frames::convert_vector;

use super::bodies::{
    cable_link, check_named_root, check_no_rotation, in_file, model_name, rigid_body_inertia,
    CableFrame, NamedRoot,
};
use super::extension::Extension;
use super::source::{link_el, Index};
use super::tree::Chain;
use crate::{CableLink, ModelError, Quadrotor, VehicleModel};

/// `<slung:vehicle link>` names the quadrotor, the root of the joint tree.
const QUADROTOR_AT_ROOT: NamedRoot = NamedRoot {
    element: "<slung:vehicle>",
    attr: "link",
    why: "the quadrotor must be the root with the cable hanging below it",
};

pub(crate) fn vehicle_model(
    robot: &urdf_rs::Robot,
    ix: &Index,
    ext: &Extension,
    chain: &Chain,
    fallback_name: &str,
) -> Result<VehicleModel, ModelError> {
    let root = &robot.links[chain.root];
    if let Some(named) = &ext.vehicle {
        check_named_root(robot, ix, &root.name, named, &QUADROTOR_AT_ROOT)?;
    }

    // The quadrotor: URDF body frame (z up) → thesis body frame (b₃ down).
    let inertia = rigid_body_inertia(root, ix, |p| format!("inertia {p}"))?;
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
        cable.push(hanging_link(link, next_joint, ix, ext)?);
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
        name: model_name(robot, fallback_name),
        quadrotor,
        cable,
    };
    // Whatever the checks above did not catch, with the element's line where it has one.
    model.validate().map_err(|e| in_file(e, ix))?;
    Ok(model)
}

/// Cable link `link` of a vehicle (thesis Ch. 3), hanging from its inboard joint;
/// `next_joint` is the joint below it, none for the last link.
fn hanging_link(
    link: &urdf_rs::Link,
    next_joint: Option<&urdf_rs::Joint>,
    ix: &Index,
    ext: &Extension,
) -> Result<CableLink, ModelError> {
    let el = link_el(&link.name);
    let lines = ix.links.get(&link.name);
    let origin_line = lines.map(|l| l.inertial_origin);

    // Centre of mass on the link axis, below the inboard joint: (0, 0, −c).
    let oz = CableFrame::Hanging.mass_z(link, ix)?;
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
        Some(j) => CableFrame::Hanging.length(link, j, ix)?,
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

    cable_link(link, ix, length, center_of_mass)
}
