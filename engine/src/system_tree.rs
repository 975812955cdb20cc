//! What the one engine plant needs to know about a kind of system (thesis Ch. 2–3 or
//! Ch. 4): its own model, state and disturbance types, how its tree is built and put in a
//! state, how the state is read back, and which bodies carry the vehicles' inputs.
//!
//! Everything else — the checks, the substep loop, the forcing, the divergence watch —
//! is the same for every kind and lives once, in `plant`.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::System;
use slung_plant::{PlantError, SystemState};

use crate::tree::TreeBody;
use crate::verify::Gaps;
use crate::EngineOptions;

/// A kind of system as one rapier multibody tree: implemented by the tree of each kind
/// (`VehicleTree`, `AssemblyTree`), which knows where each body of the model is.
pub trait SystemTree: Sized {
    /// The kind's model.
    type Model: Clone + Into<System>;
    /// The kind's state, in the thesis' coordinates.
    type State: Into<SystemState>;
    /// The disturbance as the plant's constructor takes it.
    type Disturbance;
    /// The disturbance as every engine step evaluates it.
    type StepDisturbance;
    /// The public name of the plant of this kind (for `Debug`).
    const PLANT: &'static str;

    /// Rejects a model, initial state or disturbance the engine cannot simulate, naming
    /// the element (the options are checked before).
    fn check(
        model: &Self::Model,
        initial: &Self::State,
        disturbance: &Self::Disturbance,
    ) -> Result<(), PlantError>;

    /// A rapier world holding `model`, every body at the origin at rest, and the tree.
    fn build(
        model: &Self::Model,
        options: &EngineOptions,
    ) -> Result<(PhysicsWorld, Self), PlantError>;

    /// Puts the tree in `state`; once, on the freshly built world.
    fn write(&self, world: &mut PhysicsWorld, state: &Self::State) -> Result<(), PlantError>;

    /// The state of the tree at time `t`.
    fn read(&self, world: &PhysicsWorld, t: f64) -> Result<Self::State, PlantError>;

    /// A state of NaNs shaped like the tree, at time `t` (what a failed read reports).
    fn nan_state(&self, t: f64) -> Self::State;

    /// The time of `state`.
    fn time(state: &Self::State) -> f64;

    /// How far `read` is from `written`, element by element.
    fn gaps(&self, read: &Self::State, written: &Self::State) -> Gaps;

    /// The disturbance `disturbance` prepared for the engine steps from `initial`.
    fn step_disturbance(
        disturbance: Self::Disturbance,
        initial: &Self::State,
    ) -> Self::StepDisturbance;

    /// The disturbance force (inertial) and moment (body frame) on vehicle `vehicle` at
    /// time `t`, thesis frame.
    fn disturbance_on(
        &self,
        disturbance: &Self::StepDisturbance,
        world: &PhysicsWorld,
        vehicle: usize,
        t: f64,
    ) -> Result<(Vec3, Vec3), PlantError>;

    /// The root of the tree.
    fn root(&self) -> &TreeBody;

    /// Every body of the tree, the root first.
    fn bodies(&self) -> impl Iterator<Item = &TreeBody>;

    /// The quadrotors, in model order: vehicle i takes input i.
    fn vehicles(&self) -> impl Iterator<Item = &TreeBody>;

    /// What the plant's `Debug` counts, and how many there are.
    fn debug_count(&self) -> (&'static str, usize);
}
