//! Building a plant of either kind for a scenario of either kind: the analytic plant at
//! `[plant.analytic]`, rapier at `[plant.rapier]` substeps and link inertia, both from
//! the scenario's initial state and disturbance. The scenario forms reach these through
//! [`crate::Scenario::build_plant_with`].

use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver};
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_engine::assembly::RapierAssemblyPlant;
use slung_engine::{EngineOptions, RapierPlant};
use slung_models::{PayloadAssembly, System, VehicleModel};
use slung_plant::{AssemblyDisturbance, AssemblyState, Disturbance, Plant, PlantError, State};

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

/// The error of a plant that cannot be built, naming the scenario and the plant.
fn named(kind: PlantKind, path: &std::path::Path) -> impl Fn(PlantError) -> HarnessError + '_ {
    move |e| HarnessError::scenario(path, format!("{} plant: {e}", kind.name()))
}

/// The one construction of a vehicle plant of `kind`: `model` from `start` under
/// `disturbance`, at `substeps` RKMK4 steps (with `solver`) or engine steps (with
/// `link_inertia` on point-mass links) per control step. Scenarios
/// ([`vehicle_plant`]) and hosts that hold the loop themselves
/// ([`crate::standalone_plant`]) both build through it.
#[allow(clippy::too_many_arguments)]
pub fn new_vehicle_plant(
    kind: PlantKind,
    model: &VehicleModel,
    start: State,
    disturbance: Disturbance,
    substeps: usize,
    solver: Solver,
    link_inertia: f64,
) -> Result<Box<dyn Plant>, PlantError> {
    Ok(match kind {
        PlantKind::Analytic => Box::new(AnalyticPlant::new(
            model.clone(),
            start,
            disturbance,
            AnalyticOptions { substeps, solver },
        )?),
        PlantKind::Rapier => Box::new(RapierPlant::new(
            model.clone(),
            start,
            disturbance,
            EngineOptions {
                substeps,
                link_inertia,
            },
        )?),
    })
}

/// The one construction of an assembly plant of `kind`, as [`new_vehicle_plant`].
#[allow(clippy::too_many_arguments)]
pub fn new_assembly_plant(
    kind: PlantKind,
    model: &PayloadAssembly,
    start: AssemblyState,
    disturbance: AssemblyDisturbance,
    substeps: usize,
    solver: AssemblySolver,
    link_inertia: f64,
) -> Result<Box<dyn Plant>, PlantError> {
    Ok(match kind {
        PlantKind::Analytic => Box::new(AssemblyAnalyticPlant::new(
            model.clone(),
            start,
            disturbance,
            AssemblyOptions { substeps, solver },
        )?),
        PlantKind::Rapier => Box::new(RapierAssemblyPlant::new(
            model.clone(),
            start,
            disturbance,
            EngineOptions {
                substeps,
                link_inertia,
            },
        )?),
    })
}

/// A plant of `kind` simulating `model` from the vehicle scenario `s`'s initial state
/// and disturbance, at `substeps` RKMK4 steps or engine steps per control step.
pub(crate) fn vehicle_plant(
    kind: PlantKind,
    s: &VehicleScenario,
    model: &VehicleModel,
    substeps: usize,
) -> Result<Box<dyn Plant>, HarnessError> {
    new_vehicle_plant(
        kind,
        model,
        s.initial.clone(),
        s.disturbance(),
        substeps,
        s.analytic.solver,
        s.rapier.link_inertia,
    )
    .map_err(named(kind, &s.path))
}

/// A plant of `kind` simulating `model` from the assembly scenario `s`'s initial state
/// and disturbance, at `substeps` RKMK4 steps or engine steps per control step.
pub(crate) fn assembly_plant(
    kind: PlantKind,
    s: &AssemblyScenario,
    model: &PayloadAssembly,
    substeps: usize,
) -> Result<Box<dyn Plant>, HarnessError> {
    new_assembly_plant(
        kind,
        model,
        s.initial.clone(),
        s.disturbance.clone(),
        substeps,
        s.analytic.solver,
        s.rapier.link_inertia,
    )
    .map_err(named(kind, &s.path))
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
