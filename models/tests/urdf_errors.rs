//! Bad URDF files: one test per kind of problem. Each is a good file with one thing
//! broken, written to a temporary directory and loaded with `load_urdf`; the message must
//! name the file, the element (and its line where roxmltree knows it) and the problem,
//! and nothing may panic.

mod common;

use std::path::PathBuf;

use slung_models::{load_urdf, ModelError, VehicleModel};

/// A quadrotor with a two-link cable (0.3 m rope point mass, 0.2 m to the payload).
const GOOD: &str = include_str!("data/good-vehicle.urdf");

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("urdf-errors");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn path(name: &str) -> String {
    dir().join(name).display().to_string()
}

fn load(name: &str, text: &str) -> Result<VehicleModel, ModelError> {
    let p = dir().join(name);
    std::fs::write(&p, text).unwrap();
    load_urdf(&p)
}

/// GOOD with `from` (which must be there) replaced by `to`.
fn broken(from: &str, to: &str) -> String {
    common::broken(GOOD, from, to)
}

/// Loads `text` as `name`, expects an error, checks that it names the file and contains
/// each of `parts`, and returns it.
fn error(name: &str, text: &str, parts: &[&str]) -> String {
    common::expect_error(load(name, text), &path(name), parts)
}

/// Each case: GOOD with `from` replaced by `to`, written as `name`, must fail with a
/// message containing each of `parts`.
fn rejects(cases: &[(&str, &str, &str, &[&str])]) {
    for &(name, from, to, parts) in cases {
        error(name, &broken(from, to), parts);
    }
}

/// [`rejects`] for one case whose message must also start at the line of `at` in the
/// broken file.
fn rejects_at(name: &str, from: &str, to: &str, parts: &[&str], at: &str) {
    let text = broken(from, to);
    let e = error(name, &text, parts);
    common::assert_at(&e, &path(name), &text, at);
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
    assert!(e.starts_with(&path("malformed.urdf")));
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
    rejects_at(
        "no-inertial.urdf",
        r#"<link name="payload">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>"#,
        r#"<link name="payload"/>"#,
        &["link \"payload\"", "mass is missing"],
        "<link name=\"payload\"",
    );
}

#[test]
fn missing_mass_element() {
    rejects(&[(
        "no-mass.urdf",
        r#"      <mass value="0.1"/>"#,
        "",
        &["link \"rope\"", "mass is missing"],
    )]);
}

#[test]
fn zero_mass() {
    rejects_at(
        "zero-mass.urdf",
        r#"<mass value="0.2"/>"#,
        r#"<mass value="0"/>"#,
        &["link \"payload\"", "mass must be positive, got 0"],
        "<mass value=\"0\"",
    );
}

