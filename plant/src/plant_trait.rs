use slung_models::System;

use crate::{Input, PlantError, SystemState};

/// A simulator of one [`System`]: the analytic Euler–Lagrange plants and the rapier
/// engine plants of every kind implement it, so controllers and the harness treat them
/// alike. Inputs come one per vehicle, in model order, each held constant over the step
/// (zero-order hold, DESIGN.md §4); every state a plant reports is in the thesis frame.
pub trait Plant {
    /// A short name for reports and traces ("analytic", "rapier").
    fn name(&self) -> &'static str;

    /// The immutable model being simulated.
    fn model(&self) -> &System;

    /// The current state, in the thesis frame.
    fn state(&self) -> SystemState;

    /// Writes the current state into `out`, reusing its allocation where the plant can
    /// (the harness reads the state every control step).
    fn read_state(&self, out: &mut SystemState) {
        *out = self.state();
    }

    /// Advances by `dt` seconds with `inputs[i]` held on vehicle i over the whole step.
    /// `inputs` has one entry per vehicle ([`System::vehicle_count`]).
    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError>;
}

/// Checks the arguments of [`Plant::step`] the same way for every plant, so that the
/// error reads the same whichever plant runs: a finite positive `dt` and one finite
/// input per vehicle of `model`, at time `t`.
pub fn check_step(model: &System, t: f64, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PlantError::Input(format!(
            "step size must be finite and positive, got {dt}"
        )));
    }
    let n = model.vehicle_count();
    if inputs.len() != n {
        return Err(PlantError::Input(format!(
            "{} inputs for a system of {n} vehicle{} (one per vehicle, in model order)",
            inputs.len(),
            if n == 1 { "" } else { "s" }
        )));
    }
    if let Some((i, u)) = inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
        let name = model.quadrotor(i).map_or("?", |q| q.name.as_str());
        return Err(PlantError::Input(format!(
            "input of vehicle {} ({name}) at t = {t} s is not finite: f = {}, M = {:?}",
            i + 1,
            u.f,
            u.moment
        )));
    }
    Ok(())
}
