//! The shipped URDF files: every one loads, the thesis values come through in the thesis
//! frame, and the generator writes the same vehicles.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use slung_models::generator::{write_urdf, LinkSpec, VehicleSpec};
use slung_models::thesis::ThesisVehicle;
use slung_models::{
    load_urdf, parse_urdf, read_assembly_urdf, read_urdf, urdf_kind, UrdfKind, VehicleModel,
    GRAVITY,
};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn shipped(name: &str) -> VehicleModel {
    load_urdf(&models_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_urdf_in_models_loads_and_validates() {
    let mut seen = 0;
    for entry in std::fs::read_dir(models_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("urdf") {
            continue;
        }
        match urdf_kind(&path).unwrap_or_else(|e| panic!("{e}")) {
            UrdfKind::Vehicle => {
                let v = read_urdf(&path).unwrap_or_else(|e| panic!("{e}"));
                v.model.validate().unwrap();
                assert!(v.has_extension, "{}: no <slung:vehicle>", path.display());
                assert_eq!(v.joints.len(), v.model.link_count());
            }
            UrdfKind::Assembly => {
                let a = read_assembly_urdf(&path).unwrap_or_else(|e| panic!("{e}"));
                a.model.validate().unwrap();
                assert_eq!(a.vehicle_joints.len(), a.model.vehicle_count());
            }
        }
        seen += 1;
    }
    assert!(seen >= 6, "found only {seen} URDF files in models/");
}

#[test]
fn ch2_file_has_the_thesis_values() {
    let m = shipped("ch2-quadrotor.urdf");
    assert_eq!(m.name, "ch2-quadrotor");
    assert_eq!(m.quadrotor.name, "quadrotor");
    assert_eq!(m.quadrotor.mass, 0.755);
    assert!(m.cable.is_empty());
    let r = m.quadrotor.rotors.as_ref().unwrap();
    assert_eq!(
        (
            r.arm_length,
            r.torque_coefficient,
            r.thrust_min,
            r.thrust_max
        ),
        (0.169, 0.1056, 0.0, 3.2)
    );
    assert_eq!(m.analytic_limitation(), None);
    // The same matrix as the thesis preset (mean of the printed pairs), bit for bit.
    assert_eq!(m.quadrotor.inertia, ThesisVehicle::Ch2.quadrotor().inertia);
}

/// A URDF ixy (z-up body frame) maps to the thesis J as T J T, T = diag(1, −1, −1): the
/// products with x change sign, iyz does not.
#[test]
fn ch2_inertia_conversion_keeps_the_sign_conventions() {
    let m = shipped("ch2-quadrotor.urdf");
    let j = m.quadrotor.inertia;
    // The file has ixy = −0.061785e-2, ixz = +0.02506e-2, iyz = +0.010085e-2.
    assert_eq!(j[(0, 1)], 0.061785e-2);
    assert_eq!(j[(1, 0)], 0.061785e-2);
    assert_eq!(j[(0, 2)], -0.02506e-2);
    assert_eq!(j[(2, 0)], -0.02506e-2);
    assert_eq!(j[(1, 2)], 0.010085e-2);
    assert_eq!(j[(2, 1)], 0.010085e-2);
    assert_eq!(
        Vector3::new(j[(0, 0)], j[(1, 1)], j[(2, 2)]),
        Vector3::new(5.5711e-2, 5.5757e-2, 1.05053e-2)
    );
    // And the same as T J_urdf T computed independently.
    let t = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    let j_urdf = Matrix3::new(
        5.5711e-2,
        -0.061785e-2,
        0.02506e-2,
        -0.061785e-2,
        5.5757e-2,
        0.010085e-2,
        0.02506e-2,
        0.010085e-2,
        1.05053e-2,
    );
    assert_eq!(t * j_urdf * t, j);
}

#[test]
fn ch3_file_is_the_five_link_vehicle() {
    let m = shipped("ch3-five-link.urdf");
    assert_eq!(m.quadrotor.mass, 0.5);
    assert_eq!(
        m.quadrotor.inertia,
        Matrix3::from_diagonal(&Vector3::new(0.557e-2, 0.557e-2, 1.05e-2))
    );
    assert!(m.quadrotor.rotors.is_none());
    let names: Vec<&str> = m.cable.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["link1", "link2", "link3", "link4", "payload"]);
    for l in &m.cable {
        assert_eq!((l.mass, l.length, l.center_of_mass), (0.1, 0.1, 0.1));
        assert_eq!((l.inertia, l.axial_inertia), (0.0, 0.0));
    }
    assert!((m.total_mass() - 1.0).abs() < 1e-15);
    assert!((m.hover_thrust() - GRAVITY).abs() < 1e-12);
    assert_eq!(m.analytic_limitation(), None);
    // The same model as the inline scenario tables build.
    let inline = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vector3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5]);
    assert_eq!(m.quadrotor, inline.quadrotor);
    assert_eq!(m.cable, inline.cable);
}

