//! Bad assembly URDF files: one test per kind of problem. Each is a good two-vehicle file
//! with one thing broken; the message must name the file, the element (and its line where
//! it is known) and the problem, and nothing may panic.

mod common;

use slung_models::{parse_assembly_urdf, ModelError, UrdfAssembly};

/// A payload with two cables: two links to `qa`, one link to `qb`.
const GOOD: &str = include_str!("data/good-assembly.urdf");

const FILE: &str = "models/two.urdf";

fn load(text: &str) -> Result<UrdfAssembly, ModelError> {
    parse_assembly_urdf(text, FILE)
}

/// GOOD with `from` (which must be there) replaced by `to`.
fn broken(from: &str, to: &str) -> String {
    common::broken(GOOD, from, to)
}

/// Loads `text`, expects an error naming the file and containing each of `parts`.
fn error(text: &str, parts: &[&str]) -> String {
    common::expect_error(load(text), FILE, parts)
}

/// Each case: GOOD with `from` replaced by `to` must fail with a message containing each
/// of `parts`.
fn rejects(cases: &[(&str, &str, &[&str])]) {
    for &(from, to, parts) in cases {
        error(&broken(from, to), parts);
    }
}

/// [`rejects`] for one case whose message must also start at the line of `at` in the
/// broken file.
fn rejects_at(from: &str, to: &str, parts: &[&str], at: &str) {
    let text = broken(from, to);
    let e = error(&text, parts);
    common::assert_at(&e, FILE, &text, at);
}

#[test]
fn the_template_is_good_and_in_the_thesis_frame() {
    let a = load(GOOD).unwrap();
    let m = &a.model;
    assert_eq!(m.payload.name, "box");
    assert_eq!(m.vehicle_count(), 2);
    // Cable order is vehicle → payload: a1 (next to qa) first, then a2 (at the box).
    let names: Vec<&str> = m.carriers[0]
        .cable
        .iter()
        .map(|l| l.name.as_str())
        .collect();
    assert_eq!(names, ["a1", "a2"]);
    assert_eq!(
        (m.carriers[0].cable[0].length, m.carriers[0].cable[1].length),
        (0.3, 0.2)
    );
    assert_eq!(
        m.carriers[0].attachment,
        nalgebra::Vector3::new(0.3, -0.4, -0.1)
    );
    assert_eq!(
        m.carriers[1].attachment,
        nalgebra::Vector3::new(-0.3, 0.4, -0.1)
    );
    assert!(m.carriers[0].quadrotor.rotors.is_some());
    assert!(m.carriers[1].quadrotor.rotors.is_none());
    assert_eq!(a.cable_joints, [vec!["ja1", "ja2"], vec!["jb1"]]);
    assert_eq!(a.vehicle_joints, ["jqa", "jqb"]);
    assert_eq!(m.analytic_limitation(), None);
}

#[test]
fn two_roots() {
    rejects_at(
        "</robot>",
        common::STRAY_ROOT,
        &["several root links", "\"box\"", "\"stray\"", "payload"],
        "<link name=\"stray\"",
    );
}

#[test]
fn cycle() {
    // A joint from the second vehicle back into the payload closes a loop.
    rejects(&[(
        "</robot>",
        r#"  <joint name="jloop" type="spherical">
    <parent link="qb"/>
    <child link="box"/>
  </joint>
</robot>"#,
        &["cycle", "\"jloop\""],
    )]);
}

#[test]
fn a_cable_ending_nowhere() {
    // The first cable stops at its link a1: no quadrotor above it.
    let text = broken(
        r#"  <joint name="jqa" type="spherical">
    <parent link="a1"/>
    <child link="qa"/>
    <origin xyz="0 0 0.3"/>
  </joint>
  <link name="qa">
    <inertial>
      <mass value="0.755"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
"#,
        "",
    );
    let start = text.find("<slung:vehicle link=\"qa\">").unwrap();
    let end = text.find("<slung:vehicle link=\"qb\"/>").unwrap();
    let text = format!("{}{}", &text[..start], &text[end..]);
    let e = error(
        &text,
        &[
            "link \"a1\"",
            "\"ja2\"",
            "point mass",
            "must end at a quadrotor",
        ],
    );
    let a1 = text.find("<link name=\"a1\">").unwrap();
    let inertia = a1 + text[a1..].find("<inertia ").unwrap();
    let line = text[..inertia].matches('\n').count() + 1;
    assert!(e.starts_with(&format!("{FILE}:{line}:")), "{e}");
}

#[test]
fn a_cable_ending_at_a_link_the_extension_does_not_name() {
    rejects(&[(
        r#"    <slung:vehicle link="qb"/>
"#,
        "",
        &["link \"qb\"", "no <slung:vehicle link=\"qb\">"],
    )]);
}

