//! The largest distance from their manifolds of many rotations and unit vectors, the
//! divergence check the plants make after every step: the largest of
//! [`orthogonality_error`](crate::orthogonality_error) ‖RᵀR − I‖ over the rotations and
//! [`unit_norm_error`](crate::unit_norm_error) |‖q‖ − 1| over the directions, with three
//! square roots whatever their number instead of one each.
//!
//! Why it is the same number to the bit: both errors are square roots of sums of squares
//! (nalgebra's `norm` is `norm_squared().sqrt()`), and a correctly rounded square root and
//! a correctly rounded subtraction of 1 are monotone. So the largest ‖E‖ is the root of the
//! largest ‖E‖², and the largest |√s − 1| over the directions' s = ‖q‖² is that of the
//! largest or of the smallest s. Why it matters: square roots share the divider, which
//! bounds a step more than its instruction count does (docs/performance.md, "Latency").

use crate::{Mat3, Vec3};

/// The running maximum; [`value`](Self::value) reads it.
#[derive(Clone, Copy, Debug)]
pub struct ManifoldDrift {
    /// The largest ‖RᵀR − I‖² so far.
    rotation_squared: f64,
    /// The smallest and largest ‖q‖² so far (1 before any: its error is 0).
    smallest_squared_norm: f64,
    largest_squared_norm: f64,
}

impl Default for ManifoldDrift {
    fn default() -> Self {
        Self {
            rotation_squared: 0.0,
            smallest_squared_norm: 1.0,
            largest_squared_norm: 1.0,
        }
    }
}

impl ManifoldDrift {
    /// Takes rotation `r` in.
    #[inline]
    pub fn rotation(&mut self, r: &Mat3) {
        let e = (r.transpose() * r - Mat3::identity()).norm_squared();
        self.rotation_squared = self.rotation_squared.max(e);
    }

    /// Takes direction `q` in.
    #[inline]
    pub fn direction(&mut self, q: &Vec3) {
        let s = q.norm_squared();
        self.smallest_squared_norm = self.smallest_squared_norm.min(s);
        self.largest_squared_norm = self.largest_squared_norm.max(s);
    }

    /// The largest distance of everything taken in; 0 when nothing was. A NaN component is
    /// ignored, as `f64::max` ignores it (the plants check finiteness first).
    pub fn value(&self) -> f64 {
        let unit = |s: f64| (s.sqrt() - 1.0).abs();
        self.rotation_squared
            .sqrt()
            .max(unit(self.largest_squared_norm))
            .max(unit(self.smallest_squared_norm))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{exp_so3, orthogonality_error, unit_norm_error};
    use proptest::prelude::*;

    fn perturbed_rotation(u: [f64; 3], e: [f64; 9], scale: f64) -> Mat3 {
        exp_so3(&Vec3::from(u)) + Mat3::from_row_slice(&e) * scale
    }

    proptest! {
        /// The same bits as the largest of the errors taken one by one.
        #[test]
        fn equals_the_largest_error_to_the_bit(
            rotations in prop::collection::vec(
                (prop::array::uniform3(-3.0..3.0f64), prop::array::uniform9(-1.0..1.0f64), -14i32..-1),
                0..6,
            ),
            directions in prop::collection::vec(
                (prop::array::uniform3(-1.0..1.0f64), -1.0..1.0f64, -16i32..-1),
                0..30,
            ),
        ) {
            let mut drift = ManifoldDrift::default();
            let mut expected = 0.0f64;
            for (u, e, p) in &rotations {
                let r = perturbed_rotation(*u, *e, 10f64.powi(*p));
                drift.rotation(&r);
                expected = expected.max(orthogonality_error(&r));
            }
            for (v, stretch, p) in &directions {
                let v = Vec3::from(*v);
                prop_assume!(v.norm() > 1e-3);
                let q = v.normalize() * (1.0 + stretch * 10f64.powi(*p));
                drift.direction(&q);
                expected = expected.max(unit_norm_error(&q));
            }
            prop_assert_eq!(drift.value().to_bits(), expected.to_bits());
        }
    }

    #[test]
    fn nothing_taken_in_is_on_the_manifold() {
        assert_eq!(ManifoldDrift::default().value(), 0.0);
        let mut d = ManifoldDrift::default();
        d.direction(&Vec3::new(0.0, 0.0, 1.0));
        d.rotation(&Mat3::identity());
        assert_eq!(d.value(), 0.0);
    }

    #[test]
    fn a_shrunk_direction_counts_as_much_as_a_stretched_one() {
        let mut d = ManifoldDrift::default();
        d.direction(&Vec3::new(0.0, 0.0, 1.0 - 1e-3));
        d.direction(&Vec3::new(0.0, 1.0 + 1e-9, 0.0));
        assert_eq!(d.value(), unit_norm_error(&Vec3::new(0.0, 0.0, 1.0 - 1e-3)));
    }
}
