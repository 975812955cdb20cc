//! The analytic assembly plant: the Ch. 4 vector field integrated by RKMK4.

use slung_geometry::{orthogonality_error, unit_norm_error};
use slung_models::{PayloadAssembly, System};
use slung_plant::{
    check_step, AssemblyDisturbance, AssemblyState, Input, Plant, PlantError, SystemState,
};

use super::accelerations::{AssemblyField, AssemblySolver};
use super::energy::assembly_mechanical_energy;
use super::lie_rk4::AssemblyLieRk4;

/// Options of the analytic assembly plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyOptions {
    /// RKMK4 steps per control step (the inputs are held over all of them), ≥ 1. One
    /// step per 1 ms control step is accurate for the thesis' models, as for the Ch. 3
    /// plant (analytic/tests/assembly_invariants.rs measures the error).
    pub substeps: usize,
    /// Which solve of the equations of motion.
    pub solver: AssemblySolver,
}

impl Default for AssemblyOptions {
    fn default() -> Self {
        Self {
            substeps: 1,
            solver: AssemblySolver::Auto,
        }
    }
}

/// Tolerance on the initial state's distance from the manifold.
const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// Largest distance from the manifold accepted after a step before the run is declared
/// diverged (the integrator keeps it at round-off, ~1e-15).
const MANIFOLD_DRIFT_LIMIT: f64 = 1e-6;

/// The analytic plant `multi_quad_payload` (thesis Ch. 4, Prop. 4.1 as derived in
/// docs/derivation-ch4.md).
#[derive(Clone, Debug)]
pub struct AssemblyAnalyticPlant {
    /// The model as the plant interface reports it (the field keeps its own copy).
    system: System,
    field: AssemblyField,
    integrator: AssemblyLieRk4,
    state: AssemblyState,
    /// The state before the current step, restored when a step fails.
    backup: AssemblyState,
    options: AssemblyOptions,
    work: f64,
}

impl AssemblyAnalyticPlant {
    /// A plant of `model` starting from `initial`, under the fixed `disturbance`.
    pub fn new(
        model: PayloadAssembly,
        initial: AssemblyState,
        disturbance: AssemblyDisturbance,
        options: AssemblyOptions,
    ) -> Result<Self, PlantError> {
        if options.substeps == 0 {
            return Err(PlantError::Input("substeps must be at least 1".into()));
        }
        let field = AssemblyField::new(model, disturbance, options.solver)?;
        initial.check(&field.prepared.model, INITIAL_STATE_TOLERANCE)?;
        Ok(Self {
            system: System::Assembly(field.prepared.model.clone()),
            integrator: AssemblyLieRk4::new(&field, &initial),
            field,
            backup: initial.clone(),
            state: initial,
            options,
            work: 0.0,
        })
    }

    /// The state without copying it.
    pub fn state_ref(&self) -> &AssemblyState {
        &self.state
    }

    /// The current state in the Ch. 4 coordinates (a copy).
    pub fn assembly_state(&self) -> AssemblyState {
        self.state.clone()
    }

    /// Work done by thrust, moments and disturbances since the start, J.
    pub fn work(&self) -> f64 {
        self.work
    }

    /// Mechanical energy T + V now, J.
    pub fn energy(&self) -> f64 {
        assembly_mechanical_energy(&self.field.prepared.model, &self.state)
    }

    /// The options.
    pub fn options(&self) -> AssemblyOptions {
        self.options
    }

    /// The disturbance.
    pub fn disturbance(&self) -> &AssemblyDisturbance {
        &self.field.disturbance
    }

    /// True when the O(Σnᵢ) tension solve is in use (the thesis' point-mass cables).
    pub fn uses_structured_solve(&self) -> bool {
        self.field.is_structured()
    }

    fn advance(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        let t0 = self.state.t;
        let h = dt / self.options.substeps as f64;
        for _ in 0..self.options.substeps {
            self.work += self
                .integrator
                .step(&mut self.field, &mut self.state, inputs, h)?;
        }
        // Land exactly on t₀ + dt whatever the substep round-off.
        self.state.t = t0 + dt;
        if !self.state.is_finite() || !self.work.is_finite() {
            return Err(PlantError::Diverged {
                t: self.state.t,
                what: "a state component became NaN or infinite".into(),
            });
        }
        let s = &self.state;
        let mut drift = orthogonality_error(&s.payload.r);
        for c in &s.carriers {
            drift = drift.max(orthogonality_error(&c.r));
            for l in &c.links {
                drift = drift.max(unit_norm_error(&l.q));
            }
        }
        if drift.is_nan() || drift > MANIFOLD_DRIFT_LIMIT {
            return Err(PlantError::Diverged {
                t: self.state.t,
                what: format!("the state left the manifold by {drift:.3e}"),
            });
        }
        Ok(())
    }
}

impl Plant for AssemblyAnalyticPlant {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn model(&self) -> &System {
        &self.system
    }

    fn state(&self) -> SystemState {
        SystemState::Assembly(self.state.clone())
    }

    fn read_state(&self, out: &mut SystemState) {
        match out {
            SystemState::Assembly(s) => copy_state(s, &self.state),
            other => *other = SystemState::Assembly(self.state.clone()),
        }
    }

    /// Advances by `dt` with `inputs[i]` held on vehicle i (zero-order hold). On any
    /// error the state and the work are left as they were before the call.
    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.state.t, inputs, dt)?;
        copy_state(&mut self.backup, &self.state);
        let work = self.work;
        let result = self.advance(inputs, dt);
        if result.is_err() {
            std::mem::swap(&mut self.state, &mut self.backup);
            self.work = work;
        }
        result
    }
}

/// `dst` = `src` for states of one model, reusing `dst`'s allocations (the derived
/// `clone_from` reallocates every cable's link vector each control step).
fn copy_state(dst: &mut AssemblyState, src: &AssemblyState) {
    if dst.carriers.len() != src.carriers.len()
        || dst
            .carriers
            .iter()
            .zip(&src.carriers)
            .any(|(d, s)| d.links.len() != s.links.len())
    {
        dst.clone_from(src);
        return;
    }
    dst.t = src.t;
    dst.payload = src.payload;
    for (d, s) in dst.carriers.iter_mut().zip(&src.carriers) {
        d.r = s.r;
        d.omega = s.omega;
        d.links.copy_from_slice(&s.links);
    }
}
