//! The exported tree as MJCF, MuJoCo's own format: a free joint at the root, a ball
//! joint for every other body, the point masses with the rapier plant's small inertia,
//! and per vehicle a site and four actuators that take the thesis' f, M₁, M₂, M₃.
//!
//! MuJoCo conventions used (its XML reference and "Floating objects" in its overview):
//! a free joint's qpos is the body frame's world position and its world orientation as
//! a unit quaternion (w, x, y, z), its qvel the linear velocity in the world frame and
//! the angular velocity in the body frame; a ball joint's qpos is the child frame's
//! rotation relative to its rest pose in the parent, a quaternion (w, x, y, z), and its
//! qvel the relative angular velocity in the child frame. A `general` actuator with a
//! site transmission and gear (f₁ f₂ f₃ τ₁ τ₂ τ₃) applies ctrl·gear as a force and torque
//! in the site's frame, re-evaluated at every stage of the integrator — so the input is
//! held in the body frame over the step, as both slung plants hold it.

use std::fmt::Write as _;

use slung_geometry::Mat3;
use slung_models::GRAVITY;

use super::tree::{rotor_layout, BodyRole, ExportBody, ExportTree};
use super::xml::{attr, comment, num, nums};
use super::ExportOptions;

/// The `inertial` element of a body: `diaginertia` when the tensor is diagonal in the
/// body's axes, else `fullinertia` (MuJoCo then finds the principal axes itself).
fn inertial(b: &ExportBody) -> String {
    let j: &Mat3 = &b.inertia;
    let diagonal = j[(0, 1)] == 0.0 && j[(0, 2)] == 0.0 && j[(1, 2)] == 0.0;
    let tensor = if diagonal {
        format!(
            "diaginertia=\"{}\"",
            nums(&[j[(0, 0)], j[(1, 1)], j[(2, 2)]])
        )
    } else {
        format!(
            "fullinertia=\"{}\"",
            nums(&[
                j[(0, 0)],
                j[(1, 1)],
                j[(2, 2)],
                j[(0, 1)],
                j[(0, 2)],
                j[(1, 2)]
            ])
        )
    };
    format!(
        "<inertial pos=\"{}\" mass=\"{}\" {tensor}/>",
        nums(&b.center_of_mass),
        num(b.mass)
    )
}

/// Half extents of the box of uniform density with the body's mass and principal
/// moments (MuJoCo's "equivalent inertia box"), for the picture only; at least 5 mm.
pub(crate) fn equivalent_box(b: &ExportBody) -> [f64; 3] {
    let e = b.inertia.symmetric_eigenvalues();
    let (a, c, d) = (e[0], e[1], e[2]);
    let half = |p: f64, q: f64, r: f64| (6.0 * (q + r - p) / b.mass).max(0.0).sqrt() / 2.0;
    [half(a, c, d), half(c, a, d), half(d, a, c)].map(|h| h.max(0.005))
}

fn body(tree: &ExportTree, i: usize, depth: usize, out: &mut String) {
    let b = &tree.bodies[i];
    let ind = "  ".repeat(depth);
    let n = attr(&b.name);
    let _ = writeln!(out, "{ind}<body name=\"{n}\" pos=\"{}\">", nums(&b.joint));
    let inner = "  ".repeat(depth + 1);
    match b.parent {
        // align="false": the free joint's qpos/qvel stay those of the body frame (the
        // centre of mass, thesis axes turned by T) whatever the products of inertia.
        None => {
            let _ = writeln!(out, "{inner}<freejoint name=\"{n}_free\" align=\"false\"/>");
        }
        Some(_) => {
            let _ = writeln!(
                out,
                "{inner}<joint name=\"{n}_ball\" type=\"ball\" pos=\"0 0 0\" damping=\"0\" armature=\"0\" frictionloss=\"0\"/>"
            );
        }
    }
    let _ = writeln!(out, "{inner}{}", inertial(b));
    let look = "contype=\"0\" conaffinity=\"0\" group=\"1\"";
    match &b.role {
        BodyRole::Vehicle { index, rotors } => {
            let s = equivalent_box(b);
            let arm = rotors.as_ref().map_or(0.15, |r| r.arm_length);
            let _ = writeln!(
                out,
                "{inner}<geom name=\"{n}_body\" type=\"box\" size=\"{} {} {}\" rgba=\"0.2 0.3 0.8 1\" {look}/>",
                num(arm * 0.4),
                num(arm * 0.4),
                num(s[2].min(0.02))
            );
            let _ = writeln!(
                out,
                "{inner}<!-- vehicle {}: f and M act here, at the centre of mass, in the body frame -->",
                index + 1
            );
            let _ = writeln!(out, "{inner}<site name=\"{n}_wrench\" pos=\"0 0 0\"/>");
            if let Some(r) = rotors {
                for (k, (p, _)) in rotor_layout(r).iter().enumerate() {
                    let _ = writeln!(
                        out,
                        "{inner}<site name=\"{n}_rotor{}\" pos=\"{}\" type=\"cylinder\" size=\"{} 0.003\" rgba=\"0.9 0.5 0.1 0.6\"/>",
                        k + 1,
                        nums(p),
                        num(r.arm_length * 0.4)
                    );
                }
            }
        }
        BodyRole::Link { far_end } => {
            let _ = writeln!(
                out,
                "{inner}<geom name=\"{n}_rod\" type=\"capsule\" fromto=\"0 0 0 {}\" size=\"0.002\" rgba=\"0.3 0.3 0.3 1\" {look}/>",
                nums(far_end)
            );
            let _ = writeln!(
                out,
                "{inner}<geom name=\"{n}_mass\" type=\"sphere\" pos=\"{}\" size=\"0.01\" rgba=\"0.8 0.2 0.2 1\" {look}/>",
                nums(&b.center_of_mass)
            );
        }
        BodyRole::Payload => {
            let _ = writeln!(
                out,
                "{inner}<geom name=\"{n}_shape\" type=\"box\" size=\"{}\" rgba=\"0.8 0.6 0.2 1\" {look}/>",
                nums(&equivalent_box(b))
            );
        }
    }
    for c in tree.children(i).collect::<Vec<_>>() {
        body(tree, c, depth + 1, out);
    }
    let _ = writeln!(out, "{ind}</body>");
}

