//! The Lyapunov and Riccati solvers checked by their defining properties on random
//! systems.

use nalgebra::DMatrix;
use proptest::prelude::*;
use slung_controllers::gain_design::{
    care, care_residual, eigenvalues, is_hurwitz, lqr, lu_inverse, lyapunov, lyapunov_residual,
    min_symmetric_eigenvalue, pbh_matrix, pbh_test, pbh_test_second_order, spectral_abscissa,
    Controllability, RiccatiOptions,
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

/// A = [0, I; −K, 0], B = [0; B₂].
fn second_order(k: &DMatrix<f64>, b2: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let (d, m) = (k.nrows(), b2.ncols());
    let mut a = DMatrix::<f64>::zeros(2 * d, 2 * d);
    a.view_mut((0, d), (d, d)).fill_with_identity();
    a.view_mut((d, 0), (d, d)).copy_from(&(-k));
    let mut b = DMatrix::<f64>::zeros(2 * d, m);
    b.view_mut((d, 0), (d, m)).copy_from(b2);
    (a, b)
}

/// The second-order test against the full one: the same eigenvalues, every margin either
/// the full test's to the bit or a certified lower bound of it above `certify_above`, and
/// so the same decisions at any tolerance up to `certify_above`.
fn agrees_with_the_full_test(
    full: &Controllability,
    fast: &Controllability,
    certify_above: f64,
) -> Result<usize, TestCaseError> {
    prop_assert_eq!(fast.certified_above, Some(certify_above));
    prop_assert_eq!(full.certified_above, None);
    prop_assert_eq!(full.eigenvalues.len(), fast.eigenvalues.len());
    let mut certified = 0;
    for (e, f) in full.eigenvalues.iter().zip(&fast.eigenvalues) {
        prop_assert_eq!(e.lambda, f.lambda);
        if e.margin.to_bits() != f.margin.to_bits() {
            certified += 1;
            prop_assert!(
                f.margin > certify_above,
                "λ = {}: {} not certified",
                e.lambda,
                f.margin
            );
            // A lower bound (up to the last bits of the exact margin's own round-off).
            prop_assert!(
                f.margin <= e.margin * (1.0 + 1e-9),
                "λ = {}: bound {} above the margin {}",
                e.lambda,
                f.margin,
                e.margin
            );
        }
    }
    for tol in [1e-12, 1e-10, certify_above] {
        let mark = |c: &Controllability| {
            c.eigenvalues
                .iter()
                .map(|e| e.margin <= tol)
                .collect::<Vec<_>>()
        };
        prop_assert_eq!(mark(full), mark(fast), "decisions at {}", tol);
    }
    prop_assert_eq!(full.uncontrollable(), fast.uncontrollable());
    Ok(certified)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The certificate of `pbh_test_second_order` is a lower bound of the PBH margin
    /// (checked with `certify_above` = 0, where it replaces every margin it can), on
    /// random undamped models 𝐌⁻¹𝐆 (real λ²) and general K (complex λ²), some with a
    /// mode that B₂ cannot reach (a decoupled block moved by a random change of
    /// coordinates): refused alike.
    #[test]
    fn second_order_pbh_certifies_only_below_the_margin(
        (m, g, k, b2, t, hidden, general) in (1usize..=5, 1usize..=3).prop_flat_map(|(d, m)| (
            spd(d), matrix(d, d, 3.0), matrix(d + 1, d + 1, 3.0), matrix(d, m, 2.0),
            matrix(d + 1, d + 1, 0.3), any::<bool>(), any::<bool>(),
        ))
    ) {
        let d = m.nrows();
        let k_inner = if general {
            k.view((0, 0), (d, d)).clone_owned()
        } else {
            m.clone().try_inverse().unwrap() * (&g + g.transpose())
        };
        let (k, b2) = if hidden {
            // A decoupled coordinate with stiffness k_h that no input reaches, then
            // x ↦ T x (T = I + a small random matrix): K' = T K T⁻¹, B₂' = T B₂.
            let mut kk = DMatrix::<f64>::zeros(d + 1, d + 1);
            kk.view_mut((0, 0), (d, d)).copy_from(&k_inner);
            kk[(d, d)] = k[(d, d)];
            let mut bb = DMatrix::<f64>::zeros(d + 1, b2.ncols());
            bb.view_mut((0, 0), (d, b2.ncols())).copy_from(&b2);
            let t = DMatrix::identity(d + 1, d + 1) + t;
            let t_inv = t.clone().try_inverse().unwrap();
            (&t * kk * t_inv, t * bb)
        } else {
            (k_inner, b2)
        };
        let (a, b) = second_order(&k, &b2);
        let Ok(full) = pbh_test(&a, &b, 1e-9) else {
            // No Schur form within the bound (bounded since an unbounded one hung on
            // one of these): the same error from both.
            prop_assert!(pbh_test_second_order(&a, &b, 1e-9, 0.0).is_err());
            return Ok(());
        };
        for certify_above in [0.0, 1e-9] {
            let fast = pbh_test_second_order(&a, &b, 1e-9, certify_above).unwrap();
            agrees_with_the_full_test(&full, &fast, certify_above)?;
        }
        if hidden {
            prop_assert!(!full.is_controllable());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `eigenvalues` is nalgebra's `complex_eigenvalues`, to the bit, wherever that one
    /// ends.
    #[test]
    fn bounded_eigenvalues_are_nalgebras(a in sized(|n| matrix(n, n, 3.0).boxed())) {
        let ours = eigenvalues(&a).unwrap();
        let theirs: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
        prop_assert_eq!(ours.len(), theirs.len());
        for (x, y) in ours.iter().zip(&theirs) {
            prop_assert_eq!((x.re.to_bits(), x.im.to_bits()), (y.re.to_bits(), y.im.to_bits()));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `lu_inverse` is nalgebra's `LU::try_inverse`, to the bit, on every size up to 40
    /// (odd and even, so both splits of the columns), entries over six orders of magnitude.
    #[test]
    fn lu_inverse_is_nalgebras(
        a in (1usize..=40).prop_flat_map(|n| matrix(n, n, 3.0)),
        scale in -3.0..3.0f64,
    ) {
        let a = a * 10f64.powf(scale);
        let n = a.nrows();
        let lu = a.lu();
        let theirs = lu.try_inverse();
        let ours = lu_inverse(&lu, n);
        prop_assert_eq!(ours.is_some(), theirs.is_some());
        if let (Some(x), Some(y)) = (ours, theirs) {
            let bits = |m: &DMatrix<f64>| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&x), bits(&y));
        }
    }
}

/// A singular matrix has no inverse from either, and one of the Hamiltonian's size is
/// inverted to the bit as nalgebra does.
#[test]
fn lu_inverse_refuses_a_singular_matrix_and_matches_at_the_box_size() {
    let mut s = DMatrix::<f64>::from_fn(6, 6, |i, j| ((i * 7 + j * 3) as f64).sin());
    let row = s.row(2).clone_owned();
    s.row_mut(4).copy_from(&row);
    let lu = s.clone().lu();
    assert!(lu.try_inverse().is_none());
    assert!(lu_inverse(&lu, 6).is_none());
    let a = DMatrix::<f64>::from_fn(184, 184, |i, j| {
        ((i * 184 + j) as f64 * 0.618).sin() + if i == j { 3.0 } else { 0.0 }
    });
    let lu = a.lu();
    let (x, y) = (lu_inverse(&lu, 184).unwrap(), lu.try_inverse().unwrap());
    assert!(x
        .iter()
        .zip(y.iter())
        .all(|(p, q)| p.to_bits() == q.to_bits()));
}

/// A second-order model (A = [0, I; −K, 0], 8 states, column by column) on which
/// nalgebra's unbounded Schur iteration never ends (found by the property test above):
/// `eigenvalues`, and with it the PBH tests, return.
#[test]
fn eigenvalues_end_where_the_unbounded_schur_iteration_does_not() {
    #[rustfmt::skip]
    let a = DMatrix::from_column_slice(8, 8, &[
        0.0, 0.0, 0.0, 0.0, 2.6406507908217325, 0.8342412310717321, -0.12673096883627527,
        1.0898681830041843, 0.0, 0.0, 0.0, 0.0, -1.9310850250011944, 0.8138386135204583,
        -0.5747458324480774, -0.016238023084478376, 0.0, 0.0, 0.0, 0.0, 1.5132527015726915,
        -1.1198982508445752, 2.7811443637325537, -1.9083927487059626, 0.0, 0.0, 0.0, 0.0,
        1.2485352228385338, 0.42392535391771485, 0.04248812812576063, 1.7003778428898824,
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0,
    ]);
    // The unbounded iteration does not converge within the bound (that it never does is
    // what hung the property test; not run here, as it would hang this one).
    let sweeps = slung_controllers::gain_design::SCHUR_SWEEPS_PER_DIMENSION * 8;
    assert!(nalgebra::Schur::try_new(a.clone(), f64::EPSILON, sweeps).is_none());
    let ev = eigenvalues(&a).expect("the balanced matrix converges");
    assert_eq!(ev.len(), 8);
    let scale = a.norm();
    for l in &ev {
        // Each is an eigenvalue: A − λI is singular to round-off.
        let s = pbh_matrix(&a, &DMatrix::zeros(8, 0), *l).singular_values();
        let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(smin < 1e-12 * scale, "λ = {l}: σ_min(A − λI) = {smin:e}");
    }
    let b = DMatrix::from_fn(8, 1, |i, _| if i >= 4 { 1.0 } else { 0.0 });
    let full = pbh_test(&a, &b, 1e-9).unwrap();
    let fast = pbh_test_second_order(&a, &b, 1e-9, 1e-9).unwrap();
    assert_eq!(full.uncontrollable(), fast.uncontrollable());
}

#[test]
fn second_order_pbh_refuses_another_form() {
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -2.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    assert!(pbh_test_second_order(&a, &b, 1e-9, 1e-9).is_err());
    let (a, b) = second_order(
        &DMatrix::from_row_slice(1, 1, &[4.0]),
        &DMatrix::from_row_slice(1, 1, &[1.0]),
    );
    let fast = pbh_test_second_order(&a, &b, 1e-9, 1e-9).unwrap();
    assert!(fast.is_controllable());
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
