//! Building a plant of either kind for a scenario.

use slung_analytic::AnalyticPlant;
use slung_engine::{EngineOptions, RapierPlant};
use slung_plant::{Plant, PlantError};

use crate::scenario::VehicleScenario;

/// Which plant simulates a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantKind {
    /// The thesis' Euler–Lagrange equations integrated on the manifold (RKMK4).
    Analytic,
    /// The rapier multibody engine (rapier3d-f64).
    Rapier,
}

impl PlantKind {
    /// Its name in traces and reports.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Analytic => "analytic",
            PlantKind::Rapier => "rapier",
        }
    }
}

/// A plant of `kind` for `scenario`, at its initial state.
pub fn build(kind: PlantKind, scenario: &VehicleScenario) -> Result<Box<dyn Plant>, PlantError> {
    match kind {
        PlantKind::Analytic => Ok(Box::new(AnalyticPlant::new(
            scenario.model.clone(),
            scenario.initial.clone(),
            scenario.disturbance(),
            scenario.analytic,
        )?)),
        PlantKind::Rapier => Ok(Box::new(RapierPlant::new(
            scenario.model.clone(),
            scenario.initial.clone(),
            scenario.disturbance(),
            EngineOptions {
                substeps: scenario.rapier.substeps,
                link_inertia: scenario.rapier.link_inertia,
            },
        )?)),
    }
}

/// The model the engine plant actually simulates (its small inertia given to point-mass
/// links, DESIGN.md §4), by the engine's own rule. The analytic plant run on this model
/// simulates the same system as the engine; cross-validation compares them so.
pub fn engine_equivalent_model(
    model: &slung_models::VehicleModel,
    options: &crate::scenario::RapierOptions,
) -> slung_models::VehicleModel {
    slung_engine::engine_equivalent_model(model, options.link_inertia)
}
