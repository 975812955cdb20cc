//! The saturation sat_σ of the integral terms — Ch. 3's position integral (eqs. `A`,
//! `exterm`) and its n-vehicle form in Ch. 4 — and the step of the integrator state that
//! both controllers take with it.

use nalgebra::DVector;

/// sat_σ(v) = min(max(v, −σ), σ), per component.
pub(crate) fn sat(v: f64, sigma: f64) -> f64 {
    v.clamp(-sigma, sigma)
}

/// The integrator state after one control step into `next`: e + ė dt, every component
/// clamped to [−σ, σ] when `anti_windup` is `Some(σ)`. The print integrates without
/// bound and saturates only the output, which stays pinned at ±k_zσ after a large
/// transient until e unwinds (docs/controllers.md §4.2); both controllers clamp by
/// default. `next` is the storage of an own state no longer needed, resized when its
/// length differs.
pub(crate) fn advance_integral_into(
    e: &DVector<f64>,
    rate: &DVector<f64>,
    dt: f64,
    anti_windup: Option<f64>,
    next: &mut DVector<f64>,
) {
    assert_eq!(
        e.len(),
        rate.len(),
        "advance_integral_into: e and ė differ in length"
    );
    if next.len() != e.len() {
        *next = DVector::zeros(e.len());
    }
    // e + (ė dt) component by component.
    let out = next.as_mut_slice();
    for ((n, e), r) in out.iter_mut().zip(e.as_slice()).zip(rate.as_slice()) {
        *n = e + r * dt;
    }
    if let Some(sigma) = anti_windup {
        for n in out {
            *n = sat(*n, sigma);
        }
    }
}
