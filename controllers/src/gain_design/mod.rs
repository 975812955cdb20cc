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
    controllability_matrix, kalman_rank, pbh_matrix, pbh_test, Controllability, PbhEigenvalue,
};
pub use lyapunov::{lyapunov, lyapunov_residual, sylvester_quasi_triangular};
pub use riccati::{care, care_residual, lqr, Lqr, RiccatiOptions};

use nalgebra::DMatrix;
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

/// The largest real part of the eigenvalues of a square matrix: negative iff Hurwitz.
pub fn spectral_abscissa(a: &DMatrix<f64>) -> f64 {
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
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

pub(crate) fn check_finite(m: &DMatrix<f64>, what: &'static str) -> Result<(), DesignError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DesignError::NonFinite(what))
    }
}
