//! The continuous algebraic Riccati equation (CARE) and the linear-quadratic regulator.
//!
//! AᵀP + PA − P B R⁻¹ Bᵀ P + Q = 0 is solved in two stages:
//!
//! 1. **Matrix sign function of the Hamiltonian** H = [A, −G; −Q, −Aᵀ], G = B R⁻¹ Bᵀ,
//!    by the Newton iteration Z ← ½(Z/c + c Z⁻¹) with determinant scaling
//!    c = |det Z|^{1/2N}. It needs no stabilising initial gain and converges
//!    (quadratically, after a few scaled steps) whenever H has no eigenvalue on the
//!    imaginary axis — which holds when (A, B) is stabilisable and (A, Q) detectable. With
//!    W = sign(H), the stable invariant subspace [I; P] satisfies (W + I)[I; P] = 0, i.e.
//!    the overdetermined, consistent system [W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁], solved by
//!    least squares (SVD).
//! 2. **Newton–Kleinman refinement**: starting from K = R⁻¹BᵀP (stabilising), solve the
//!    Lyapunov equation (A − BK)ᵀP⁺ + P⁺(A − BK) = −(Q + KᵀRK) and repeat. Each step is a
//!    Bartels–Stewart solve; the iteration is monotone and quadratically convergent from
//!    any stabilising gain, so it polishes the sign-function result to round-off and
//!    certifies that P is the stabilising solution (A − BK stays Hurwitz). It stops when
//!    P changes by less than 1e-14, or when a change below 1e-8 fails to halve (the
//!    round-off floor of a large P, ~1e-12 for the Ch. 4 box), and then accepts P by its
//!    residual.
//!
//! Why not the others: an ordered Hamiltonian Schur method needs eigenvalue reordering,
//! which nalgebra does not provide; Newton–Kleinman alone needs a stabilising start, which
//! an unstable open loop (a hanging chain is marginally stable, an inverted one unstable)
//! does not give for free. The sign function supplies exactly that start.

use nalgebra::DMatrix;

use super::{check_finite, is_hurwitz, lu_inverse, lyapunov, Controllability, DesignError};

/// Iteration limits of [`care`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiccatiOptions {
    /// Maximum sign-function iterations.
    pub max_sign_iterations: usize,
    /// Relative change ‖Z⁺ − Z‖₁ / ‖Z⁺‖₁ at which the sign iteration stops.
    pub sign_tolerance: f64,
    /// Maximum Newton–Kleinman refinement steps.
    pub max_newton_steps: usize,
}

impl Default for RiccatiOptions {
    fn default() -> Self {
        Self {
            max_sign_iterations: 100,
            sign_tolerance: 1e-13,
            max_newton_steps: 30,
        }
    }
}

/// A relative change of P below which a Newton–Kleinman step that fails to halve the
/// previous change counts as round-off (quadratic convergence would square it).
const NEWTON_ROUND_OFF: f64 = 1e-8;

/// An LQR design: the gain K of u = −Kz minimising ∫ zᵀQz + uᵀRu dt.
#[derive(Clone, Debug)]
pub struct Lqr {
    /// K = R⁻¹BᵀP.
    pub k: DMatrix<f64>,
    /// The stabilising solution P of the CARE (symmetric positive semidefinite).
    pub p: DMatrix<f64>,
    /// A − BK (Hurwitz).
    pub closed_loop: DMatrix<f64>,
}

fn one_norm(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let r_inv = r.clone().try_inverse().unwrap_or_else(|| r * f64::NAN);
    (a.transpose() * p + p * a - p * b * r_inv * b.transpose() * p + q).norm()
}

