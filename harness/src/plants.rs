//! Building a plant of either kind for a scenario of either kind: the analytic plant at
//! `[plant.analytic]`, rapier at `[plant.rapier]` substeps and link inertia, both from
//! the scenario's initial state and disturbance. The scenario forms reach these through
//! [`crate::Scenario::build_plant_with`].

use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions};
use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_engine::assembly::RapierAssemblyPlant;
use slung_engine::{EngineOptions, RapierPlant};
use slung_models::{PayloadAssembly, System, VehicleModel};
use slung_plant::{Plant, PlantError};

use crate::scenario::{AssemblyScenario, RapierOptions, VehicleScenario};
use crate::HarnessError;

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

/// The engine options of `rapier` at `substeps` per control step.
fn engine_options(rapier: &RapierOptions, substeps: usize) -> EngineOptions {
    EngineOptions {
        substeps,
        link_inertia: rapier.link_inertia,
    }
}

/// The error of a plant that cannot be built, naming the scenario and the plant.
fn named(kind: PlantKind, path: &std::path::Path) -> impl Fn(PlantError) -> HarnessError + '_ {
    move |e| HarnessError::scenario(path, format!("{} plant: {e}", kind.name()))
}

/// A plant of `kind` simulating `model` from the vehicle scenario `s`'s initial state
/// and disturbance, at `substeps` RKMK4 steps or engine steps per control step.
pub(crate) fn vehicle_plant(
    kind: PlantKind,
    s: &VehicleScenario,
    model: &VehicleModel,
    substeps: usize,
) -> Result<Box<dyn Plant>, HarnessError> {
    let built: Result<Box<dyn Plant>, PlantError> = match kind {
        PlantKind::Analytic => AnalyticPlant::new(
            model.clone(),
            s.initial.clone(),
            s.disturbance(),
            AnalyticOptions {
                substeps,
                solver: s.analytic.solver,
            },
        )
        .map(|p| Box::new(p) as Box<dyn Plant>),
        PlantKind::Rapier => RapierPlant::new(
            model.clone(),
            s.initial.clone(),
            s.disturbance(),
            engine_options(&s.rapier, substeps),
        )
        .map(|p| Box::new(p) as Box<dyn Plant>),
    };
    built.map_err(named(kind, &s.path))
}

/// A plant of `kind` simulating `model` from the assembly scenario `s`'s initial state
/// and disturbance, at `substeps` RKMK4 steps or engine steps per control step.
pub(crate) fn assembly_plant(
    kind: PlantKind,
    s: &AssemblyScenario,
    model: &PayloadAssembly,
    substeps: usize,
) -> Result<Box<dyn Plant>, HarnessError> {
    let built: Result<Box<dyn Plant>, PlantError> = match kind {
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
            engine_options(&s.rapier, substeps),
        )
        .map(|p| Box::new(p) as Box<dyn Plant>),
    };
    built.map_err(named(kind, &s.path))
}

/// The system the engine plant actually simulates (its small inertia given to
/// point-mass links, DESIGN.md §4), by the engine's own rule. The analytic plant run on
/// it simulates the same system as the engine; cross-validation compares them so.
pub fn engine_equivalent(system: &System, rapier: &RapierOptions) -> System {
    match system {
        System::Vehicle(m) => System::Vehicle(engine_equivalent_model(m, rapier)),
        System::Assembly(a) => System::Assembly(engine_equivalent_assembly(a, rapier)),
    }
}

/// [`engine_equivalent`] of an assembly.
pub fn engine_equivalent_assembly(
    model: &PayloadAssembly,
    rapier: &RapierOptions,
) -> PayloadAssembly {
    slung_engine::assembly::engine_equivalent_assembly(model, rapier.link_inertia)
}

/// [`engine_equivalent`] of a vehicle model.
pub fn engine_equivalent_model(model: &VehicleModel, rapier: &RapierOptions) -> VehicleModel {
    slung_engine::engine_equivalent_model(model, rapier.link_inertia)
}
