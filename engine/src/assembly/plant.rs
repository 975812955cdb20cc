//! [`RapierAssemblyPlant`]: the engine plant of a payload assembly behind the
//! [`Plant`] interface.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::{Mat3, Vec3};
use slung_models::{PayloadAssembly, System};
use slung_plant::{
    check_step, AssemblyDisturbance, AssemblyState, CarrierState, Input, LinkState, Plant,
    PlantError, RigidBodyState, SystemState,
};

use super::build::{build, AssemblyTree};
use super::energy::{self, AssemblyPoints};
use super::state;
use crate::{forcing, settings, tree, EngineOptions};

/// Tolerance on the initial state's distance from the manifold (as the analytic plant).
const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// How far the state read back after writing the initial state may be from it: the round
/// trip (matrix → quaternion → matrix, direction → shortest arc → axis) costs a few ulps;
/// anything larger means the engine is not in the state it was given.
const READBACK_TOLERANCE: f64 = 1e-12;

/// The assembly of a [`PayloadAssembly`] simulated by rapier's reduced-coordinate
/// multibody, one tree rooted at the payload (DESIGN.md §4). States in and out are in the
/// thesis frame.
pub struct RapierAssemblyPlant {
    model: PayloadAssembly,
    /// The model as the plant interface reports it.
    system: System,
    world: PhysicsWorld,
    bodies: AssemblyTree,
    disturbance: AssemblyDisturbance,
    options: EngineOptions,
    t: f64,
}

impl std::fmt::Debug for RapierAssemblyPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierAssemblyPlant")
            .field("model", &self.model.name)
            .field("vehicles", &self.bodies.carriers.len())
            .field("options", &self.options)
            .field("t", &self.t)
            .finish_non_exhaustive()
    }
}

