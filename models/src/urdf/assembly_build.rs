//! A payload assembly (thesis Ch. 4): from the parsed URDF, the assembly extension and
//! the tree to a [`PayloadAssembly`] in the thesis frame (conventions: models/README.md,
//! "Assemblies (thesis Ch. 4)"). How each link and joint is read as a body is shared with
//! the vehicle loader (`bodies`); what is the assembly's own is here: the payload at the
//! root, where each cable is attached to it, and the quadrotor at the end of each cable.
//!
//! Frames, URDF (z up): the payload link's frame is the payload body frame turned by T;
//! each cable link's frame origin is its joint on the payload side, parallel to the
//! payload frame at rest, with the next joint (toward the vehicle) at (0, 0, +l): the
//! cable hangs down from the vehicles to the payload, so seen from the payload it goes up.
//! A thesis link's point mass sits at its payload end (eq. `xij`), i.e. at the link frame
//! origin.

use nalgebra::Vector3;
use slung_geometry::frames::convert_vector;

use super::bodies::{
    cable_link, check_named_root, check_no_rotation, in_file, link_frame_inertia, model_name,
    rigid_body_inertia, CableFrame, NamedRoot,
};
use super::extension::AssemblyExtension;
use super::source::{joint_el, link_el, Index};
use super::tree::AssemblyTree;
use crate::{CableLink, Carrier, ModelError, Payload, PayloadAssembly, Quadrotor};

/// A quadrotor's centre of mass must be at its joint to within this, m.
const COM_AT_JOINT_TOL: f64 = 1e-12;

/// `<slung:assembly payload>` names the payload, the root of the joint tree.
const PAYLOAD_AT_ROOT: NamedRoot = NamedRoot {
    element: "<slung:assembly>",
    attr: "payload",
    why: "the payload must be the root, with the cables hanging from it",
};

