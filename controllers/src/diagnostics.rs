//! What the Ch. 2–3 laws report besides their input ([`Diagnostics`]), for the
//! diagnostics trace (`control.csv`) and tests.

use slung_geometry::{AttitudeError, Mat3, Vec3};

/// What a law reports besides its input, for traces and tests.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics {
    /// Index of the active flight mode (0 for single-mode laws).
    pub mode: usize,
    /// Ψ, e_R, e_Ω against the commanded attitude.
    pub attitude: AttitudeError,
    /// R_c (or R_d in attitude mode).
    pub r_c: Mat3,
    /// Ω_c, rad/s.
    pub omega_c: Vec3,
    /// Ω̇_c, rad/s².
    pub omega_c_dot: Vec3,
    /// e_x = x − x_d, m, when a position reference is active.
    pub e_x: Option<Vec3>,
    /// e_v = v − ẋ_d, m/s, when a position reference is active.
    pub e_v: Option<Vec3>,
}

impl Diagnostics {
    /// Diagnostics with only the attitude part.
    pub fn attitude_only(mode: usize, attitude: AttitudeError, r_c: Mat3) -> Self {
        Self {
            mode,
            attitude,
            r_c,
            omega_c: Vec3::zeros(),
            omega_c_dot: Vec3::zeros(),
            e_x: None,
            e_v: None,
        }
    }
}
