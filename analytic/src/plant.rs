//! The analytic plant: the vector field of [`VectorField`] integrated by [`LieRk4`].

use slung_geometry::{orthogonality_error, unit_norm_error};
use slung_models::{System, VehicleModel};
use slung_plant::{
    check_step, Disturbance, Input, Plant, PlantError, Regressor, State, SystemState,
};

use crate::{mechanical_energy, LieRk4, VectorField};

/// How the coupled translational equations are solved at each evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Solver {
    /// The O(n) articulated recursion along the chain (default).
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

/// Tolerance on the initial state's distance from the manifold.
const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// The analytic plant `quadrotor` (no cable links: Ch. 2, EL1–EL4) or `quadrotor_cable`
/// (n ≥ 1 links: Ch. 3, Prop. 3.1).
#[derive(Clone, Debug)]
pub struct AnalyticPlant {
    /// The model as the plant interface reports it (the field keeps its own copy).
    system: System,
    field: VectorField,
    integrator: LieRk4,
    state: State,
    options: AnalyticOptions,
    work: f64,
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
        if options.substeps == 0 {
            return Err(PlantError::Input("substeps must be at least 1".into()));
        }
        for (name, w, theta) in [
            ("x", &disturbance.regressor_x, &disturbance.theta_x),
            ("R", &disturbance.regressor_r, &disturbance.theta_r),
        ] {
            let cols = match w {
                Regressor::Identity => 3,
                Regressor::Custom(f) => f(&initial).ncols(),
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
        Ok(Self {
            system: System::Vehicle(model.clone()),
            integrator: LieRk4::new(&initial),
            field: VectorField::new(model, disturbance, options.solver),
            state: initial,
            options,
            work: 0.0,
        })
    }

    /// The thesis name of this plant: `quadrotor` or `quadrotor_cable`.
    pub fn kind(&self) -> &'static str {
        if self.field.model().link_count() == 0 {
            "quadrotor"
        } else {
            "quadrotor_cable"
        }
    }

    /// The state without copying it.
    pub fn state_ref(&self) -> &State {
        &self.state
    }

    /// The current state in the Ch. 2–3 coordinates (a copy).
    pub fn vehicle_state(&self) -> State {
        self.state.clone()
    }

    /// The vector field (for linearisations and tests).
    pub fn field_mut(&mut self) -> &mut VectorField {
        &mut self.field
    }

    /// Work done on the vehicle by thrust, moment and disturbances since the start, J.
    pub fn work(&self) -> f64 {
        self.work
    }

    /// Mechanical energy T + V now, J.
    pub fn energy(&self) -> f64 {
        mechanical_energy(self.field.model(), &self.state)
    }

    /// The options.
    pub fn options(&self) -> AnalyticOptions {
        self.options
    }
}

impl Plant for AnalyticPlant {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn model(&self) -> &System {
        &self.system
    }

    fn state(&self) -> SystemState {
        SystemState::Vehicle(self.state.clone())
    }

    fn read_state(&self, out: &mut SystemState) {
        match out {
            SystemState::Vehicle(s) => s.clone_from(&self.state),
            other => *other = SystemState::Vehicle(self.state.clone()),
        }
    }

    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.state.t, inputs, dt)?;
        let input = &inputs[0];
        let t0 = self.state.t;
        let h = dt / self.options.substeps as f64;
        for _ in 0..self.options.substeps {
            self.work += self
                .integrator
                .step(&mut self.field, &mut self.state, input, h);
        }
        // Land exactly on t₀ + dt whatever the substep round-off.
        self.state.t = t0 + dt;
        if !self.state.is_finite() {
            return Err(PlantError::Diverged {
                t: self.state.t,
                what: "a state component became NaN or infinite".into(),
            });
        }
        let drift = orthogonality_error(&self.state.body.r).max(
            self.state
                .links
                .iter()
                .map(|l| unit_norm_error(&l.q))
                .fold(0.0, f64::max),
        );
        if drift > 1e-6 {
            return Err(PlantError::Diverged {
                t: self.state.t,
                what: format!("the state left the manifold by {drift:.3e}"),
            });
        }
        Ok(())
    }
}
