//! Thesis Ch. 4 assemblies in the harness: n quadrotors on cables carrying one rigid
//! payload. What is particular to their TOML form and the §4.5 diagnostics; the run
//! loop, the trace, the record and the recorded run are the harness's one pipeline
//! (`crate::run`, `crate::trace`, `crate::run_record`, `crate::recorded_run`):
//!
//! * [`scenario`]: [`AssemblyScenario`] from TOML (docs/scenario-format.md, "Assemblies");
//! * [`control`]: `[controller] kind = "payload-assembly"` (Prop. 4.3) or open-loop inputs;
//! * [`plant`]: [`build_plant`] on either plant;
//! * [`instrumented`]: the Ch. 4 controller with its `control.csv` diagnostics;
//! * [`record`]: its resolved form in `run.json`;
//! * [`summary`]: golden summaries; [`gains`]: `slung check-gains`; [`plot`]: the §4.5
//!   panels.
//!
//! [`scenario_kind`] tells a vehicle scenario from an assembly one by the kind of its
//! model file, so that every command can dispatch.

pub mod control;
pub mod instrumented;
pub mod plant;
pub mod record;
pub mod scenario;
pub mod summary;

use std::path::Path;

use serde::Deserialize;
use slung_models::UrdfKind;

pub use control::{AssemblyControl, AssemblyControllerSpec};
pub use plant::{build_plant, build_plant_with, engine_equivalent};
pub use scenario::AssemblyScenario;

use crate::HarnessError;

/// Which kind of scenario a file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioKind {
    /// One quadrotor with its cable ([`crate::scenario::VehicleScenario`]).
    Vehicle,
    /// Several quadrotors carrying a payload ([`AssemblyScenario`]).
    Assembly,
}

#[derive(Deserialize)]
struct Peek {
    model: Option<PeekModel>,
}

#[derive(Deserialize)]
struct PeekModel {
    file: Option<std::path::PathBuf>,
}

/// The kind of the scenario at `path`: an assembly when its `[model] file` is an assembly
/// URDF (`slung_models::urdf_kind`), a vehicle otherwise (inline models are vehicles).
/// Only the model's kind is read here; the loader of that kind checks everything else.
pub fn scenario_kind(path: &Path) -> Result<ScenarioKind, HarnessError> {
    let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Io {
        path: path.to_path_buf(),
        what: "cannot read the scenario",
        source,
    })?;
    // Lenient on everything but the model: the full parse reports the rest.
    let peek: Peek = toml::from_str(&text)
        .map_err(|e| HarnessError::scenario(path, e.to_string().trim_end().to_string()))?;
    let Some(file) = peek.model.and_then(|m| m.file) else {
        return Ok(ScenarioKind::Vehicle);
    };
    let full = path
        .parent()
        .map(|d| d.join(&file))
        .unwrap_or_else(|| file.clone());
    match slung_models::urdf_kind(&full) {
        Ok(UrdfKind::Assembly) => Ok(ScenarioKind::Assembly),
        Ok(UrdfKind::Vehicle) => Ok(ScenarioKind::Vehicle),
        Err(e) => Err(HarnessError::scenario(path, format!("[model] file: {e}"))),
    }
}
