//! The analytic plant of Ch. 2–3: the vector field of [`VectorField`] integrated by RKMK4
//! ([`LieRk4`](crate::LieRk4)).

use std::convert::Infallible;

use slung_geometry::ManifoldDrift;
use slung_models::{System, VehicleModel};
use slung_plant::{Disturbance, Input, Plant, PlantError, Regressor, State, SystemState};

use crate::lie_rk4::stepper;
use crate::manifold_plant::{
    check_substeps, ManifoldPlant, PlantState, Screen, INITIAL_STATE_TOLERANCE,
};
use crate::{mechanical_energy, VectorField};

/// How the coupled translational equations are solved at each evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Solver {
    /// The O(n) solve along the chain (default; `recursive` in scenario files, after
    /// the articulated recursion it once was): the tension solve for point masses on
    /// massless rods, the joint-force solve for links with inertia.
    #[default]
    Recursive,
    /// The thesis' ELwm matrix, dense LU, O(n³): the reference form.
    Dense,
}

impl std::str::FromStr for Solver {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "recursive" => Ok(Self::Recursive),
            "dense" => Ok(Self::Dense),
            other => Err(format!(
                "unknown solver '{other}' (expected 'recursive' or 'dense')"
            )),
        }
    }
}

/// Options of the analytic plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalyticOptions {
    /// RKMK4 steps per control step (the input is held over all of them), ≥ 1.
    pub substeps: usize,
    /// The linear solve of the translational equations.
    pub solver: Solver,
}

impl Default for AnalyticOptions {
    fn default() -> Self {
        Self {
            substeps: 1,
            solver: Solver::Recursive,
        }
    }
}

/// The analytic plant `quadrotor` (no cable links: Ch. 2, EL1–EL4) or `quadrotor_cable`
/// (n ≥ 1 links: Ch. 3, Prop. 3.1): [`VectorField`] integrated by RKMK4 on the shared
/// core of both analytic plants (module `manifold_plant`).
#[derive(Clone, Debug)]
pub struct AnalyticPlant {
    core: ManifoldPlant<State>,
    options: AnalyticOptions,
}

impl AnalyticPlant {
    /// A plant of `model` starting from `initial`, under `disturbance`.
    pub fn new(
        model: VehicleModel,
        initial: State,
        disturbance: Disturbance,
        options: AnalyticOptions,
    ) -> Result<Self, PlantError> {
        model.validate()?;
        if let Some(why) = model.analytic_limitation() {
            return Err(PlantError::Unsupported(why));
        }
        initial.check(&model, INITIAL_STATE_TOLERANCE)?;
        check_substeps(options.substeps)?;
        check_disturbance(&disturbance, &initial)?;
        Ok(Self {
            core: ManifoldPlant::new(
                System::Vehicle(model.clone()),
                VectorField::new(model, disturbance, options.solver),
                stepper(&initial),
                initial,
                options.substeps,
            ),
            options,
        })
    }

    /// The thesis name of this plant: `quadrotor` or `quadrotor_cable`.
    pub fn kind(&self) -> &'static str {
        if self.core.field.model().link_count() == 0 {
            "quadrotor"
        } else {
            "quadrotor_cable"
        }
    }

    /// The state without copying it.
    pub fn state_ref(&self) -> &State {
        &self.core.state
    }

    /// The current state in the Ch. 2–3 coordinates (a copy).
    pub fn vehicle_state(&self) -> State {
        self.core.state.clone()
    }

    /// The vector field (for linearisations and tests).
    pub fn field_mut(&mut self) -> &mut VectorField {
        &mut self.core.field
    }

    /// Work done on the vehicle by thrust, moment and disturbances since the start, J.
    pub fn work(&self) -> f64 {
        self.core.work
    }

    /// Mechanical energy T + V now, J.
    pub fn energy(&self) -> f64 {
        mechanical_energy(self.core.field.model(), &self.core.state)
    }

    /// The options.
    pub fn options(&self) -> AnalyticOptions {
        self.options
    }
}

/// Checks that each disturbance parameter θ (of Δ_x = W_xθ_x and Δ_R = W_Rθ_R, thesis
/// §2.3) is finite and has one entry per column of its regressor W (evaluated at the
/// initial state for a custom one).
fn check_disturbance(disturbance: &Disturbance, initial: &State) -> Result<(), PlantError> {
    for (name, w, theta) in [
        ("x", &disturbance.regressor_x, &disturbance.theta_x),
        ("R", &disturbance.regressor_r, &disturbance.theta_r),
    ] {
        let cols = match w {
            Regressor::Identity => 3,
            Regressor::Custom(f) => f(initial).ncols(),
        };
        if theta.len() != cols {
            return Err(PlantError::Input(format!(
                "disturbance θ_{name} has {} entries but W_{name} has {cols} columns",
                theta.len()
            )));
        }
        if theta.iter().any(|v| !v.is_finite()) {
            return Err(PlantError::Input(format!(
                "disturbance θ_{name} has a non-finite entry"
            )));
        }
    }
    Ok(())
}

impl PlantState for State {
    fn all_finite(&self) -> bool {
        self.is_finite()
    }

    fn manifold_drift(&self) -> f64 {
        let mut drift = ManifoldDrift::default();
        drift.rotation(&self.body.r);
        for l in &self.links {
            drift.direction(&l.q);
        }
        drift.value()
    }

    fn screen(&self, screen: &mut Screen) {
        screen.body(&self.body);
        screen.links(&self.links);
    }

    fn plant_error(never: Infallible) -> PlantError {
        match never {}
    }
}

impl Plant for AnalyticPlant {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn model(&self) -> &System {
        &self.core.system
    }

    fn state(&self) -> SystemState {
        SystemState::Vehicle(self.core.state.clone())
    }

    fn read_state(&self, out: &mut SystemState) {
        match out {
            SystemState::Vehicle(s) => s.clone_from(&self.core.state),
            other => *other = SystemState::Vehicle(self.core.state.clone()),
        }
    }

    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        self.core.check_step(inputs, dt)?;
        self.core.advance(&inputs[0], dt)
    }
}
