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

/// The result of [`pbh_test`] or [`pbh_test_second_order`].
#[derive(Clone, Debug, PartialEq)]
pub struct Controllability {
    /// Every eigenvalue with its margin.
    pub eigenvalues: Vec<PbhEigenvalue>,
    /// The tolerance used.
    pub tolerance: f64,
    /// `None` when every margin is the exact σ_min (to round-off); `Some(c)` when a
    /// margin above c may be a lower bound of it ([`pbh_test_second_order`] certified
    /// that mode by a cheaper test instead of computing its margin).
    pub certified_above: Option<f64>,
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
    check_shapes(a, b)?;
    pbh_with(a, b, rel_tol, None, |lambda, scale| {
        full_margin(a, b, lambda, scale)
    })
}

/// The PBH test of a second-order model — A = [0, I; −K, 0], B = [0; B₂], the form of
/// both linearisations (𝐌𝐱̈ + 𝐆𝐱 = 𝐁δu with K = 𝐌⁻¹𝐆, B₂ = 𝐌⁻¹𝐁) — with the same
/// eigenvalues as [`pbh_test`] and the same margins wherever a decision at a tolerance up
/// to `certify_above` depends on them, at a fraction of its cost: a mode is first tried
/// by the half-size matrix R = [K + λ²I, B₂] (real when λ² is, as for every mode of an
/// undamped model), and only a mode that this does not certify gets the SVD of
/// [A − λI, B]. On the Ch. 4 box (92 states) it replaces 49 complex 92 × 116 SVDs by as
/// many real 46 × 58 ones.
///
/// The certificate. For w = (w₁, w₂), ‖w‖ = 1, and y = w₁ᴴ − λw₂ᴴ,
///
///   wᴴ[A − λI, B] = [−λy − w₂ᴴ(K + λ²I), y, w₂ᴴB₂],
///
/// so with s = ‖w₂‖, r = σ_min(R), ρ = √(1 + |λ|²): minimising over ‖y‖,
/// ‖wᴴ[A − λI, B]‖ ≥ r s/ρ; and ‖wᴴ[A − λI, B]‖ ≥ ‖y‖ ≥ √(1 − s²) − |λ|s. Splitting at
/// s₀ = 1/(√2 (1 + |λ|)) gives
///
///   σ_min([A − λI, B]) ≥ min(r, ρ) / (√2 (1 + |λ|) ρ),
///
/// the margin reported for a mode where this, with r lowered by the SVD's round-off
/// (and by |Im λ²| where R is taken real, Weyl), exceeds `certify_above`. Such a mode's
/// margin is then a lower bound ([`Controllability::certified_above`]); every other
/// margin is the one [`pbh_test`] returns, to the bit. Fails when (A, B) is not of this
/// form.
pub fn pbh_test_second_order(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    rel_tol: f64,
    certify_above: f64,
) -> Result<Controllability, DesignError> {
    check_shapes(a, b)?;
    let n = a.nrows();
    let d = n / 2;
    let second_order = n.is_multiple_of(2)
        && (0..d).all(|i| {
            (0..d).all(|j| {
                a[(i, j)] == 0.0
                    && a[(i, d + j)] == if i == j { 1.0 } else { 0.0 }
                    && a[(d + i, d + j)] == 0.0
            })
        })
        && (0..d).all(|i| (0..b.ncols()).all(|j| b[(i, j)] == 0.0));
    if !second_order {
        return Err(DesignError::Dimension(
            "the second-order PBH test needs A = [0, I; −K, 0] and B = [0; B₂]".into(),
        ));
    }
    let k = -a.view((d, 0), (d, d)).clone_owned();
    let b2 = b.rows(d, d).clone_owned();
    pbh_with(a, b, rel_tol, Some(certify_above), |lambda, scale| {
        let bound = second_order_bound(&k, &b2, lambda) / scale;
        if bound > certify_above {
            bound
        } else {
            full_margin(a, b, lambda, scale)
        }
    })
}

fn check_shapes(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), DesignError> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n {
        return Err(DesignError::Dimension(format!(
            "A {:?} and B {:?}",
            a.shape(),
            b.shape()
        )));
    }
    Ok(())
}

