//! The shipped assembly files (thesis §4.5) and the assembly generator: the files are what
//! the generator writes, they load back to the presets, and irregular assemblies
//! round-trip.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use slung_models::generator::{write_assembly_urdf, AssemblySpec, LinkSpec, PayloadSpec};
use slung_models::thesis::ThesisVehicle;
use slung_models::thesis_ch4::{ch4_box, ch4_box_heavy, ch4_quadrotor, ch4_rod, ThesisAssembly};
use slung_models::{
    load_assembly_urdf, load_urdf, parse_assembly_urdf, read_assembly_urdf, urdf_kind,
    urdf_kind_of, PayloadAssembly, UrdfKind,
};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

#[test]
fn shipped_files_are_what_the_generator_writes_and_load_to_the_presets() {
    for (a, preset) in [
        (ThesisAssembly::Box, ch4_box()),
        (ThesisAssembly::BoxHeavy, ch4_box_heavy()),
        (ThesisAssembly::Rod, ch4_rod()),
    ] {
        let path = models_dir().join(format!("{}.urdf", a.key()));
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            a.spec().to_urdf().unwrap(),
            "{} differs from what the generator writes now",
            path.display()
        );
        assert_eq!(urdf_kind(&path).unwrap(), UrdfKind::Assembly);
        let loaded = load_assembly_urdf(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded, preset, "{}", path.display());
        assert_eq!(loaded.name, a.key());
        assert_eq!(ThesisAssembly::from_key(a.key()), Some(a));
    }
}

#[test]
fn single_vehicle_files_are_vehicles() {
    for f in [
        "ch2-quadrotor.urdf",
        "ch3-five-link.urdf",
        "ch5-one-link.urdf",
    ] {
        assert_eq!(
            urdf_kind(&models_dir().join(f)).unwrap(),
            UrdfKind::Vehicle,
            "{f}"
        );
    }
    let e = urdf_kind_of("<robot", "x.urdf").unwrap_err().to_string();
    assert!(
        e.starts_with("x.urdf:") && e.contains("malformed XML"),
        "{e}"
    );
}

