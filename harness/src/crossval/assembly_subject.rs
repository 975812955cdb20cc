//! A Ch. 4 assembly scenario as a [`Subject`](super::Subject) of the cross-validation
//! study: the reference is the analytic assembly plant on the model the engine simulates
//! (its link inertia modelled: the structured solve's joint-force cables) at four times the scenario's
//! substeps; the engine is the rapier tree rooted at the payload.

use slung_models::PayloadAssembly;
use slung_plant::Plant;

use super::quantities::{Layout, Sample};
use super::scenario_subject::{samples, ScenarioSubject};
use super::sensitivity::assembly_variants;
use crate::plants::{engine_equivalent_assembly, PlantKind};
use crate::scenario::AssemblyScenario;
use crate::{HarnessError, Scenario};

/// An assembly scenario to cross-validate.
pub struct AssemblySubject<'a> {
    /// The scenario (possibly cut at the comparison horizon).
    pub scenario: &'a AssemblyScenario,
    /// True when `scenario` was cut short of the file's duration.
    pub truncated: bool,
}

/// The reference run of `s` with the analytic plant on `model`, at four times the
/// scenario's substeps so that its own error is negligible against the engine's.
fn reference(s: &AssemblyScenario, model: &PayloadAssembly) -> Result<Vec<Sample>, HarnessError> {
    let system = slung_models::System::Assembly(model.clone());
    let mut plant = s.build_plant_with(PlantKind::Analytic, &system, s.analytic.substeps * 4)?;
    samples(s, plant.as_mut())
}

impl ScenarioSubject for AssemblySubject<'_> {
    type Scenario = AssemblyScenario;
    fn scenario(&self) -> &AssemblyScenario {
        self.scenario
    }
    fn layout(&self) -> Layout {
        Layout::assembly(&self.scenario.model)
    }
    fn is_truncated(&self) -> bool {
        self.truncated
    }
    fn reference_run(&self) -> Result<Vec<Sample>, HarnessError> {
        let s = self.scenario;
        reference(s, &engine_equivalent_assembly(&s.model, &s.rapier))
    }
    fn perturbed_runs(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError> {
        assembly_variants(self.scenario)
            .into_iter()
            .map(|(label, s, model)| Ok((label, reference(&s, &model)?)))
            .collect()
    }
    fn engine_plant(&self, substeps: usize) -> Result<Box<dyn Plant>, HarnessError> {
        self.scenario
            .build_plant_with(PlantKind::Rapier, &self.scenario.system, substeps)
    }
}