#[test]
fn ch5_file_is_the_one_link_experiment() {
    let m = shipped("ch5-one-link.urdf");
    assert_eq!(m.quadrotor.mass, 0.791);
    assert_eq!(m.cable.len(), 1);
    assert_eq!(m.cable[0].name, "payload");
    assert_eq!((m.cable[0].mass, m.cable[0].length), (0.036, 0.7));
    assert!((m.hover_thrust() - 0.827 * GRAVITY).abs() < 1e-12);
    assert_eq!(m.quadrotor.rotors.as_ref().unwrap().thrust_max, 3.2);
}

#[test]
fn generator_round_trips_the_shipped_files() {
    for (v, file) in [
        (ThesisVehicle::Ch2, "ch2-quadrotor.urdf"),
        (ThesisVehicle::Ch3, "ch3-five-link.urdf"),
        (ThesisVehicle::Ch5, "ch5-one-link.urdf"),
    ] {
        let spec = VehicleSpec::thesis(v);
        let text = spec.to_urdf().unwrap();
        let generated = parse_urdf(&text, "generated.urdf").unwrap_or_else(|e| panic!("{e}"));
        let from_file = shipped(file);
        assert_eq!(generated.model, from_file, "{file}");
        assert_eq!(generated.model, spec.build().unwrap(), "{file}");
        // And writing the loaded file again gives the same model.
        let again = parse_urdf(&write_urdf(&from_file), "again.urdf").unwrap();
        assert_eq!(again.model, from_file, "{file}");
    }
}

#[test]
fn generator_round_trips_long_and_irregular_cables() {
    let links: Vec<LinkSpec> = (0..50)
        .map(|i| LinkSpec {
            name: None,
            mass: 0.01 + 1e-4 * i as f64,
            length: 0.02 + 1e-3 * (i % 7) as f64,
            inertia: 1e-9,
            axial_inertia: 1e-9,
            center_of_mass: None,
        })
        .collect();
    let mut spec = VehicleSpec::thesis(ThesisVehicle::Ch2)
        .named("fifty")
        .with_links(links)
        .with_payload_mass(0.3);
    spec.quadrotor.cable_attachment = Vector3::new(0.01, -0.02, 0.03);
    // A distributed last link: a rod with its centre of mass halfway.
    let last = spec.links.last_mut().unwrap();
    last.center_of_mass = Some(last.length / 2.0);
    last.inertia = 0.3 * last.length * last.length / 12.0;
    last.axial_inertia = 0.0;
    let model = spec.build().unwrap();
    let back = parse_urdf(&spec.to_urdf().unwrap(), "fifty.urdf").unwrap();
    assert_eq!(back.model, model);
    assert_eq!(back.joints.len(), 50);
    assert_eq!(back.model.cable[49].mass, 0.3);
    assert!(back.model.analytic_limitation().is_some());
}

/// Line numbers come from a table, not from a scan of the text per element: a long
/// cable loads in time linear in its length.
#[test]
fn a_two_thousand_link_cable_loads_quickly() {
    let spec = VehicleSpec::thesis(ThesisVehicle::Ch3).with_uniform_cable(2000, 1e-4, 1e-3);
    let text = spec.to_urdf().unwrap();
    let start = std::time::Instant::now();
    let v = parse_urdf(&text, "long.urdf").unwrap();
    let took = start.elapsed();
    assert_eq!(v.model, spec.build().unwrap());
    assert_eq!(v.joints.last().map(String::as_str), Some("joint2000"));
    assert!(took.as_secs_f64() < 2.0, "loading took {took:?}");
}
