//! Vehicle models in URDF: the loader (URDF → [`VehicleModel`]).
//!
//! The conventions (models/README.md has them with examples):
//! - URDF frames are z up (REP 103); the vehicle link's frame is the body frame, x forward,
//!   y left, z up. The model is in the thesis frame (b₃ down); the one conversion is
//!   [`slung_geometry::frames`] (T = diag(1, −1, −1)).
//! - The vehicle is the root link of the joint tree (named by the extension element when
//!   it is present); below it hangs one chain of `type="spherical"` joints, one cable link
//!   per joint, names = URDF link names, in chain order, vehicle to payload.
//! - A cable link's frame origin is its inboard joint; its point mass (inertial origin) is
//!   at (0, 0, −cᵢ), normally cᵢ = lᵢ; the next joint's origin is at (0, 0, −lᵢ), which
//!   gives the link its length. The last link's length is that of `<slung:cable_end>` when
//!   given, else the depth of its point mass (the payload at the end of the cable).
//! - A point-mass link has a zero `<inertia>`; a link with distributed inertia must be
//!   symmetric about its axis (ixx = iyy, no products).
//! - The extension element `<slung:vehicle xmlns:slung="urn:slung:vehicle:1">` (see
//!   [`EXTENSION_NAMESPACE`]) holds what URDF has no tag for: the vehicle link, the rotors
//!   (arm length, torque coefficient, thrust limits, layout and spin) and the last link's
//!   length.
//!
//! Assemblies (thesis Ch. 4: several quadrotors carrying one payload) have their own
//! loader, [`load_assembly_urdf`]: the payload is the root link, one chain of spherical
//! joints per vehicle runs payload → link nᵢ → … → link 1 → quadrotor (a leaf, joined at
//! its centre of mass), and a `<slung:assembly>` element marks the file as one.
//! [`urdf_kind`] tells the two kinds of file apart.
//!
//! Every problem is a [`ModelError::InFile`] naming the file, the line where roxmltree
//! knows it, the link or joint, and what is wrong; nothing here panics on bad input.

mod assembly_build;
mod bodies;
mod build;
mod extension;
mod source;
mod tree;

use std::path::Path;

pub use extension::{EXTENSION_NAMESPACE, THESIS_ROTOR_LAYOUT};

use crate::{ModelError, PayloadAssembly, VehicleModel};

/// A loaded URDF vehicle: the model and what else the file says that the model does not
/// keep (joint names, for reports).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfVehicle {
    /// The model, thesis frame.
    pub model: VehicleModel,
    /// The joint above each cable link, in chain order (`joints[i]` holds `model.cable[i]`).
    pub joints: Vec<String>,
    /// Whether the file has the `<slung:vehicle>` extension element.
    pub has_extension: bool,
}

/// A loaded URDF assembly: the model and the joint names (for reports).
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfAssembly {
    /// The model, thesis frame.
    pub model: PayloadAssembly,
    /// Per vehicle, the joint above each cable link in model order (vehicle → payload):
    /// `cable_joints[i][j]` holds `model.carriers[i].cable[j]`.
    pub cable_joints: Vec<Vec<String>>,
    /// Per vehicle, the joint that holds the quadrotor (at the vehicle end of link 1).
    pub vehicle_joints: Vec<String>,
}

/// What a URDF file describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfKind {
    /// One quadrotor with its cable ([`load_urdf`]).
    Vehicle,
    /// Several quadrotors carrying one payload ([`load_assembly_urdf`]).
    Assembly,
}

/// Whether the file at `path` is a single vehicle or an assembly: an assembly has a
/// `<slung:assembly>` element under `<robot>` (models/README.md). Only the XML is read; the
/// loader of that kind checks the rest.
pub fn urdf_kind(path: &Path) -> Result<UrdfKind, ModelError> {
    let file = path.display().to_string();
    let text = read_text(path, &file)?;
    urdf_kind_of(&text, &file)
}

/// [`urdf_kind`] of URDF text; `file` names it in errors.
pub fn urdf_kind_of(text: &str, file: &str) -> Result<UrdfKind, ModelError> {
    let doc = source::parse_document(text, file)?;
    let assembly = doc
        .root_element()
        .children()
        .any(|n| extension::is_slung(n, "assembly"));
    Ok(if assembly {
        UrdfKind::Assembly
    } else {
        UrdfKind::Vehicle
    })
}