/// σ_min([A − λI, B]) / `scale`.
fn full_margin(a: &DMatrix<f64>, b: &DMatrix<f64>, lambda: Complex<f64>, scale: f64) -> f64 {
    let s = pbh_matrix(a, b, lambda).singular_values();
    s.iter().copied().fold(f64::INFINITY, f64::min) / scale
}

/// The lower bound min(r, ρ)/(√2 (1 + |λ|) ρ) of σ_min([A − λI, B]) from
/// r ≤ σ_min([K + λ²I, B₂]) (see [`pbh_test_second_order`]).
fn second_order_bound(k: &DMatrix<f64>, b2: &DMatrix<f64>, lambda: Complex<f64>) -> f64 {
    let (d, m) = (k.nrows(), b2.ncols());
    let l2 = lambda * lambda;
    // Backward error of the SVD, generously: its singular values are those of R + E with
    // ‖E‖₂ ≤ c ε ‖R‖ for a modest c.
    let round_off = |norm: f64| 64.0 * (d + m) as f64 * f64::EPSILON * norm;
    let r = if l2.im.abs() <= 1e-8 * (1.0 + l2.norm()) {
        // λ² real up to round-off: the real matrix, whose singular values are within
        // |Im λ²| of the complex one's (Weyl).
        let mut r = DMatrix::<f64>::zeros(d, d + m);
        r.view_mut((0, 0), (d, d)).copy_from(k);
        for i in 0..d {
            r[(i, i)] += l2.re;
        }
        r.view_mut((0, d), (d, m)).copy_from(b2);
        let s = r
            .singular_values()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        s - round_off(r.norm()) - l2.im.abs()
    } else {
        let mut r = DMatrix::<Complex<f64>>::zeros(d, d + m);
        for i in 0..d {
            for j in 0..d {
                r[(i, j)] = Complex::new(k[(i, j)], 0.0);
            }
            r[(i, i)] += l2;
            for j in 0..m {
                r[(i, d + j)] = Complex::new(b2[(i, j)], 0.0);
            }
        }
        let s = r
            .singular_values()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        s - round_off(r.norm())
    };
    // r ≤ 0 certifies nothing; so does a NaN.
    if r.is_nan() || r <= 0.0 {
        return 0.0;
    }
    let mag = lambda.norm();
    let rho = (1.0 + mag * mag).sqrt();
    r.min(rho) / (std::f64::consts::SQRT_2 * (1.0 + mag) * rho)
}

/// The PBH test with the margin of each eigenvalue from `margin(λ, ‖[A, B]‖_F)`.
fn pbh_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    rel_tol: f64,
    certified_above: Option<f64>,
    margin: impl Fn(Complex<f64>, f64) -> f64 + Sync,
) -> Result<Controllability, DesignError> {
    let n = a.nrows();
    let scale = (a.norm_squared() + b.norm_squared())
        .sqrt()
        .max(f64::MIN_POSITIVE);
    let eig = super::eigenvalues(a)?;
    // A is real, so [A − λ̄I, B] is the complex conjugate of [A − λI, B] and has the same
    // singular values: the second of a conjugate pair (the eigensolver returns them as
    // exact conjugates) takes its partner's margin instead of another SVD, which halves
    // the cost of the test on the oscillatory models of Ch. 3–4 (43 of the 92 SVDs of the
    // box). The SVD only adds, multiplies and takes moduli, each of which commutes with
    // conjugation in floating point, so the margin is the one the SVD would return, to
    // the bit (controllers/tests/gain_design.rs). (The certificate of
    // `pbh_test_second_order` depends on λ only through λ² and |λ|, which conjugation
    // maps to their conjugate and itself.)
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
        .map(|&i| (i, margin(eig[i], scale)))
        .collect();
    let mut margins = vec![f64::NAN; n];
    for (i, m) in computed {
        margins[i] = m;
    }
    for i in 0..n {
        if let Some(j) = partner[i] {
            margins[i] = margins[j];
        }
    }
    let out: Vec<PbhEigenvalue> = eig
        .iter()
        .zip(margins)
        .map(|(&lambda, margin)| PbhEigenvalue { lambda, margin })
        .collect();
    Ok(Controllability {
        eigenvalues: out,
        tolerance: rel_tol,
        certified_above,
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