#[test]
fn each_loader_refuses_the_other_kind_and_says_so() {
    let e = load_urdf(&models_dir().join("ch4-box.urdf"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("<slung:assembly>") && e.contains("load_assembly_urdf"),
        "{e}"
    );
    let e = load_assembly_urdf(&models_dir().join("ch3-five-link.urdf"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ch3-five-link.urdf") && e.contains("<slung:vehicle>"),
        "{e}"
    );
    let text = std::fs::read_to_string(models_dir().join("ch2-quadrotor.urdf")).unwrap();
    // The vehicle without its extension element: nothing says it is an assembly.
    let stripped: String = text
        .lines()
        .filter(|l| !l.contains("slung:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = parse_assembly_urdf(&stripped, "bare.urdf")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no <slung:assembly"), "{e}");
}

/// Three vehicles with unequal cables, a payload with products of inertia, rotors on one
/// vehicle, arbitrary attachment points.
fn irregular() -> AssemblySpec {
    let j0 = Matrix3::new(0.04, 0.002, -0.001, 0.002, 0.05, 0.003, -0.001, 0.003, 0.07);
    let mut with_rotors = ThesisVehicle::Ch2.quadrotor();
    with_rotors.mass = 0.9;
    AssemblySpec::new("irregular", PayloadSpec::with_inertia("crate", 0.8, j0))
        .with_carrier(
            ch4_quadrotor(),
            vec![
                LinkSpec::point_mass(0.02, 0.3),
                LinkSpec::point_mass(0.011, 0.17),
            ],
            Vector3::new(0.21, -0.13, -0.05),
        )
        .with_carrier(
            with_rotors,
            (1..=7)
                .map(|j| LinkSpec::point_mass(0.003 * j as f64, 0.05 + 0.01 * j as f64))
                .collect(),
            Vector3::new(-0.3, 0.25, 0.02),
        )
        .with_carrier(
            ch4_quadrotor(),
            vec![LinkSpec::point_mass(0.07, 1.3)],
            Vector3::new(0.0, 0.0, -0.1),
        )
}

#[test]
fn irregular_assemblies_round_trip_bit_for_bit() {
    let spec = irregular();
    let model = spec.build().unwrap();
    let text = spec.to_urdf().unwrap();
    assert_eq!(
        urdf_kind_of(&text, "irregular.urdf").unwrap(),
        UrdfKind::Assembly
    );
    let back = parse_assembly_urdf(&text, "irregular.urdf").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.model, model);
    assert_eq!(back.model.carriers[1].cable.len(), 7);
    assert_eq!(
        back.model.carriers[1]
            .quadrotor
            .rotors
            .as_ref()
            .unwrap()
            .thrust_max,
        3.2
    );
    assert!(back.model.carriers[0].quadrotor.rotors.is_none());
    // Joint names in model order, vehicle to payload.
    assert_eq!(
        back.cable_joints[0],
        ["cable1_link1_joint", "cable1_link2_joint"]
    );
    assert_eq!(back.vehicle_joints[2], "quadrotor3_joint");
    // Writing the loaded model again gives the same text.
    assert_eq!(
        write_assembly_urdf(&back.model),
        write_assembly_urdf(&model)
    );
}

/// The payload frame is z up in the file: ρ = [0.3, −0.4, −0.1] (b₂ right, b₃ down) is
/// written as (0.3, 0.4, 0.1), and J₁₂, J₁₃ change sign.
#[test]
fn the_file_is_in_the_urdf_frame() {
    let text = irregular().to_urdf().unwrap();
    assert!(
        text.contains("<origin xyz=\"0.21 0.13 0.05\" rpy=\"0 0 0\"/>"),
        "{text}"
    );
    assert!(text.contains("ixy=\"-0.002\" ixz=\"0.001\""), "{text}");
    // The cable goes up from the payload: the joint toward the vehicle is at +l.
    assert!(
        text.contains("<origin xyz=\"0 0 1.3\" rpy=\"0 0 0\"/>"),
        "{text}"
    );
}

#[test]
fn distributed_links_and_centre_of_mass_offsets_load() {
    let mut spec = irregular();
    let l = &mut spec.carriers[0].links[1];
    l.center_of_mass = Some(0.1);
    l.inertia = 2e-5;
    l.axial_inertia = 1e-6;
    let back = parse_assembly_urdf(&spec.to_urdf().unwrap(), "rod-links.urdf")
        .unwrap_or_else(|e| panic!("{e}"))
        .model;
    let got = &back.carriers[0].cable[1];
    assert!((got.center_of_mass - 0.1).abs() < 1e-15);
    assert_eq!((got.inertia, got.axial_inertia), (2e-5, 1e-6));
    assert!(back.analytic_limitation().is_some());
}

#[test]
fn read_assembly_names_the_file_when_it_is_missing() {
    let e = read_assembly_urdf(Path::new("/nonexistent/a.urdf"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/a.urdf") && e.contains("cannot read"),
        "{e}"
    );
}

#[test]
fn generator_checks_the_assembly() {
    let mut spec = irregular();
    spec.carriers[2].links.clear();
    let e = spec.build().unwrap_err().to_string();
    assert!(
        e.contains("quadrotor3") && e.contains("at least one link"),
        "{e}"
    );
    let mut spec = irregular();
    spec.carriers[0].quadrotor.cable_attachment = Vector3::new(0.0, 0.0, 0.01);
    let e = spec.build().unwrap_err().to_string();
    assert!(e.contains("centre of mass"), "{e}");
    let mut spec = irregular();
    spec.carriers[1].links[0].name = Some("crate".into());
    let e = spec.build().unwrap_err().to_string();
    assert!(e.contains("crate") && e.contains("two bodies"), "{e}");
    let _: PayloadAssembly = irregular().build().unwrap();
}