pub(crate) fn payload_assembly(
    robot: &urdf_rs::Robot,
    ix: &Index,
    ext: &AssemblyExtension,
    tree: &AssemblyTree,
    fallback_name: &str,
) -> Result<PayloadAssembly, ModelError> {
    let root = &robot.links[tree.root];
    if let Some(named) = &ext.payload {
        check_named_root(robot, ix, &root.name, named, &PAYLOAD_AT_ROOT)?;
    }
    let leaves: Vec<&str> = tree
        .branches
        .iter()
        .filter_map(|b| b.steps.last().map(|&(_, l)| robot.links[l].name.as_str()))
        .collect();
    for v in &ext.vehicles {
        if !leaves.contains(&v.link.as_str()) {
            let problem = if robot.links.iter().any(|l| l.name == v.link) {
                format!(
                    "link \"{}\" is not the end of a cable: a quadrotor is the last link of its \
                     chain (the quadrotors are {})",
                    v.link,
                    quoted(&leaves)
                )
            } else {
                format!("link \"{}\" does not exist", v.link)
            };
            return Err(ix.err(Some(v.line), "<slung:vehicle>", problem));
        }
    }

    let payload = payload(root, ix)?;
    let com_up = Vector3::from(root.inertial.origin.xyz.0);
    let mut carriers = Vec::with_capacity(tree.branches.len());
    for branch in &tree.branches {
        // A branch has at least one step (the joint below the payload starts it).
        let (first_joint, _) = branch.steps[0];
        let first = &robot.joints[first_joint];
        let (_, leaf) = branch.steps[branch.steps.len() - 1];
        let quad_link = &robot.links[leaf];
        for &(j, _) in &branch.steps {
            check_no_rotation(&robot.joints[j], ix)?;
        }
        // ρᵢ: the first joint relative to the payload's centre of mass, turned by T.
        let attachment =
            convert_vector(&(Vector3::from(first.origin.xyz.0) - com_up)).map(|v| v + 0.0);

        // Cable links in tree order (link nᵢ first); each one's length is given by the
        // joint below it, toward the vehicle.
        let cable_steps = &branch.steps[..branch.steps.len() - 1];
        let mut cable = Vec::with_capacity(cable_steps.len());
        for (k, &(_, l)) in cable_steps.iter().enumerate() {
            let next = &robot.joints[branch.steps[k + 1].0];
            cable.push(rising_link(&robot.links[l], next, ix)?);
        }
        cable.reverse(); // thesis order: vehicle → payload

        let rotors = ext
            .vehicles
            .iter()
            .find(|v| v.link == quad_link.name)
            .and_then(|v| v.rotors.clone());
        let quadrotor = quadrotor(quad_link, &first.name, ix, rotors)?;
        if !ext.vehicles.is_empty() && !ext.vehicles.iter().any(|v| v.link == quad_link.name) {
            return Err(ix.err(
                ix.link_line(&quad_link.name),
                link_el(&quad_link.name),
                format!(
                    "ends the cable that starts at joint \"{}\", but <slung:assembly> (line {}) \
                     has no <slung:vehicle link=\"{}\">: list every quadrotor or none",
                    first.name, ext.line, quad_link.name
                ),
            ));
        }
        if cable.is_empty() {
            return Err(ix.err(
                ix.joint_line(&first.name),
                joint_el(&first.name),
                format!(
                    "joins quadrotor \"{}\" directly to the payload: each quadrotor of an \
                     assembly hangs on a cable of at least one link (payload → link nᵢ → … → \
                     link 1 → quadrotor)",
                    quad_link.name
                ),
            ));
        }
        carriers.push(Carrier {
            quadrotor,
            cable,
            attachment,
        });
    }

    let model = PayloadAssembly {
        name: model_name(robot, fallback_name),
        payload,
        carriers,
    };
    model.validate().map_err(|e| in_file(e, ix))?;
    Ok(model)
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The root link as the payload: mass, inertia about its centre of mass (thesis frame).
fn payload(root: &urdf_rs::Link, ix: &Index) -> Result<Payload, ModelError> {
    let inertia = rigid_body_inertia(root, ix, |p| {
        format!("payload inertia {p} (the payload is a rigid body)")
    })?;
    Ok(Payload {
        name: root.name.clone(),
        mass: root.inertial.mass.value,
        inertia,
    })
}

/// Cable link `link` of an assembly (thesis Ch. 4), rising from its payload-side joint
/// (its frame origin); `next` is the joint toward the vehicle.
fn rising_link(
    link: &urdf_rs::Link,
    next: &urdf_rs::Joint,
    ix: &Index,
) -> Result<CableLink, ModelError> {
    let length = CableFrame::Rising.length(link, next, ix)?;

    // The point mass on the link axis, s ≥ 0 above the payload-side joint (s = 0 for the
    // thesis link, eq. `xij`).
    let oz = CableFrame::Rising.mass_z(link, ix)?;
    if oz < 0.0 || oz > length * (1.0 + 1e-12) {
        return Err(ix.err(
            ix.links.get(&link.name).map(|l| l.inertial_origin),
            link_el(&link.name),
            format!(
                "centre of mass (inertial origin) at z = {oz} is outside the link, which runs \
                 from its payload-side joint (z = 0, where a thesis link's point mass sits) to \
                 the joint toward the vehicle (z = {length})"
            ),
        ));
    }
    // The model measures it from the vehicle end of the link.
    cable_link(link, ix, length, (length - oz).max(0.0))
}

/// The leaf of a cable as the quadrotor, joined at its centre of mass (thesis eq. `xi`).
fn quadrotor(
    link: &urdf_rs::Link,
    first_joint: &str,
    ix: &Index,
    rotors: Option<crate::Rotors>,
) -> Result<Quadrotor, ModelError> {
    let el = link_el(&link.name);
    let lines = ix.links.get(&link.name);
    let j_up = link_frame_inertia(&link.inertial);
    if j_up.iter().all(|&v| v == 0.0) {
        return Err(ix.err(
            lines.map(|l| l.inertia),
            &el,
            format!(
                "the cable that starts at joint \"{first_joint}\" ends at this link, a point mass \
                 (zero inertia): every cable of an assembly must end at a quadrotor, a rigid \
                 body with positive-definite inertia joined at its centre of mass"
            ),
        ));
    }
    let inertia = rigid_body_inertia(link, ix, |p| format!("quadrotor inertia {p}"))?;
    let com = Vector3::from(link.inertial.origin.xyz.0);
    if com.amax() > COM_AT_JOINT_TOL {
        return Err(ix.err(
            lines.map(|l| l.inertial_origin),
            &el,
            format!(
                "centre of mass (inertial origin) at ({}, {}, {}): the cable joins a quadrotor \
                 of an assembly at its centre of mass (thesis eq. xi), so its inertial origin \
                 must be xyz=\"0 0 0\", the joint",
                com.x, com.y, com.z
            ),
        ));
    }
    Ok(Quadrotor {
        name: link.name.clone(),
        mass: link.inertial.mass.value,
        inertia,
        rotors,
        cable_attachment: Vector3::zeros(),
    })
}
