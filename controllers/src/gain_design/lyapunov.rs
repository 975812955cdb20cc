//! The continuous Lyapunov equation AᵀP + PA = −Q by the Bartels–Stewart method.
//!
//! A = U T Uᵀ (real Schur form: U orthogonal, T quasi-upper-triangular with 1×1 and 2×2
//! diagonal blocks). With Y = UᵀPU and C = −UᵀQU the equation becomes TᵀY + YT = C, which
//! is solved block by block in the order (k, l) = (0, 0), (0, 1), …: block (k, l) obeys
//!
//! T_kkᵀ Y_kl + Y_kl T_ll = C_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl,
//!
//! a Sylvester equation of size at most 2×2, solved through its Kronecker form. The cost
//! is O(N³) (the Schur decomposition dominates), so the (4n + 6)-dimensional closed loop
//! of a cable with n = 20 links (N = 86) takes milliseconds, where the Kronecker form of
//! the whole equation (N² = 7396 unknowns) would not be practical.

use nalgebra::DMatrix;

use super::{check_finite, DesignError};

/// The P with AᵀP + PA = −Q (Q symmetric). The solution is unique when no two
/// eigenvalues of A sum to zero; it is symmetric, and positive definite when A is
/// Hurwitz and Q positive definite. The returned P is symmetrised exactly.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError> {
    LyapunovSolver::new(a)?.solve(q)
}

/// AᵀP + PA = −Q for one A and many Q: A's real Schur form, the O(N³) part of
/// [`lyapunov`], found once (the Ch. 3 integral's design solves it for some sixty Q on
/// one closed loop). Each [`LyapunovSolver::solve`] is [`lyapunov`]'s, to the bit.
#[derive(Clone, Debug)]
pub struct LyapunovSolver {
    /// U of A = U T Uᵀ.
    u: DMatrix<f64>,
    /// T, quasi-upper-triangular.
    t: DMatrix<f64>,
}

impl LyapunovSolver {
    /// The Schur form of `a` (square, finite).
    pub fn new(a: &DMatrix<f64>) -> Result<Self, DesignError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(DesignError::Dimension(format!(
                "A is {}×{}; it must be N×N",
                a.nrows(),
                a.ncols()
            )));
        }
        check_finite(a, "A")?;
        if n == 0 {
            return Ok(Self {
                u: DMatrix::zeros(0, 0),
                t: DMatrix::zeros(0, 0),
            });
        }
        // Bounded, as every Schur form here (`super::bounded_schur`): nalgebra's unbounded
        // iteration can run forever.
        let (u, t) = super::bounded_schur(a.clone())
            .ok_or_else(|| {
                DesignError::NoConvergence(format!(
                    "the Schur form of the {n}×{n} A: not within {} QR sweeps",
                    super::SCHUR_SWEEPS_PER_DIMENSION * n
                ))
            })?
            .unpack();
        Ok(Self { u, t })
    }

    /// The P with AᵀP + PA = −Q for this A (Q symmetric, N×N), symmetrised exactly.
    pub fn solve(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>, DesignError> {
        let n = self.t.nrows();
        if q.nrows() != n || q.ncols() != n {
            return Err(DesignError::Dimension(format!(
                "A is {n}×{n}, Q is {}×{}; both must be N×N",
                q.nrows(),
                q.ncols()
            )));
        }
        check_finite(q, "Q")?;
        if n == 0 {
            return Ok(DMatrix::zeros(0, 0));
        }
        let u = &self.u;
        let c = -(u.transpose() * q * u);
        let y = sylvester_quasi_triangular(&self.t, &c)?;
        let p = u * y * u.transpose();
        Ok((&p + p.transpose()) * 0.5)
    }
}

/// ‖AᵀP + PA + Q‖_F: the residual of a Lyapunov solution.
pub fn lyapunov_residual(a: &DMatrix<f64>, p: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    (a.transpose() * p + p * a + q).norm()
}

/// The diagonal blocks of a quasi-upper-triangular matrix: (start, size) with size 1 or
/// 2 (larger if the Schur iteration left a longer unreduced run, which is still solved
/// correctly, only more slowly).
fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let negligible = 1e-15 * t.norm();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        let mut size = 1;
        while i + size < n && t[(i + size, i + size - 1)].abs() > negligible {
            size += 1;
        }
        blocks.push((i, size));
        i += size;
    }
    blocks
}

