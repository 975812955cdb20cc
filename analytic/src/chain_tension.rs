//! O(n) solve of the Ch. 3 equations for the thesis' point-mass chain (every link
//! inertia zero) by the rod tensions: a symmetric, irreducibly diagonally dominant
//! tridiagonal system, solved by the Thomas algorithm, which is backward stable for such
//! matrices. Every acceleration then follows locally from the two tensions at its mass, so
//! no error is carried along the chain (the articulated recursion this replaced amplified
//! round-off along long bent chains, docs/derivation-ch3.md §5b).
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

/// The tension solve of one model: its constants (1/m of every point mass, the rod
/// lengths, the constant diagonal) computed once, and the elimination buffers.
#[derive(Clone, Debug, Default)]
pub struct TensionSolver {
    /// 1/mᵢ, i = 0 (the vehicle) … n.
    inv_mass: Vec<f64>,
    /// lᵢ, i = 1 … n (index i − 1), and 1/lᵢ.
    length: Vec<f64>,
    inv_length: Vec<f64>,
    /// −(1/mᵢ + 1/mᵢ₋₁): row i's diagonal before elimination.
    diag0: Vec<f64>,
    /// 1/dᵢ of the Thomas-eliminated diagonal.
    inv_diag: Vec<f64>,
    /// qᵢ·qᵢ₊₁/mᵢ: row i's super-diagonal, which is also row i+1's sub-diagonal.
    sup: Vec<f64>,
    /// The right-hand side, then the tensions Tᵢ.
    tension: Vec<f64>,
}

impl TensionSolver {
    /// True when the tension solve applies: every link is a point mass on a massless rod.
    pub fn applies(model: &VehicleModel) -> bool {
        model.cable.iter().all(|l| l.inertia == 0.0)
    }

    /// The solver of `model` (already validated: every mass and length positive).
    pub fn new(model: &VehicleModel) -> Self {
        let n = model.link_count();
        let inv_mass: Vec<f64> = std::iter::once(model.quadrotor.mass)
            .chain(model.cable.iter().map(|l| l.mass))
            .map(|m| 1.0 / m)
            .collect();
        Self {
            diag0: (0..n).map(|i| -(inv_mass[i] + inv_mass[i + 1])).collect(),
            inv_mass,
            length: model.cable.iter().map(|l| l.length).collect(),
            inv_length: model.cable.iter().map(|l| 1.0 / l.length).collect(),
            inv_diag: vec![0.0; n],
            sup: vec![0.0; n],
            tension: vec![0.0; n],
        }
    }

    /// ẍ of the vehicle and ω̇ᵢ of every link at `state`, for `external_force` = −fRe₃ + Δ_x.
    pub fn accelerations(
        &mut self,
        state: &State,
        external_force: &Vec3,
        link_omega_dot: &mut [Vec3],
    ) -> Vec3 {
        let n = self.length.len();
        let e3g = Vec3::new(0.0, 0.0, GRAVITY);
        let links = &state.links[..n];
        if n == 0 {
            return e3g + external_force * self.inv_mass[0];
        }
        let (inv_mass, inv_length, diag0) = (
            &self.inv_mass[..n + 1],
            &self.inv_length[..n],
            &self.diag0[..n],
        );
        let (inv_diag, sup, t) = (
            &mut self.inv_diag[..n],
            &mut self.sup[..n],
            &mut self.tension[..n],
        );
        // Assembly and Thomas forward elimination in one pass (no pivoting needed:
        // irreducibly diagonally dominant). Row i is rod i+1 in the thesis' numbering,
        // masses i (above) and i+1 (below); its sub-diagonal is row i−1's super-diagonal
        // (zero before row 0, so row 0 eliminates nothing). Each row keeps 1/dᵢ of its
        // eliminated diagonal, so that one division a row is left and none is on the
        // back-substitution's chain: the rows depend on each other through dᵢ₋₁, and a
        // step is bound by these chains' latency more than by its instructions
        // (docs/performance.md, "Latency").
        let (mut sup_above, mut inv_diag_above, mut t_above) = (0.0, 1.0, 0.0);
        let mut forcing = links[0].q.dot(external_force) * inv_mass[0];
        for i in 0..n {
            let q = links[i].q;
            let qd = links[i].omega.cross(&q);
            // dᵢ = dᵢ⁰ − sᵢ₋₁²/dᵢ₋₁ and rᵢ − (sᵢ₋₁/dᵢ₋₁) rᵢ₋₁.
            let d = diag0[i] - sup_above * sup_above * inv_diag_above;
            let r =
                forcing - self.length[i] * qd.norm_squared() - sup_above * inv_diag_above * t_above;
            forcing = 0.0;
            let s = match links.get(i + 1) {
                Some(below) => q.dot(&below.q) * inv_mass[i + 1],
                None => 0.0,
            };
            let inv_d = 1.0 / d;
            (inv_diag[i], sup[i], t[i]) = (inv_d, s, r);
            (sup_above, inv_diag_above, t_above) = (s, inv_d, r);
        }
        // Back-substitution.
        let mut t_below = 0.0;
        for i in (0..n).rev() {
            t[i] = (t[i] - sup[i] * t_below) * inv_diag[i];
            t_below = t[i];
        }
        // Each mass's acceleration from the two tensions at it (Newton), and
        // ω̇ᵢ = qᵢ × (ẍᵢ − ẍᵢ₋₁)/lᵢ.
        let x_ddot = e3g + (external_force + links[0].q * t[0]) * inv_mass[0];
        let mut above = x_ddot;
        for i in 0..n {
            let q = links[i].q;
            let pull_below = match links.get(i + 1) {
                Some(below) => below.q * t[i + 1],
                None => Vec3::zeros(),
            };
            let acc = e3g + (pull_below - q * t[i]) * inv_mass[i + 1];
            link_omega_dot[i] = q.cross(&(acc - above)) * inv_length[i];
            above = acc;
        }
        x_ddot
    }
}
