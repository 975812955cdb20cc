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

use std::ops::{Add, Mul};

use slung_geometry::{Mat3, Vec3};

use crate::lanes::{Lanes, Mat3Lanes, Vec3Lanes};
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
    #[inline]
    fn exp_s2_lanes(u: &Vec3Lanes, q: &Vec3Lanes) -> Vec3Lanes {
        exp_s2_small_lanes(u, q)
    }
    #[inline]
    fn exp_so3_lanes(u: &Vec3Lanes) -> Mat3Lanes {
        exp_so3_small_lanes(u)
    }
}

/// θ² below which the series are used.
const SERIES_LIMIT: f64 = 1e-2;

/// θ² below which the series are cut after the θ⁶ term instead of θ¹⁰: the first omitted
/// term is then below θ⁸/40320 < 2.5e-21 (θ² < 1e-4), as far below an ulp as the longer
/// series' (it is the usual case: θ = c h ‖ω‖ ≈ 1e-3 at 1 ms and 1 rad/s).
const SHORT_SERIES_LIMIT: f64 = 1e-4;

/// A number the series are evaluated in: one f64, or one of each of two problems
/// ([`Lanes`]), so that both are the same formula, operation for operation.
trait SeriesNumber: Copy + Add<Output = Self> + Mul<Output = Self> {
    /// A coefficient of the series (in every lane).
    fn constant(c: f64) -> Self;
}

impl SeriesNumber for f64 {
    #[inline(always)]
    fn constant(c: f64) -> f64 {
        c
    }
}

impl SeriesNumber for Lanes {
    #[inline(always)]
    fn constant(c: f64) -> Lanes {
        Lanes::splat(c)
    }
}

/// (cos θ, sin θ/θ, (1 − cos θ)/θ²) for θ² = t2 < SHORT_SERIES_LIMIT, Horner form (the
/// coefficients are folded at compile time, so no division is left).
#[inline(always)]
fn short_series<T: SeriesNumber>(t2: T) -> (T, T, T) {
    let k = T::constant;
    let a = k(1.0) + t2 * (k(-1.0 / 2.0) + t2 * (k(1.0 / 24.0) + t2 * k(-1.0 / 720.0)));
    let b = k(1.0) + t2 * (k(-1.0 / 6.0) + t2 * (k(1.0 / 120.0) + t2 * k(-1.0 / 5040.0)));
    let c = k(1.0 / 2.0) + t2 * (k(-1.0 / 24.0) + t2 * (k(1.0 / 720.0) + t2 * k(-1.0 / 40320.0)));
    (a, b, c)
}

/// The same for SHORT_SERIES_LIMIT ≤ t2 < SERIES_LIMIT, to the θ¹⁰ term (one angle at a
/// time: a pair of lanes takes it lane by lane, `coefficients_lanes`).
#[inline]
fn long_series(t2: f64) -> (f64, f64, f64) {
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

/// (cos θ, sin θ/θ, (1 − cos θ)/θ²) for θ² = t2 < SERIES_LIMIT.
#[inline]
fn series_coefficients(t2: f64) -> (f64, f64, f64) {
    if t2 < SHORT_SERIES_LIMIT {
        return short_series(t2);
    }
    long_series(t2)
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

/// [`exp_s2_small`] of two problems, one per lane, each lane the bits of its problem
/// alone: the same formula in [`Lanes`].
#[inline]
pub(crate) fn exp_s2_small_lanes(u: &Vec3Lanes, q: &Vec3Lanes) -> Vec3Lanes {
    let (a, b, c) = coefficients_lanes(u.norm_squared());
    q.scale(a) + u.cross(q).scale(b) + u.scale(u.dot(q) * c)
}

/// [`exp_so3_small`] of two problems, one per lane, each lane the bits of its problem
/// alone (as [`exp_s2_small_lanes`]).
#[inline]
pub(crate) fn exp_so3_small_lanes(x: &Vec3Lanes) -> Mat3Lanes {
    let (a, b, c) = coefficients_lanes(x.norm_squared());
    let cx = x.scale(c);
    let bx = x.scale(b);
    let (xy, xz, yz) = (cx.x * x.y, cx.x * x.z, cx.y * x.z);
    Mat3Lanes {
        m: [
            [a + cx.x * x.x, xy - bx.z, xz + bx.y],
            [xy + bx.z, a + cx.y * x.y, yz - bx.x],
            [xz - bx.y, yz + bx.x, a + cx.z * x.z],
        ],
    }
}

/// The coefficients of two angles θ² = t2, one per lane: the short series in [`Lanes`]
/// where both take it (an RK stage's angles almost always do), lane by lane otherwise.
#[inline(always)]
fn coefficients_lanes(t2: Lanes) -> (Lanes, Lanes, Lanes) {
    let [t0, t1] = t2.to_array();
    if t0 < SHORT_SERIES_LIMIT && t1 < SHORT_SERIES_LIMIT {
        return short_series(t2);
    }
    let ((a0, b0, c0), (a1, b1, c1)) = (coefficients(t0), coefficients(t1));
    (Lanes::new(a0, a1), Lanes::new(b0, b1), Lanes::new(c0, c1))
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

    /// Each lane of the two-link map is the one-link map's bits, whichever branch each
    /// lane's angle takes (both short, both long, one beyond the series, mixed).
    #[test]
    fn lanes_give_each_link_its_own_bits() {
        let v: Vec<(Vec3, Vec3)> = vectors().collect();
        let bits = |a: Vec3, b: Vec3| {
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        };
        for (i, &(u0, w0)) in v.iter().enumerate() {
            for j in [(i + 1) % v.len(), (i * 37 + 11) % v.len()] {
                let (u1, w1) = v[j];
                let (q0, q1) = (w0.normalize(), w1.normalize());
                let moved =
                    exp_s2_small_lanes(&Vec3Lanes::new(&u0, &u1), &Vec3Lanes::new(&q0, &q1));
                assert!(
                    bits(moved.lane(0), exp_s2_small(&u0, &q0)),
                    "{u0:?} beside {u1:?}"
                );
                assert!(
                    bits(moved.lane(1), exp_s2_small(&u1, &q1)),
                    "{u1:?} beside {u0:?}"
                );
            }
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
