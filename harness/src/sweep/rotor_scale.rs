//! A plant whose rotors give a fixed fraction of what is commanded: vehicle i receives
//! sᵢ f and sᵢ M for a command (f, M) (a weaker or stronger vehicle than the controller
//! was designed for: every rotor's force, and so the moment it makes, scaled by sᵢ).
//! The trace records the commands; the plant simulates what the rotors give.

use slung_models::System;
use slung_plant::{Input, Plant, PlantError, SystemState};

/// `inner` with the inputs of vehicle i scaled by `scale[i]` before every step.
pub struct RotorScaledPlant {
    inner: Box<dyn Plant>,
    scale: Vec<f64>,
    scaled: Vec<Input>,
}

impl RotorScaledPlant {
    /// Wraps `inner`; `scale` has one factor per vehicle.
    pub fn new(inner: Box<dyn Plant>, scale: Vec<f64>) -> Self {
        Self {
            inner,
            scaled: Vec::with_capacity(scale.len()),
            scale,
        }
    }
}

impl Plant for RotorScaledPlant {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn model(&self) -> &System {
        self.inner.model()
    }
    fn state(&self) -> SystemState {
        self.inner.state()
    }
    fn read_state(&self, out: &mut SystemState) {
        self.inner.read_state(out)
    }
    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        self.scaled.clear();
        self.scaled
            .extend(inputs.iter().zip(&self.scale).map(|(u, s)| Input {
                f: s * u.f,
                moment: *s * u.moment,
            }));
        // A wrong input count is the inner plant's error to report.
        if self.scaled.len() != inputs.len() {
            return self.inner.step(inputs, dt);
        }
        self.inner.step(&self.scaled, dt)
    }
}
