//! The exponential and logarithm of SO(3), and the inverse of its trivialised tangent
//! map, as needed by the Lie-group integrator.

use crate::{hat, vee, Mat3, Vec3};

/// Rodrigues' coefficients (cos θ, sin θ/θ, (1 − cos θ)/θ²) at θ² = `t2`, by libm, and
/// by their Taylor series below θ = 1e-4 so that they keep full relative precision. The
/// one place they are written: `exp_so3`, `exp_s2` and the analytic plants' series maps
/// (above their series range) take them from here.
#[inline]
pub fn rodrigues_coefficients(t2: f64) -> (f64, f64, f64) {
    if t2 < 1e-8 {
        (
            1.0 - t2 / 2.0 + t2 * t2 / 24.0,
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        let t = t2.sqrt();
        (t.cos(), t.sin() / t, (1.0 - t.cos()) / t2)
    }
}

/// exp(x̂) by Rodrigues' formula: I + (sin θ/θ) x̂ + ((1 − cos θ)/θ²) x̂², θ = ‖x‖.
#[inline]
pub fn exp_so3(x: &Vec3) -> Mat3 {
    let (_, a, b) = rodrigues_coefficients(x.norm_squared());
    let h = hat(x);
    Mat3::identity() + h * a + h * h * b
}

/// The principal logarithm: the x with ‖x‖ ≤ π such that exp(x̂) = R. Accurate at and
/// near θ = π, where the skew part of R vanishes and the axis is read from the symmetric
/// part instead.
#[inline]
pub fn log_so3(r: &Mat3) -> Vec3 {
    let cos_t = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let w = vee(r); // = sin θ · axis
    let sin_t = w.norm();
    let t = sin_t.atan2(cos_t);
    if t < 1e-4 {
        // θ/sinθ ≈ 1 + θ²/6.
        return w * (1.0 + t * t / 6.0);
    }
    if t < std::f64::consts::PI - 1e-3 {
        return w * (t / sin_t);
    }
    // Near π: R + Rᵀ = 2 cos θ I + 2 (1 − cos θ) a aᵀ. Take the best-conditioned column.
    let s = (r + r.transpose()) * 0.5 - Mat3::identity() * cos_t;
    let k = (0..3)
        .max_by(|&i, &j| s[(i, i)].total_cmp(&s[(j, j)]))
        .unwrap_or(0);
    let mut axis: Vec3 = s.column(k).into();
    axis /= axis.norm();
    // Fix the sign with the skew part (which still carries sin θ · axis).
    if axis.dot(&w) < 0.0 {
        axis = -axis;
    }
    axis * t
}

/// dexp⁻¹ of so(3) in the left-trivialised convention: if Y(t) = exp(û(t)) Y₀ and
/// Ẏ = ω̂ Y, then u̇ = dexp⁻¹_u(ω) = ω − ½ u×ω + (1/θ²)(1 − (θ/2) cot(θ/2)) u×(u×ω).
/// For a right-trivialised equation (Ṙ = R Ω̂, R = R₀ exp(û)), use dexp⁻¹_{−u}(Ω).
#[inline]
pub fn dexp_inv(u: &Vec3, w: &Vec3) -> Vec3 {
    let t2 = u.norm_squared();
    // c(θ) = (1 − (θ/2)cot(θ/2))/θ² = 1/12 + θ²/720 + θ⁴/30240 + …
    let c = if t2 < 1e-6 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let t = t2.sqrt();
        (1.0 - 0.5 * t / (0.5 * t).tan()) / t2
    };
    let uw = u.cross(w);
    w - uw * 0.5 + u.cross(&uw) * c
}

/// ‖RᵀR − I‖ (Frobenius): how far a stored rotation has drifted from SO(3).
#[inline]
pub fn orthogonality_error(r: &Mat3) -> f64 {
    (r.transpose() * r - Mat3::identity()).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
        (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vec3::new(a, b, c))
    }

    proptest! {
        #[test]
        fn exp_is_a_rotation(x in vec3(10.0)) {
            let r = exp_so3(&x);
            prop_assert!(orthogonality_error(&r) < 1e-14);
            prop_assert!((r.determinant() - 1.0).abs() < 1e-14);
        }

        #[test]
        fn log_inverts_exp_away_from_pi(x in vec3(1.8)) {
            // ‖x‖ ≤ 1.8·√3 ≈ 3.12 < π; also exercises the near-π branch close to it.
            prop_assume!(x.norm() < std::f64::consts::PI - 1e-6);
            let y = log_so3(&exp_so3(&x));
            prop_assert!((y - x).norm() < 1e-9 * (1.0 + x.norm()), "x={x:?} y={y:?}");
        }

        #[test]
        fn exp_of_log_is_identity(x in vec3(10.0)) {
            let r = exp_so3(&x);
            prop_assert!((exp_so3(&log_so3(&r)) - r).norm() < 1e-9);
        }

        #[test]
        fn dexp_inv_inverts_the_tangent_map(u in vec3(1.5), w in vec3(1.0)) {
            // d/ds exp(û + s ŵ') exp(−û) at s = 0 equals (dexp_u w')^, so the ω̂ that
            // moves exp(û) is ω = dexp_u(w'); check dexp⁻¹_u(ω) = w' by finite differences.
            let wp = w;
            let eps = 1e-6;
            let d = (exp_so3(&(u + wp * eps)) - exp_so3(&(u - wp * eps))) / (2.0 * eps);
            let omega = vee(&(d * exp_so3(&u).transpose()));
            let back = dexp_inv(&u, &omega);
            prop_assert!((back - wp).norm() < 1e-7, "back={back:?} wp={wp:?}");
        }
    }

    #[test]
    fn log_at_pi_recovers_the_axis() {
        let axis = Vec3::new(1.0, 2.0, -2.0).normalize();
        let r = exp_so3(&(axis * std::f64::consts::PI));
        let l = log_so3(&r);
        assert!((l.norm() - std::f64::consts::PI).abs() < 1e-7);
        assert!(l.normalize().cross(&axis).norm() < 1e-7);
    }
}
