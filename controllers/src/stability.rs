//! The sufficient stability conditions of Props. 2.2 and 2.3, as numbers.
//!
//! Each function returns every condition with its two sides, so a report (e.g. a later
//! `slung check-gains`) can print which one fails and by how much. The conditions are
//! stated for scalar gains, as in the thesis; for per-axis gains evaluate them with the
//! smallest and the largest gains.

use nalgebra::{Matrix2, SymmetricEigen};
use slung_geometry::Mat3;

/// One condition: `value` compared with `bound` (`holds` = value < bound, or value > bound
/// for lower bounds as said in `relation`).
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// What is checked, with the thesis equation label.
    pub name: String,
    /// The left-hand side.
    pub value: f64,
    /// "<" or ">".
    pub relation: &'static str,
    /// The right-hand side.
    pub bound: f64,
    /// Whether it holds.
    pub holds: bool,
}

impl Condition {
    fn less(name: impl Into<String>, value: f64, bound: f64) -> Self {
        Self {
            name: name.into(),
            value,
            relation: "<",
            bound,
            holds: value < bound,
        }
    }

    fn greater(name: impl Into<String>, value: f64, bound: f64) -> Self {
        Self {
            name: name.into(),
            value,
            relation: ">",
            bound,
            holds: value > bound,
        }
    }
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "[{}] {}: {:.6} {} {:.6}",
            if self.holds { "ok" } else { "FAIL" },
            self.name,
            self.value,
            self.relation,
            self.bound
        )
    }
}

/// True when every condition holds.
pub fn all_hold(conditions: &[Condition]) -> bool {
    conditions.iter().all(|c| c.holds)
}

fn min_eig(m: &Matrix2<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}

fn inertia_extremes(j: &Mat3) -> (f64, f64) {
    let e = SymmetricEigen::new((j + j.transpose()) * 0.5).eigenvalues;
    (e.min(), e.max())
}

/// The data of Prop. 2.2 (attitude mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeModeData {
    /// J, kg m².
    pub inertia: Mat3,
    /// k_R.
    pub k_r: f64,
    /// k_Ω.
    pub k_omega: f64,
    /// c₂.
    pub c2: f64,
    /// sup ‖Ω_d‖, rad/s (the bound behind B₂).
    pub omega_d_max: f64,
    /// ψ₂ < 2 of the domain D₂ (enters M₂₂).
    pub psi2: f64,
}

impl AttitudeModeData {
    /// B₂ = ‖2J − tr(J) I‖₂ sup‖Ω_d‖ (eq. `B_2`, taken with equality).
    pub fn b2(&self) -> f64 {
        let j = (self.inertia + self.inertia.transpose()) * 0.5;
        let m = j * 2.0 - Mat3::identity() * j.trace();
        let e = SymmetricEigen::new(m).eigenvalues;
        e.abs().max() * self.omega_d_max
    }

    /// W₂ (eq. `W2`).
    pub fn w2(&self) -> Matrix2<f64> {
        let (_, lmax) = inertia_extremes(&self.inertia);
        let off = -0.5 * self.c2 * (self.k_omega + self.b2());
        Matrix2::new(
            self.c2 * self.k_r,
            off,
            off,
            self.k_omega - 2.0 * self.c2 * lmax,
        )
    }
}

