//! State-feedback gains for the linearised cable model (eq. `delu`): the printed §3.5
//! gains under each possible reading of their 3×2 link blocks, and LQR design for any
//! vehicle.
//!
//! δu = −K_x 𝐱 − K_ẋ 𝐱̇ with K_x = [k_x I₃, k_q₁ Π, …, k_qn Π] and
//! K_ẋ = [k_v I₃, k_ω₁ Π, …, k_ωn Π]. The thesis prints Π = I₃ₓ₂ = C, which pushes the
//! vehicle *perpendicular* to the deflection δqᵢ = ξᵢ × e₃ of link i (C Cᵀξᵢ = e₃ × δqᵢ).
//! A feedback that is equivariant under reflections of the horizontal plane — which any
//! LQR gain on this model is — acts along the deflection itself, Π = ±(−ê₃C). Which reading
//! makes the printed numbers stabilising is a test (docs/controllers.md §4.3).

use nalgebra::{DMatrix, DVector, Matrix3x2};

use crate::gain_design::{lqr, DesignError, Lqr};
use crate::linearization::{deflection_map, tangent_basis, CableLinearization};

/// The 3×2 block Π that maps a link coordinate Cᵀξᵢ into a force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkBlock {
    /// Π = I₃ₓ₂ = C, as printed: force along ξᵢ = e₃ × δqᵢ.
    Printed,
    /// Π = −C.
    NegatedPrinted,
    /// Π = −ê₃C (Π𝐱ᵢ = δqᵢ): δu ∋ −k_qᵢ δqᵢ − k_ωᵢ δq̇ᵢ, the vehicle pushed *away from*
    /// the side the link swung to.
    AgainstDeflection,
    /// Π = ê₃C (Π𝐱ᵢ = −δqᵢ): δu ∋ +k_qᵢ δqᵢ + k_ωᵢ δq̇ᵢ, the vehicle pushed *toward* the
    /// side the link swung to (under the payload). The reading under which the printed
    /// §3.5 gains are stabilising.
    AlongDeflection,
}

impl LinkBlock {
    /// All four readings.
    pub const ALL: [LinkBlock; 4] = [
        LinkBlock::Printed,
        LinkBlock::NegatedPrinted,
        LinkBlock::AgainstDeflection,
        LinkBlock::AlongDeflection,
    ];

    /// Π.
    pub fn matrix(&self) -> Matrix3x2<f64> {
        let c = tangent_basis();
        match self {
            LinkBlock::Printed => c,
            LinkBlock::NegatedPrinted => -c,
            LinkBlock::AgainstDeflection => deflection_map(),
            LinkBlock::AlongDeflection => -deflection_map(),
        }
    }
}

/// [k I₃, k₁ Π, …, kₙ Π] ∈ ℝ^{3×(3+2n)}.
pub fn block_gain(k: f64, links: &[f64], block: LinkBlock) -> DMatrix<f64> {
    let n = links.len();
    let mut m = DMatrix::<f64>::zeros(3, 3 + 2 * n);
    for r in 0..3 {
        m[(r, r)] = k;
    }
    let pi = block.matrix();
    for (i, ki) in links.iter().enumerate() {
        for r in 0..3 {
            for c in 0..2 {
                m[(r, 3 + 2 * i + c)] = ki * pi[(r, c)];
            }
        }
    }
    m
}

/// K_x and K_ẋ of δu = −K_x 𝐱 − K_ẋ 𝐱̇.
#[derive(Clone, Debug, PartialEq)]
pub struct CableGains {
    /// K_x ∈ ℝ^{3×(3+2n)}.
    pub kx: DMatrix<f64>,
    /// K_ẋ ∈ ℝ^{3×(3+2n)}.
    pub kxdot: DMatrix<f64>,
}

