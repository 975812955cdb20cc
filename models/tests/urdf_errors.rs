//! Bad URDF files: one test per kind of problem. Each is a good file with one thing
//! broken, written to a temporary directory and loaded with `load_urdf`; the message must
//! name the file, the element (and its line where roxmltree knows it) and the problem,
//! and nothing may panic.

use std::path::PathBuf;

use slung_models::{load_urdf, ModelError, VehicleModel};

/// A quadrotor with a two-link cable (0.3 m rope point mass, 0.2 m to the payload).
const GOOD: &str = r#"<?xml version="1.0"?>
<robot name="test-vehicle">
  <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quad">
    <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_max="3.2">
      <slung:rotor index="1" axis="+x" spin="cw"/>
      <slung:rotor index="2" axis="-y" spin="ccw"/>
      <slung:rotor index="3" axis="-x" spin="cw"/>
      <slung:rotor index="4" axis="+y" spin="ccw"/>
    </slung:rotors>
  </slung:vehicle>
  <link name="quad">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
  <joint name="j1" type="spherical">
    <parent link="quad"/>
    <child link="rope"/>
    <origin xyz="0 0 0"/>
  </joint>
  <link name="rope">
    <inertial>
      <origin xyz="0 0 -0.3"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j2" type="spherical">
    <parent link="rope"/>
    <child link="payload"/>
    <origin xyz="0 0 -0.3"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
"#;

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("urdf-errors");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, text: &str) -> PathBuf {
    let p = dir().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load(name: &str, text: &str) -> Result<VehicleModel, ModelError> {
    load_urdf(&write(name, text))
}

/// GOOD with `from` (which must be there) replaced by `to`.
fn broken(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "the template has no {from:?}");
    GOOD.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    text[..at].matches('\n').count() + 1
}

/// Loads `text` as `name`, expects an error, checks that it names the file and contains
/// each of `parts`, and returns it.
fn error(name: &str, text: &str, parts: &[&str]) -> String {
    let e = load(name, text).expect_err("a bad file loaded").to_string();
    let path = dir().join(name).display().to_string();
    assert!(e.starts_with(&path), "{e}\n(does not name {path})");
    for p in parts {
        assert!(e.contains(p), "{e}\n(no {p:?})");
    }
    e
}

/// `path:LINE:` at the start of the message.
fn at_line(name: &str, line: usize) -> String {
    format!("{}:{line}:", dir().join(name).display())
}

#[test]
fn the_template_is_good() {
    let m = load("good.urdf", GOOD).unwrap();
    assert_eq!(m.name, "test-vehicle");
    assert_eq!(m.cable.len(), 2);
    assert_eq!((m.cable[0].length, m.cable[1].length), (0.3, 0.2));
    assert_eq!(m.analytic_limitation(), None);
}

#[test]
fn malformed_xml_names_the_line() {
    let text = broken("</link>\n  <joint name=\"j1\"", "\n  <joint name=\"j1\"");
    let e = error("malformed.urdf", &text, &["malformed XML"]);
    assert!(e.starts_with(&dir().join("malformed.urdf").display().to_string()));
    // roxmltree reports where the mismatch shows: some line after the opening.
    assert!(e.contains("malformed.urdf:"), "{e}");
}

#[test]
fn not_a_robot() {
    error(
        "not-robot.urdf",
        "<sdf version=\"1.6\"><model name=\"x\"/></sdf>",
        &["<sdf>", "must be <robot>"],
    );
}