impl RapierAssemblyPlant {
    /// A plant of `model` starting from `initial` (thesis frame), under the fixed
    /// `disturbance` (a force on each vehicle, inertial, and a moment on each vehicle, its
    /// body frame).
    ///
    /// Fails, naming the element, on a model, state, disturbance or option it cannot
    /// simulate; never panics.
    pub fn new(
        model: PayloadAssembly,
        initial: AssemblyState,
        disturbance: AssemblyDisturbance,
        options: EngineOptions,
    ) -> Result<Self, PlantError> {
        options.check()?;
        model.validate()?;
        for c in &model.carriers {
            let a = c.quadrotor.cable_attachment;
            if a != Vec3::zeros() {
                return Err(PlantError::Unsupported(format!(
                    "{}: cable attached at [{}, {}, {}] m from the centre of mass; in an \
                     assembly the cable joins the vehicle at its centre of mass (thesis eq. xi)",
                    c.quadrotor.name, a.x, a.y, a.z
                )));
            }
        }
        initial.check(&model, INITIAL_STATE_TOLERANCE)?;
        check_disturbance(&disturbance, &model)?;

        let (mut world, bodies) = build(&model, &options)?;
        state::write(&mut world, &bodies, &initial)?;
        let plant = Self {
            system: System::from(model.clone()),
            model,
            world,
            bodies,
            disturbance,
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

    /// The payload, vehicles and link point masses where rapier has them now (thesis
    /// frame).
    pub fn body_points(&self) -> Result<AssemblyPoints, PlantError> {
        energy::points(&self.world, &self.bodies, &self.model)
    }

    /// The mechanical energy T + V of the system the engine integrates (its link inertia
    /// included), J, with the potential −m g e₃·x of every centre of mass.
    pub fn mechanical_energy(&self) -> Result<f64, PlantError> {
        energy::mechanical_energy(
            &self.world,
            &self.bodies,
            &self.model,
            self.options.link_inertia,
        )
    }

    /// Reads the state and compares it with what was written.
    fn verify_initial_state(&self, initial: &AssemblyState) -> Result<(), PlantError> {
        let s = state::read(&self.world, &self.bodies, initial.t)?;
        let rel = |a: &Vec3, b: &Vec3| (a - b).norm() / (1.0 + b.norm());
        let (p, w) = (&s.payload, &initial.payload);
        let name = &self.model.payload.name;
        let mut worst = vec![
            (format!("x of {name}"), rel(&p.x, &w.x)),
            (format!("v of {name}"), rel(&p.v, &w.v)),
            (format!("R of {name}"), (p.r - w.r).norm()),
            (format!("Omega of {name}"), rel(&p.omega, &w.omega)),
        ];
        for ((a, w), m) in s
            .carriers
            .iter()
            .zip(&initial.carriers)
            .zip(&self.model.carriers)
        {
            let q = &m.quadrotor.name;
            worst.push((format!("R of {q}"), (a.r - w.r).norm()));
            worst.push((format!("Omega of {q}"), rel(&a.omega, &w.omega)));
            for ((al, wl), lm) in a.links.iter().zip(&w.links).zip(&m.cable) {
                let omega = wl.omega - wl.q * wl.q.dot(&wl.omega);
                worst.push((format!("q of {}", lm.name), (al.q - wl.q).norm()));
                worst.push((format!("omega of {}", lm.name), rel(&al.omega, &omega)));
            }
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

    /// Every generalised velocity is finite and rapier quarantined nothing.
    fn check_finite(&self) -> Result<(), PlantError> {
        let diverged = |what: String| PlantError::Diverged { t: self.t, what };
        if let Some(h) = self.world.quarantine().bodies().first() {
            let name = self
                .bodies
                .bodies()
                .find(|b| b.handle == *h)
                .map(|b| b.name.clone())
                .unwrap_or_else(|| "a body".into());
            return Err(diverged(format!(
                "rapier quarantined {name} (its pose or velocity became NaN or infinite)"
            )));
        }
        let finite = self
            .bodies
            .payload
            .multibody(&self.world)
            .map(|mb| mb.generalized_velocity().iter().all(|v| v.is_finite()))
            .unwrap_or(false);
        if finite {
            Ok(())
        } else {
            Err(diverged("a velocity became NaN or infinite".into()))
        }
    }
}

impl RapierAssemblyPlant {
    /// The current state in the Ch. 4 coordinates.
    pub fn assembly_state(&self) -> AssemblyState {
        // Every handle was checked at construction and none is ever removed, so the read
        // cannot fail; a NaN state reports a failure the way step() would.
        state::read(&self.world, &self.bodies, self.t)
            .unwrap_or_else(|_| nan_state(&self.model, self.t))
    }
}

impl Plant for RapierAssemblyPlant {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn model(&self) -> &System {
        &self.system
    }

    fn state(&self) -> SystemState {
        SystemState::Assembly(self.assembly_state())
    }

    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.t, inputs, dt)?;
        let t0 = self.t;
        let n = self.options.substeps;
        let h = dt / n as f64;
        self.world.integration_parameters = settings::integration_parameters(h);
        for k in 0..n {
            // Thrust −fᵢRᵢe₃ and Mᵢ (+ Δ_Ri) along vehicle i's axes of this instant, Δ_xi
            // inertial: re-applied before every engine step (see `forcing`).
            for (i, (u, cb)) in inputs.iter().zip(&self.bodies.carriers).enumerate() {
                let (df, dm) = (self.disturbance.force(i), self.disturbance.moment(i));
                if !forcing::apply(&mut self.world, cb.vehicle.handle, u, &df, &dm) {
                    return Err(tree::lost(&self.bodies.payload));
                }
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

/// A state of NaNs shaped like `model`.
fn nan_state(model: &PayloadAssembly, t: f64) -> AssemblyState {
    let nan = Vec3::repeat(f64::NAN);
    AssemblyState {
        t,
        payload: RigidBodyState {
            x: nan,
            v: nan,
            r: Mat3::repeat(f64::NAN),
            omega: nan,
        },
        carriers: model
            .carriers
            .iter()
            .map(|c| CarrierState {
                r: Mat3::repeat(f64::NAN),
                omega: nan,
                links: vec![LinkState { q: nan, omega: nan }; c.cable.len()],
            })
            .collect(),
    }
}

/// At most one force and one moment per vehicle, all finite.
fn check_disturbance(d: &AssemblyDisturbance, model: &PayloadAssembly) -> Result<(), PlantError> {
    let n = model.carriers.len();
    for (what, v) in [("force", &d.vehicle_force), ("moment", &d.vehicle_moment)] {
        if v.len() > n {
            return Err(PlantError::Input(format!(
                "disturbance: {} vehicle {what}s for an assembly of {n} vehicles",
                v.len()
            )));
        }
        if let Some(i) = v.iter().position(|x| x.iter().any(|c| !c.is_finite())) {
            return Err(PlantError::Input(format!(
                "disturbance {what} on {} has a non-finite component",
                model.carriers[i].quadrotor.name
            )));
        }
    }
    Ok(())
}