#[test]
fn negative_mass() {
    rejects(&[(
        "negative-mass.urdf",
        r#"<mass value="0.5"/>"#,
        r#"<mass value="-0.5"/>"#,
        &["link \"quad\"", "mass must be positive, got -0.5"],
    )]);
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
fn huge_numbers_are_refused() {
    // Finite, but past what the plants can multiply: 1e300 kg overflows the first step.
    rejects(&[
        (
            "huge-mass.urdf",
            r#"<mass value="0.1"/>"#,
            r#"<mass value="1e300"/>"#,
            &["link \"rope\"", "mass", "1e300 is beyond ±1e15"],
        ),
        (
            "huge-origin.urdf",
            r#"<mass value="0.1"/>"#,
            r#"<mass value="1e16"/>"#,
            &["link \"rope\"", "mass", "1e16 is beyond"],
        ),
    ]);
}

#[test]
fn non_numeric_mass() {
    rejects(&[(
        "nonnumeric-mass.urdf",
        r#"<mass value="0.1"/>"#,
        r#"<mass value="0.1kg"/>"#,
        &["link \"rope\"", "\"0.1kg\" is not a number"],
    )]);
}

#[test]
fn non_numeric_origin() {
    rejects_at(
        "nonnumeric-origin.urdf",
        r#"<origin xyz="0 0 -0.2"/>"#,
        r#"<origin xyz="0 0 minus0.2"/>"#,
        &[
            "link \"payload\"",
            "inertial origin xyz",
            "\"minus0.2\" is not a number",
        ],
        "minus0.2",
    );
    // urdf-rs would silently drop the bad token; a count mismatch is caught too.
    rejects(&[(
        "short-origin.urdf",
        r#"<origin xyz="0 0 -0.2"/>"#,
        r#"<origin xyz="0 -0.2"/>"#,
        &["expected three numbers, found 2"],
    )]);
}

#[test]
fn non_numeric_inertia() {
    rejects(&[
        (
            "nonnumeric-inertia.urdf",
            r#"izz="0.0105""#,
            r#"izz="big""#,
            &["link \"quad\"", "izz", "\"big\" is not a number"],
        ),
        (
            "missing-izz.urdf",
            r#" izz="0.0105""#,
            "",
            &["link \"quad\"", "izz is missing"],
        ),
    ]);
}

#[test]
fn inertia_not_positive_definite() {
    rejects_at(
        "indefinite.urdf",
        r#"ixx="0.00557" ixy="0""#,
        r#"ixx="0.00557" ixy="0.01""#,
        &["link \"quad\"", "inertia is not positive definite"],
        "<inertia ixx=\"0.00557\"",
    );
    rejects(&[(
        "negative-moment.urdf",
        r#"ixx="0.00557" ixy="0""#,
        r#"ixx="-0.00557" ixy="0""#,
        &["link \"quad\"", "not positive definite"],
    )]);
}

/// The rope's point-mass inertia, which the cable-link cases replace.
const ROPE_INERTIA: &str = r#"<mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#;

#[test]
fn inertia_breaking_the_triangle_inequality() {
    rejects(&[
        (
            "triangle.urdf",
            r#"izz="0.0105""#,
            r#"izz="0.02""#,
            &["link \"quad\"", "triangle inequality"],
        ),
        // A cable link too: izz > ixx + iyy.
        (
            "link-triangle.urdf",
            ROPE_INERTIA,
            r#"<mass value="0.1"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="3e-6"/>"#,
            &["link \"rope\"", "triangle inequality"],
        ),
    ]);
}

#[test]
fn cable_link_inertia_negative_or_not_axisymmetric() {
    rejects(&[
        (
            "link-negative.urdf",
            ROPE_INERTIA,
            r#"<mass value="0.1"/>
      <inertia ixx="-1e-6" ixy="0" ixz="0" iyy="-1e-6" iyz="0" izz="0"/>"#,
            &["link \"rope\"", "not positive semi-definite"],
        ),
        (
            "link-asymmetric.urdf",
            ROPE_INERTIA,
            r#"<mass value="0.1"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="0"/>"#,
            &["link \"rope\"", "not symmetric about the link axis"],
        ),
    ]);
}

#[test]
fn joint_to_a_missing_parent() {
    rejects_at(
        "missing-parent.urdf",
        r#"<parent link="rope"/>"#,
        r#"<parent link="rop"/>"#,
        &["joint \"j2\"", "parent link \"rop\" does not exist"],
        "<joint name=\"j2\"",
    );
}

#[test]
fn joint_to_a_missing_child() {
    rejects(&[(
        "missing-child.urdf",
        r#"<child link="payload"/>"#,
        r#"<child link="load"/>"#,
        &["joint \"j2\"", "child link \"load\" does not exist"],
    )]);
}

#[test]
fn cycle() {
    rejects(&[
        // j1: quad → rope, j2: rope → payload, plus j3: payload → quad.
        (
            "cycle.urdf",
            "</robot>",
            r#"  <joint name="j3" type="spherical">
    <parent link="payload"/>
    <child link="quad"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
</robot>"#,
            &["cycle", "\"j3\""],
        ),
        // A joint from a link to itself.
        (
            "self-loop.urdf",
            r#"<child link="payload"/>"#,
            r#"<child link="rope"/>"#,
            &["cycle"],
        ),
    ]);
}

#[test]
fn several_roots() {
    rejects_at(
        "two-roots.urdf",
        "</robot>",
        common::STRAY_ROOT,
        &["several root links", "\"quad\"", "\"stray\""],
        "<link name=\"stray\"",
    );
}

#[test]
fn branching_tree() {
    rejects(&[(
        "branch.urdf",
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
        &[
            "link \"quad\"",
            "2 child joints",
            "one chain",
            // The shape of an assembly without its marker.
            "<slung:assembly>",
        ],
    )]);
}

#[test]
fn unsupported_joint_type() {
    rejects_at(
        "revolute.urdf",
        r#"name="j2" type="spherical""#,
        r#"name="j2" type="revolute""#,
        &[
            "joint \"j2\"",
            "\"revolute\" is not supported",
            "\"spherical\"",
        ],
        "type=\"revolute\"",
    );
    rejects(&[(
        "ball.urdf",
        r#"name="j2" type="spherical""#,
        r#"name="j2" type="ball""#,
        &[
            "joint \"j2\"",
            "unknown joint type \"ball\"",
            "only supported joint type is \"spherical\"",
        ],
    )]);
}

/// The joint below the rope, which the length cases move.
const J2_ORIGIN: &str = r#"<child link="payload"/>
    <origin xyz="0 0 -0.3"/>"#;

#[test]
fn link_length_of_zero_between_joints() {
    rejects(&[(
        "zero-length.urdf",
        J2_ORIGIN,
        r#"<child link="payload"/>
    <origin xyz="0 0 0"/>"#,
        &["joint \"j2\"", "link length of zero", "\"rope\""],
    )]);
}

#[test]
fn link_length_of_zero_at_the_end() {
    rejects(&[(
        "zero-length-last.urdf",
        r#"<origin xyz="0 0 -0.2"/>"#,
        r#"<origin xyz="0 0 0"/>"#,
        &["link \"payload\"", "link length of zero"],
    )]);
}

#[test]
fn next_joint_off_the_link_axis_or_above_it() {
    rejects(&[
        (
            "off-axis.urdf",
            J2_ORIGIN,
            r#"<child link="payload"/>
    <origin xyz="0.1 0 -0.3"/>"#,
            &["joint \"j2\"", "off the axis"],
        ),
        (
            "upward.urdf",
            J2_ORIGIN,
            r#"<child link="payload"/>
    <origin xyz="0 0 0.3"/>"#,
            &["joint \"j2\"", "above the inboard joint"],
        ),
    ]);
}

#[test]
fn joint_rotation_is_rejected() {
    rejects(&[(
        "rotated-joint.urdf",
        J2_ORIGIN,
        r#"<child link="payload"/>
    <origin xyz="0 0 -0.3" rpy="0 0.1 0"/>"#,
        &["joint \"j2\"", "rpy", "must be \"0 0 0\""],
    )]);
}

#[test]
fn duplicate_names() {
    rejects(&[(
        "duplicate.urdf",
        r#"<link name="payload">"#,
        r#"<link name="rope">"#,
        &["link \"rope\"", "a second link with this name"],
    )]);
}

#[test]
fn extension_errors_name_the_element() {
    rejects(&[
        (
            "layout.urdf",
            r#"index="2" axis="-y""#,
            r#"index="2" axis="+y""#,
            &["<slung:rotor index=\"2\">", "not the thesis layout"],
        ),
        (
            "typo.urdf",
            r#"thrust_max="3.2""#,
            r#"thrust_max="3.2" thrust_maximum="4""#,
            &["<slung:rotors>", "unknown attribute \"thrust_maximum\""],
        ),
        (
            "thrust.urdf",
            r#"thrust_max="3.2""#,
            r#"thrust_max="-1""#,
            &["<slung:rotors>", "thrust_max must be positive"],
        ),
        (
            "torque.urdf",
            r#"torque_coefficient="0.1056""#,
            r#"torque_coefficient="x""#,
            &[
                "<slung:rotors>",
                "torque_coefficient",
                "\"x\" is not a number",
            ],
        ),
        (
            "three-rotors.urdf",
            r#"      <slung:rotor index="4" axis="+y" spin="ccw"/>"#,
            "",
            &["<slung:rotors>", "rotor 4 is missing"],
        ),
        (
            "vehicle-not-root.urdf",
            r#"link="quad">"#,
            r#"link="payload">"#,
            &["<slung:vehicle>", "not the root"],
        ),
        (
            "version.urdf",
            "urn:slung:vehicle:1",
            "urn:slung:vehicle:2",
            &["unsupported slung extension namespace"],
        ),
    ]);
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
    rejects(&[(
        "cable-end.urdf",
        r#"</slung:rotors>"#,
        r#"</slung:rotors>
    <slung:cable_end link="rope" length="0.4"/>"#,
        &["<slung:cable_end>", "not the last link"],
    )]);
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
