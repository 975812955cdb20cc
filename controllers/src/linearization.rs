//! The linearised cable model of Prop. 3.2 in closed form.
//!
//! About the hanging equilibrium (x = x_d, qᵢ = e₃, ωᵢ = 0, thrust u* = −M₀₀ g e₃) with
//! δqᵢ = ξᵢ × e₃, ξᵢ ⊥ e₃, the state is 𝐱 = (δx, Cᵀξ₁, …, Cᵀξₙ) ∈ ℝ^{3+2n}, C = [e₁ e₂],
//! and the simplified dynamics (the thrust replaced by a free force u, eq. `xddot_sim`)
//! linearise to 𝐌 𝐱̈ + 𝐆 𝐱 = 𝐁 δu, δu = u − u* = u + M₀₀ g e₃ (eq. `Lin`):
//!
//! * 𝐌_xx = M₀₀ I₃, 𝐌_xq,i = −M₀ᵢ ê₃ C, 𝐌_qx = 𝐌_xqᵀ, 𝐌_qq,ij = Mᵢⱼ I₂ (+ jᵢ I₂ on the
//!   diagonal when the link has a perpendicular inertia jᵢ — zero in the thesis);
//! * 𝐆 = diag(0₃, (Σ_{a≥i} m_a) g lᵢ I₂);
//! * 𝐁 = [I₃; 0].
//!
//! Derivation (docs/controllers.md §4): δqᵢ = −ê₃C𝐱ᵢ and δωᵢ = C𝐱̇ᵢ; the x-row of ELwm
//! gives M₀₀δẍ − Σ M₀ⱼ ê₃ C 𝐱̈ⱼ = δu; the qᵢ-row, projected with Cᵀ, gives
//! M₀ᵢ Cᵀê₃ δẍ + Σⱼ Mᵢⱼ 𝐱̈ⱼ = −(Σ_{a≥i} m_a) g lᵢ 𝐱ᵢ (from q̂ᵢ e₃ → δqᵢ × e₃ = −ξᵢ), and
//! Cᵀê₃ = (−ê₃C)ᵀ makes 𝐌 symmetric. This matches the printed matrices; the printed
//! definition δu = u − M₀₀ g e₃ (eq. `delxLin`) has the wrong sign, see docs.

use nalgebra::{DMatrix, DVector, Matrix3x2};
use slung_geometry::{hat, Vec3};
use slung_models::{MassCoefficients, VehicleModel, GRAVITY};
use slung_plant::State;

use crate::second_order;

/// 𝐌, 𝐆, 𝐁 of Prop. 3.2 for one vehicle, with the first-order forms built on them.
#[derive(Clone, Debug, PartialEq)]
pub struct CableLinearization {
    /// Number of links n.
    pub n: usize,
    /// M₀₀ = m + Σ mᵢ, kg.
    pub total_mass: f64,
    /// 𝐌 ∈ ℝ^{(3+2n)×(3+2n)}, symmetric positive definite.
    pub m: DMatrix<f64>,
    /// 𝐆 ∈ ℝ^{(3+2n)×(3+2n)}, diagonal.
    pub g: DMatrix<f64>,
    /// 𝐁 ∈ ℝ^{(3+2n)×3}.
    pub b: DMatrix<f64>,
    /// 𝐌⁻¹.
    pub m_inv: DMatrix<f64>,
}

/// C = [e₁ e₂]: a link's coordinate Cᵀξ is the horizontal part of its small rotation ξ
/// about the hanging direction e₃ (ξ ⊥ e₃), in both chapters' linearisations.
pub fn tangent_basis() -> Matrix3x2<f64> {
    Matrix3x2::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0)
}

/// −ê₃C = [[0, 1], [−1, 0], [0, 0]]: maps Cᵀξ to the deflection δq = ξ × e₃.
pub fn deflection_map() -> Matrix3x2<f64> {
    -hat(&Vec3::z()) * tangent_basis()
}

