//! y = A x for the controllers' dense matrix–vector products, the same floating-point
//! operations as nalgebra's `&DMatrix * &DVector` in the same order — y = A₀x₀, then
//! y += Aⱼxⱼ column by column — so the same bits (a NaN's sign aside), at about a third of
//! its instructions.
//!
//! Why not nalgebra's own: its product is generic scalar code (an iterator, a clone and a
//! checked index per multiply-add), ≈ 3.2 instructions a multiply-add, and the Ch. 4
//! controller's ≈ 11.4k multiply-adds a step cost it ≈ 37k of its 61k instructions
//! (callgrind, the box). Here four columns are added per pass over y, each element kept
//! in a register across them, and the loop over the rows is left to the compiler to
//! vectorise; the per-element order of the additions is nalgebra's.

use nalgebra::{DMatrix, DVector};

/// A x (panics when the shapes do not fit, as nalgebra's product does).
pub fn mat_vec(a: &DMatrix<f64>, x: &DVector<f64>) -> DVector<f64> {
    let (n, m) = a.shape();
    assert_eq!(m, x.len(), "mat_vec: A is {n}×{m}, x has {} rows", x.len());
    let mut y = DVector::<f64>::zeros(n);
    if m == 0 || n == 0 {
        return y;
    }
    let (first, rest) = a.as_slice().split_at(n);
    let (x0, x_rest) = x.as_slice().split_at(1);
    let out = &mut y.as_mut_slice()[..n];
    // y = A₀ x₀ (a product, not 0 + A₀x₀: the sign of a zero is nalgebra's).
    for (yi, ai) in out.iter_mut().zip(first) {
        *yi = ai * x0[0];
    }
    let blocks = rest.chunks_exact(4 * n);
    let xs = x_rest.chunks_exact(4);
    let (tail, x_tail) = (blocks.remainder(), xs.remainder());
    for (block, xb) in blocks.zip(xs) {
        let (c0, block) = block.split_at(n);
        let (c1, block) = block.split_at(n);
        let (c2, c3) = block.split_at(n);
        add_four(out, [c0, c1, c2, c3], [xb[0], xb[1], xb[2], xb[3]]);
    }
    for (c, xj) in tail.chunks_exact(n).zip(x_tail) {
        for (yi, ci) in out.iter_mut().zip(c) {
            *yi += ci * xj;
        }
    }
    y
}

/// y += c₀x₀, then += c₁x₁, += c₂x₂, += c₃x₃, element by element in one pass.
#[inline(always)]
fn add_four(y: &mut [f64], [c0, c1, c2, c3]: [&[f64]; 4], [x0, x1, x2, x3]: [f64; 4]) {
    let n = y.len();
    let (c0, c1, c2, c3) = (&c0[..n], &c1[..n], &c2[..n], &c3[..n]);
    for i in 0..n {
        y[i] = y[i] + c0[i] * x0 + c1[i] * x1 + c2[i] * x2 + c3[i] * x3;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The bits of each entry, every NaN as one (which NaN an addition of two returns
    /// depends on the operands' order, and nothing reads it).
    fn bits(v: &DVector<f64>) -> Vec<u64> {
        v.iter()
            .map(|x| {
                if x.is_nan() {
                    f64::NAN.to_bits()
                } else {
                    x.to_bits()
                }
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// nalgebra's product, to the bit, on every shape up to 13 × 13 (all remainders of
        /// the four-column passes), with entries spanning 18 orders of magnitude, exact
        /// zeros of both signs, and the occasional infinity or NaN.
        #[test]
        fn equals_nalgebras_product_to_the_bit(
            (n, m, a, x) in (0usize..=13, 0usize..=13).prop_flat_map(|(n, m)| {
                let entry = prop_oneof![
                    8 => (-1.0f64..1.0, -9i32..9).prop_map(|(v, e)| v * 10f64.powi(e)),
                    1 => Just(0.0),
                    1 => Just(-0.0),
                    1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(f64::NAN)],
                ];
                (
                    Just(n),
                    Just(m),
                    proptest::collection::vec(entry.clone(), n * m),
                    proptest::collection::vec(entry, m),
                )
            })
        ) {
            let a = DMatrix::from_vec(n, m, a);
            let x = DVector::from_vec(x);
            prop_assert_eq!(bits(&mat_vec(&a, &x)), bits(&(&a * &x)));
        }
    }
}
