//! What the Ch. 4 law reports ([`AssemblyDiagnostics`]): the quantities of the thesis'
//! §4.5 panels, for the diagnostics trace (`control.csv`) and tests.

use slung_geometry::{AttitudeError, Mat3, Vec3};

/// What the law reports about one vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleDiagnostics {
    /// Ψᵢ, e_Rᵢ, e_Ωᵢ against R_ic.
    pub attitude: AttitudeError,
    /// R_ic.
    pub r_c: Mat3,
    /// Ω_ic, rad/s.
    pub omega_c: Vec3,
    /// Ω̇_ic, rad/s².
    pub omega_c_dot: Vec3,
    /// Aᵢ, the ideal thrust vector, N, inertial.
    pub a: Vec3,
    /// fᵢ = −Aᵢ·Rᵢe₃ as commanded (before any rotor saturation), N.
    pub f: f64,
}

/// The quantities of the thesis' §4.5 panels, per control step.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyDiagnostics {
    /// e_x₀ = x₀ − x₀d, m.
    pub e_x0: Vec3,
    /// ė_x₀ = v₀, m/s (a fixed set point).
    pub e_v0: Vec3,
    /// Ψ₀ = ½tr(I − R₀) (R₀d = I); for a rod along a, 1 − a·R₀a (its direction error).
    pub psi0: f64,
    /// Ω₀, rad/s.
    pub omega0: Vec3,
    /// e_q = Σᵢⱼ ‖q_ij − e₃‖.
    pub e_q: f64,
    /// e_ω = Σᵢⱼ ‖ω_ij‖, rad/s.
    pub e_omega: f64,
    /// One per vehicle.
    pub vehicles: Vec<VehicleDiagnostics>,
}
