//! The URDF elements both writers write, each in one place: a vehicle file (thesis
//! Ch. 2–3, [`super::write_urdf`]) and an assembly file (Ch. 4,
//! [`super::write_assembly_urdf`]) are made of the same bodies (rigid bodies, cable
//! links), the same spherical joints and the same `<slung:rotors>`, and differ only in
//! how they are arranged (models/README.md). Numbers are written in Rust's shortest
//! round-trip form, so the loaders read back the very f64 that was written.

use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};
use slung_geometry::frames::convert_inertia;

use crate::urdf::THESIS_ROTOR_LAYOUT;
use crate::Rotors;

/// The XML declaration, the leading comment and the opening `<robot>` tag of a file: where
/// it comes from, the `notes` (one comment line each, already made comment-safe), a
/// `summary` line of the model and the `conventions` paragraph of its kind, which closes
/// the comment (models/README.md).
pub(super) fn header(
    s: &mut String,
    model_name: &str,
    notes: impl IntoIterator<Item = String>,
    summary: &str,
    conventions: &str,
) {
    s.push_str("<?xml version=\"1.0\"?>\n<!--\n");
    let _ = writeln!(
        s,
        "  {}: written by slung_models::generator.",
        comment_safe(model_name)
    );
    for line in notes {
        let _ = writeln!(s, "  {line}");
    }
    let _ = writeln!(s, "  {summary}");
    s.push_str(conventions);
    let _ = writeln!(s, "<robot name=\"{}\">", attr(model_name));
}

/// `<slung:rotors>` with the four rotors of the thesis layout, each line indented by
/// `indent` (the element sits in `<slung:vehicle>` at either depth).
pub(super) fn rotors(s: &mut String, indent: &str, r: &Rotors) {
    let _ = writeln!(
        s,
        "{indent}<slung:rotors arm_length=\"{}\" torque_coefficient=\"{}\" thrust_min=\"{}\" \
         thrust_max=\"{}\">",
        num(r.arm_length),
        num(r.torque_coefficient),
        num(r.thrust_min),
        num(r.thrust_max)
    );
    for (i, axis, spin) in THESIS_ROTOR_LAYOUT {
        let _ = writeln!(
            s,
            "{indent}  <slung:rotor index=\"{i}\" axis=\"{axis}\" spin=\"{spin}\"/>"
        );
    }
    let _ = writeln!(s, "{indent}</slung:rotors>");
}

/// A rigid body (a quadrotor, a payload) with its centre of mass at its frame origin;
/// `j` in the thesis body frame, written as T J T (the URDF body frame is z up).
pub(super) fn rigid_link(s: &mut String, name: &str, mass: f64, j: &Matrix3<f64>) {
    let j = convert_inertia(j);
    let _ = writeln!(s, "  <link name=\"{}\">", attr(name));
    s.push_str("    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n");
    let _ = writeln!(s, "      <mass value=\"{}\"/>", num(mass));
    let _ = writeln!(
        s,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
        num(j[(0, 0)]),
        num(j[(0, 1)]),
        num(j[(0, 2)]),
        num(j[(1, 1)]),
        num(j[(1, 2)]),
        num(j[(2, 2)])
    );
    s.push_str("    </inertial>\n  </link>\n");
}

/// A cable link: its mass on the link axis at `mass_z` in its frame (below the inboard
/// joint in a vehicle, above the payload-side joint in an assembly), its inertia
/// axisymmetric (perpendicular moment `inertia`, `axial_inertia` about the axis).
pub(super) fn cable_link(
    s: &mut String,
    name: &str,
    mass_z: f64,
    mass: f64,
    inertia: f64,
    axial_inertia: f64,
) {
    let _ = writeln!(s, "  <link name=\"{}\">", attr(name));
    s.push_str("    <inertial>\n");
    let _ = writeln!(
        s,
        "      <origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/>",
        num(mass_z)
    );
    let _ = writeln!(s, "      <mass value=\"{}\"/>", num(mass));
    let _ = writeln!(
        s,
        "      <inertia ixx=\"{0}\" ixy=\"0\" ixz=\"0\" iyy=\"{0}\" iyz=\"0\" izz=\"{1}\"/>",
        num(inertia),
        num(axial_inertia)
    );
    s.push_str("    </inertial>\n  </link>\n");
}

/// A spherical joint `name` from `parent` to `child`, at `origin` in the parent's URDF
/// frame, not rotated (cable frames are parallel to the root's at rest).
pub(super) fn spherical_joint(
    s: &mut String,
    name: &str,
    parent: &str,
    child: &str,
    origin: &Vector3<f64>,
) {
    let _ = writeln!(s, "  <joint name=\"{}\" type=\"spherical\">", attr(name));
    let _ = writeln!(s, "    <parent link=\"{}\"/>", attr(parent));
    let _ = writeln!(s, "    <child link=\"{}\"/>", attr(child));
    let _ = writeln!(
        s,
        "    <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        num(origin.x),
        num(origin.y),
        num(origin.z)
    );
    s.push_str("  </joint>\n");
}

/// A number in the shortest form that reads back to the same f64 (no "-0").
pub(super) fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:?}")
    }
}

/// A number for people: 10 significant digits (0.827, not 0.8270000000000001).
pub(super) fn rounded(v: f64) -> String {
    num(format!("{v:.9e}").parse().unwrap_or(v))
}

/// An attribute value, escaped.
pub(super) fn attr(v: &str) -> String {
    v.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Text that can sit inside an XML comment.
pub(super) fn comment_safe(v: &str) -> String {
    let mut s = v.replace("--", "- -");
    if s.ends_with('-') {
        s.push(' ');
    }
    s
}