impl CableLinearization {
    /// The linearisation of `model` (n ≥ 0 links; n = 0 gives the bare quadrotor).
    pub fn new(model: &VehicleModel) -> Self {
        let n = model.link_count();
        let dim = 3 + 2 * n;
        // M₀₀, M₀ᵢ, Mᵢⱼ and the hanging masses Σ_{a≥i} m_a of eq. `Mij`, as the plant's.
        let coeffs = MassCoefficients::new(model);
        let m00 = coeffs.m00;
        let nmap = deflection_map();
        let mut m = DMatrix::<f64>::zeros(dim, dim);
        for k in 0..3 {
            m[(k, k)] = m00;
        }
        for i in 0..n {
            let m0i = coeffs.m0[i];
            // 𝐌_xq,i = −M₀ᵢ ê₃ C = M₀ᵢ · deflection_map.
            for r in 0..3 {
                for c in 0..2 {
                    m[(r, 3 + 2 * i + c)] = m0i * nmap[(r, c)];
                    m[(3 + 2 * i + c, r)] = m0i * nmap[(r, c)];
                }
            }
            for j in 0..n {
                let mij = coeffs.mij(i, j);
                for c in 0..2 {
                    m[(3 + 2 * i + c, 3 + 2 * j + c)] = mij;
                }
            }
            for c in 0..2 {
                m[(3 + 2 * i + c, 3 + 2 * i + c)] += model.cable[i].inertia;
            }
        }
        let mut g = DMatrix::<f64>::zeros(dim, dim);
        for i in 0..n {
            for c in 0..2 {
                g[(3 + 2 * i + c, 3 + 2 * i + c)] =
                    coeffs.hanging_mass[i] * GRAVITY * coeffs.length[i];
            }
        }
        let mut b = DMatrix::<f64>::zeros(dim, 3);
        for k in 0..3 {
            b[(k, k)] = 1.0;
        }
        let m_inv = second_order::mass_inverse(&m)
            .unwrap_or_else(|| DMatrix::from_element(dim, dim, f64::NAN));
        Self {
            n,
            total_mass: m00,
            m,
            g,
            b,
            m_inv,
        }
    }

    /// dim 𝐱 = 3 + 2n.
    pub fn dim(&self) -> usize {
        3 + 2 * self.n
    }

    /// The open loop ż₁ = A z₁ + B_u δu on z₁ = (𝐱, 𝐱̇): A = [0, I; −𝐌⁻¹𝐆, 0],
    /// B_u = [0; 𝐌⁻¹𝐁] (module `second_order`).
    pub fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        second_order::open_loop(&self.m_inv, &self.g, &self.b)
    }

    /// 𝔹 = [0; 𝐌⁻¹] ∈ ℝ^{(4n+6)×(2n+3)}, the input matrix of generalised forces.
    pub fn force_input(&self) -> DMatrix<f64> {
        second_order::force_input(&self.m_inv)
    }

    /// 𝔸 = [0, I; −𝐌⁻¹(𝐆 + 𝐁K_x), −𝐌⁻¹𝐁K_ẋ]: the closed loop under δu = −K_x𝐱 − K_ẋ𝐱̇.
    pub fn closed_loop(&self, kx: &DMatrix<f64>, kxdot: &DMatrix<f64>) -> DMatrix<f64> {
        second_order::closed_loop(&self.m_inv, &self.g, &self.b, kx, kxdot)
    }

    /// The coordinates z₁ = (𝐱, 𝐱̇) of a measured state about the hover point `x_d`, as the
    /// controller uses them (eq. `delu`): 𝐱 = (x − x_d, Cᵀ(e₃ × q₁), …),
    /// 𝐱̇ = (v, Cᵀω₁, …). To first order Cᵀ(e₃ × qᵢ) = Cᵀξᵢ and Cᵀωᵢ = Cᵀξ̇ᵢ.
    pub fn coordinates(&self, state: &State, x_d: &Vec3) -> DVector<f64> {
        let mut z = DVector::<f64>::zeros(2 * self.dim());
        self.coordinates_into(state, x_d, z.as_mut_slice());
        z
    }

    /// [`CableLinearization::coordinates`] into `z` (2(3 + 2n) entries, every one
    /// written when the state has the n links; the rest left as they are).
    pub fn coordinates_into(&self, state: &State, x_d: &Vec3, z: &mut [f64]) {
        let d = self.dim();
        assert_eq!(
            z.len(),
            2 * d,
            "coordinates: z has {} entries, not 2·{d}",
            z.len()
        );
        let dx = state.body.x - x_d;
        for k in 0..3 {
            z[k] = dx[k];
            z[d + k] = state.body.v[k];
        }
        for (i, l) in state.links.iter().enumerate().take(self.n) {
            // e₃ × q = (−q_y, q_x, 0).
            z[3 + 2 * i] = -l.q.y;
            z[3 + 2 * i + 1] = l.q.x;
            z[d + 3 + 2 * i] = l.omega.x;
            z[d + 3 + 2 * i + 1] = l.omega.y;
        }
    }
}
