use slung_plant::{Input, State};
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

/// A controller: given the measured state at the start of a control step, the input
/// (f, M) to hold over [t, t + dt). A controller with a state of its own (integral terms,
/// adaptive estimates) advances it over the same step, so it is integrated in step with
/// the plant.
pub trait Controller {
    /// A short name for reports.
    fn name(&self) -> &str;

    /// The input held over [state.t, state.t + dt).
    fn step(&mut self, measured: &State, dt: f64) -> Result<Input, ControlError>;
}
