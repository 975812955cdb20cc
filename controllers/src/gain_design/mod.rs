//! Gain design on linear models: the continuous Lyapunov equation, the continuous
//! algebraic Riccati equation with LQR, and controllability tests.
//!
//! No external control library is used; every solver is written here and tested by the
//! defining property of what it computes (residual, symmetry, definiteness, Hurwitz
//! closed loop), not by comparison with another implementation.

mod controllability;
mod lyapunov;
mod riccati;

pub use controllability::{
    controllability_matrix, kalman_rank, pbh_matrix, pbh_test, pbh_test_second_order,
    Controllability, PbhEigenvalue,
};
pub use lyapunov::{lyapunov, lyapunov_residual, sylvester_quasi_triangular, LyapunovSolver};
pub use riccati::{
    care, care_residual, lqr, lqr_with_pbh, Lqr, RiccatiOptions, STABILISABILITY_TOLERANCE,
};

use nalgebra::{Complex, DMatrix};
use thiserror::Error;

/// Why a gain-design computation failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The matrices do not have compatible sizes.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// A matrix contains NaN or infinity.
    #[error("non-finite entry in {0}")]
    NonFinite(&'static str),
    /// The equation has no unique solution (e.g. λᵢ(A) + λⱼ(A) = 0 for Lyapunov).
    #[error("singular equation: {0}")]
    Singular(String),
    /// An iteration did not converge.
    #[error("no convergence: {0}")]
    NoConvergence(String),
    /// The pair is not stabilisable / detectable, so no stabilising solution exists.
    #[error("no stabilising solution: {0}")]
    NotStabilizable(String),
}

/// QR sweeps per dimension allowed to the Schur decomposition of [`spectral_abscissa`].
pub const SCHUR_SWEEPS_PER_DIMENSION: usize = 1000;

/// The largest real part of the eigenvalues of a square matrix: negative iff Hurwitz;
/// NaN when the eigenvalues cannot be computed (a non-finite entry, or no convergence),
/// which no test of stability passes.
///
/// Why bounded: `complex_eigenvalues` runs nalgebra's Schur iteration with no limit on
/// its sweeps, and it never returned on a 46-state closed loop of the Ch. 4 box with the
/// integral terms (the k_z search of `AssemblyIntegral::best_gain`). The matrix is
/// balanced first (Parlett–Reinsch: a diagonal similarity D⁻¹AD, same eigenvalues), as
/// LAPACK's eigenvalue drivers do, which is what lets the QR iteration converge on
/// badly scaled loops like that one.
pub fn spectral_abscissa(a: &DMatrix<f64>) -> f64 {
    if !a.iter().all(|x| x.is_finite()) {
        return f64::NAN;
    }
    match bounded_eigenvalues(balanced(a)) {
        Some(ev) => ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max),
        None => f64::NAN,
    }
}

/// The eigenvalues of a square matrix: those of nalgebra's `complex_eigenvalues`, in its
/// order and to its bits, when its Schur iteration converges within
/// [`SCHUR_SWEEPS_PER_DIMENSION`] sweeps per dimension; else those of the balanced
/// matrix (as [`spectral_abscissa`]); an error when neither converges or an entry is
/// not finite. Why not `complex_eigenvalues` itself: its iteration has no bound and can
/// run forever (see [`spectral_abscissa`]; a random 8 × 8 second-order model did too).
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, DesignError> {
    if !a.iter().all(|x| x.is_finite()) {
        return Err(DesignError::NonFinite(
            "the matrix whose eigenvalues are needed",
        ));
    }
    bounded_eigenvalues(a.clone())
        .or_else(|| {
            let b = balanced(a);
            bounded_eigenvalues(b.clone()).or_else(|| bounded_eigenvalues(reflected(&b)))
        })
        .ok_or_else(|| {
            DesignError::NoConvergence(format!(
                "the eigenvalues of a {}×{} matrix: no Schur form within {} QR sweeps",
                a.nrows(),
                a.ncols(),
                SCHUR_SWEEPS_PER_DIMENSION * a.nrows().max(1)
            ))
        })
}

