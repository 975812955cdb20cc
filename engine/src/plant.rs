//! [`RapierPlant`]: the engine plant behind the [`Plant`] interface.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::{System, VehicleModel};
use slung_plant::{
    check_step, Disturbance, Input, Plant, PlantError, Regressor, State, SystemState,
};

use crate::vehicle::build::{build, Vehicle};
use crate::vehicle::points::{self, BodyPoints};
use crate::vehicle::state;
use crate::{forcing, settings, EngineOptions};

/// Tolerance on the initial state's distance from the manifold (as the analytic plant).
const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// How far the state read back after writing the initial state may be from it. The
/// round trip (matrix → quaternion → matrix, direction → shortest arc → axis) costs a
/// few ulps; anything larger means the engine is not in the state it was given.
const READBACK_TOLERANCE: f64 = 1e-12;

/// The vehicle of a [`VehicleModel`] simulated by rapier's reduced-coordinate multibody
/// (DESIGN.md §1, §4). States in and out are in the thesis frame.
pub struct RapierPlant {
    model: VehicleModel,
    /// The model as the plant interface reports it.
    system: System,
    world: PhysicsWorld,
    vehicle: Vehicle,
    disturbance: Disturbance,
    /// Δ_x, Δ_R when the disturbance does not depend on the state (no read-back needed).
    constant_disturbance: Option<(Vec3, Vec3)>,
    options: EngineOptions,
    t: f64,
}

impl std::fmt::Debug for RapierPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierPlant")
            .field("model", &self.model.name)
            .field("links", &self.vehicle.links.len())
            .field("options", &self.options)
            .field("t", &self.t)
            .finish_non_exhaustive()
    }
}

impl RapierPlant {
    /// A plant of `model` starting from `initial` (thesis frame), under `disturbance`.
    ///
    /// Fails, naming the element, on a model, state, disturbance or option it cannot
    /// simulate; never panics.
    pub fn new(
        model: VehicleModel,
        initial: State,
        disturbance: Disturbance,
        options: EngineOptions,
    ) -> Result<Self, PlantError> {
        options.check()?;
        model.validate()?;
        initial.check(&model, INITIAL_STATE_TOLERANCE)?;
        check_disturbance(&disturbance, &initial)?;

        let (mut world, vehicle) = build(&model, &options)?;
        state::write(&mut world, &vehicle, &initial)?;
        let constant_disturbance = (matches!(disturbance.regressor_x, Regressor::Identity)
            && matches!(disturbance.regressor_r, Regressor::Identity))
        .then(|| (disturbance.force(&initial), disturbance.moment(&initial)));
        let plant = Self {
            system: System::from(model.clone()),
            model,
            world,
            vehicle,
            disturbance,
            constant_disturbance,
            options,
            t: initial.t,
        };
        plant.verify_initial_state(&initial)?;
        Ok(plant)
    }

    /// The options.
    pub fn options(&self) -> EngineOptions {
        self.options
    }

    /// The joints and point masses where rapier has them now (thesis frame).
    pub fn body_points(&self) -> Result<BodyPoints, PlantError> {
        points::points(&self.world, &self.vehicle, &self.model)
    }

    /// The principal moments of inertia the engine gives each link (perpendicular,
    /// perpendicular, axial), kg m²: the model's, with `link_inertia` for each zero.
    pub fn link_principal_inertia(&self) -> Vec<[f64; 3]> {
        self.model
            .cable
            .iter()
            .map(|l| crate::mass::link_principal_inertia(l, self.options.link_inertia).to_array())
            .collect()
    }

    /// Reads the state and compares it with what was written.
    fn verify_initial_state(&self, initial: &State) -> Result<(), PlantError> {
        let s = state::read(&self.world, &self.vehicle, initial.t)?;
        let b = (&s.body, &initial.body);
        let mut worst = [
            ("x", (b.0.x - b.1.x).norm() / (1.0 + b.1.x.norm())),
            ("v", (b.0.v - b.1.v).norm() / (1.0 + b.1.v.norm())),
            ("R", (b.0.r - b.1.r).norm()),
            (
                "Omega",
                (b.0.omega - b.1.omega).norm() / (1.0 + b.1.omega.norm()),
            ),
        ]
        .map(|(what, e)| (what.to_string(), e))
        .to_vec();
        for (i, (a, w)) in s.links.iter().zip(&initial.links).enumerate() {
            let name = &self.model.cable[i].name;
            let omega = w.omega - w.q * w.q.dot(&w.omega);
            worst.push((format!("q of {name}"), (a.q - w.q).norm()));
            worst.push((
                format!("omega of {name}"),
                (a.omega - omega).norm() / (1.0 + omega.norm()),
            ));
        }
        match worst
            .into_iter()
            .find(|(_, e)| e.is_nan() || *e > READBACK_TOLERANCE)
        {
            None => Ok(()),
            Some((what, e)) => Err(PlantError::InitialState(format!(
                "the engine does not hold the initial {what}: read back {e:.3e} away"
            ))),
        }
    }

