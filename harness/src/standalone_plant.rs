//! A plant of a model alone, started from a state the caller gives: for a host that
//! holds the stepping loop itself and may put the plant back to any state (the Python
//! package, `python/`: `slung.AnalyticPlant(model)`, `slung.RapierPlant(model)` and their
//! `reset(state)`). A scenario builds its plants in [`crate::plants`], with its own
//! disturbance and `[plant]` options; here there is no disturbance and the options are
//! the caller's. One function for both kinds of system, so that a host need not match
//! on the kind.

use slung_analytic::assembly::AssemblyOptions;
use slung_analytic::{AnalyticOptions, Solver};
use slung_engine::EngineOptions;
use slung_models::System;
use slung_plant::{AssemblyDisturbance, Disturbance, Plant, PlantError, SystemState};

use crate::plants::{new_assembly_plant, new_vehicle_plant, PlantKind};

/// The options of a standalone plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandaloneOptions {
    /// RKMK4 steps (analytic) or engine steps (rapier) per call of `step`, ≥ 1.
    pub substeps: usize,
    /// The Ch. 2–3 analytic plant's solve of the translational equations (a Ch. 4
    /// analytic plant picks its solve itself, `AssemblySolver::Auto`).
    pub solver: Solver,
    /// The engine's inertia of a point-mass link, kg m² (rapier only).
    pub link_inertia: f64,
}

impl StandaloneOptions {
    /// The defaults of a scenario's `[plant]` tables for `kind`: one RKMK4 step per
    /// control step, or 16 engine steps with 1e-7 kg m² of link inertia.
    pub fn default_for(kind: PlantKind) -> Self {
        let engine = EngineOptions::default();
        Self {
            substeps: match kind {
                PlantKind::Analytic => AnalyticOptions::default().substeps,
                PlantKind::Rapier => engine.substeps,
            },
            solver: AnalyticOptions::default().solver,
            link_inertia: engine.link_inertia,
        }
    }
}

/// A plant of `kind` simulating `system` from `start`, undisturbed. Every constructor
/// checks the model, the state and the options and names what is wrong.
pub fn standalone_plant(
    kind: PlantKind,
    system: &System,
    start: SystemState,
    options: StandaloneOptions,
) -> Result<Box<dyn Plant>, PlantError> {
    let o = options;
    match (system, start) {
        (System::Vehicle(m), SystemState::Vehicle(s)) => new_vehicle_plant(
            kind,
            m,
            s,
            Disturbance::none(),
            o.substeps,
            o.solver,
            o.link_inertia,
        ),
        (System::Assembly(m), SystemState::Assembly(s)) => new_assembly_plant(
            kind,
            m,
            s,
            AssemblyDisturbance::default(),
            o.substeps,
            AssemblyOptions::default().solver,
            o.link_inertia,
        ),
        _ => Err(PlantError::InitialState(format!(
            "a state of the other kind for the {} system {}",
            system.kind(),
            system.name()
        ))),
    }
}