#[test]
fn a_vehicle_entry_that_is_not_a_cable_end() {
    rejects(&[
        (
            r#"<slung:vehicle link="qb"/>"#,
            r#"<slung:vehicle link="a1"/>"#,
            &["<slung:vehicle>", "\"a1\" is not the end of a cable"],
        ),
        (
            r#"<slung:vehicle link="qb"/>"#,
            r#"<slung:vehicle link="qc"/>"#,
            &["\"qc\" does not exist"],
        ),
    ]);
}

#[test]
fn non_spherical_joint() {
    rejects_at(
        r#"name="ja1" type="spherical""#,
        r#"name="ja1" type="fixed""#,
        &["joint \"ja1\"", "\"fixed\" is not supported", "spherical"],
        "<joint name=\"ja1\"",
    );
}

#[test]
fn a_quadrotor_directly_on_the_payload() {
    // Drop b1: qb hangs from the box itself.
    rejects_at(
        r#"  <joint name="jb1" type="spherical">
    <parent link="box"/>
    <child link="b1"/>
    <origin xyz="-0.3 -0.4 0.1"/>
  </joint>
  <link name="b1">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="jqb" type="spherical">
    <parent link="b1"/>"#,
        r#"  <joint name="jqb" type="spherical">
    <parent link="box"/>"#,
        &["joint \"jqb\"", "directly to the payload", "\"qb\""],
        "<joint name=\"jqb\"",
    );
}

#[test]
fn a_branching_cable() {
    rejects(&[(
        "</robot>",
        r#"  <joint name="jx" type="spherical">
    <parent link="a2"/>
    <child link="extra"/>
    <origin xyz="0 0 0.2"/>
  </joint>
  <link name="extra">
    <inertial>
      <mass value="0.7"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>"#,
        &["link \"a2\"", "2 child joints", "one chain of links"],
    )]);
}

#[test]
fn payload_that_is_not_the_root() {
    rejects(&[(
        r#"payload="box""#,
        r#"payload="a2""#,
        &[
            "<slung:assembly>",
            "payload=\"a2\" is not the root",
            "\"box\"",
        ],
    )]);
}

#[test]
fn quadrotor_joined_off_its_centre_of_mass() {
    rejects(&[(
        r#"    <inertial>
      <mass value="0.8"/>"#,
        r#"    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.8"/>"#,
        &["link \"qb\"", "at its centre of mass", "xyz=\"0 0 0\""],
    )]);
}

#[test]
fn link_joints_below_or_at_the_payload_side_joint() {
    let ja1 = r#"<origin xyz="0 0 0.2"/>"#;
    rejects(&[
        (
            ja1,
            r#"<origin xyz="0 0 -0.2"/>"#,
            &[
                "joint \"ja1\"",
                "below the payload-side joint",
                "(0, 0, +l)",
            ],
        ),
        (
            ja1,
            r#"<origin xyz="0 0 0"/>"#,
            &["joint \"ja1\"", "link length of zero"],
        ),
        (
            ja1,
            r#"<origin xyz="0.1 0 0.2"/>"#,
            &["joint \"ja1\"", "off the axis"],
        ),
    ]);
}

#[test]
fn link_mass_outside_the_link() {
    rejects(&[(
        r#"    <inertial>
      <mass value="0.03"/>"#,
        r#"    <inertial>
      <origin xyz="0 0 0.7"/>
      <mass value="0.03"/>"#,
        &["link \"b1\"", "outside the link"],
    )]);
}

#[test]
fn extension_mistakes() {
    let no_ext: String = GOOD
        .lines()
        .filter(|l| !l.contains("slung:"))
        .map(|l| format!("{l}\n"))
        .collect();
    error(&no_ext, &["<robot>", "no <slung:assembly"]);
    let qb = r#"    <slung:vehicle link="qb"/>"#;
    rejects(&[
        (
            r#"payload="box""#,
            r#"payload="box" frame="up""#,
            &["<slung:assembly>", "unknown attribute \"frame\""],
        ),
        (
            qb,
            r#"    <slung:vehicle link="qb"><slung:cable_end link="b1" length="0.5"/></slung:vehicle>"#,
            &["<slung:cable_end>", "not used in an assembly"],
        ),
        (
            qb,
            r#"    <slung:vehicle link="qb"/>
    <slung:vehicle link="qb"/>"#,
            &["a second entry"],
        ),
        (
            "</robot>",
            r#"  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="qa"/>
</robot>"#,
            &["<slung:vehicle>", "inside <slung:assembly>"],
        ),
    ]);
}

#[test]
fn payload_inertia_must_be_a_rigid_body() {
    rejects(&[(
        r#"<inertia ixx="0.03" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>"#,
        r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.04"/>"#,
        &["link \"box\"", "triangle inequality"],
    )]);
}

#[test]
fn duplicate_names_and_bad_numbers() {
    rejects(&[
        (
            r#"<mass value="0.02"/>"#,
            r#"<mass value="-0.02"/>"#,
            &["link \"a1\"", "mass must be positive"],
        ),
        (
            r#"<origin xyz="0.3 0.4 0.1"/>"#,
            r#"<origin xyz="0.3 0.4"/>"#,
            &["joint \"ja2\"", "three numbers"],
        ),
    ]);
}
