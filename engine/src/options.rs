//! The options of the engine plant.

use slung_plant::PlantError;

/// How the engine plant discretises time and how it completes a point-mass link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineOptions {
    /// Engine steps per control step, ≥ 1; each is a rapier step of `dt / substeps`.
    ///
    /// rapier's integrator is first order (DESIGN.md §4), so the error falls like
    /// 1/`substeps`. Thrust and moment are re-applied along the current body axes at every
    /// engine step (see `forcing`), which is how the analytic plant holds them.
    pub substeps: usize,
    /// Moment of inertia, kg m², that the engine gives a cable link about any principal
    /// axis (perpendicular or along the link) where the model says 0.
    ///
    /// The thesis links are point masses; a rigid body in any engine needs positive
    /// principal inertia (DESIGN.md §4). Keep it tiny, and model the same value in the
    /// analytic plant (`CableLink::inertia`) when the two are compared: a swinging chain
    /// is sensitive to it (DESIGN.md §5; measured in `docs/engine-convergence.md`).
    pub link_inertia: f64,
}

impl Default for EngineOptions {
    /// 16 engine steps per control step and 1e-7 kg m²: the defaults of the scenario's
    /// `[plant.rapier]` section. On the Ch. 3 swing at a 1 ms control step, 16 substeps
    /// leave 0.42 mm of payload error at 0.5 s (docs/engine-convergence.md).
    fn default() -> Self {
        Self {
            substeps: 16,
            link_inertia: 1e-7,
        }
    }
}

impl EngineOptions {
    /// Rejects options no engine can run.
    pub(crate) fn check(&self) -> Result<(), PlantError> {
        if self.substeps == 0 {
            return Err(PlantError::Input(
                "engine substeps must be at least 1".into(),
            ));
        }
        if !(self.link_inertia.is_finite() && self.link_inertia > 0.0) {
            return Err(PlantError::Input(format!(
                "engine link inertia must be finite and positive, got {} kg m²",
                self.link_inertia
            )));
        }
        Ok(())
    }
}