/// The MJCF text of `tree`.
pub fn write(tree: &ExportTree, opts: &ExportOptions) -> String {
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    out.push_str(&comment("", &super::header(tree, opts, "MJCF (MuJoCo)")));
    let _ = writeln!(out, "<mujoco model=\"{}\">", attr(&tree.name));
    out.push_str(&comment(
        "  ",
        "inertiafromgeom=\"false\": mass and inertia come from the <inertial> elements only;\n\
         the geoms are pictures (no mass, no contact).",
    ));
    out.push_str("  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n");
    out.push_str(&comment(
        "  ",
        &format!(
            "Gravity: thesis +g e3 (e3 down) is -g z here (z up), g = {GRAVITY} m/s^2.\n\
             RK4 at the stated timestep (the slung checker python/mujoco_peer.py sets its own);\n\
             no contact, no air: the thesis model has neither."
        ),
    ));
    let _ = writeln!(
        out,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"RK4\" density=\"0\" viscosity=\"0\">",
        num(opts.timestep),
        num(-GRAVITY)
    );
    out.push_str("    <flag contact=\"disable\"/>\n  </option>\n");

    let rotors: Vec<&ExportBody> = tree
        .vehicles()
        .filter(|b| {
            matches!(
                b.role,
                BodyRole::Vehicle {
                    rotors: Some(_),
                    ..
                }
            )
        })
        .collect();
    if !rotors.is_empty() {
        out.push_str(&comment(
            "  ",
            "Rotor data of the slung model (thesis 2.1): rotors 1..4 on +x, -y, -x, +y at\n\
             arm_length d (sites <vehicle>_rotor1..4); thrust f_i along +z; reaction torque\n\
             (-1)^i c_tf f_i about b3 = -z. Thrust limits per rotor in N.",
        ));
        out.push_str("  <custom>\n");
        for b in &rotors {
            if let BodyRole::Vehicle {
                rotors: Some(r), ..
            } = &b.role
            {
                let n = attr(&b.name);
                for (key, v) in [
                    ("arm_length", r.arm_length),
                    ("torque_coefficient", r.torque_coefficient),
                    ("thrust_min", r.thrust_min),
                    ("thrust_max", r.thrust_max),
                ] {
                    let _ = writeln!(out, "    <numeric name=\"{n}_{key}\" data=\"{}\"/>", num(v));
                }
            }
        }
        out.push_str("  </custom>\n");
    }

    out.push_str("  <worldbody>\n");
    body(tree, 0, 2, &mut out);
    out.push_str("  </worldbody>\n");

    out.push_str(&comment(
        "  ",
        "Per vehicle, ctrl takes the thesis input directly: <vehicle>_f is the total thrust\n\
         f (N, along -b3 = +z), <vehicle>_M1..M3 the moment M (N m) in the thesis body frame\n\
         (b1 forward = x, b2 right = -y, b3 down = -z, hence the gear signs). Unlimited.",
    ));
    out.push_str("  <actuator>\n");
    for b in tree.vehicles() {
        let n = attr(&b.name);
        for (what, gear) in [
            ("f", "0 0 1 0 0 0"),
            ("M1", "0 0 0 1 0 0"),
            ("M2", "0 0 0 0 -1 0"),
            ("M3", "0 0 0 0 0 -1"),
        ] {
            let _ = writeln!(
                out,
                "    <general name=\"{n}_{what}\" site=\"{n}_wrench\" gear=\"{gear}\"/>"
            );
        }
    }
    out.push_str("  </actuator>\n");
    out.push_str("</mujoco>\n");
    out
}
