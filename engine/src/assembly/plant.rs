//! [`RapierAssemblyPlant`]: the engine plant over the Ch. 4 assembly's tree.

use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyDisturbance, AssemblyState, CarrierState, PlantError};

use super::build::{self, AssemblyTree};
use super::energy::{self, AssemblyPoints};
use super::state;
use crate::plant::{EnginePlant, INITIAL_STATE_TOLERANCE};
use crate::readback::{nan_link, nan_rigid_body};
use crate::system_tree::SystemTree;
use crate::tree::TreeBody;
use crate::verify::Gaps;
use crate::EngineOptions;

/// The assembly of a [`PayloadAssembly`] simulated by rapier's reduced-coordinate
/// multibody, one tree rooted at the payload (DESIGN.md §4). States in and out are in the
/// thesis frame.
pub type RapierAssemblyPlant = EnginePlant<AssemblyTree>;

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
        Self::start(model, initial, disturbance, options)
    }

    /// The current state in the Ch. 4 coordinates.
    pub fn assembly_state(&self) -> AssemblyState {
        self.current_state()
    }

    /// The payload, vehicles and link point masses where rapier has them now (thesis
    /// frame).
    pub fn body_points(&self) -> Result<AssemblyPoints, PlantError> {
        energy::points(&self.world, &self.tree, &self.model)
    }

    /// The mechanical energy T + V of the system the engine integrates (its link inertia
    /// included), J, with the potential −m g e₃·x of every centre of mass.
    pub fn mechanical_energy(&self) -> Result<f64, PlantError> {
        energy::mechanical_energy(
            &self.world,
            &self.tree,
            &self.model,
            self.options.link_inertia,
        )
    }
}

impl SystemTree for AssemblyTree {
    type Model = PayloadAssembly;
    type State = AssemblyState;
    type Disturbance = AssemblyDisturbance;
    type StepDisturbance = AssemblyDisturbance;
    const PLANT: &'static str = "RapierAssemblyPlant";

    fn check(
        model: &PayloadAssembly,
        initial: &AssemblyState,
        d: &AssemblyDisturbance,
    ) -> Result<(), PlantError> {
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
        initial.check(model, INITIAL_STATE_TOLERANCE)?;
        check_disturbance(d, model)
    }

    fn build(
        model: &PayloadAssembly,
        options: &EngineOptions,
    ) -> Result<(PhysicsWorld, Self), PlantError> {
        build::build(model, options)
    }

    fn write(&self, world: &mut PhysicsWorld, s: &AssemblyState) -> Result<(), PlantError> {
        state::write(world, self, s)
    }

    fn read(&self, world: &PhysicsWorld, t: f64) -> Result<AssemblyState, PlantError> {
        state::read(world, self, t)
    }

    fn nan_state(&self, t: f64) -> AssemblyState {
        let nan = nan_rigid_body();
        AssemblyState {
            t,
            carriers: self
                .carriers
                .iter()
                .map(|c| CarrierState {
                    r: nan.r,
                    omega: nan.omega,
                    links: vec![nan_link(); c.links.len()],
                })
                .collect(),
            payload: nan,
        }
    }

    fn time(s: &AssemblyState) -> f64 {
        s.t
    }

    fn gaps(&self, read: &AssemblyState, written: &AssemblyState) -> Gaps {
        let mut gaps = Gaps::default();
        gaps.rigid_body(&self.payload.name, &read.payload, &written.payload);
        for ((a, w), bodies) in read
            .carriers
            .iter()
            .zip(&written.carriers)
            .zip(&self.carriers)
        {
            gaps.attitude(&bodies.vehicle.name, (&a.r, &a.omega), (&w.r, &w.omega));
            for ((al, wl), body) in a.links.iter().zip(&w.links).zip(&bodies.links) {
                gaps.link(&body.name, al, wl);
            }
        }
        gaps
    }

    fn step_disturbance(
        disturbance: AssemblyDisturbance,
        _initial: &AssemblyState,
    ) -> AssemblyDisturbance {
        disturbance
    }

    fn disturbance_on(
        &self,
        disturbance: &AssemblyDisturbance,
        _world: &PhysicsWorld,
        vehicle: usize,
        _t: f64,
    ) -> Result<(Vec3, Vec3), PlantError> {
        Ok((disturbance.force(vehicle), disturbance.moment(vehicle)))
    }

    fn root(&self) -> &TreeBody {
        &self.payload
    }

    /// The payload, then each carrier's links (model order) and vehicle.
    fn bodies(&self) -> impl Iterator<Item = &TreeBody> {
        std::iter::once(&self.payload).chain(
            self.carriers
                .iter()
                .flat_map(|c| c.links.iter().chain(std::iter::once(&c.vehicle))),
        )
    }

    fn vehicles(&self) -> impl Iterator<Item = &TreeBody> {
        self.carriers.iter().map(|c| &c.vehicle)
    }

    fn debug_count(&self) -> (&'static str, usize) {
        ("vehicles", self.carriers.len())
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
