use slung_geometry::Vec3;
use slung_models::PayloadAssembly;

use crate::{AssemblyState, Input, PlantError};

/// Fixed disturbances of an assembly (thesis §4.5, rod case): a force on each vehicle
/// (inertial, N) and a moment on each vehicle (its body frame, N m), the Δ_x, Δ_R of
/// Ch. 3 per vehicle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AssemblyDisturbance {
    /// Δ_xi, N, inertial; empty means zero for every vehicle.
    pub vehicle_force: Vec<Vec3>,
    /// Δ_Ri, N m, vehicle body frame; empty means zero.
    pub vehicle_moment: Vec<Vec3>,
}

impl AssemblyDisturbance {
    /// Δ_xi of vehicle i.
    pub fn force(&self, i: usize) -> Vec3 {
        self.vehicle_force
            .get(i)
            .copied()
            .unwrap_or_else(Vec3::zeros)
    }

    /// Δ_Ri of vehicle i.
    pub fn moment(&self, i: usize) -> Vec3 {
        self.vehicle_moment
            .get(i)
            .copied()
            .unwrap_or_else(Vec3::zeros)
    }
}

/// A simulator of one [`PayloadAssembly`] (thesis Ch. 4): the analytic plant and the
/// rapier plant both implement it. The counterpart of [`Plant`](crate::Plant) for
/// several vehicles; inputs come one per vehicle, in model order.
pub trait AssemblyPlant {
    /// A short name for reports and traces ("analytic", "rapier").
    fn name(&self) -> &'static str;

    /// The immutable model being simulated.
    fn model(&self) -> &PayloadAssembly;

    /// The current state, in the thesis frame.
    fn state(&self) -> AssemblyState;

    /// Advances by `dt` seconds with `inputs[i]` held on vehicle i over the whole step.
    fn step(&mut self, inputs: &[Input], dt: f64) -> Result<(), PlantError>;
}