/// Prop. 2.2: the bounds on c₂ (eq. `c2`) and the definiteness of M₂₁, M₂₂, W₂ that the
/// proof needs.
pub fn prop_2_2(d: &AttitudeModeData) -> Vec<Condition> {
    let (lmin, lmax) = inertia_extremes(&d.inertia);
    let b2 = d.b2();
    let m21 = Matrix2::new(d.k_r, -d.c2 * lmax, -d.c2 * lmax, lmin) * 0.5;
    let m22 = Matrix2::new(2.0 * d.k_r / (2.0 - d.psi2), d.c2 * lmax, d.c2 * lmax, lmax) * 0.5;
    vec![
        Condition::less("ψ₂ < 2 (domain D₂)", d.psi2, 2.0),
        Condition::less(
            "c₂ < √(k_R λ_m)/λ_M (eq. c2)",
            d.c2,
            (d.k_r * lmin).sqrt() / lmax,
        ),
        Condition::less(
            format!("c₂ < 4k_Ω/(8k_Rλ_M + (k_Ω + B₂)²), B₂ = {b2:.6} (eq. c2)"),
            d.c2,
            4.0 * d.k_omega / (8.0 * d.k_r * lmax + (d.k_omega + b2).powi(2)),
        ),
        Condition::greater("λ_min(M₂₁) (eq. V2b)", min_eig(&m21), 0.0),
        Condition::greater("λ_min(M₂₂) (eq. V2b)", min_eig(&m22), 0.0),
        Condition::greater("λ_min(W₂) (eq. W2)", min_eig(&d.w2()), 0.0),
    ]
}

/// The data of Prop. 2.3 (position mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionModeData {
    /// The attitude part (its ψ₂ is replaced by ψ₁ in M₂₂).
    pub attitude: AttitudeModeData,
    /// m, kg.
    pub mass: f64,
    /// k_x.
    pub k_x: f64,
    /// k_v.
    pub k_v: f64,
    /// c₁.
    pub c1: f64,
    /// ψ₁ < 1: Ψ(R(0), R_c(0)) < ψ₁ (eq. `Psi0`).
    pub psi1: f64,
    /// B₁ > ‖−mge₃ + mẍ_d‖ (eq. `B`).
    pub b1: f64,
    /// B_{W_x} B_θ.
    pub bw_btheta: f64,
    /// e_{x,max} of the domain D₁.
    pub ex_max: f64,
}

impl PositionModeData {
    /// α = √(ψ₁(2 − ψ₁)).
    pub fn alpha(&self) -> f64 {
        (self.psi1 * (2.0 - self.psi1)).sqrt()
    }

    /// W₁ (eq. `W1`).
    pub fn w1(&self) -> Matrix2<f64> {
        let a = self.alpha();
        let off = -0.5 * self.c1 * self.k_v * (1.0 + a);
        Matrix2::new(
            self.c1 * self.k_x * (1.0 - a),
            off,
            off,
            self.k_v * (1.0 - a) - self.mass * self.c1,
        )
    }

    /// W₁₂ (eq. `W12`).
    pub fn w12(&self) -> Matrix2<f64> {
        let s = self.bw_btheta + self.b1;
        Matrix2::new(self.c1 * s, 0.0, s + self.k_x * self.ex_max, 0.0)
    }
}

