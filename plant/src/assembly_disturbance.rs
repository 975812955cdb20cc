use slung_geometry::Vec3;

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
    /// Δ_xi of vehicle i. (`#[inline]`, as `moment`: the analytic plant reads both at
    /// every evaluation, four a step, across the crate boundary; the two calls were ≈ 40
    /// of the ≈ 77 instructions a vehicle and evaluation of its `vehicle_forces`.)
    #[inline]
    pub fn force(&self, i: usize) -> Vec3 {
        self.vehicle_force
            .get(i)
            .copied()
            .unwrap_or_else(Vec3::zeros)
    }

    /// Δ_Ri of vehicle i.
    #[inline]
    pub fn moment(&self, i: usize) -> Vec3 {
        self.vehicle_moment
            .get(i)
            .copied()
            .unwrap_or_else(Vec3::zeros)
    }
}