/// D⁻¹AD with D the Parlett–Reinsch balancing of A (the same eigenvalues).
fn balanced(a: &DMatrix<f64>) -> DMatrix<f64> {
    let mut b = a.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    b
}

/// HAH with the Householder reflection H = I − 2vvᵀ/vᵀv of a fixed v with no zero or
/// repeated entry (vₖ = 1 + k/n): an orthogonal similarity (the same eigenvalues) that
/// breaks the zero and identity blocks of a second-order model, on which the QR
/// iteration without exceptional shifts can cycle.
fn reflected(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let v = nalgebra::DVector::from_fn(n, |k, _| 1.0 + k as f64 / n as f64);
    let h = DMatrix::identity(n, n) - &v * v.transpose() * (2.0 / v.norm_squared());
    &h * a * &h
}

/// The real Schur form of `a` if nalgebra's QR iteration finds it within
/// [`SCHUR_SWEEPS_PER_DIMENSION`] sweeps per dimension (the one bound every Schur form
/// here has), or None.
pub(crate) fn bounded_schur(a: DMatrix<f64>) -> Option<nalgebra::Schur<f64, nalgebra::Dyn>> {
    let sweeps = SCHUR_SWEEPS_PER_DIMENSION * a.nrows().max(1);
    nalgebra::Schur::try_new(a, f64::EPSILON, sweeps)
}

/// The eigenvalues from a Schur form found within the sweep bound, or None.
fn bounded_eigenvalues(a: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    bounded_schur(a).map(|s| s.complex_eigenvalues().iter().copied().collect())
}

/// True when every eigenvalue of `a` has a negative real part.
pub fn is_hurwitz(a: &DMatrix<f64>) -> bool {
    spectral_abscissa(a) < 0.0
}

/// The smallest eigenvalue of the symmetric part of `a`.
pub fn min_symmetric_eigenvalue(a: &DMatrix<f64>) -> f64 {
    let s = (a + a.transpose()) * 0.5;
    s.symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// The inverse of the matrix whose LU factors are `lu` (n × n), as nalgebra's
/// `lu.try_inverse()` computes it — the identity's columns permuted and solved by the two
/// triangular solves, each column on its own — but with the first and the second half of
/// the columns solved at once on two threads (rayon's pool). Every column sees exactly
/// the operations it sees in `try_inverse`, so the result is the same to the bit. None
/// when a diagonal entry of U is zero (the matrix is singular), as `try_inverse`.
///
/// Why: the LQR's matrix sign iteration inverts the 2N × 2N Hamiltonian about a dozen
/// times (N = 92 on the Ch. 4 box: 184 × 184), and the triangular solves were half of a
/// closed-loop box run's design (docs/performance.md, "Before the first step").
pub fn lu_inverse(
    lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    n: usize,
) -> Option<DMatrix<f64>> {
    let mut inv = DMatrix::<f64>::identity(n, n);
    let half = n / 2;
    if half == 0 {
        return lu.solve_mut(&mut inv).then_some(inv);
    }
    let (mut first, mut second) = inv.columns_range_pair_mut(0..half, half..);
    let (a, b) = rayon::join(|| lu.solve_mut(&mut first), || lu.solve_mut(&mut second));
    (a && b).then_some(inv)
}

pub(crate) fn check_finite(m: &DMatrix<f64>, what: &'static str) -> Result<(), DesignError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DesignError::NonFinite(what))
    }
}

#[cfg(test)]
mod spectral_abscissa_tests {
    use super::spectral_abscissa;
    use nalgebra::DMatrix;

    #[test]
    fn it_is_the_largest_real_part_or_nan() {
        // Eigenvalues −1 ± 2i and −3, badly scaled by a diagonal similarity.
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, -2.0, -1.0, 0.0, 0.0, 0.0, -3.0]);
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1e6, 1e-6]));
        let scaled = d.clone() * &a * d.try_inverse().unwrap();
        assert!((spectral_abscissa(&a) + 1.0).abs() < 1e-12);
        assert!((spectral_abscissa(&scaled) + 1.0).abs() < 1e-9);
        let mut bad = a.clone();
        bad[(0, 1)] = f64::NAN;
        assert!(spectral_abscissa(&bad).is_nan());
    }
}
