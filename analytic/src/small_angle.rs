//! The so(3) and S² maps of the integrator, evaluated by their Taylor series when the
//! argument is small — as it always is in an RK stage (θ = c h ‖ω‖, ~1e-2 at 1 ms) —
//! and by libm's closed forms otherwise (the coefficients only: one Rodrigues formula
//! per map for both). Why: sin, cos and tan of libm were a fifth of the
//! cost of an assembly step (perf, 4 × 5 box) and 15 % of a Ch. 3 five-link step
//! (callgrind); the series are a few FMAs. Both analytic plants use them.
//!
//! Below θ² = 1e-2 the series are truncated after the θ¹⁰ term, so the first omitted term
//! is below θ¹²/4.8e8 ≈ 2e-21 for cos; below θ² = 1e-4 (the usual case) after the θ⁶
//! term, first omitted term < 2.5e-21: far below one ulp of the coefficients either way.
//! The unit tests compare with the closed forms of `slung_geometry`.

use slung_geometry::{Mat3, Vec3};

use crate::rkmk4::So3Maps;

/// The maps of the analytic plants' integrator: these series below [`SERIES_LIMIT`], the closed
/// forms above it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Series;

impl So3Maps for Series {
    #[inline]
    fn exp_so3(u: &Vec3) -> Mat3 {
        exp_so3_small(u)
    }
    #[inline]
    fn exp_s2(u: &Vec3, q: &Vec3) -> Vec3 {
        exp_s2_small(u, q)
    }
}

/// θ² below which the series are used.
const SERIES_LIMIT: f64 = 1e-2;

/// θ² below which the series are cut after the θ⁶ term instead of θ¹⁰: the first omitted
/// term is then below θ⁸/40320 < 2.5e-21 (θ² < 1e-4), as far below an ulp as the longer
/// series' (it is the usual case: θ = c h ‖ω‖ ≈ 1e-3 at 1 ms and 1 rad/s).
const SHORT_SERIES_LIMIT: f64 = 1e-4;

/// (cos θ, sin θ/θ, (1 − cos θ)/θ²) for θ² = t2 < SERIES_LIMIT, Horner form (the
/// coefficients are folded at compile time, so no division is left).
#[inline]
fn series_coefficients(t2: f64) -> (f64, f64, f64) {
    if t2 < SHORT_SERIES_LIMIT {
        let a = 1.0 + t2 * (-1.0 / 2.0 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0)));
        let b = 1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0)));
        let c = 1.0 / 2.0 + t2 * (-1.0 / 24.0 + t2 * (1.0 / 720.0 + t2 * (-1.0 / 40320.0)));
        return (a, b, c);
    }
    let a = 1.0
        + t2 * (-1.0 / 2.0
            + t2 * (1.0 / 24.0
                + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40320.0 + t2 * (-1.0 / 3628800.0)))));
    let b = 1.0
        + t2 * (-1.0 / 6.0
            + t2 * (1.0 / 120.0
                + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362880.0 + t2 * (-1.0 / 39916800.0)))));
    let c = 1.0 / 2.0
        + t2 * (-1.0 / 24.0
            + t2 * (1.0 / 720.0
                + t2 * (-1.0 / 40320.0 + t2 * (1.0 / 3628800.0 + t2 * (-1.0 / 479001600.0)))));
    (a, b, c)
}

/// `slung_geometry::rodrigues_coefficients` for θ² = t2 ≥ SERIES_LIMIT (libm), out of
/// line, since a stage's angle is almost never large. Only θ² crosses the call, so that the
/// inlined hot path keeps its vectors in registers (a closure over u and q had u stored to
/// the stack and the result passed through it on every call: ≈ 10 instructions a move).
#[cold]
#[inline(never)]
fn closed_form_coefficients(t2: f64) -> (f64, f64, f64) {
    slung_geometry::rodrigues_coefficients(t2)
}

/// The coefficients at any θ² = t2: the series below [`SERIES_LIMIT`], libm above.
#[inline]
fn coefficients(t2: f64) -> (f64, f64, f64) {
    if t2 >= SERIES_LIMIT {
        return closed_form_coefficients(t2);
    }
    series_coefficients(t2)
}

/// exp(û) q: Rodrigues applied to a vector, q cos θ + (u × q) sin θ/θ + u (u·q)(1 − cos θ)/θ²
/// (the arithmetic of `slung_geometry::exp_s2`, with these coefficients).
#[inline]
pub(crate) fn exp_s2_small(u: &Vec3, q: &Vec3) -> Vec3 {
    let (a, b, c) = coefficients(u.norm_squared());
    q * a + u.cross(q) * b + u * (u.dot(q) * c)
}

/// exp(x̂) = I + b x̂ + c x̂², with x̂² = x xᵀ − θ²I and 1 − cθ² = cos θ = a: the entries
/// a δᵢⱼ + c xᵢxⱼ + b x̂ᵢⱼ directly (≈ 20 operations where the two matrix products of
/// `slung_geometry::exp_so3` take ≈ 80).
#[inline]
pub(crate) fn exp_so3_small(x: &Vec3) -> Mat3 {
    let (a, b, c) = coefficients(x.norm_squared());
    let cx = x * c;
    let bx = x * b;
    let (xy, xz, yz) = (cx.x * x.y, cx.x * x.z, cx.y * x.z);
    Mat3::new(
        a + cx.x * x.x,
        xy - bx.z,
        xz + bx.y,
        xy + bx.z,
        a + cx.y * x.y,
        yz - bx.x,
        xz - bx.y,
        yz + bx.x,
        a + cx.z * x.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::{exp_s2, exp_so3};

    fn vectors() -> impl Iterator<Item = (Vec3, Vec3)> {
        (0..400).map(|k| {
            let s = |j: usize| ((k * 7 + j) as f64 * 1.618).sin();
            // Magnitudes from 1e-6 up to just past the series limit.
            let mag = 10f64.powf(-6.0 + 5.2 * (k as f64 / 399.0));
            let u = Vec3::new(s(0), s(1), s(2)).normalize() * mag;
            (u, Vec3::new(s(3), s(4), s(5)))
        })
    }

    #[test]
    fn series_equal_the_closed_forms() {
        for (u, w) in vectors() {
            let q = w.normalize();
            assert!(
                (exp_s2_small(&u, &q) - exp_s2(&u, &q)).norm() < 4e-16,
                "{u:?}"
            );
            assert!((exp_so3_small(&u) - exp_so3(&u)).norm() < 6e-16, "{u:?}");
        }
    }

    #[test]
    fn series_keep_unit_vectors_and_rotations() {
        for (u, w) in vectors() {
            let q = w.normalize();
            assert!((exp_s2_small(&u, &q).norm() - 1.0).abs() < 4e-16);
            let r = exp_so3_small(&u);
            assert!((r.transpose() * r - Mat3::identity()).norm() < 8e-16);
        }
    }
}
