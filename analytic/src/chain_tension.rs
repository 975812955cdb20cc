//! O(n) solve of the Ch. 3 equations for the thesis' point-mass chain (every link
//! inertia zero) by the rod tensions: a symmetric, irreducibly diagonally dominant
//! tridiagonal system, solved by the Thomas algorithm, which is backward stable for such
//! matrices. Every acceleration then follows locally from the two tensions at its mass, so
//! no error is carried along the chain — unlike the articulated recursion
//! (`chain_recursive.rs`), whose forward pass amplifies round-off on long chains.
//!
//! Rod i (length lᵢ, direction qᵢ) pulls mass i toward mass i−1 with tension Tᵢ (mass 0
//! is the vehicle, m₀ = m). Newton: m₀ẍ₀ = m₀ g e₃ + F_ext + T₁q₁ and
//! mᵢẍᵢ = mᵢ g e₃ − Tᵢqᵢ + Tᵢ₊₁qᵢ₊₁ (Tₙ₊₁ = 0). The second derivative of the rod
//! constraint ‖xᵢ − xᵢ₋₁‖ = lᵢ is qᵢ·(ẍᵢ − ẍᵢ₋₁) = −lᵢ‖q̇ᵢ‖², which gives for each i
//!
//!   −(1/mᵢ + 1/mᵢ₋₁) Tᵢ + (qᵢ·qᵢ₊₁/mᵢ) Tᵢ₊₁ + (qᵢ·qᵢ₋₁/mᵢ₋₁) Tᵢ₋₁
//!       = −lᵢ‖q̇ᵢ‖² + [i = 1] q₁·F_ext/m₀.
//!
//! Then ω̇ᵢ = qᵢ × (ẍᵢ − ẍᵢ₋₁)/lᵢ. docs/derivation-ch3.md §5.

use slung_geometry::Vec3;
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::State;

/// Scratch space for the tension solve.
#[derive(Clone, Debug, Default)]
pub struct TensionSolver {
    sub: Vec<f64>,
    diag: Vec<f64>,
    sup: Vec<f64>,
    rhs: Vec<f64>,
}

impl TensionSolver {
    /// True when the tension solve applies: every link is a point mass on a massless rod.
    pub fn applies(model: &VehicleModel) -> bool {
        model.cable.iter().all(|l| l.inertia == 0.0)
    }

    /// ẍ of the vehicle and ω̇ᵢ of every link, for `external_force` = −fRe₃ + Δ_x.
    pub fn accelerations(
        &mut self,
        model: &VehicleModel,
        state: &State,
        external_force: &Vec3,
        link_omega_dot: &mut [Vec3],
    ) -> Vec3 {
        let n = model.link_count();
        let m0 = model.quadrotor.mass;
        let e3g = Vec3::new(0.0, 0.0, GRAVITY);
        if n == 0 {
            return e3g + external_force / m0;
        }
        for v in [&mut self.sub, &mut self.diag, &mut self.sup, &mut self.rhs] {
            v.clear();
            v.resize(n, 0.0);
        }
        let mass = |i: usize| if i == 0 { m0 } else { model.cable[i - 1].mass };
        for i in 0..n {
            // Row i is rod i+1 in the thesis' numbering; masses i (above) and i+1 (below).
            let q = state.links[i].q;
            let (m_above, m_below) = (mass(i), mass(i + 1));
            self.diag[i] = -(1.0 / m_below + 1.0 / m_above);
            if i + 1 < n {
                self.sup[i] = q.dot(&state.links[i + 1].q) / m_below;
            }
            if i > 0 {
                self.sub[i] = q.dot(&state.links[i - 1].q) / m_above;
            }
            let qd = state.links[i].omega.cross(&q);
            self.rhs[i] = -model.cable[i].length * qd.norm_squared();
        }
        self.rhs[0] += state.links[0].q.dot(external_force) / m0;
        // Thomas algorithm (no pivoting needed: irreducibly diagonally dominant).
        for i in 1..n {
            let w = self.sub[i] / self.diag[i - 1];
            self.diag[i] -= w * self.sup[i - 1];
            self.rhs[i] -= w * self.rhs[i - 1];
        }
        self.rhs[n - 1] /= self.diag[n - 1];
        for i in (0..n - 1).rev() {
            self.rhs[i] = (self.rhs[i] - self.sup[i] * self.rhs[i + 1]) / self.diag[i];
        }
        let tension = &self.rhs;
        let x_ddot = e3g + (external_force + state.links[0].q * tension[0]) / m0;
        let mut above = x_ddot;
        for i in 0..n {
            let q = state.links[i].q;
            let pull_below = if i + 1 < n {
                state.links[i + 1].q * tension[i + 1]
            } else {
                Vec3::zeros()
            };
            let acc = e3g + (pull_below - q * tension[i]) / model.cable[i].mass;
            link_omega_dot[i] = q.cross(&(acc - above)) / model.cable[i].length;
            above = acc;
        }
        x_ddot
    }
}