/// Solves TᵀY + YT = C for Y, with T quasi-upper-triangular (a real Schur form).
pub fn sylvester_quasi_triangular(
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, DesignError> {
    let n = t.nrows();
    let blocks = diagonal_blocks(t);
    let mut y = DMatrix::<f64>::zeros(n, n);
    let scale = t.norm().max(f64::MIN_POSITIVE);
    for &(sk, p) in &blocks {
        for &(sl, q) in &blocks {
            // C_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl; the sums are one product each
            // with every block row above k / block column left of l (zero blocks of T below
            // the diagonal contribute nothing).
            let mut rhs = c.view((sk, sl), (p, q)).clone_owned();
            if sk > 0 {
                rhs -= t.view((0, sk), (sk, p)).transpose() * y.view((0, sl), (sk, q));
            }
            if sl > 0 {
                rhs -= y.view((sk, 0), (p, sl)) * t.view((0, sl), (sl, q));
            }
            let tkk = t.view((sk, sk), (p, p));
            let tll = t.view((sl, sl), (q, q));
            // vec(T_kkᵀ X + X T_ll) = (I_q ⊗ T_kkᵀ + T_llᵀ ⊗ I_p) vec(X), column-major vec.
            let m = p * q;
            let mut k = DMatrix::<f64>::zeros(m, m);
            for col in 0..q {
                for r in 0..p {
                    let row = r + col * p;
                    for r2 in 0..p {
                        k[(row, r2 + col * p)] += tkk[(r2, r)];
                    }
                    for c2 in 0..q {
                        k[(row, r + c2 * p)] += tll[(c2, col)];
                    }
                }
            }
            let lu = k.lu();
            let pivot = lu
                .u()
                .diagonal()
                .iter()
                .map(|v| v.abs())
                .fold(f64::INFINITY, f64::min);
            if pivot <= 1e-14 * scale {
                return Err(DesignError::Singular(format!(
                    "eigenvalues of A sum to (nearly) zero in blocks at {sk} and {sl} \
                     (pivot {pivot:.3e}); the Lyapunov equation has no unique solution"
                )));
            }
            let rhs_vec = DMatrix::from_column_slice(m, 1, rhs.as_slice());
            let x = lu.solve(&rhs_vec).ok_or_else(|| {
                DesignError::Singular(format!("singular block system at ({sk}, {sl})"))
            })?;
            for col in 0..q {
                for r in 0..p {
                    y[(sk + r, sl + col)] = x[r + col * p];
                }
            }
        }
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_case() {
        // 2aP = −q.
        let a = DMatrix::from_element(1, 1, -2.0);
        let q = DMatrix::from_element(1, 1, 3.0);
        let p = lyapunov(&a, &q).unwrap();
        assert!((p[(0, 0)] - 0.75).abs() < 1e-15);
    }

    #[test]
    fn complex_pair_block() {
        // A lightly damped oscillator: a 2×2 Schur block.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.1]);
        let q = DMatrix::identity(2, 2);
        let p = lyapunov(&a, &q).unwrap();
        assert!(lyapunov_residual(&a, &p, &q) < 1e-12);
    }

    /// One factorisation serves every Q: each solution has a round-off residual, is
    /// symmetric and positive definite (A Hurwitz, Q positive definite); a Q of another
    /// size is refused.
    #[test]
    fn one_schur_form_solves_many_q() {
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -1.0, 2.0, 0.0, 0.5, //
                -2.0, -0.3, 1.0, 0.0, //
                0.0, 0.0, -0.7, 3.0, //
                0.1, 0.0, -3.0, -0.2,
            ],
        );
        let solver = LyapunovSolver::new(&a).unwrap();
        for k in 0..5 {
            let w = 10f64.powi(k - 2);
            let mut q = DMatrix::identity(4, 4);
            q[(0, 0)] = w;
            q[(1, 2)] = 0.1;
            q[(2, 1)] = 0.1;
            let p = solver.solve(&q).unwrap();
            assert!(lyapunov_residual(&a, &p, &q) < 1e-12 * (1.0 + w), "w = {w}");
            assert_eq!(p, p.transpose());
            assert!(
                p.clone().cholesky().is_some(),
                "w = {w}: P not positive definite"
            );
        }
        assert!(matches!(
            solver.solve(&DMatrix::identity(3, 3)),
            Err(DesignError::Dimension(_))
        ));
    }

    #[test]
    fn rejects_a_marginal_matrix() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let q = DMatrix::identity(2, 2);
        assert!(matches!(lyapunov(&a, &q), Err(DesignError::Singular(_))));
    }
}
