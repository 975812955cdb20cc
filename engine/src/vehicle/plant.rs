//! [`RapierPlant`]: the engine plant over the Ch. 2–3 vehicle's tree.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::VehicleModel;
use slung_plant::{Disturbance, PlantError, Regressor, State};

use super::build::{self, VehicleTree};
use super::points::{self, BodyPoints};
use super::state;
use crate::plant::{EnginePlant, INITIAL_STATE_TOLERANCE};
use crate::readback::{nan_link, nan_rigid_body};
use crate::system_tree::SystemTree;
use crate::tree::TreeBody;
use crate::verify::Gaps;
use crate::EngineOptions;

/// The vehicle of a [`VehicleModel`] simulated by rapier's reduced-coordinate multibody,
/// the tree rooted at the quadrotor (DESIGN.md §1, §4). States in and out are in the
/// thesis frame.
pub type RapierPlant = EnginePlant<VehicleTree>;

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
        Self::start(model, initial, disturbance, options)
    }

    /// The current state in the Ch. 2–3 coordinates.
    pub fn vehicle_state(&self) -> State {
        self.current_state()
    }

    /// The joints and point masses where rapier has them now (thesis frame).
    pub fn body_points(&self) -> Result<BodyPoints, PlantError> {
        points::points(&self.world, &self.tree, &self.model)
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
}

/// The Ch. 2–3 disturbance as the engine steps evaluate it: Δ_x = W_x θ_x, Δ_R = W_R θ_R
/// at the state of each engine step, or once for all when neither W depends on the state
/// (no read-back needed).
pub struct StateDisturbance {
    disturbance: Disturbance,
    constant: Option<(Vec3, Vec3)>,
}

impl SystemTree for VehicleTree {
    type Model = VehicleModel;
    type State = State;
    type Disturbance = Disturbance;
    type StepDisturbance = StateDisturbance;
    const PLANT: &'static str = "RapierPlant";

    fn check(model: &VehicleModel, initial: &State, d: &Disturbance) -> Result<(), PlantError> {
        model.validate()?;
        initial.check(model, INITIAL_STATE_TOLERANCE)?;
        check_disturbance(d, initial)
    }

    fn build(
        model: &VehicleModel,
        options: &EngineOptions,
    ) -> Result<(PhysicsWorld, Self), PlantError> {
        build::build(model, options)
    }

    fn write(&self, world: &mut PhysicsWorld, s: &State) -> Result<(), PlantError> {
        state::write(world, self, s)
    }

    fn read(&self, world: &PhysicsWorld, t: f64) -> Result<State, PlantError> {
        state::read(world, self, t)
    }

    fn nan_state(&self, t: f64) -> State {
        State {
            t,
            body: nan_rigid_body(),
            links: vec![nan_link(); self.links.len()],
        }
    }

    fn time(s: &State) -> f64 {
        s.t
    }

    fn gaps(&self, read: &State, written: &State) -> Gaps {
        let mut gaps = Gaps::default();
        gaps.rigid_body(&self.root.name, &read.body, &written.body);
        for ((body, a), w) in self.links.iter().zip(&read.links).zip(&written.links) {
            gaps.link(&body.name, a, w);
        }
        gaps
    }

    fn step_disturbance(disturbance: Disturbance, initial: &State) -> StateDisturbance {
        let constant = (matches!(disturbance.regressor_x, Regressor::Identity)
            && matches!(disturbance.regressor_r, Regressor::Identity))
        .then(|| (disturbance.force(initial), disturbance.moment(initial)));
        StateDisturbance {
            disturbance,
            constant,
        }
    }

    fn disturbance_on(
        &self,
        disturbance: &StateDisturbance,
        world: &PhysicsWorld,
        _vehicle: usize,
        t: f64,
    ) -> Result<(Vec3, Vec3), PlantError> {
        match disturbance.constant {
            Some(d) => Ok(d),
            None => {
                let s = self.read(world, t)?;
                let d = &disturbance.disturbance;
                Ok((d.force(&s), d.moment(&s)))
            }
        }
    }

    fn root(&self) -> &TreeBody {
        &self.root
    }

    fn bodies(&self) -> impl Iterator<Item = &TreeBody> {
        std::iter::once(&self.root).chain(&self.links)
    }

    fn vehicles(&self) -> impl Iterator<Item = &TreeBody> {
        std::iter::once(&self.root)
    }

    fn debug_count(&self) -> (&'static str, usize) {
        ("links", self.links.len())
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
