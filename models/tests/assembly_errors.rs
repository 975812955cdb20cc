//! Bad assembly URDF files: one test per kind of problem. Each is a good two-vehicle file
//! with one thing broken; the message must name the file, the element (and its line where
//! it is known) and the problem, and nothing may panic.

use slung_models::{parse_assembly_urdf, ModelError, UrdfAssembly};

/// A payload with two cables: two links to `qa`, one link to `qb`.
const GOOD: &str = r#"<?xml version="1.0"?>
<robot name="two">
  <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="box">
    <slung:vehicle link="qa">
      <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_max="3.2">
        <slung:rotor index="1" axis="+x" spin="cw"/>
        <slung:rotor index="2" axis="-y" spin="ccw"/>
        <slung:rotor index="3" axis="-x" spin="cw"/>
        <slung:rotor index="4" axis="+y" spin="ccw"/>
      </slung:rotors>
    </slung:vehicle>
    <slung:vehicle link="qb"/>
  </slung:assembly>
  <link name="box">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <joint name="ja2" type="spherical">
    <parent link="box"/>
    <child link="a2"/>
    <origin xyz="0.3 0.4 0.1"/>
  </joint>
  <link name="a2">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="ja1" type="spherical">
    <parent link="a2"/>
    <child link="a1"/>
    <origin xyz="0 0 0.2"/>
  </joint>
  <link name="a1">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="jqa" type="spherical">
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
  <joint name="jb1" type="spherical">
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
    <parent link="b1"/>
    <child link="qb"/>
    <origin xyz="0 0 0.5"/>
  </joint>
  <link name="qb">
    <inertial>
      <mass value="0.8"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.011"/>
    </inertial>
  </link>
</robot>
"#;

const FILE: &str = "models/two.urdf";

fn load(text: &str) -> Result<UrdfAssembly, ModelError> {
    parse_assembly_urdf(text, FILE)
}

/// GOOD with `from` (which must be there) replaced by `to`.
fn broken(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "the template has no {from:?}");
    GOOD.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    text[..at].matches('\n').count() + 1
}

/// Loads `text`, expects an error naming the file and containing each of `parts`.
fn error(text: &str, parts: &[&str]) -> String {
    let e = load(text).expect_err("a bad file loaded").to_string();
    assert!(e.starts_with(FILE), "{e}\n(does not name {FILE})");
    for p in parts {
        assert!(e.contains(p), "{e}\n(no {p:?})");
    }
    e
}

fn at_line(text: &str, needle: &str) -> String {
    format!("{FILE}:{}:", line_of(text, needle))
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
    let text = broken(
        "</robot>",
        r#"  <link name="stray">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>"#,
    );
    let e = error(
        &text,
        &["several root links", "\"box\"", "\"stray\"", "payload"],
    );
    assert!(
        e.starts_with(&at_line(&text, "<link name=\"stray\"")),
        "{e}"
    );
}

#[test]
fn cycle() {
    // A joint from the second vehicle back into the payload closes a loop.
    let text = broken(
        "</robot>",
        r#"  <joint name="jloop" type="spherical">
    <parent link="qb"/>
    <child link="box"/>
  </joint>
</robot>"#,
    );
    error(&text, &["cycle", "\"jloop\""]);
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
    let text = broken(
        r#"    <slung:vehicle link="qb"/>
"#,
        "",
    );
    error(&text, &["link \"qb\"", "no <slung:vehicle link=\"qb\">"]);
}

#[test]
fn a_vehicle_entry_that_is_not_a_cable_end() {
    let text = broken(
        r#"<slung:vehicle link="qb"/>"#,
        r#"<slung:vehicle link="a1"/>"#,
    );
    error(
        &text,
        &["<slung:vehicle>", "\"a1\" is not the end of a cable"],
    );
    let text = broken(
        r#"<slung:vehicle link="qb"/>"#,
        r#"<slung:vehicle link="qc"/>"#,
    );
    error(&text, &["\"qc\" does not exist"]);
}

#[test]
fn non_spherical_joint() {
    let text = broken(
        r#"name="ja1" type="spherical""#,
        r#"name="ja1" type="fixed""#,
    );
    let e = error(
        &text,
        &["joint \"ja1\"", "\"fixed\" is not supported", "spherical"],
    );
    assert!(e.starts_with(&at_line(&text, "<joint name=\"ja1\"")), "{e}");
}

