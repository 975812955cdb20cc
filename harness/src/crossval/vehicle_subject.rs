//! A Ch. 2–3 vehicle scenario as a [`Subject`](super::Subject) of the cross-validation
//! study: the caller gives the reference simulation and the engine plant (the command
//! line's are the analytic plant on the engine's model at four times the substeps, and
//! rapier).

use slung_plant::{Plant, PlantError};

use super::quantities::{Layout, Sample};
use super::scenario_subject::ScenarioSubject;
use super::sensitivity::vehicle_variants;
use crate::scenario::VehicleScenario;
use crate::HarnessError;

/// Builds the engine plant of a scenario at a given substep count.
pub type EngineBuilder<'a> =
    &'a dyn Fn(&VehicleScenario, usize) -> Result<Box<dyn Plant>, PlantError>;

/// A vehicle scenario as a [`Subject`](super::Subject): `reference` simulates a scenario
/// on the reference plant, `engine` builds the engine plant of a scenario at a substep
/// count.
pub struct VehicleSubject<'a> {
    /// The scenario.
    pub scenario: &'a VehicleScenario,
    /// The reference simulation of a (possibly perturbed) scenario.
    pub reference: &'a dyn Fn(&VehicleScenario) -> Result<Vec<Sample>, PlantError>,
    /// The engine plant at a substep count.
    pub engine: EngineBuilder<'a>,
    /// True when `scenario` was cut short of its file's duration (at the horizon).
    pub truncated: bool,
}

impl ScenarioSubject for VehicleSubject<'_> {
    type Scenario = VehicleScenario;
    fn scenario(&self) -> &VehicleScenario {
        self.scenario
    }
    fn layout(&self) -> Layout {
        Layout::vehicle(&self.scenario.model)
    }
    fn is_truncated(&self) -> bool {
        self.truncated
    }
    fn reference_run(&self) -> Result<Vec<Sample>, HarnessError> {
        Ok((self.reference)(self.scenario)?)
    }
    fn perturbed_runs(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError> {
        vehicle_variants(self.scenario)
            .into_iter()
            .map(|(label, s)| Ok((label, (self.reference)(&s)?)))
            .collect()
    }
    fn engine_plant(&self, substeps: usize) -> Result<Box<dyn Plant>, HarnessError> {
        Ok((self.engine)(self.scenario, substeps)?)
    }
}
