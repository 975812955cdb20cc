//! What both analytic plants are around their vector field — the Ch. 2–3
//! [`AnalyticPlant`](crate::AnalyticPlant) and the Ch. 4
//! [`AssemblyAnalyticPlant`](crate::assembly::AssemblyAnalyticPlant): the state on its
//! configuration manifold, advanced by RKMK4 with the inputs held over `substeps` steps
//! of each control step (zero-order hold, DESIGN.md §4), the work of the inputs and
//! disturbances summed over the steps (so that E − W is conserved to the method's
//! order), and the checks that a step stayed finite and on the manifold.
//!
//! What differs between the two is the state space ([`PlantState`]: its rates, its
//! maps, how far it is from its manifold) and what the plant checks and keeps around
//! this core (its model and disturbance, and the assembly's restore of the state when a
//! step fails).

use slung_models::System;
use slung_plant::{check_step, Input, PlantError};

use crate::rkmk4::{LieGroupState, Rkmk4};

/// Tolerance on the initial state's distance from the manifold.
pub(crate) const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// Largest distance from the manifold accepted after a step before the run is declared
/// diverged (the integrator keeps it at round-off, ~1e-15).
pub(crate) const MANIFOLD_DRIFT_LIMIT: f64 = 1e-6;

/// A state space an analytic plant simulates: RKMK4-integrable, with the measures its
/// checks need.
pub(crate) trait PlantState: LieGroupState {
    /// True when every number is finite.
    fn all_finite(&self) -> bool;

    /// The largest distance from the manifold: ‖RᵀR − I‖ of every rotation and
    /// |‖q‖ − 1| of every link direction.
    fn manifold_drift(&self) -> f64;

    /// An evaluation's failure as the plant reports it.
    fn plant_error(e: Self::Error) -> PlantError;
}

/// The substep count of a plant's options, checked (≥ 1).
pub(crate) fn check_substeps(substeps: usize) -> Result<(), PlantError> {
    if substeps == 0 {
        return Err(PlantError::Input("substeps must be at least 1".into()));
    }
    Ok(())
}

/// The core of an analytic plant of state space `S`.
#[derive(Clone, Debug)]
pub(crate) struct ManifoldPlant<S: PlantState> {
    /// The model as the plant interface reports it (the field keeps its own copy).
    pub system: System,
    /// The vector field the state is integrated along.
    pub field: S::Field,
    integrator: Rkmk4<S>,
    /// The state now.
    pub state: S,
    /// RKMK4 steps per control step, ≥ 1 ([`check_substeps`]).
    substeps: usize,
    /// Work done by the inputs and disturbances since the start, J.
    pub work: f64,
}

impl<S: PlantState> ManifoldPlant<S> {
    /// A plant at `initial` (already checked against the model), at zero work.
    pub fn new(
        system: System,
        field: S::Field,
        integrator: Rkmk4<S>,
        initial: S,
        substeps: usize,
    ) -> Self {
        Self {
            system,
            field,
            integrator,
            state: initial,
            substeps,
            work: 0.0,
        }
    }

    /// The arguments of [`Plant::step`](slung_plant::Plant::step) checked as every plant
    /// checks them.
    pub fn check_step(&self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.state.time(), inputs, dt)
    }

    /// Advances by `dt` with `input` held: `substeps` RKMK4 steps of dt/substeps, the
    /// time then set to exactly t₀ + dt; fails when the state or the work became
    /// non-finite or the state left the manifold by more than [`MANIFOLD_DRIFT_LIMIT`].
    /// On failure the state and the work are those the failing step reached.
    pub fn advance(&mut self, input: &S::Input, dt: f64) -> Result<(), PlantError> {
        let t0 = self.state.time();
        let h = dt / self.substeps as f64;
        for _ in 0..self.substeps {
            self.work += self
                .integrator
                .step(&mut self.field, &mut self.state, input, h)
                .map_err(S::plant_error)?;
        }
        // Land exactly on t₀ + dt whatever the substep round-off.
        self.state.set_time(t0 + dt);
        let t = self.state.time();
        if !self.state.all_finite() || !self.work.is_finite() {
            return Err(PlantError::Diverged {
                t,
                what: "a state component became NaN or infinite".into(),
            });
        }
        let drift = self.state.manifold_drift();
        if drift.is_nan() || drift > MANIFOLD_DRIFT_LIMIT {
            return Err(PlantError::Diverged {
                t,
                what: format!("the state left the manifold by {drift:.3e}"),
            });
        }
        Ok(())
    }
}
