use slung_models::VehicleModel;

use crate::{Input, PlantError, State};

/// A simulator of one [`VehicleModel`]: the analytic Euler–Lagrange plant and the rapier
/// engine plant both implement it, so controllers and the harness treat them alike.
pub trait Plant {
    /// A short name for reports and traces ("analytic", "rapier").
    fn name(&self) -> &'static str;

    /// The immutable model being simulated.
    fn model(&self) -> &VehicleModel;

    /// The current state, in the thesis frame.
    fn state(&self) -> State;

    /// Writes the current state into `out`, reusing its allocation where the plant can
    /// (the harness reads the state every control step).
    fn read_state(&self, out: &mut State) {
        *out = self.state();
    }

    /// Advances by `dt` seconds with `input` held constant over the whole step.
    fn step(&mut self, input: &Input, dt: f64) -> Result<(), PlantError>;
}
