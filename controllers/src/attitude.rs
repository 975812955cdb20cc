//! The geometric attitude tracking moment on the G-weighted error of Prop. 1.
//!
//! M = −k_R e_R − k_Ω e_Ω − τ + feed-forward, where τ is the term that cancels the
//! disturbance estimate (W_R θ̄_R of eq. `aM`, or k_I e_I of eq. `Mi`), and the
//! feed-forward is one of the two printed forms:
//!
//! * [`Feedforward::Ch2`] (eqs. `aM`, `M`): (RᵀR_dΩ_d)^∧ J RᵀR_dΩ_d + J RᵀR_dΩ̇_d; the
//!   error dynamics are J ė_Ω = (Je_Ω + d)^∧ e_Ω − k_R e_R − k_Ω e_Ω + W_R θ̃_R with
//!   d = (2J − tr(J) I) RᵀR_dΩ_d (appendix, eq. `JeWdot`).
//! * [`Feedforward::Ch3`] (eq. `Mi`): Ω × JΩ − J(Ω̂ RᵀR_cΩ_c − RᵀR_cΩ̇_c); the error
//!   dynamics are exactly J ė_Ω = −k_R e_R − k_Ω e_Ω − k_I e_I + Δ_R (the appendix of
//!   Ch. 3 copies the Ch. 2 form with the d term, which this feed-forward cancels).
//!
//! The adaptive / integral rates are θ̄̇_R = γ_R W_Rᵀ(e_Ω + c₂e_R) (eq. `eI`) and
//! ė_I = e_Ω + c₂e_R (eq. `integralterm`); both are computed by the callers from the
//! returned error.

use slung_geometry::{hat, AttitudeError, ErrorWeight, Mat3, Vec3};

use crate::attitude_command::AttitudeCommand;
use crate::Gain;

/// Which printed feed-forward the moment uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Feedforward {
    /// Ch. 2, eqs. `aM` / `M`.
    #[default]
    Ch2,
    /// Ch. 3, eq. `Mi` (Lee's form).
    Ch3,
}

/// Proportional and derivative gains of the attitude loop, and the weight G of Ψ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeGains {
    /// k_R, N m (per axis allowed).
    pub k_r: Gain,
    /// k_Ω, N m s.
    pub k_omega: Gain,
    /// G = diag(g₁, g₂, g₃) of Ψ = ½ tr[G(I − R_dᵀR)] (Prop. 1); I for the usual error.
    pub weight: ErrorWeight,
}

/// The moment and the errors it was computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeOutput {
    /// Ψ, e_R, e_Ω.
    pub error: AttitudeError,
    /// M, N m, body frame.
    pub moment: Vec3,
}

/// The attitude tracking moment for attitude `r`, body rate `omega` and inertia `j`
/// against `cmd`; `cancel` is subtracted (W_R θ̄_R or k_I e_I).
pub fn attitude_moment(
    gains: &AttitudeGains,
    feedforward: Feedforward,
    j: &Mat3,
    cmd: &AttitudeCommand,
    r: &Mat3,
    omega: &Vec3,
    cancel: &Vec3,
) -> AttitudeOutput {
    let error = AttitudeError::new(&gains.weight, r, omega, &cmd.r, &cmd.omega);
    let rt_rd = r.transpose() * cmd.r;
    let omega_r = rt_rd * cmd.omega;
    let omega_r_dot = rt_rd * cmd.omega_dot;
    let ff = match feedforward {
        Feedforward::Ch2 => omega_r.cross(&(j * omega_r)) + j * omega_r_dot,
        Feedforward::Ch3 => omega.cross(&(j * omega)) - j * (hat(omega) * omega_r - omega_r_dot),
    };
    let moment = -gains.k_r.apply(&error.e_r) - gains.k_omega.apply(&error.e_omega) - cancel + ff;
    AttitudeOutput { error, moment }
}