    /// Every generalised velocity (or, for a bare quadrotor, its velocity) is finite and
    /// rapier quarantined nothing.
    fn check_finite(&self) -> Result<(), PlantError> {
        let diverged = |what: String| PlantError::Diverged { t: self.t, what };
        if let Some(h) = self.world.quarantine().bodies().first() {
            let name = self
                .vehicle
                .bodies()
                .find(|b| b.handle == *h)
                .map(|b| b.name.clone())
                .unwrap_or_else(|| "a body".into());
            return Err(diverged(format!(
                "rapier quarantined {name} (its pose or velocity became NaN or infinite)"
            )));
        }
        let finite = match self.vehicle.root.multibody(&self.world) {
            Some(mb) => mb.generalized_velocity().iter().all(|v| v.is_finite()),
            None => self
                .world
                .bodies
                .get(self.vehicle.root.handle)
                .map(|rb| rb.linvel().is_finite() && rb.angvel().is_finite())
                .unwrap_or(false),
        };
        if finite {
            Ok(())
        } else {
            Err(diverged("a velocity became NaN or infinite".into()))
        }
    }
}

impl RapierPlant {
    /// The current state in the Ch. 2–3 coordinates.
    pub fn vehicle_state(&self) -> State {
        // Every handle was checked at construction and none is ever removed, so the
        // read cannot fail; a NaN state reports a failure the way step() would.
        state::read(&self.world, &self.vehicle, self.t).unwrap_or_else(|_| State {
            t: self.t,
            body: slung_plant::RigidBodyState {
                x: Vec3::repeat(f64::NAN),
                v: Vec3::repeat(f64::NAN),
                r: slung_geometry::Mat3::repeat(f64::NAN),
                omega: Vec3::repeat(f64::NAN),
            },
            links: Vec::new(),
        })
    }
}

impl Plant for RapierPlant {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn model(&self) -> &System {
        &self.system
    }

    fn state(&self) -> SystemState {
        SystemState::Vehicle(self.vehicle_state())
    }

    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.t, inputs, dt)?;
        let input = &inputs[0];
        let t0 = self.t;
        let n = self.options.substeps;
        let h = dt / n as f64;
        self.world.integration_parameters = settings::integration_parameters(h);
        for k in 0..n {
            let (df, dm) = match self.constant_disturbance {
                Some(d) => d,
                None => {
                    let s = state::read(&self.world, &self.vehicle, t0 + k as f64 * h)?;
                    (self.disturbance.force(&s), self.disturbance.moment(&s))
                }
            };
            if !forcing::apply(&mut self.world, self.vehicle.root.handle, input, &df, &dm) {
                return Err(PlantError::Unsupported(format!(
                    "{}: its body is missing from the rapier world",
                    self.vehicle.root.name
                )));
            }
            self.world.step();
            self.t = t0 + (k + 1) as f64 * h;
            self.check_finite()?;
        }
        // Land exactly on t₀ + dt whatever the substep round-off.
        self.t = t0 + dt;
        Ok(())
    }
}

/// θ must have one entry per column of W, and be finite.
fn check_disturbance(d: &Disturbance, initial: &State) -> Result<(), PlantError> {
    for (name, w, theta) in [
        ("x", &d.regressor_x, &d.theta_x),
        ("R", &d.regressor_r, &d.theta_r),
    ] {
        let w_at = w.evaluate(initial);
        if w_at.nrows() != 3 || theta.len() != w_at.ncols() {
            return Err(PlantError::Input(format!(
                "disturbance W_{name} is {}×{} but must be 3×{} for θ_{name}",
                w_at.nrows(),
                w_at.ncols(),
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
