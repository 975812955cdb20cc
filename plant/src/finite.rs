//! Whether every number of a state is finite, in one pass.
//!
//! Why: the harness checks each state it reads (a plant of any kind can diverge), and a
//! test per number with a branch each cost ≈ 900 instructions a step of the Ch. 4 box,
//! about what the plant spends on its own checks. A sum is finite when every term is: a
//! NaN or an infinity in any term makes it NaN or infinite. Only when the sum is not
//! finite (a non-finite number, or finite ones that overflowed) are the numbers tested
//! one by one, so the answer is always the exact one. The analytic plants' own check
//! after each step (`slung_analytic`'s `manifold_plant::Screen`) uses the same sum, in the
//! one pass that also bounds the drift from the manifold, which this check does not need.

use slung_geometry::{Mat3, Vec3};

/// A state whose numbers can be handed over three at a time.
pub(crate) trait Vectors {
    /// Hands every number of `self` to `f`, three at a time (a scalar with two zeros).
    fn each_vector(&self, f: impl FnMut(&Vec3));
}

impl Vectors for Mat3 {
    /// Column by column.
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        for c in self.column_iter() {
            f(&c.into_owned());
        }
    }
}

impl<T: Vectors> Vectors for [T] {
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        for x in self {
            x.each_vector(&mut f);
        }
    }
}

/// True when every number of `x` is finite.
pub(crate) fn all_finite(x: &(impl Vectors + ?Sized)) -> bool {
    let mut sum = Vec3::zeros();
    x.each_vector(|v| sum += v);
    if (sum.x + sum.y + sum.z).is_finite() {
        return true;
    }
    let mut all = true;
    x.each_vector(|v| all &= v.iter().all(|c| c.is_finite()));
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Numbers(Vec<f64>);

    impl Vectors for Numbers {
        fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
            for c in self.0.chunks(3) {
                f(&Vec3::new(c[0], c[1], c[2]));
            }
        }
    }

    /// The screen's answer is the exact test's for every kind of number in every place,
    /// including finite numbers whose sum overflows and infinities of both signs.
    #[test]
    fn agrees_with_testing_each_number() {
        let specials = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            -f64::MAX,
            0.0,
            -0.0,
            1e-310,
        ];
        for n in [3usize, 6, 12] {
            for i in 0..n {
                for j in 0..n {
                    for &a in &specials {
                        for &b in &specials {
                            let mut x = vec![0.5; n];
                            x[i] = a;
                            x[j] = b;
                            let exact = x.iter().all(|c| c.is_finite());
                            assert_eq!(all_finite(&Numbers(x.clone())), exact, "{x:?}");
                        }
                    }
                }
            }
        }
    }
}
