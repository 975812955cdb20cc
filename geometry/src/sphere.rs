//! The two-sphere S² = {q ∈ ℝ³ : ‖q‖ = 1}: tangent projections and the action of SO(3).

use crate::Vec3;

/// (I − q qᵀ) v = −q̂² v: the part of v tangent to S² at q (q a unit vector).
#[inline]
pub fn project_tangent(q: &Vec3, v: &Vec3) -> Vec3 {
    v - q * q.dot(v)
}

/// exp(û) q: the point reached from q by rotating it with the inertial rotation vector u.
/// This is the SO(3) action the integrator uses, so q stays on S² to round-off.
#[inline]
pub fn exp_s2(u: &Vec3, q: &Vec3) -> Vec3 {
    // Rodrigues applied to a vector: q cos θ + (u × q) sin θ/θ + u (u·q)(1 − cos θ)/θ².
    let (a, b, c) = crate::rodrigues_coefficients(u.norm_squared());
    q * a + u.cross(q) * b + u * (u.dot(q) * c)
}

/// |‖q‖ − 1|: how far a stored direction has drifted from S².
#[inline]
pub fn unit_norm_error(q: &Vec3) -> f64 {
    (q.norm() - 1.0).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exp_so3;
    use proptest::prelude::*;

    fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
        (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vec3::new(a, b, c))
    }

    proptest! {
        #[test]
        fn projection_is_tangent_and_idempotent(q in vec3(1.0), v in vec3(5.0)) {
            prop_assume!(q.norm() > 1e-3);
            let q = q.normalize();
            let p = project_tangent(&q, &v);
            prop_assert!(p.dot(&q).abs() < 1e-12 * (1.0 + v.norm()));
            prop_assert!((project_tangent(&q, &p) - p).norm() < 1e-12 * (1.0 + v.norm()));
            // −q̂² v is the same projection.
            let h = crate::hat(&q);
            prop_assert!((-(h * h) * v - p).norm() < 1e-12 * (1.0 + v.norm()));
        }

        #[test]
        fn exp_action_stays_on_the_sphere(q in vec3(1.0), u in vec3(10.0)) {
            prop_assume!(q.norm() > 1e-3);
            let q = q.normalize();
            prop_assert!(unit_norm_error(&exp_s2(&u, &q)) < 1e-14);
            prop_assert!((exp_s2(&u, &q) - exp_so3(&u) * q).norm() < 1e-13);
        }

        #[test]
        fn exp_action_small_angle_branch_is_continuous(q in vec3(1.0), u in vec3(1.0)) {
            prop_assume!(q.norm() > 1e-3 && u.norm() > 1e-3);
            let q = q.normalize();
            let u = u.normalize() * 0.99e-4;
            prop_assert!((exp_s2(&u, &q) - exp_so3(&u) * q).norm() < 1e-15);
        }
    }
}