#[test]
fn unreadable_file() {
    let e = load_urdf(&dir().join("does-not-exist.urdf"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("does-not-exist.urdf") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn missing_inertial_is_a_missing_mass() {
    let text = broken(
        r#"<link name="payload">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>"#,
        r#"<link name="payload"/>"#,
    );
    let e = error(
        "no-inertial.urdf",
        &text,
        &["link \"payload\"", "mass is missing"],
    );
    assert!(
        e.starts_with(&at_line(
            "no-inertial.urdf",
            line_of(&text, "<link name=\"payload\"")
        )),
        "{e}"
    );
}

#[test]
fn missing_mass_element() {
    let text = broken(r#"      <mass value="0.1"/>"#, "");
    error("no-mass.urdf", &text, &["link \"rope\"", "mass is missing"]);
}

#[test]
fn zero_mass() {
    let text = broken(r#"<mass value="0.2"/>"#, r#"<mass value="0"/>"#);
    let e = error(
        "zero-mass.urdf",
        &text,
        &["link \"payload\"", "mass must be positive, got 0"],
    );
    assert!(
        e.starts_with(&at_line(
            "zero-mass.urdf",
            line_of(&text, "<mass value=\"0\"")
        )),
        "{e}"
    );
}

#[test]
fn negative_mass() {
    let text = broken(r#"<mass value="0.5"/>"#, r#"<mass value="-0.5"/>"#);
    error(
        "negative-mass.urdf",
        &text,
        &["link \"quad\"", "mass must be positive, got -0.5"],
    );
}

#[test]
fn non_finite_mass() {
    for (i, v) in ["inf", "NaN", "-infinity"].iter().enumerate() {
        let text = broken(r#"<mass value="0.1"/>"#, &format!(r#"<mass value="{v}"/>"#));
        error(
            &format!("nonfinite-mass-{i}.urdf"),
            &text,
            &["link \"rope\"", "mass", "not a finite number"],
        );
    }
}

#[test]
fn non_numeric_mass() {
    let text = broken(r#"<mass value="0.1"/>"#, r#"<mass value="0.1kg"/>"#);
    error(
        "nonnumeric-mass.urdf",
        &text,
        &["link \"rope\"", "\"0.1kg\" is not a number"],
    );
}

#[test]
fn non_numeric_origin() {
    let text = broken(
        r#"<origin xyz="0 0 -0.2"/>"#,
        r#"<origin xyz="0 0 minus0.2"/>"#,
    );
    let e = error(
        "nonnumeric-origin.urdf",
        &text,
        &[
            "link \"payload\"",
            "inertial origin xyz",
            "\"minus0.2\" is not a number",
        ],
    );
    assert!(
        e.starts_with(&at_line(
            "nonnumeric-origin.urdf",
            line_of(&text, "minus0.2")
        )),
        "{e}"
    );
    // urdf-rs would silently drop the bad token; a count mismatch is caught too.
    let text = broken(r#"<origin xyz="0 0 -0.2"/>"#, r#"<origin xyz="0 -0.2"/>"#);
    error(
        "short-origin.urdf",
        &text,
        &["expected three numbers, found 2"],
    );
}

#[test]
fn non_numeric_inertia() {
    let text = broken(r#"izz="0.0105""#, r#"izz="big""#);
    error(
        "nonnumeric-inertia.urdf",
        &text,
        &["link \"quad\"", "izz", "\"big\" is not a number"],
    );
    let text = broken(r#" izz="0.0105""#, "");
    error(
        "missing-izz.urdf",
        &text,
        &["link \"quad\"", "izz is missing"],
    );
}

#[test]
fn inertia_not_positive_definite() {
    let text = broken(r#"ixx="0.00557" ixy="0""#, r#"ixx="0.00557" ixy="0.01""#);
    let e = error(
        "indefinite.urdf",
        &text,
        &["link \"quad\"", "inertia is not positive definite"],
    );
    assert!(
        e.starts_with(&at_line(
            "indefinite.urdf",
            line_of(&text, "<inertia ixx=\"0.00557\"")
        )),
        "{e}"
    );
    let text = broken(r#"ixx="0.00557" ixy="0""#, r#"ixx="-0.00557" ixy="0""#);
    error(
        "negative-moment.urdf",
        &text,
        &["link \"quad\"", "not positive definite"],
    );
}

#[test]
fn inertia_breaking_the_triangle_inequality() {
    let text = broken(r#"izz="0.0105""#, r#"izz="0.02""#);
    error(
        "triangle.urdf",
        &text,
        &["link \"quad\"", "triangle inequality"],
    );
    // A cable link too: izz > ixx + iyy.
    let text = broken(
        r#"<mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#,
        r#"<mass value="0.1"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="3e-6"/>"#,
    );
    error(
        "link-triangle.urdf",
        &text,
        &["link \"rope\"", "triangle inequality"],
    );
}

#[test]
fn cable_link_inertia_negative_or_not_axisymmetric() {
    let text = broken(
        r#"<mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#,
        r#"<mass value="0.1"/>
      <inertia ixx="-1e-6" ixy="0" ixz="0" iyy="-1e-6" iyz="0" izz="0"/>"#,
    );
    error(
        "link-negative.urdf",
        &text,
        &["link \"rope\"", "not positive semi-definite"],
    );
    let text = broken(
        r#"<mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#,
        r#"<mass value="0.1"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="0"/>"#,
    );
    error(
        "link-asymmetric.urdf",
        &text,
        &["link \"rope\"", "not symmetric about the link axis"],
    );
}

#[test]
fn joint_to_a_missing_parent() {
    let text = broken(r#"<parent link="rope"/>"#, r#"<parent link="rop"/>"#);
    let e = error(
        "missing-parent.urdf",
        &text,
        &["joint \"j2\"", "parent link \"rop\" does not exist"],
    );
    assert!(
        e.starts_with(&at_line(
            "missing-parent.urdf",
            line_of(&text, "<joint name=\"j2\"")
        )),
        "{e}"
    );
}

#[test]
fn joint_to_a_missing_child() {
    let text = broken(r#"<child link="payload"/>"#, r#"<child link="load"/>"#);
    error(
        "missing-child.urdf",
        &text,
        &["joint \"j2\"", "child link \"load\" does not exist"],
    );
}

#[test]
fn cycle() {
    // j1: quad → rope, j2: rope → payload, plus j3: payload → quad.
    let text = broken(
        "</robot>",
        r#"  <joint name="j3" type="spherical">
    <parent link="payload"/>
    <child link="quad"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
</robot>"#,
    );
    error("cycle.urdf", &text, &["cycle", "\"j3\""]);
    // A joint from a link to itself.
    let text = broken(r#"<child link="payload"/>"#, r#"<child link="rope"/>"#);
    error("self-loop.urdf", &text, &["cycle"]);
}

#[test]
fn several_roots() {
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
        "two-roots.urdf",
        &text,
        &["several root links", "\"quad\"", "\"stray\""],
    );
    assert!(
        e.starts_with(&at_line(
            "two-roots.urdf",
            line_of(&text, "<link name=\"stray\"")
        )),
        "{e}"
    );
}

#[test]
fn branching_tree() {
    let text = broken(
        "</robot>",
        r#"  <joint name="j3" type="spherical">
    <parent link="quad"/>
    <child link="second"/>
  </joint>
  <link name="second">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>"#,
    );
    error(
        "branch.urdf",
        &text,
        &["link \"quad\"", "2 child joints", "one chain"],
    );
}

#[test]
fn unsupported_joint_type() {
    let text = broken(
        r#"name="j2" type="spherical""#,
        r#"name="j2" type="revolute""#,
    );
    let e = error(
        "revolute.urdf",
        &text,
        &[
            "joint \"j2\"",
            "\"revolute\" is not supported",
            "\"spherical\"",
        ],
    );
    assert!(
        e.starts_with(&at_line(
            "revolute.urdf",
            line_of(&text, "type=\"revolute\"")
        )),
        "{e}"
    );
    let text = broken(r#"name="j2" type="spherical""#, r#"name="j2" type="ball""#);
    error(
        "ball.urdf",
        &text,
        &[
            "joint \"j2\"",
            "unknown joint type \"ball\"",
            "only supported joint type is \"spherical\"",
        ],
    );
}

#[test]
fn link_length_of_zero_between_joints() {
    let text = broken(
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3"/>"#,
        r#"<child link="payload"/>
    <origin xyz="0 0 0"/>"#,
    );
    error(
        "zero-length.urdf",
        &text,
        &["joint \"j2\"", "link length of zero", "\"rope\""],
    );
}

#[test]
fn link_length_of_zero_at_the_end() {
    let text = broken(r#"<origin xyz="0 0 -0.2"/>"#, r#"<origin xyz="0 0 0"/>"#);
    error(
        "zero-length-last.urdf",
        &text,
        &["link \"payload\"", "link length of zero"],
    );
}

#[test]
fn next_joint_off_the_link_axis_or_above_it() {
    let text = broken(
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3"/>"#,
        r#"<child link="payload"/>
    <origin xyz="0.1 0 -0.3"/>"#,
    );
    error("off-axis.urdf", &text, &["joint \"j2\"", "off the axis"]);
    let text = broken(
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3"/>"#,
        r#"<child link="payload"/>
    <origin xyz="0 0 0.3"/>"#,
    );
    error(
        "upward.urdf",
        &text,
        &["joint \"j2\"", "above the inboard joint"],
    );
}

#[test]
fn joint_rotation_is_rejected() {
    let text = broken(
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3"/>"#,
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3" rpy="0 0.1 0"/>"#,
    );
    error(
        "rotated-joint.urdf",
        &text,
        &["joint \"j2\"", "rpy", "must be \"0 0 0\""],
    );
}

#[test]
fn duplicate_names() {
    let text = broken(r#"<link name="payload">"#, r#"<link name="rope">"#);
    error(
        "duplicate.urdf",
        &text,
        &["link \"rope\"", "a second link with this name"],
    );
}

#[test]
fn extension_errors_name_the_element() {
    let text = broken(r#"index="2" axis="-y""#, r#"index="2" axis="+y""#);
    error(
        "layout.urdf",
        &text,
        &["<slung:rotor index=\"2\">", "not the thesis layout"],
    );
    let text = broken(
        r#"thrust_max="3.2""#,
        r#"thrust_max="3.2" thrust_maximum="4""#,
    );
    error(
        "typo.urdf",
        &text,
        &["<slung:rotors>", "unknown attribute \"thrust_maximum\""],
    );
    let text = broken(r#"thrust_max="3.2""#, r#"thrust_max="-1""#);
    error(
        "thrust.urdf",
        &text,
        &["<slung:rotors>", "thrust_max must be positive"],
    );
    let text = broken(
        r#"torque_coefficient="0.1056""#,
        r#"torque_coefficient="x""#,
    );
    error(
        "torque.urdf",
        &text,
        &[
            "<slung:rotors>",
            "torque_coefficient",
            "\"x\" is not a number",
        ],
    );
    let text = broken(r#"      <slung:rotor index="4" axis="+y" spin="ccw"/>"#, "");
    error(
        "three-rotors.urdf",
        &text,
        &["<slung:rotors>", "rotor 4 is missing"],
    );
    let text = broken(r#"link="quad">"#, r#"link="payload">"#);
    error(
        "vehicle-not-root.urdf",
        &text,
        &["<slung:vehicle>", "not the root"],
    );
    let text = broken("urn:slung:vehicle:1", "urn:slung:vehicle:2");
    error(
        "version.urdf",
        &text,
        &["unsupported slung extension namespace"],
    );
}

#[test]
fn models_the_analytic_plant_cannot_run_still_load() {
    // The last link as a rod of distributed mass: centre of mass halfway, length given.
    let text = broken(
        r#"</slung:rotors>"#,
        r#"</slung:rotors>
    <slung:cable_end link="payload" length="0.4"/>"#,
    )
    .replacen(
        r#"<origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#,
        r#"<origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0.002666666666666667" ixy="0" ixz="0" iyy="0.002666666666666667" iyz="0" izz="0"/>"#,
        1,
    );
    let m = load("rod.urdf", &text).unwrap_or_else(|e| panic!("{e}"));
    let last = &m.cable[1];
    assert_eq!((last.length, last.center_of_mass), (0.4, 0.2));
    let why = m.analytic_limitation().expect("a rod is not a point mass");
    assert!(
        why.contains("payload") && why.contains("centre of mass"),
        "{why}"
    );

    // An attachment point below the centre of mass (URDF z = −0.05 → thesis b₃ = +0.05).
    let text = broken(
        r#"<child link="rope"/>
    <origin xyz="0 0 0"/>"#,
        r#"<child link="rope"/>
    <origin xyz="0.02 0 -0.05"/>"#,
    );
    let m = load("offset.urdf", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        m.quadrotor.cable_attachment,
        nalgebra::Vector3::new(0.02, 0.0, 0.05)
    );
    let why = m.analytic_limitation().expect("an offset attachment");
    assert!(why.contains("attached"), "{why}");
}

#[test]
fn cable_end_must_name_the_last_link() {
    let text = broken(
        r#"</slung:rotors>"#,
        r#"</slung:rotors>
    <slung:cable_end link="rope" length="0.4"/>"#,
    );
    error(
        "cable-end.urdf",
        &text,
        &["<slung:cable_end>", "not the last link"],
    );
}

#[test]
fn inertial_rotation_is_applied_to_the_vehicle_inertia() {
    // diag(1, 2, 2.5)×10⁻² rotated by yaw = 90°: x and y swap.
    let text = broken(
        r#"<mass value="0.5"/>
      <inertia ixx="0.00557" ixy="0" ixz="0" iyy="0.00557" iyz="0" izz="0.0105"/>"#,
        r#"<origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>"#,
    );
    let m = load("rotated-inertia.urdf", &text).unwrap_or_else(|e| panic!("{e}"));
    let j = m.quadrotor.inertia;
    assert!(
        (j[(0, 0)] - 0.02).abs() < 1e-15 && (j[(1, 1)] - 0.01).abs() < 1e-15,
        "{j}"
    );
    assert!(j[(0, 1)].abs() < 1e-15, "{j}");
}
