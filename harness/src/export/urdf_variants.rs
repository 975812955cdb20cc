//! The exported tree as URDF, in the dialect each engine documents for what standard
//! URDF lacks (a ball joint, a floating base):
//!
//! - **MuJoCo** (`urdf-mujoco`): `type="spherical"` joints (MuJoCo's URDF reader maps
//!   them to ball joints), a `<mujoco>` element with the compiler and option settings,
//!   and the floating base as a `world` link joined to the root by `type="floating"`
//!   (a free joint); without it MuJoCo welds the root to the world.
//! - **Drake** (`urdf-drake`): each ball joint as `<drake:joint type="ball">` with the
//!   standard nested elements (Drake's URDF extensions); the root floats because no
//!   joint welds it to the world.
//! - **PyBullet** (`urdf-pybullet`): `type="spherical"` joints; the root floats when
//!   loaded with `useFixedBase=False` (the default). PyBullet computes inertia from the
//!   collision shapes unless `flags=p.URDF_USE_INERTIA_FROM_FILE` is given — the files
//!   have no collision shapes, and docs/export.md loads them with that flag.
//!
//! URDF has no actuators here: apply f along the vehicle link's +z and M (thesis body
//! frame turned by T) as an external force and torque on the vehicle link, in its frame.

use std::fmt::Write as _;

use super::mjcf::equivalent_box;
use super::tree::{BodyRole, ExportBody, ExportTree};
use super::xml::{attr, comment, num, nums};
use super::{ExportOptions, Target};

fn link(b: &ExportBody, out: &mut String) {
    let j = &b.inertia;
    let n = attr(&b.name);
    let _ = writeln!(out, "  <link name=\"{n}\">");
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
        nums(&b.center_of_mass)
    );
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(b.mass));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        num(j[(0, 0)]),
        num(j[(0, 1)]),
        num(j[(0, 2)]),
        num(j[(1, 1)]),
        num(j[(1, 2)]),
        num(j[(2, 2)])
    );
    let _ = writeln!(out, "    </inertial>");
    // A picture only (no <collision>: the thesis model has no contact).
    let (origin, geometry) = match &b.role {
        BodyRole::Link { .. } => (nums(&b.center_of_mass), "<sphere radius=\"0.01\"/>".into()),
        BodyRole::Vehicle { rotors, .. } => {
            let arm = rotors.as_ref().map_or(0.15, |r| r.arm_length);
            (
                "0 0 0".into(),
                format!("<box size=\"{} {} 0.02\"/>", num(arm * 0.8), num(arm * 0.8)),
            )
        }
        BodyRole::Payload => (
            "0 0 0".into(),
            format!(
                "<box size=\"{}\"/>",
                nums(&equivalent_box(b).map(|h| 2.0 * h))
            ),
        ),
    };
    let _ = writeln!(out, "    <visual>");
    let _ = writeln!(out, "      <origin xyz=\"{origin}\" rpy=\"0 0 0\"/>");
    let _ = writeln!(out, "      <geometry>{geometry}</geometry>");
    let _ = writeln!(out, "    </visual>");
    let _ = writeln!(out, "  </link>");
}

fn joint(tree: &ExportTree, b: &ExportBody, parent: usize, target: Target, out: &mut String) {
    let n = attr(&b.name);
    let p = attr(&tree.bodies[parent].name);
    let (open, close) = match target {
        Target::UrdfDrake => (
            format!("  <drake:joint name=\"{n}_joint\" type=\"ball\">"),
            "  </drake:joint>",
        ),
        _ => (
            format!("  <joint name=\"{n}_joint\" type=\"spherical\">"),
            "  </joint>",
        ),
    };
    let _ = writeln!(out, "{open}");
    let _ = writeln!(out, "    <parent link=\"{p}\"/>");
    let _ = writeln!(out, "    <child link=\"{n}\"/>");
    let _ = writeln!(
        out,
        "    <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
        nums(&b.joint)
    );
    if target == Target::UrdfPybullet {
        // Unused by a spherical joint; PyBullet's parser warns without one.
        let _ = writeln!(out, "    <axis xyz=\"0 0 1\"/>");
    }
    let _ = writeln!(out, "{close}");
}

/// The URDF text of `tree` for `target` (one of the URDF targets).
pub fn write(tree: &ExportTree, opts: &ExportOptions, target: Target) -> String {
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    out.push_str(&comment("", &super::header(tree, opts, target.describe())));
    let ns = match target {
        Target::UrdfDrake => " xmlns:drake=\"http://drake.mit.edu\"",
        _ => "",
    };
    let _ = writeln!(out, "<robot name=\"{}\"{ns}>", attr(&tree.name));
    if target == Target::UrdfMujoco {
        out.push_str(&comment(
            "  ",
            "MuJoCo's URDF extension: compiler and option as in the MJCF export.",
        ));
        out.push_str("  <mujoco>\n");
        out.push_str(
            "    <compiler angle=\"radian\" balanceinertia=\"false\" discardvisual=\"false\" fusestatic=\"false\"/>\n",
        );
        let _ = writeln!(
            out,
            "    <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"RK4\"/>",
            num(opts.timestep),
            num(-slung_models::GRAVITY)
        );
        out.push_str("  </mujoco>\n");
    }
    for (i, b) in tree.bodies.iter().enumerate() {
        if i == 0 && target == Target::UrdfMujoco {
            out.push_str(&comment(
                "  ",
                "The floating base: MuJoCo reads a link named \"world\" as its world body and a\n\
                 \"floating\" joint as a free joint.",
            ));
            out.push_str("  <link name=\"world\"/>\n");
            let _ = writeln!(
                out,
                "  <joint name=\"{}_free\" type=\"floating\">\n    <parent link=\"world\"/>\n    <child link=\"{}\"/>\n  </joint>",
                attr(&b.name),
                attr(&b.name)
            );
        }
        link(b, &mut out);
        if let Some(p) = b.parent {
            joint(tree, b, p, target, &mut out);
        }
    }
    out.push_str("</robot>\n");
    out
}