#[test]
fn a_quadrotor_directly_on_the_payload() {
    // Drop b1: qb hangs from the box itself.
    let text = broken(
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
    );
    let e = error(
        &text,
        &["joint \"jqb\"", "directly to the payload", "\"qb\""],
    );
    assert!(e.starts_with(&at_line(&text, "<joint name=\"jqb\"")), "{e}");
}

#[test]
fn a_branching_cable() {
    let text = broken(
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
    );
    error(
        &text,
        &["link \"a2\"", "2 child joints", "one chain of links"],
    );
}

#[test]
fn payload_that_is_not_the_root() {
    let text = broken(r#"payload="box""#, r#"payload="a2""#);
    error(
        &text,
        &[
            "<slung:assembly>",
            "payload=\"a2\" is not the root",
            "\"box\"",
        ],
    );
}

#[test]
fn quadrotor_joined_off_its_centre_of_mass() {
    let text = broken(
        r#"    <inertial>
      <mass value="0.8"/>"#,
        r#"    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.8"/>"#,
    );
    error(
        &text,
        &["link \"qb\"", "at its centre of mass", "xyz=\"0 0 0\""],
    );
}

#[test]
fn link_joints_below_or_at_the_payload_side_joint() {
    let text = broken(r#"<origin xyz="0 0 0.2"/>"#, r#"<origin xyz="0 0 -0.2"/>"#);
    error(
        &text,
        &[
            "joint \"ja1\"",
            "below the payload-side joint",
            "(0, 0, +l)",
        ],
    );
    let text = broken(r#"<origin xyz="0 0 0.2"/>"#, r#"<origin xyz="0 0 0"/>"#);
    error(&text, &["joint \"ja1\"", "link length of zero"]);
    let text = broken(r#"<origin xyz="0 0 0.2"/>"#, r#"<origin xyz="0.1 0 0.2"/>"#);
    error(&text, &["joint \"ja1\"", "off the axis"]);
}

#[test]
fn link_mass_outside_the_link() {
    let text = broken(
        r#"    <inertial>
      <mass value="0.03"/>"#,
        r#"    <inertial>
      <origin xyz="0 0 0.7"/>
      <mass value="0.03"/>"#,
    );
    error(&text, &["link \"b1\"", "outside the link"]);
}

#[test]
fn extension_mistakes() {
    let no_ext: String = GOOD
        .lines()
        .filter(|l| !l.contains("slung:"))
        .map(|l| format!("{l}\n"))
        .collect();
    error(&no_ext, &["<robot>", "no <slung:assembly"]);
    let text = broken(r#"payload="box""#, r#"payload="box" frame="up""#);
    error(&text, &["<slung:assembly>", "unknown attribute \"frame\""]);
    let text = broken(
        r#"    <slung:vehicle link="qb"/>"#,
        r#"    <slung:vehicle link="qb"><slung:cable_end link="b1" length="0.5"/></slung:vehicle>"#,
    );
    error(&text, &["<slung:cable_end>", "not used in an assembly"]);
    let text = broken(
        r#"    <slung:vehicle link="qb"/>"#,
        r#"    <slung:vehicle link="qb"/>
    <slung:vehicle link="qb"/>"#,
    );
    error(&text, &["a second entry"]);
    let text = broken(
        "</robot>",
        r#"  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="qa"/>
</robot>"#,
    );
    error(&text, &["<slung:vehicle>", "inside <slung:assembly>"]);
}

#[test]
fn payload_inertia_must_be_a_rigid_body() {
    let text = broken(
        r#"<inertia ixx="0.03" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>"#,
        r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.04"/>"#,
    );
    error(&text, &["link \"box\"", "triangle inequality"]);
}

#[test]
fn duplicate_names_and_bad_numbers() {
    let text = broken(r#"<mass value="0.02"/>"#, r#"<mass value="-0.02"/>"#);
    error(&text, &["link \"a1\"", "mass must be positive"]);
    let text = broken(
        r#"<origin xyz="0.3 0.4 0.1"/>"#,
        r#"<origin xyz="0.3 0.4"/>"#,
    );
    error(&text, &["joint \"ja2\"", "three numbers"]);
}