/// Prop. 2.3: eqs. `c1b`, `kRkWb`, `c2` and the definiteness of M₁₁, M₁₂, M₂₁, M₂₂, W₁,
/// W₂, W that the proof needs.
pub fn prop_2_3(d: &PositionModeData) -> Vec<Condition> {
    let a = d.alpha();
    let mut att = d.attitude;
    att.psi2 = d.psi1;
    let mut out = vec![Condition::less("ψ₁ < 1 (eq. Psi0)", d.psi1, 1.0)];
    out.push(Condition::less(
        format!("c₁ < 4k_xk_v(1−α)²/(k_v²(1+α)² + 4mk_x(1−α)), α = {a:.6} (eq. c1b)"),
        d.c1,
        4.0 * d.k_x * d.k_v * (1.0 - a).powi(2)
            / (d.k_v.powi(2) * (1.0 + a).powi(2) + 4.0 * d.mass * d.k_x * (1.0 - a)),
    ));
    out.push(Condition::less(
        "c₁ < √(k_x/m) (eq. c1b)",
        d.c1,
        (d.k_x / d.mass).sqrt(),
    ));
    let w1 = d.w1();
    let w2 = att.w2();
    let w12 = d.w12();
    let lw1 = min_eig(&w1);
    let lw2 = min_eig(&w2);
    // ‖W₁₂‖₂, the spectral norm.
    let n12 = w12.svd(false, false).singular_values.max();
    // Meaningful only for W₁ > 0; otherwise no λ_m(W₂) is large enough.
    let rhs = if lw1 > 0.0 {
        n12 * n12 / (4.0 * lw1)
    } else {
        f64::INFINITY
    };
    out.push(Condition::greater(
        "λ_m(W₂) > ‖W₁₂‖²/(4λ_m(W₁)) (eq. kRkWb)",
        lw2,
        rhs,
    ));
    let m11 = Matrix2::new(d.k_x, -d.mass * d.c1, -d.mass * d.c1, d.mass) * 0.5;
    let m12 = Matrix2::new(d.k_x, d.mass * d.c1, d.mass * d.c1, d.mass) * 0.5;
    out.push(Condition::greater(
        "λ_min(M₁₁) (eq. Vb)",
        min_eig(&m11),
        0.0,
    ));
    out.push(Condition::greater(
        "λ_min(M₁₂) (eq. Vb)",
        min_eig(&m12),
        0.0,
    ));
    out.push(Condition::greater("λ_min(W₁) (eq. W1)", lw1, 0.0));
    let w = Matrix2::new(lw1, -0.5 * n12, -0.5 * n12, lw2);
    out.push(Condition::greater("λ_min(W) (eq. eq53)", min_eig(&w), 0.0));
    for c in prop_2_2(&att) {
        if !c.name.starts_with("ψ₂") {
            out.push(c);
        }
    }
    out
}

/// The largest ‖Ω(0)‖ along a body axis of inertia `j_axis` = âᵀJâ from which the proof
/// of Prop. 2.2 (attitude mode, fixed R_d so Ω_d = 0, no disturbance, no adaptive term)
/// keeps the attitude in D₂ = {Ψ < ψ₂ < 2} for every ψ₂ < 2, at Ψ(R(0), R_d) = `psi0`.
///
/// Why: with M of eq. `aM` and Ω_d = 0, J ė_Ω = −k_R e_R − k_Ω e_Ω + (Je_Ω)^ e_Ω, so
/// E = ½ e_Ω·Je_Ω + k_R Ψ has Ė = −k_Ω‖e_Ω‖² ≤ 0 (Ψ̇ = e_R·e_Ω, eq. `Psidot00`). Then
/// k_R Ψ(t) ≤ E(0), and E(0) < 2k_R keeps Ψ(t) < 2 for all t: inside D₂, where LaSalle
/// leaves only e_R = e_Ω = 0, i.e. R = R_d. The thesis states the domain D₂ (eq. `D2`)
/// but not this condition on Ω(0) that keeps a trajectory in it; it is
/// ½ âᵀJâ ‖Ω(0)‖² + k_R Ψ(0) < 2 k_R. Zero when `psi0` ≥ 2.
pub fn attitude_mode_omega_bound(k_r: f64, j_axis: f64, psi0: f64) -> f64 {
    if psi0 >= 2.0 {
        return 0.0;
    }
    (2.0 * k_r * (2.0 - psi0) / j_axis).sqrt()
}

#[cfg(test)]
mod domain_tests {
    use super::attitude_mode_omega_bound;

    #[test]
    fn the_bound_is_where_the_energy_reaches_two_k_r() {
        let (k_r, j) = (0.7, 5.6e-3);
        for psi0 in [0.0, 0.5, 1.0, 1.9] {
            let w = attitude_mode_omega_bound(k_r, j, psi0);
            let energy = 0.5 * j * w * w + k_r * psi0;
            assert!((energy - 2.0 * k_r).abs() < 1e-12 * k_r, "{psi0}: {energy}");
        }
        assert_eq!(attitude_mode_omega_bound(k_r, j, 2.0), 0.0);
    }
}