fn check_sizes(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(), DesignError> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(DesignError::Dimension(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?}: need A N×N, B N×M, Q N×N, R M×M",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    check_finite(a, "A")?;
    check_finite(b, "B")?;
    check_finite(q, "Q")?;
    check_finite(r, "R")?;
    if (q - q.transpose()).norm() > 1e-12 * q.norm().max(1.0)
        || (r - r.transpose()).norm() > 1e-12 * r.norm().max(1.0)
    {
        return Err(DesignError::Dimension("Q and R must be symmetric".into()));
    }
    Ok(())
}

/// The stabilising solution P of AᵀP + PA − PBR⁻¹BᵀP + Q = 0 (R symmetric positive
/// definite, Q symmetric positive semidefinite, (A, B) stabilisable, (A, Q) detectable).
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: RiccatiOptions,
) -> Result<DMatrix<f64>, DesignError> {
    check_sizes(a, b, q, r)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let r_chol = r
        .clone()
        .cholesky()
        .ok_or_else(|| DesignError::Dimension("R must be positive definite".into()))?;
    let r_inv = r_chol.inverse();
    let g = b * &r_inv * b.transpose();

    // Stage 1: sign(H).
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-&g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut converged = false;
    let mut scaling = true;
    for _ in 0..options.max_sign_iterations {
        let lu = z.clone().lu();
        let log_det: f64 = lu.u().diagonal().iter().map(|v| v.abs().ln()).sum();
        let inv = lu_inverse(&lu, 2 * n).ok_or_else(|| {
            DesignError::NotStabilizable(
                "the Hamiltonian matrix is singular: an eigenvalue on the imaginary axis \
                 (the pair is not stabilisable or not detectable)"
                    .into(),
            )
        })?;
        let c = if scaling {
            (log_det / (2 * n) as f64).exp()
        } else {
            1.0
        };
        if !c.is_finite() || c <= 0.0 {
            return Err(DesignError::NotStabilizable(
                "the Hamiltonian matrix is singular".into(),
            ));
        }
        let z_new = (&z / c + inv * c) * 0.5;
        let change = one_norm(&(&z_new - &z)) / one_norm(&z_new);
        z = z_new;
        if change < 1e-2 {
            scaling = false;
        }
        if change <= options.sign_tolerance {
            converged = true;
            break;
        }
    }
    check_finite(&z, "sign(H)")?;
    // Accept a result that stalled just above the tolerance: the Newton stage polishes.
    let w11 = z.view((0, 0), (n, n));
    let w12 = z.view((0, n), (n, n));
    let w21 = z.view((n, 0), (n, n));
    let w22 = z.view((n, n), (n, n));
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w22 + DMatrix::identity(n, n)));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w11 + DMatrix::identity(n, n))));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let svd = lhs.svd(true, true);
    let mut p = svd
        .solve(&rhs, 1e-14 * svd.singular_values.max())
        .map_err(|e| DesignError::Singular(e.to_string()))?;
    p = (&p + p.transpose()) * 0.5;

    // Stage 2: Newton–Kleinman.
    let mut polished = false;
    let mut previous_change = f64::INFINITY;
    for _ in 0..options.max_newton_steps {
        let k = &r_inv * b.transpose() * &p;
        let ac = a - b * &k;
        let rhs_q = q + k.transpose() * r * &k;
        // The Hurwitz check (a Schur form of the balanced A − BK) and the Lyapunov solve
        // (a Schur form of A − BK itself) are independent: both at once, on two threads;
        // the check still decides first.
        let (hurwitz, p_new) = rayon::join(|| is_hurwitz(&ac), || lyapunov(&ac, &rhs_q));
        if !hurwitz {
            return Err(DesignError::NotStabilizable(format!(
                "the sign-function solution does not stabilise A − BK{}; (A, B) is not \
                 stabilisable or (A, Q) not detectable",
                if converged {
                    ""
                } else {
                    " (and the sign iteration did not converge)"
                }
            )));
        }
        let p_new = p_new?;
        let change = (&p_new - &p).norm() / p_new.norm().max(f64::MIN_POSITIVE);
        p = p_new;
        if change < 1e-14 {
            polished = true;
            break;
        }
        // Near the solution each step squares the error, so a small change that no
        // longer halves is round-off, which more steps only stir: stop, and accept by the
        // residual below. (The Ch. 4 box's 92-state P moved by 3e-12–6e-12 at every one
        // of the 30 steps the limit allowed, from the first on: 0.25 s of a 0.7 s run.)
        if change < NEWTON_ROUND_OFF && change > 0.5 * previous_change {
            break;
        }
        previous_change = change;
    }
    if !polished {
        // Round-off can keep the last digit moving; accept when the residual is small.
        let res = care_residual(a, b, q, r, &p);
        let scale = q.norm() + 2.0 * a.norm() * p.norm() + p.norm().powi(2) * g.norm();
        if res > 1e-9 * scale.max(f64::MIN_POSITIVE) {
            return Err(DesignError::NoConvergence(format!(
                "Newton–Kleinman stalled with residual {res:.3e}"
            )));
        }
    }
    Ok(p)
}

