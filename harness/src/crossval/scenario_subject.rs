//! A scenario file as a [`Subject`] of the study, once for both system kinds. Its name,
//! time grid, controller columns and engine runs are the scenario's own (the
//! [`Scenario`] interface both forms answer); what a kind supplies is its layout, how its
//! reference runs and which copies of it perturb the reference ([`ScenarioSubject`]):
//! [`VehicleSubject`](super::VehicleSubject) (Ch. 2–3, the plants given by the caller)
//! and [`AssemblySubject`](super::AssemblySubject) (Ch. 4).

use slung_plant::Plant;

use super::quantities::{sample, Layout, Sample};
use super::study::Subject;
use crate::run::simulate;
use crate::{HarnessError, Scenario};

/// What a [`Subject`] built on a scenario of one kind supplies itself; every such type is
/// a [`Subject`] by the implementation below.
pub(crate) trait ScenarioSubject {
    /// The scenario form of the kind.
    type Scenario: Scenario;
    /// The scenario (possibly cut at the comparison horizon).
    fn scenario(&self) -> &Self::Scenario;
    /// The bodies and vehicles of its samples, as the plants are built.
    fn layout(&self) -> Layout;
    /// True when the scenario was cut short of its file's duration.
    fn is_truncated(&self) -> bool;
    /// The reference run of the scenario.
    fn reference_run(&self) -> Result<Vec<Sample>, HarnessError>;
    /// The reference runs of its perturbed copies, each with a label (DESIGN.md §5).
    fn perturbed_runs(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError>;
    /// The engine plant at `substeps` per control step.
    fn engine_plant(&self, substeps: usize) -> Result<Box<dyn Plant>, HarnessError>;
}

impl<T: ScenarioSubject> Subject for T {
    fn name(&self) -> String {
        self.scenario().name().to_owned()
    }
    fn layout(&self) -> Layout {
        ScenarioSubject::layout(self)
    }
    fn control_step(&self) -> f64 {
        self.scenario().grid().control_step
    }
    fn output_step(&self) -> f64 {
        let grid = self.scenario().grid();
        grid.control_step * grid.output_every as f64
    }
    fn reference(&self) -> Result<Vec<Sample>, HarnessError> {
        self.reference_run()
    }
    fn perturbed_references(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError> {
        self.perturbed_runs()
    }
    fn engine(&self, substeps: usize) -> Result<Vec<Sample>, HarnessError> {
        let mut plant = self.engine_plant(substeps)?;
        samples(self.scenario(), plant.as_mut())
    }
    fn control_columns(&self) -> Option<Vec<String>> {
        let c = self.scenario().controller().diagnostic_columns();
        (!c.is_empty()).then_some(c)
    }
    fn truncated(&self) -> bool {
        self.is_truncated()
    }
}

/// Samples of `scenario` on `plant`: the scenario's controller (or open-loop schedule)
/// at its initial own state, one sample per output step with the controller's
/// diagnostics.
pub fn samples<S: Scenario + ?Sized>(
    scenario: &S,
    plant: &mut dyn Plant,
) -> Result<Vec<Sample>, HarnessError> {
    let mut out = Vec::new();
    let model = plant.model().clone();
    let mut controller = scenario.controller();
    simulate(
        &scenario.grid(),
        plant,
        controller.as_mut(),
        false,
        |s, u, c| {
            out.push(sample(&model, s, u, c.unwrap_or(&[])));
            Ok(())
        },
    )?;
    Ok(out)
}
