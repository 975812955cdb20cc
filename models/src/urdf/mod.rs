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
//! Every problem is a [`ModelError::InFile`] naming the file, the line where roxmltree
//! knows it, the link or joint, and what is wrong; nothing here panics on bad input.

mod build;
mod extension;
mod source;
mod tree;

use std::path::Path;

pub use extension::{EXTENSION_NAMESPACE, THESIS_ROTOR_LAYOUT};

use crate::{ModelError, VehicleModel};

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

/// Loads a vehicle from a URDF file.
pub fn load_urdf(path: &Path) -> Result<VehicleModel, ModelError> {
    read_urdf(path).map(|v| v.model)
}

/// Loads a vehicle from a URDF file, with its joint names.
pub fn read_urdf(path: &Path) -> Result<UrdfVehicle, ModelError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::Unreadable {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "vehicle".into());
    parse(&text, &file, &stem)
}

/// Parses URDF text; `file` names it in errors (and is the model name when `<robot>` has
/// none).
pub fn parse_urdf(text: &str, file: &str) -> Result<UrdfVehicle, ModelError> {
    parse(text, file, file)
}

fn parse(text: &str, file: &str, fallback_name: &str) -> Result<UrdfVehicle, ModelError> {
    let doc = source::parse_document(text, file)?;
    let ix = source::index(&doc, file)?;
    let ext = extension::read(&doc, &ix)?;
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| ix.err(None, "", format!("not a valid URDF (urdf-rs): {e}")))?;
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