/// PBH margin below which a mode counts as unreachable by B (relative to ‖[A, B]‖).
pub const STABILISABILITY_TOLERANCE: f64 = 1e-9;

/// The LQR gain for ż = Az + Bu with cost ∫ zᵀQz + uᵀRu dt. A pair with a mode B cannot
/// reach and that is not strictly stable is refused by a PBH test first: the Riccati
/// iterations can otherwise return a "solution" in which the unreachable eigenvalue of
/// A − BK is round-off around zero and merely looks stable (the Ch. 4 rod's spin about
/// its axis came out as −1.9e-5 ± 1.9e-5i).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, DesignError> {
    check_sizes(a, b, q, r)?;
    // The test and the Riccati solve are independent: both at once, on two threads; the
    // test's verdicts still come first, and the solution is read only after them.
    let (pbh, riccati) = rayon::join(
        || super::controllability::pbh_test(a, b, STABILISABILITY_TOLERANCE),
        || care(a, b, q, r, RiccatiOptions::default()),
    );
    lqr_with_pbh(a, b, q, r, &pbh?, || riccati)
}

/// [`lqr`] for a caller that has already run the PBH test of (A, B) (at any tolerance:
/// only its margins are read, against [`STABILISABILITY_TOLERANCE`]), so that the test,
/// the costliest step of a large design (two thirds of the Ch. 4 box's), runs once. The
/// Riccati solution P comes from `riccati`, which must give [`care`] of the same A, B, Q,
/// R with the default options (`|| care(a, b, q, r, RiccatiOptions::default())`, or a
/// solution computed beside the test on another thread, as [`lqr`] does); it is called
/// only once the test's margins have passed, so every verdict is the test's.
pub fn lqr_with_pbh(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    pbh: &Controllability,
    riccati: impl FnOnce() -> Result<DMatrix<f64>, DesignError>,
) -> Result<Lqr, DesignError> {
    check_sizes(a, b, q, r)?;
    if pbh.eigenvalues.len() != a.nrows() {
        return Err(DesignError::Dimension(format!(
            "a PBH test of {} eigenvalues for A {:?}",
            pbh.eigenvalues.len(),
            a.shape()
        )));
    }
    let scale = a.norm().max(f64::MIN_POSITIVE);
    let bad: Vec<String> = pbh
        .eigenvalues
        .iter()
        .filter(|e| {
            e.margin <= STABILISABILITY_TOLERANCE
                && e.lambda.re >= -STABILISABILITY_TOLERANCE * scale
        })
        .map(|e| format!("{:.3e}{:+.3e}i", e.lambda.re, e.lambda.im))
        .collect();
    if !bad.is_empty() {
        return Err(DesignError::NotStabilizable(format!(
            "the input cannot reach the mode(s) λ = {} of A, which are not stable",
            bad.join(", ")
        )));
    }
    let p = riccati()?;
    let r_inv = r
        .clone()
        .cholesky()
        .ok_or_else(|| DesignError::Dimension("R must be positive definite".into()))?
        .inverse();
    let k = r_inv * b.transpose() * &p;
    let closed_loop = a - b * &k;
    Ok(Lqr { k, p, closed_loop })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_integrator_has_the_textbook_gain() {
        // ẍ = u, Q = diag(q, 0), R = 1: K = [√q, √(2√q)].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![4.0, 0.0]));
        let r = DMatrix::identity(1, 1);
        let l = lqr(&a, &b, &q, &r).unwrap();
        assert!((l.k[(0, 0)] - 2.0).abs() < 1e-12, "{}", l.k);
        assert!((l.k[(0, 1)] - 2.0).abs() < 1e-12, "{}", l.k);
    }

    #[test]
    fn lqr_with_a_given_pbh_test_is_lqr() {
        // A damped oscillator and an integrator, two inputs.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -4.0, -0.1, 0.0, 0.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
        let q = DMatrix::identity(3, 3);
        let r = DMatrix::identity(2, 2);
        let own = lqr(&a, &b, &q, &r).unwrap();
        // A test run at another tolerance: only its margins are read.
        let pbh = crate::gain_design::pbh_test(&a, &b, 1e-3).unwrap();
        let given = lqr_with_pbh(&a, &b, &q, &r, &pbh, || {
            care(&a, &b, &q, &r, RiccatiOptions::default())
        })
        .unwrap();
        assert_eq!(own.k, given.k);
        // A test of another pair does not fit.
        let other = crate::gain_design::pbh_test(
            &a.view((0, 0), (2, 2)).clone_owned(),
            &b.rows(0, 2).clone_owned(),
            1e-9,
        )
        .unwrap();
        assert!(matches!(
            lqr_with_pbh(&a, &b, &q, &r, &other, || care(
                &a,
                &b,
                &q,
                &r,
                RiccatiOptions::default()
            )),
            Err(DesignError::Dimension(_))
        ));
    }

    /// A Riccati solution computed before the call gives the gain of one computed in it,
    /// and it is not read when the PBH test refuses the pair: the refusal is the test's.
    #[test]
    fn a_riccati_solution_computed_beside_the_pbh_test_is_read_only_after_it() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -4.0, -0.1, 0.0, 0.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
        let (q, r) = (DMatrix::identity(3, 3), DMatrix::identity(2, 2));
        let pbh = crate::gain_design::pbh_test(&a, &b, STABILISABILITY_TOLERANCE).unwrap();
        let p = care(&a, &b, &q, &r, RiccatiOptions::default());
        let beside = lqr_with_pbh(&a, &b, &q, &r, &pbh, || p).unwrap();
        let inside = lqr_with_pbh(&a, &b, &q, &r, &pbh, || {
            care(&a, &b, &q, &r, RiccatiOptions::default())
        });
        assert_eq!(beside.k, inside.unwrap().k);

        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let (q, r) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
        let pbh = crate::gain_design::pbh_test(&a, &b, STABILISABILITY_TOLERANCE).unwrap();
        let mut read = false;
        let refused = lqr_with_pbh(&a, &b, &q, &r, &pbh, || {
            read = true;
            Err(DesignError::Singular("not to be seen".into()))
        });
        assert!(matches!(refused, Err(DesignError::NotStabilizable(_))));
        assert!(
            !read,
            "the Riccati solution was read before the PBH verdict"
        );
    }

    #[test]
    fn unstabilisable_pair_is_refused() {
        // An unstable mode that B cannot reach.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = DMatrix::identity(1, 1);
        assert!(care(&a, &b, &q, &r, RiccatiOptions::default()).is_err());
        assert!(matches!(
            lqr(&a, &b, &q, &r),
            Err(DesignError::NotStabilizable(_))
        ));
    }

    #[test]
    fn an_unreachable_marginal_mode_is_refused_and_a_stable_one_accepted() {
        // A rigid body's spin that no input reaches: λ = 0, neither stable nor reachable.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.0]);
        let q = DMatrix::identity(3, 3);
        let r = DMatrix::identity(1, 1);
        let e = lqr(&a, &b, &q, &r).unwrap_err();
        assert!(e.to_string().contains("cannot reach"), "{e}");
        // The same mode strictly stable (λ = −1): stabilisable, accepted.
        let mut a2 = a.clone();
        a2[(2, 2)] = -1.0;
        let l = lqr(&a2, &b, &q, &r).unwrap();
        assert!(crate::gain_design::is_hurwitz(&l.closed_loop));
    }
}
