//! [`EnginePlant`]: the one rapier plant, behind the [`Plant`] interface, for every kind
//! of system; [`RapierPlant`](crate::RapierPlant) (Ch. 2–3) and
//! [`RapierAssemblyPlant`](crate::RapierAssemblyPlant) (Ch. 4) are it over their trees.
//!
//! Construction checks everything before touching rapier, builds the tree, writes the
//! initial state and reads it back. A control step is `substeps` engine steps; before
//! each one, every vehicle's thrust −fᵢRᵢe₃ and moment Mᵢ + Δ_Ri are re-applied along its
//! body axes of that instant and Δ_xi inertially (see `forcing`), and after each one the
//! plant stops at the first non-finite velocity.

use std::fmt;

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_models::System;
use slung_plant::{check_step, Input, Plant, PlantError, SystemState};

use crate::system_tree::SystemTree;
use crate::{forcing, settings, tree, EngineOptions};

/// Tolerance on the initial state's distance from the manifold (as the analytic plant).
pub(crate) const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// How far the state read back after writing the initial state may be from it (see
/// `verify`).
const READBACK_TOLERANCE: f64 = 1e-12;

/// A system simulated by rapier's reduced-coordinate multibody, as one tree (DESIGN.md
/// §1, §4). States in and out are in the thesis frame.
pub struct EnginePlant<T: SystemTree> {
    pub(crate) model: T::Model,
    /// The model as the plant interface reports it.
    system: System,
    pub(crate) world: PhysicsWorld,
    /// Where each body of the model is in `world`.
    pub(crate) tree: T,
    /// The disturbance, as the engine steps evaluate it.
    disturbance: T::StepDisturbance,
    pub(crate) options: EngineOptions,
    t: f64,
}

impl<T: SystemTree> fmt::Debug for EnginePlant<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (counted, count) = self.tree.debug_count();
        f.debug_struct(T::PLANT)
            .field("model", &self.system.name())
            .field(counted, &count)
            .field("options", &self.options)
            .field("t", &self.t)
            .finish_non_exhaustive()
    }
}

impl<T: SystemTree> EnginePlant<T> {
    /// A plant of `model` starting from `initial` (thesis frame), under `disturbance`.
    ///
    /// Fails, naming the element, on a model, state, disturbance or option it cannot
    /// simulate; never panics.
    pub(crate) fn start(
        model: T::Model,
        initial: T::State,
        disturbance: T::Disturbance,
        options: EngineOptions,
    ) -> Result<Self, PlantError> {
        options.check()?;
        T::check(&model, &initial, &disturbance)?;

        let (mut world, tree) = T::build(&model, &options)?;
        tree.write(&mut world, &initial)?;
        let plant = Self {
            disturbance: T::step_disturbance(disturbance, &initial),
            system: model.clone().into(),
            model,
            world,
            tree,
            options,
            t: T::time(&initial),
        };
        plant.verify_initial_state(&initial)?;
        Ok(plant)
    }

    /// The options.
    pub fn options(&self) -> EngineOptions {
        self.options
    }

    /// The current state in the kind's coordinates.
    pub(crate) fn current_state(&self) -> T::State {
        // Every handle was checked at construction and none is ever removed, so the read
        // cannot fail; a NaN state reports a failure the way step() would.
        self.tree
            .read(&self.world, self.t)
            .unwrap_or_else(|_| self.tree.nan_state(self.t))
    }

    /// Reads the state and compares it with what was written.
    fn verify_initial_state(&self, initial: &T::State) -> Result<(), PlantError> {
        let read = self.tree.read(&self.world, T::time(initial))?;
        self.tree.gaps(&read, initial).check(READBACK_TOLERANCE)
    }

    /// Every generalised velocity (or, for a plain body, its velocity) is finite and
    /// rapier quarantined nothing.
    fn check_finite(&self) -> Result<(), PlantError> {
        let diverged = |what: String| PlantError::Diverged { t: self.t, what };
        if let Some(h) = self.world.quarantine().bodies().first() {
            let name = self
                .tree
                .bodies()
                .find(|b| b.handle == *h)
                .map(|b| b.name.clone())
                .unwrap_or_else(|| "a body".into());
            return Err(diverged(format!(
                "rapier quarantined {name} (its pose or velocity became NaN or infinite)"
            )));
        }
        let root = self.tree.root();
        let finite = match root.multibody(&self.world) {
            Some(mb) => mb.generalized_velocity().iter().all(|v| v.is_finite()),
            None => self
                .world
                .bodies
                .get(root.handle)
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

impl<T: SystemTree> Plant for EnginePlant<T> {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn model(&self) -> &System {
        &self.system
    }

    fn state(&self) -> SystemState {
        self.current_state().into()
    }

    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.t, inputs, dt)?;
        let t0 = self.t;
        let n = self.options.substeps;
        let h = dt / n as f64;
        self.world.integration_parameters = settings::integration_parameters(h);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            // Thrust −fᵢRᵢe₃ and Mᵢ (+ Δ_Ri) along vehicle i's axes of this instant, Δ_xi
            // inertial: re-applied before every engine step (see `forcing`).
            for (i, (u, vehicle)) in inputs.iter().zip(self.tree.vehicles()).enumerate() {
                let (df, dm) = self
                    .tree
                    .disturbance_on(&self.disturbance, &self.world, i, t)?;
                if !forcing::apply(&mut self.world, vehicle.handle, u, &df, &dm) {
                    return Err(tree::lost(self.tree.root()));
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
