use slung_plant::{Input, SystemState};
use thiserror::Error;

/// Why a controller could not produce an input.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControlError {
    /// The controller's own computation failed (a singular command, a NaN).
    #[error("controller {name} at t = {t} s: {problem}")]
    Failed {
        name: String,
        t: f64,
        problem: String,
    },
}

/// A controller: given the measured state at the start of a control step, one input
/// (fᵢ, Mᵢ) per vehicle to hold over [t, t + dt). A controller with a state of its own
/// (integral terms, adaptive estimates) advances it over the same step, so it is
/// integrated in step with the plant. The thesis laws run through
/// [`Integrated`](crate::Integrated); an open-loop schedule is
/// [`OpenLoopSchedule`](crate::OpenLoopSchedule); a user's controller implements this
/// trait directly.
pub trait Controller {
    /// A short name for reports.
    fn name(&self) -> &str;

    /// Writes into `inputs` (one per vehicle, model order) the inputs held over
    /// [measured.t, measured.t + dt).
    fn step(
        &mut self,
        measured: &SystemState,
        dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError>;

    /// The names of the values of a diagnostics row (`control.csv`, the first is `t`);
    /// empty for a controller that reports none (the default, and open loop).
    fn diagnostic_columns(&self) -> Vec<String> {
        Vec::new()
    }

    /// The diagnostics row of the last [`step`](Self::step): what the controller computed
    /// at that measured state, before its own state advanced. `None` when it reports none.
    fn last_diagnostics(&self) -> Option<&[f64]> {
        None
    }

    /// The diagnostics row the controller would give at `measured` with its own state as
    /// it is now, without stepping (the law is pure): the row of the last sample, where
    /// no step starts. `Ok(None)` when it reports none.
    fn probe_diagnostics(&self, _measured: &SystemState) -> Result<Option<Vec<f64>>, ControlError> {
        Ok(None)
    }
}
