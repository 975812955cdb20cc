//! Controllability of (A, B): the Kalman rank test and the Popov–Belevitch–Hautus test.
//!
//! The Kalman matrix [B, AB, …, A^{N−1}B] is exact in theory but its columns grow like
//! ‖A‖^{N−1}, so for the 86-state model of a 20-link cable its numerical rank means
//! little. The PBH test — rank [A − λI, B] = N for every eigenvalue λ of A — needs one
//! SVD per eigenvalue and stays well scaled; it is the one to trust for large N, and it
//! names the uncontrollable modes.

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;

use super::DesignError;

/// [B, AB, A²B, …, A^{N−1}B].
pub fn controllability_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let m = b.ncols();
    let mut c = DMatrix::<f64>::zeros(n, n * m);
    let mut blk = b.clone();
    for k in 0..n {
        c.view_mut((0, k * m), (n, m)).copy_from(&blk);
        blk = a * blk;
    }
    c
}

/// The numerical rank of the Kalman matrix: singular values above `rel_tol` times the
/// largest.
pub fn kalman_rank(a: &DMatrix<f64>, b: &DMatrix<f64>, rel_tol: f64) -> usize {
    let c = controllability_matrix(a, b);
    let s = c.singular_values();
    let max = s.max();
    s.iter().filter(|v| **v > rel_tol * max).count()
}

/// The PBH margin of one eigenvalue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PbhEigenvalue {
    /// λ, an eigenvalue of A.
    pub lambda: Complex<f64>,
    /// σ_min([A − λI, B]) / ‖[A, B]‖_F: 0 for an uncontrollable mode.
    pub margin: f64,
}

/// The result of [`pbh_test`].
#[derive(Clone, Debug, PartialEq)]
pub struct Controllability {
    /// Every eigenvalue with its margin.
    pub eigenvalues: Vec<PbhEigenvalue>,
    /// The tolerance used.
    pub tolerance: f64,
}

impl Controllability {
    /// True when every margin exceeds the tolerance.
    pub fn is_controllable(&self) -> bool {
        self.eigenvalues.iter().all(|e| e.margin > self.tolerance)
    }

    /// The smallest margin.
    pub fn worst_margin(&self) -> f64 {
        self.eigenvalues
            .iter()
            .map(|e| e.margin)
            .fold(f64::INFINITY, f64::min)
    }

    /// The eigenvalues whose margin is at or below the tolerance.
    pub fn uncontrollable(&self) -> Vec<Complex<f64>> {
        self.eigenvalues
            .iter()
            .filter(|e| e.margin <= self.tolerance)
            .map(|e| e.lambda)
            .collect()
    }
}

/// The PBH matrix [A − λI, B] ∈ ℂ^{N×(N+M)}: λ is an uncontrollable eigenvalue of A
/// exactly when it loses rank, and its left null vectors w (wᵀA = λwᵀ, wᵀB = 0) are the
/// combinations of states no input moves.
pub fn pbh_matrix(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    lambda: Complex<f64>,
) -> DMatrix<Complex<f64>> {
    let n = a.nrows();
    let m = b.ncols();
    let mut h = DMatrix::<Complex<f64>>::zeros(n, n + m);
    for i in 0..n {
        for j in 0..n {
            h[(i, j)] = Complex::new(a[(i, j)], 0.0);
        }
        h[(i, i)] -= lambda;
        for j in 0..m {
            h[(i, n + j)] = Complex::new(b[(i, j)], 0.0);
        }
    }
    h
}

/// The PBH test with relative tolerance `rel_tol` (1e-9 is a sensible default).
pub fn pbh_test(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    rel_tol: f64,
) -> Result<Controllability, DesignError> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n {
        return Err(DesignError::Dimension(format!(
            "A {:?} and B {:?}",
            a.shape(),
            b.shape()
        )));
    }
    let scale = (a.norm_squared() + b.norm_squared())
        .sqrt()
        .max(f64::MIN_POSITIVE);
    let eig: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
    // A is real, so [A − λ̄I, B] is the complex conjugate of [A − λI, B] and has the same
    // singular values: the second of a conjugate pair (the eigensolver returns them as
    // exact conjugates) takes its partner's margin instead of another SVD, which halves
    // the cost of the test on the oscillatory models of Ch. 3–4 (43 of the 92 SVDs of the
    // box). The SVD only adds, multiplies and takes moduli, each of which commutes with
    // conjugation in floating point, so the margin is the one the SVD would return, to
    // the bit (controllers/tests/gain_design.rs).
    let partner: Vec<Option<usize>> = (0..n)
        .map(|i| {
            let l = eig[i];
            (l.im != 0.0)
                .then(|| (0..i).find(|&j| eig[j] == l.conj()))
                .flatten()
        })
        .collect();
    // The SVDs left are independent: spread over the cores (rayon's pool, which a sweep
    // already runs in), each margin the same bits whichever thread computes it.
    let own: Vec<usize> = (0..n).filter(|&i| partner[i].is_none()).collect();
    let computed: Vec<(usize, f64)> = own
        .par_iter()
        .map(|&i| {
            let s = pbh_matrix(a, b, eig[i]).singular_values();
            (i, s.iter().copied().fold(f64::INFINITY, f64::min) / scale)
        })
        .collect();
    let mut margin = vec![f64::NAN; n];
    for (i, m) in computed {
        margin[i] = m;
    }
    for i in 0..n {
        if let Some(j) = partner[i] {
            margin[i] = margin[j];
        }
    }
    let out: Vec<PbhEigenvalue> = eig
        .iter()
        .zip(margin)
        .map(|(&lambda, margin)| PbhEigenvalue { lambda, margin })
        .collect();
    Ok(Controllability {
        eigenvalues: out,
        tolerance: rel_tol,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decoupled_mode_is_found() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]);
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        let c = pbh_test(&a, &b, 1e-9).unwrap();
        assert!(!c.is_controllable());
        let u = c.uncontrollable();
        assert_eq!(u.len(), 1);
        assert!((u[0].re + 2.0).abs() < 1e-12);
        assert_eq!(kalman_rank(&a, &b, 1e-9), 1);
    }
}
