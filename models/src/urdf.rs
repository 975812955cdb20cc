//! URDF loading (placeholder until the loader lands: see issue "Vehicle models in URDF").

use std::path::Path;

use crate::{ModelError, VehicleModel};

/// Loads a vehicle from a URDF file.
pub fn load_urdf(path: &Path) -> Result<VehicleModel, ModelError> {
    Err(ModelError::Invalid {
        element: path.display().to_string(),
        problem: "URDF loading is not available in this build".into(),
    })
}
