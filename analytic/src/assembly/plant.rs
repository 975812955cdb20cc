//! The analytic assembly plant: the Ch. 4 vector field integrated by RKMK4.

use slung_geometry::ManifoldDrift;
use slung_models::{PayloadAssembly, System};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant, PlantError, SystemState};

use super::accelerations::{AssemblyField, AssemblySolver};
use super::energy::assembly_mechanical_energy;
use super::lie_rk4::assembly_stepper;
use crate::manifold_plant::{
    check_substeps, ManifoldPlant, PlantState, Screen, INITIAL_STATE_TOLERANCE,
};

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

/// The analytic plant `multi_quad_payload` (thesis Ch. 4, Prop. 4.1 as derived in
/// docs/derivation-ch4.md): the assembly's vector field integrated by RKMK4 on the shared
/// core of both analytic plants (module `manifold_plant`).
#[derive(Clone, Debug)]
pub struct AssemblyAnalyticPlant {
    core: ManifoldPlant<AssemblyState>,
    /// The state before the current step, restored when a step fails (with more than one
    /// substep; with one, the stepper keeps it: `ManifoldPlant::advance_or_restore`).
    backup: AssemblyState,
    options: AssemblyOptions,
}

impl AssemblyAnalyticPlant {
    /// A plant of `model` starting from `initial`, under the fixed `disturbance`.
    pub fn new(
        model: PayloadAssembly,
        initial: AssemblyState,
        disturbance: AssemblyDisturbance,
        options: AssemblyOptions,
    ) -> Result<Self, PlantError> {
        check_substeps(options.substeps)?;
        let field = AssemblyField::new(model, disturbance, options.solver)?;
        initial.check(&field.prepared.model, INITIAL_STATE_TOLERANCE)?;
        let integrator = assembly_stepper(&field, &initial);
        Ok(Self {
            backup: initial.clone(),
            core: ManifoldPlant::new(
                System::Assembly(field.prepared.model.clone()),
                field,
                integrator,
                initial,
                options.substeps,
            ),
            options,
        })
    }

    /// The state without copying it.
    pub fn state_ref(&self) -> &AssemblyState {
        &self.core.state
    }

    /// The current state in the Ch. 4 coordinates (a copy).
    pub fn assembly_state(&self) -> AssemblyState {
        self.core.state.clone()
    }

    /// Work done by thrust, moments and disturbances since the start, J.
    pub fn work(&self) -> f64 {
        self.core.work
    }

    /// Mechanical energy T + V now, J.
    pub fn energy(&self) -> f64 {
        assembly_mechanical_energy(&self.core.field.prepared.model, &self.core.state)
    }

    /// The options.
    pub fn options(&self) -> AssemblyOptions {
        self.options
    }

    /// The disturbance.
    pub fn disturbance(&self) -> &AssemblyDisturbance {
        &self.core.field.disturbance
    }

    /// True when the O(Σnᵢ) tension solve is in use (the thesis' point-mass cables).
    pub fn uses_structured_solve(&self) -> bool {
        self.core.field.is_structured()
    }
}

impl PlantState for AssemblyState {
    fn all_finite(&self) -> bool {
        self.is_finite()
    }

    fn manifold_drift(&self) -> f64 {
        let mut drift = ManifoldDrift::default();
        drift.rotation(&self.payload.r);
        for c in &self.carriers {
            drift.rotation(&c.r);
            for l in &c.links {
                drift.direction(&l.q);
            }
        }
        drift.value()
    }

    fn screen(&self, screen: &mut Screen) {
        screen.body(&self.payload);
        for c in &self.carriers {
            screen.vector(&c.omega);
            screen.rotation(&c.r);
            screen.links(&c.links);
        }
    }

    fn plant_error(e: PlantError) -> PlantError {
        e
    }
}

impl Plant for AssemblyAnalyticPlant {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn model(&self) -> &System {
        &self.core.system
    }

    fn state(&self) -> SystemState {
        SystemState::Assembly(self.core.state.clone())
    }

    fn read_state(&self, out: &mut SystemState) {
        match out {
            SystemState::Assembly(s) => s.clone_from(&self.core.state),
            other => *other = SystemState::Assembly(self.core.state.clone()),
        }
    }

    /// Advances by `dt` with `inputs[i]` held on vehicle i (zero-order hold). On any
    /// error the state and the work are left as they were before the call (an
    /// evaluation of the assembly can fail mid-step: a singular payload system).
    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        self.core.check_step(inputs, dt)?;
        self.core.advance_or_restore(inputs, dt, &mut self.backup)
    }
}
