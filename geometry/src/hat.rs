//! The hat map ℝ³ → so(3) and its inverse, the vee map (thesis eq. `hat`).

use crate::{Mat3, Vec3};

/// x̂ such that x̂ y = x × y for every y (thesis eq. `hat`).
#[inline]
pub fn hat(x: &Vec3) -> Mat3 {
    Mat3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}

/// The inverse of [`hat`] on skew-symmetric matrices. For a matrix that is not exactly
/// skew-symmetric this returns the vee of its skew part, which is what the thesis' error
/// vectors (e.g. e_R = ½(G R_dᵀR − RᵀR_d G)^∨) need.
#[inline]
pub fn vee(a: &Mat3) -> Vec3 {
    Vec3::new(
        0.5 * (a[(2, 1)] - a[(1, 2)]),
        0.5 * (a[(0, 2)] - a[(2, 0)]),
        0.5 * (a[(1, 0)] - a[(0, 1)]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn vec3() -> impl Strategy<Value = Vec3> {
        (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64).prop_map(|(a, b, c)| Vec3::new(a, b, c))
    }

    proptest! {
        #[test]
        fn hat_is_the_cross_product(x in vec3(), y in vec3()) {
            prop_assert!((hat(&x) * y - x.cross(&y)).norm() <= 1e-12 * (1.0 + x.norm() * y.norm()));
        }

        #[test]
        fn vee_inverts_hat(x in vec3()) {
            prop_assert!((vee(&hat(&x)) - x).norm() <= 1e-15 * (1.0 + x.norm()));
        }

        #[test]
        fn hat_is_skew(x in vec3()) {
            let h = hat(&x);
            prop_assert!((h + h.transpose()).norm() == 0.0);
        }

        #[test]
        fn hat_squared_is_outer_product_minus_norm(x in vec3()) {
            // x̂² = x xᵀ − ‖x‖² I, used for the tangent projection −q̂² = I − q qᵀ.
            let lhs = hat(&x) * hat(&x);
            let rhs = x * x.transpose() - Mat3::identity() * x.norm_squared();
            prop_assert!((lhs - rhs).norm() <= 1e-12 * (1.0 + x.norm_squared()));
        }
    }
}
