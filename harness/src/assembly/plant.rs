//! Building either assembly plant for a scenario.

use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions};
use slung_engine::assembly::RapierAssemblyPlant;
use slung_engine::EngineOptions;
use slung_models::PayloadAssembly;
use slung_plant::Plant;

use super::scenario::AssemblyScenario;
use crate::plants::PlantKind;
use crate::HarnessError;

/// A plant of `kind` for `s` at its initial state: the analytic plant at
/// `[plant.analytic]`, rapier at `[plant.rapier]` substeps and link inertia.
pub fn build_plant(kind: PlantKind, s: &AssemblyScenario) -> Result<Box<dyn Plant>, HarnessError> {
    let substeps = match kind {
        PlantKind::Analytic => s.analytic.substeps,
        PlantKind::Rapier => s.rapier.substeps,
    };
    build_plant_with(kind, s, &s.model, substeps)
}

/// A plant of `kind` for `s` with an explicit `model` (e.g. the engine-equivalent model
/// of [`engine_equivalent`] as a reference) and `substeps` (RKMK4 steps or engine steps
/// per control step), from the scenario's initial state and disturbance.
pub fn build_plant_with(
    kind: PlantKind,
    s: &AssemblyScenario,
    model: &PayloadAssembly,
    substeps: usize,
) -> Result<Box<dyn Plant>, HarnessError> {
    let built: Result<Box<dyn Plant>, _> = match kind {
        PlantKind::Analytic => AssemblyAnalyticPlant::new(
            model.clone(),
            s.initial.clone(),
            s.disturbance.clone(),
            AssemblyOptions {
                substeps,
                solver: s.analytic.solver,
            },
        )
        .map(|p| Box::new(p) as Box<dyn Plant>),
        PlantKind::Rapier => RapierAssemblyPlant::new(
            model.clone(),
            s.initial.clone(),
            s.disturbance.clone(),
            EngineOptions {
                substeps,
                link_inertia: s.rapier.link_inertia,
            },
        )
        .map(|p| Box::new(p) as Box<dyn Plant>),
    };
    built.map_err(|e| HarnessError::scenario(&s.path, format!("{} plant: {e}", kind.name())))
}

/// The model the engine plant actually simulates (its link inertia given to point-mass
/// links), for an analytic reference of the same system.
pub fn engine_equivalent(s: &AssemblyScenario) -> PayloadAssembly {
    slung_engine::assembly::engine_equivalent_assembly(&s.model, s.rapier.link_inertia)
}