/// Weights of the LQR design on z₁ = (𝐱, 𝐱̇): Q = diag(q_x I₃, q_q I₂ₙ, q_v I₃,
/// q_ω I₂ₙ), R = r I₃ (cost ∫ z₁ᵀQz₁ + r‖δu‖² dt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    /// q_x on δx, 1/m².
    pub position: f64,
    /// q_q on every Cᵀξᵢ.
    pub links: f64,
    /// q_v on δẋ.
    pub velocity: f64,
    /// q_ω on every Cᵀωᵢ.
    pub link_rates: f64,
    /// r on δu, 1/N².
    pub input: f64,
}

impl Default for LqrWeights {
    /// Q = diag(100 I₃, 10 I₂ₙ, 10 I₃, 1 I₂ₙ), R = I₃: unit-free weights that put the
    /// position loop near the printed bandwidth. For the §3.5 vehicle they give k_x = 10.0,
    /// k_v = 7.95 (printed 12.8, 4.22) and a slowest closed-loop mode at −2.33 (printed
    /// gains: −0.505); the link gains alternate in sign along the chain (+50.9, −23.4,
    /// −8.76, −2.27, −0.093 in the [`LinkBlock::AlongDeflection`] reading).
    fn default() -> Self {
        Self {
            position: 100.0,
            links: 10.0,
            velocity: 10.0,
            link_rates: 1.0,
            input: 1.0,
        }
    }
}

impl LqrWeights {
    /// (Q, R) for `n` links.
    pub fn matrices(&self, n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let d = 3 + 2 * n;
        let mut q = DVector::<f64>::zeros(2 * d);
        for k in 0..d {
            let pos = if k < 3 { self.position } else { self.links };
            let vel = if k < 3 {
                self.velocity
            } else {
                self.link_rates
            };
            q[k] = pos;
            q[d + k] = vel;
        }
        (
            DMatrix::from_diagonal(&q),
            DMatrix::identity(3, 3) * self.input,
        )
    }
}

impl CableGains {
    /// The printed form with scalar k_x, k_v and per-link k_q, k_ω, under reading `block`.
    pub fn from_printed(
        k_x: f64,
        k_v: f64,
        k_q: &[f64],
        k_omega: &[f64],
        block: LinkBlock,
    ) -> Result<Self, String> {
        if k_q.len() != k_omega.len() {
            return Err(format!(
                "{} link position gains but {} link rate gains",
                k_q.len(),
                k_omega.len()
            ));
        }
        Ok(Self {
            kx: block_gain(k_x, k_q, block),
            kxdot: block_gain(k_v, k_omega, block),
        })
    }

    /// The §3.5 gains (n = 5): k_x = 12.8, k_v = 4.22,
    /// k_q = [11.01, 6.67, 1.97, 0.41, 0.069], k_ω = [0.93, 0.24, 0.032, 0.030, 0.025].
    pub fn thesis_ch3(block: LinkBlock) -> Self {
        Self::from_printed(12.8, 4.22, &THESIS_KQ, &THESIS_KOMEGA, block)
            .expect("five and five gains")
    }

    /// LQR on the linearised model with `weights`.
    pub fn lqr(lin: &CableLinearization, weights: &LqrWeights) -> Result<(Self, Lqr), DesignError> {
        let (a, bu) = lin.state_space();
        let (q, r) = weights.matrices(lin.n);
        let design = lqr(&a, &bu, &q, &r)?;
        let d = lin.dim();
        let kx = design.k.view((0, 0), (3, d)).clone_owned();
        let kxdot = design.k.view((0, d), (3, d)).clone_owned();
        Ok((Self { kx, kxdot }, design))
    }

    /// 𝔸 for these gains.
    pub fn closed_loop(&self, lin: &CableLinearization) -> DMatrix<f64> {
        lin.closed_loop(&self.kx, &self.kxdot)
    }
}

/// The printed k_q of §3.5.
pub const THESIS_KQ: [f64; 5] = [11.01, 6.67, 1.97, 0.41, 0.069];
/// The printed k_ω of §3.5.
pub const THESIS_KOMEGA: [f64; 5] = [0.93, 0.24, 0.032, 0.030, 0.025];