/// Loads an assembly (thesis Ch. 4) from a URDF file.
pub fn load_assembly_urdf(path: &Path) -> Result<PayloadAssembly, ModelError> {
    read_assembly_urdf(path).map(|a| a.model)
}

/// Loads an assembly from a URDF file, with its joint names.
pub fn read_assembly_urdf(path: &Path) -> Result<UrdfAssembly, ModelError> {
    read_file(path, "assembly", parse_assembly)
}

/// Parses assembly URDF text; `file` names it in errors (and is the model name when
/// `<robot>` has none).
pub fn parse_assembly_urdf(text: &str, file: &str) -> Result<UrdfAssembly, ModelError> {
    parse_assembly(text, file, file)
}

fn parse_assembly(text: &str, file: &str, fallback_name: &str) -> Result<UrdfAssembly, ModelError> {
    let (robot, ix, ext) = read_document(text, file, extension::read_assembly)?;
    let tree = tree::assembly_tree(&robot, &ix)?;
    let model = assembly_build::payload_assembly(&robot, &ix, &ext, &tree, fallback_name)?;
    let name = |j: usize| robot.joints[j].name.clone();
    Ok(UrdfAssembly {
        model,
        cable_joints: tree
            .branches
            .iter()
            .map(|b| {
                b.steps[..b.steps.len() - 1]
                    .iter()
                    .rev()
                    .map(|&(j, _)| name(j))
                    .collect()
            })
            .collect(),
        vehicle_joints: tree
            .branches
            .iter()
            .filter_map(|b| b.steps.last().map(|&(j, _)| name(j)))
            .collect(),
    })
}

/// Loads a vehicle from a URDF file.
pub fn load_urdf(path: &Path) -> Result<VehicleModel, ModelError> {
    read_urdf(path).map(|v| v.model)
}

/// Loads a vehicle from a URDF file, with its joint names.
pub fn read_urdf(path: &Path) -> Result<UrdfVehicle, ModelError> {
    read_file(path, "vehicle", parse)
}

/// Parses URDF text; `file` names it in errors (and is the model name when `<robot>` has
/// none).
pub fn parse_urdf(text: &str, file: &str) -> Result<UrdfVehicle, ModelError> {
    parse(text, file, file)
}

fn parse(text: &str, file: &str, fallback_name: &str) -> Result<UrdfVehicle, ModelError> {
    let (robot, ix, ext) = read_document(text, file, extension::read)?;
    let chain = tree::chain(&robot, &ix)?;
    let model = build::vehicle_model(&robot, &ix, &ext, &chain, fallback_name)?;
    Ok(UrdfVehicle {
        model,
        joints: chain
            .steps
            .iter()
            .map(|&(j, _)| robot.joints[j].name.clone())
            .collect(),
        has_extension: ext.present,
    })
}

/// Reads the file at `path` with `parse(text, file, fallback name)`; the model name
/// when `<robot>` has none is the file stem (`default_stem` if the path has none).
fn read_file<T>(
    path: &Path,
    default_stem: &str,
    parse: fn(&str, &str, &str) -> Result<T, ModelError>,
) -> Result<T, ModelError> {
    let file = path.display().to_string();
    let text = read_text(path, &file)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| default_stem.into());
    parse(&text, &file, &stem)
}

fn read_text(path: &Path, file: &str) -> Result<String, ModelError> {
    std::fs::read_to_string(path).map_err(|e| ModelError::Unreadable {
        file: file.to_string(),
        message: e.to_string(),
    })
}

/// The passes both kinds of file go through before their own tree and model, in this
/// order: the XML with the strict checks and lines ([`source`]), the file's extension
/// (`extension`, read with the index), then urdf-rs for the rest.
fn read_document<E>(
    text: &str,
    file: &str,
    extension: fn(&roxmltree::Document<'_>, &source::Index) -> Result<E, ModelError>,
) -> Result<(urdf_rs::Robot, source::Index, E), ModelError> {
    let doc = source::parse_document(text, file)?;
    let ix = source::index(&doc, file)?;
    let ext = extension(&doc, &ix)?;
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| ix.err(None, "", format!("not a valid URDF (urdf-rs): {e}")))?;
    Ok((robot, ix, ext))
}
