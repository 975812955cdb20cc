//! The saturation sat_σ of the integral terms — Ch. 3's position integral (eqs. `A`,
//! `exterm`) and its n-vehicle form in Ch. 4 — and the step of the integrator state that
//! both controllers take with it.

use nalgebra::DVector;

/// sat_σ(v) = min(max(v, −σ), σ), per component.
pub(crate) fn sat(v: f64, sigma: f64) -> f64 {
    v.clamp(-sigma, sigma)
}

/// The integrator state after one control step: e + ė dt, every component clamped to
/// [−σ, σ] when `anti_windup` is `Some(σ)`. The print integrates without bound and
/// saturates only the output, which stays pinned at ±k_zσ after a large transient until
/// e unwinds (docs/controllers.md §4.2); both controllers clamp by default.
pub(crate) fn advance_integral(
    e: &DVector<f64>,
    rate: &DVector<f64>,
    dt: f64,
    anti_windup: Option<f64>,
) -> DVector<f64> {
    let mut next = e + rate * dt;
    if let Some(sigma) = anti_windup {
        next.apply(|v| *v = sat(*v, sigma));
    }
    next
}
