//! The Lyapunov and Riccati solvers checked by their defining properties on random
//! systems.

use nalgebra::DMatrix;
use proptest::prelude::*;
use slung_controllers::gain_design::{
    care, care_residual, is_hurwitz, lqr, lyapunov, lyapunov_residual, min_symmetric_eigenvalue,
    pbh_matrix, pbh_test, spectral_abscissa, RiccatiOptions,
};

fn matrix(n: usize, m: usize, range: f64) -> impl Strategy<Value = DMatrix<f64>> {
    proptest::collection::vec(-range..range, n * m)
        .prop_map(move |v| DMatrix::from_row_slice(n, m, &v))
}

/// A random Hurwitz matrix: M shifted so that its rightmost eigenvalue is at −margin.
fn stable(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    (matrix(n, n, 3.0), 0.05..2.0f64).prop_map(move |(m, margin)| {
        let s = spectral_abscissa(&m);
        m - DMatrix::identity(n, n) * (s + margin)
    })
}

/// A random symmetric positive definite matrix L Lᵀ + εI.
fn spd(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    (matrix(n, n, 2.0), 0.01..1.0f64)
        .prop_map(move |(l, e)| &l * l.transpose() + DMatrix::identity(n, n) * e)
}

fn sized<T: std::fmt::Debug>(
    f: impl Fn(usize) -> BoxedStrategy<T> + 'static,
) -> impl Strategy<Value = T> {
    (1usize..=8).prop_flat_map(f)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn lyapunov_solution_has_its_defining_properties(
        (a, q) in sized(|n| (stable(n), spd(n)).boxed())
    ) {
        let p = lyapunov(&a, &q).unwrap();
        let scale = q.norm() + 2.0 * a.norm() * p.norm();
        prop_assert!(lyapunov_residual(&a, &p, &q) < 1e-10 * scale,
            "residual {}", lyapunov_residual(&a, &p, &q));
        prop_assert!((&p - p.transpose()).norm() == 0.0);
        // Hurwitz A and Q > 0 give P > 0.
        prop_assert!(p.clone().cholesky().is_some(), "P not positive definite: {}", p);
    }

    #[test]
    fn riccati_solution_has_its_defining_properties(
        (a, b, q) in (1usize..=7, 1usize..=3).prop_flat_map(|(n, m)| {
            (matrix(n, n, 2.0), matrix(n, m.min(n), 2.0), spd(n))
        })
    ) {
        let m = b.ncols();
        let r = DMatrix::identity(m, m);
        // Random (A, B) is controllable with probability one; skip the rare exception.
        let ctrb = pbh_test(&a, &b, 1e-6).unwrap();
        prop_assume!(ctrb.is_controllable());
        let p = care(&a, &b, &q, &r, RiccatiOptions::default()).unwrap();
        let scale = q.norm() + 2.0 * a.norm() * p.norm() + p.norm().powi(2) * b.norm().powi(2);
        let res = care_residual(&a, &b, &q, &r, &p);
        prop_assert!(res < 1e-9 * scale, "residual {res} (scale {scale})");
        prop_assert!((&p - p.transpose()).norm() == 0.0);
        prop_assert!(min_symmetric_eigenvalue(&p) > -1e-10 * p.norm(), "P not PSD");
        let l = lqr(&a, &b, &q, &r).unwrap();
        prop_assert!(is_hurwitz(&l.closed_loop), "A − BK not Hurwitz: {}", spectral_abscissa(&l.closed_loop));
    }

    /// The PBH margin of the second eigenvalue of a conjugate pair is its partner's (one
    /// SVD per pair): it must be the margin that an SVD of [A − λI, B] at that eigenvalue
    /// returns, to the bit, and every complex eigenvalue must find its partner.
    #[test]
    fn pbh_margins_equal_one_svd_per_eigenvalue(
        (a, b) in (2usize..=9, 1usize..=3).prop_flat_map(|(n, m)| {
            (matrix(n, n, 2.0), matrix(n, m.min(n), 2.0))
        })
    ) {
        let c = pbh_test(&a, &b, 1e-9).unwrap();
        prop_assert_eq!(c.eigenvalues.len(), a.nrows());
        let scale = (a.norm_squared() + b.norm_squared()).sqrt();
        for e in &c.eigenvalues {
            let s = pbh_matrix(&a, &b, e.lambda).singular_values();
            let direct = s.iter().copied().fold(f64::INFINITY, f64::min) / scale;
            prop_assert_eq!(e.margin.to_bits(), direct.to_bits(), "λ = {}", e.lambda);
            if e.lambda.im != 0.0 {
                prop_assert!(c.eigenvalues.iter().any(|f| f.lambda == e.lambda.conj()));
            }
        }
    }
}

#[test]
fn lyapunov_of_a_large_lightly_damped_system() {
    // 86 states: a chain of weakly damped oscillators coupled in a line.
    let n = 86;
    let mut a = DMatrix::<f64>::zeros(n, n);
    for i in 0..n / 2 {
        let w = 1.0 + i as f64;
        a[(2 * i, 2 * i + 1)] = 1.0;
        a[(2 * i + 1, 2 * i)] = -w * w;
        a[(2 * i + 1, 2 * i + 1)] = -0.01;
        if i + 1 < n / 2 {
            a[(2 * i + 1, 2 * i + 2)] = 0.1;
        }
    }
    assert!(is_hurwitz(&a));
    let q = DMatrix::identity(n, n);
    let p = lyapunov(&a, &q).unwrap();
    let res = lyapunov_residual(&a, &p, &q);
    assert!(res < 1e-8 * p.norm(), "residual {res}, ‖P‖ {}", p.norm());
    assert!(p.cholesky().is_some());
}
