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
//! vectorise; the per-element order of the additions is nalgebra's. A matrix of at most
//! 16 rows (the gains: three per vehicle; every product of the Ch. 3 controller, 13 rows
//! for five links) keeps all of y in registers across every column instead: 1.0
//! instruction a multiply-add where the passes over y took 3.2–3.5 on the box's 12 × 46
//! gains (callgrind); the 46-row products take 1.8.

use nalgebra::DMatrix;
use slung_geometry::Vec3;

/// y = A x into `y`, which the caller owns (a controller's scratch: no allocation);
/// panics when the shapes do not fit, as nalgebra's product does.
pub fn mat_vec_into(a: &DMatrix<f64>, x: &[f64], y: &mut [f64]) {
    let (n, m) = a.shape();
    assert!(
        m == x.len() && n == y.len(),
        "mat_vec: A is {n}×{m}, x has {} rows, y {}",
        x.len(),
        y.len()
    );
    if m == 0 || n == 0 {
        y.fill(0.0);
        return;
    }
    // Up to 16 rows all of y stays in registers (eight of SSE2's sixteen): the gains
    // (three rows per vehicle) and every product of the Ch. 3 controller, whose model
    // has 3 + 2n coordinates (13 for five links).
    macro_rules! up_to_16_rows {
        ($($n:literal)*) => {
            match n {
                $($n => {
                    y.copy_from_slice(&few_rows_array::<$n>(a, x));
                    return;
                })*
                _ => {}
            }
        };
    }
    up_to_16_rows!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    let (first, rest) = a.as_slice().split_at(n);
    let (x0, x_rest) = x.split_at(1);
    // y = A₀ x₀ (a product, not 0 + A₀x₀: the sign of a zero is nalgebra's).
    for (yi, ai) in y.iter_mut().zip(first) {
        *yi = ai * x0[0];
    }
    let blocks = rest.chunks_exact(4 * n);
    let xs = x_rest.chunks_exact(4);
    let (tail, x_tail) = (blocks.remainder(), xs.remainder());
    for (block, xb) in blocks.zip(xs) {
        add_columns::<4>(y, block, xb);
    }
    // The last one to three columns in one pass too.
    match x_tail.len() {
        3 => add_columns::<3>(y, tail, x_tail),
        2 => add_columns::<2>(y, tail, x_tail),
        1 => add_columns::<1>(y, tail, x_tail),
        _ => {}
    }
}

/// A x for an A of three rows as a vector, without a heap allocation (the Ch. 3
/// controller's gains; panics when the shapes do not fit).
pub fn mat_vec3(a: &DMatrix<f64>, x: &[f64]) -> Vec3 {
    let (n, m) = a.shape();
    assert!(
        n == 3 && m == x.len(),
        "mat_vec3: A is {n}×{m}, x has {} rows",
        x.len()
    );
    if m == 0 {
        return Vec3::zeros();
    }
    Vec3::from(few_rows_array::<3>(a, x))
}

/// y = Aᵀ v for an A of three rows (the Ch. 2 regressors W, 3 × P: Wᵀ maps a force or
/// moment error to the P parameters) into `y`, in the order of nalgebra's
/// `A.transpose() * v`: yⱼ = A₀ⱼv₀, then += A₁ⱼv₁, += A₂ⱼv₂ (row i of A is column i of
/// Aᵀ). Without the transposed copy and the result that product allocates.
pub fn tr_mat_vec3(a: &DMatrix<f64>, v: &Vec3, y: &mut [f64]) {
    let (n, m) = a.shape();
    assert!(
        n == 3 && m == y.len(),
        "tr_mat_vec3: A is {n}×{m}, y has {} rows",
        y.len()
    );
    for (yj, column) in y.iter_mut().zip(a.as_slice().chunks_exact(3)) {
        let mut s = column[0] * v[0];
        s += column[1] * v[1];
        s += column[2] * v[2];
        *yj = s;
    }
}

/// A x for an A of N rows (N known when compiling, so every column's N multiply-adds are
/// unrolled and y is held in registers across the columns), in nalgebra's order:
/// y = A₀x₀, then y += Aⱼxⱼ. m ≥ 1 (checked by the caller).
#[inline(always)]
fn few_rows_array<const N: usize>(a: &DMatrix<f64>, x: &[f64]) -> [f64; N] {
    let mut columns = a
        .as_slice()
        .chunks_exact(N)
        .map(|c| <&[f64; N]>::try_from(c).expect("columns of N rows"));
    let first = columns.next().expect("m ≥ 1");
    let (x0, x_rest) = x.split_first().expect("m ≥ 1");
    let mut y: [f64; N] = std::array::from_fn(|i| first[i] * x0);
    for (c, xj) in columns.zip(x_rest) {
        for i in 0..N {
            y[i] += c[i] * xj;
        }
    }
    y
}

/// y += c₀x₀, then += c₁x₁, …, += c_{K−1}x_{K−1}, element by element in one pass over y
/// (`columns`: K columns of y's length, one after the other; `x`: their K multipliers).
#[inline(always)]
fn add_columns<const K: usize>(y: &mut [f64], columns: &[f64], x: &[f64]) {
    let n = y.len();
    let c: [&[f64]; K] = std::array::from_fn(|k| &columns[k * n..(k + 1) * n]);
    let x: [f64; K] = std::array::from_fn(|k| x[k]);
    for i in 0..n {
        let mut v = y[i];
        for k in 0..K {
            v += c[k][i] * x[k];
        }
        y[i] = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;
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

        /// nalgebra's product, to the bit, on every shape up to 20 × 22 (every row count
        /// held in registers, up to 16, and past it all remainders of the four-column
        /// passes), with entries spanning 18 orders of magnitude, exact
        /// zeros of both signs, and the occasional infinity or NaN.
        #[test]
        fn equals_nalgebras_product_to_the_bit(
            (n, m, a, x) in (0usize..=20, 0usize..=22).prop_flat_map(|(n, m)| {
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
            // Into a buffer that held something else (a reused scratch): every entry
            // is written.
            let mut y = vec![f64::NAN; n];
            mat_vec_into(&a, x.as_slice(), &mut y);
            prop_assert_eq!(bits(&DVector::from_vec(y)), bits(&(&a * &x)));
            if n == 3 {
                let v = mat_vec3(&a, x.as_slice());
                if m >= 1 {
                    // Aᵀ times a 3-vector, against nalgebra's product with the transpose
                    // (the first three entries of x as the vector).
                    let w = Vec3::new(x[0], x[m.min(2) / 2], x[m - 1]);
                    let mut y = vec![f64::NAN; m];
                    tr_mat_vec3(&a, &w, &mut y);
                    let expected = a.transpose() * DVector::from_column_slice(w.as_slice());
                    prop_assert_eq!(bits(&DVector::from_vec(y)), bits(&expected));
                }
                prop_assert_eq!(bits(&DVector::from_column_slice(v.as_slice())), bits(&(&a * &x)));
            }
        }
    }
}
