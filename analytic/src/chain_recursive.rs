//! O(n) solve of the Ch. 3 equations of motion by a recursion along the chain.
//!
//! Prop. 3.1 couples ẍ and every ω̇ᵢ through a dense (3 + 3n)² matrix. The chain is a
//! tree, so the same accelerations follow from an articulated-body recursion (Featherstone)
//! specialised to point masses on massless rods joined by spherical joints:
//!
//! * Link i (point mass mᵢ at xᵢ, inertia jᵢ about it perpendicular to the rod) obeys
//!   mᵢ ẍᵢ = mᵢ g e₃ − Fᵢ + Fᵢ₊₁ and jᵢ ω̇ᵢ = lᵢ qᵢ × Fᵢ, where Fᵢ is the force link i
//!   exerts on the body above it (through joint i, at xᵢ₋₁), and
//!   ẍᵢ = ẍᵢ₋₁ − lᵢ q̂ᵢ ω̇ᵢ − lᵢ‖q̇ᵢ‖² qᵢ.
//! * Tip to root, the force of the subchain below joint i is affine in the acceleration
//!   of its support: Fᵢ = −Aᵢ ẍᵢ₋₁ + bᵢ (Aᵢ the articulated inertia, symmetric PSD).
//! * The quadrotor closes it: (m I + A₁) ẍ = m g e₃ + F_ext + b₁; root to tip then gives
//!   every ω̇ᵢ.
//!
//! `docs/derivation-ch3.md` derives this from the Lagrangian and shows it equals the
//! ELwm form; the tests check the two solves agree to round-off.

use nalgebra::Matrix3;
use slung_geometry::{hat, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::State;

type Mat3 = Matrix3<f64>;

/// Scratch space for the recursion; reuse one per plant so evaluations do not allocate.
#[derive(Clone, Debug, Default)]
pub struct ChainSolver {
    /// Âᵢ = mᵢ I + Aᵢ₊₁.
    a_hat: Vec<Mat3>,
    /// cᵢ + lᵢ‖q̇ᵢ‖² Âᵢ qᵢ: the part of the link-i torque balance not involving ẍᵢ₋₁.
    rhs: Vec<Vec3>,
    /// Kᵢ = Dᵢ⁻¹ lᵢ q̂ᵢ with Dᵢ = jᵢ(I − qqᵀ) + lᵢ² q̂ᵢᵀ Âᵢ q̂ᵢ + s qqᵀ.
    k: Vec<Mat3>,
    /// ‖q̇ᵢ‖².
    q_dot_sq: Vec<f64>,
}

impl ChainSolver {
    /// A solver for chains of `n` links.
    pub fn new(n: usize) -> Self {
        Self {
            a_hat: vec![Mat3::zeros(); n],
            rhs: vec![Vec3::zeros(); n],
            k: vec![Mat3::zeros(); n],
            q_dot_sq: vec![0.0; n],
        }
    }

    /// ẍ of the quadrotor and ω̇ᵢ of every link (written to `link_omega_dot`), for
    /// `external_force` = every non-gravitational force on the quadrotor (−fRe₃ + Δ_x),
    /// inertial frame. The link rates of `state` are used through their tangential part
    /// only (q̇ᵢ = ωᵢ × qᵢ).
    pub fn accelerations(
        &mut self,
        model: &VehicleModel,
        state: &State,
        external_force: &Vec3,
        link_omega_dot: &mut [Vec3],
    ) -> Vec3 {
        let n = model.link_count();
        if self.a_hat.len() != n {
            *self = Self::new(n);
        }
        let e3g = Vec3::new(0.0, 0.0, GRAVITY);
        let id = Mat3::identity();

        // Backward pass: articulated inertia A and bias b of the subchain below joint i.
        let mut a_below = Mat3::zeros();
        let mut b_below = Vec3::zeros();
        for i in (0..n).rev() {
            let link = &model.cable[i];
            let q = state.links[i].q;
            let qd = state.links[i].omega.cross(&q);
            let w2 = qd.norm_squared();
            let l = link.length;
            let a_hat = id * link.mass + a_below;
            let c = e3g * link.mass + b_below;
            let qh = hat(&q);
            let qqt = q * q.transpose();
            // −q̂ Â q̂ = q̂ᵀ Â q̂ is PSD and annihilates q; the q qᵀ term (any positive
            // scale) makes D invertible without touching the tangent solution.
            let s = l * l * a_hat.trace() / 3.0 + link.inertia;
            let d = (id - qqt) * link.inertia - qh * a_hat * qh * (l * l) + qqt * s;
            let d_inv = d.try_inverse().unwrap_or_else(Mat3::zeros);
            let k = d_inv * qh * l;
            let rhs = c + a_hat * q * (l * w2);
            // ẍᵢ = Pᵢ ẍᵢ₋₁ + dᵢ, Fᵢ = cᵢ − Âᵢ ẍᵢ = −Âᵢ Pᵢ ẍᵢ₋₁ + (cᵢ − Âᵢ dᵢ).
            let p = id + qh * k * a_hat * l;
            let dvec = -(qh * (k * rhs)) * l - q * (l * w2);
            a_below = a_hat * p;
            b_below = c - a_hat * dvec;
            self.a_hat[i] = a_hat;
            self.rhs[i] = rhs;
            self.k[i] = k;
            self.q_dot_sq[i] = w2;
        }

        // The quadrotor: (m I + A₁) ẍ = m g e₃ + F_ext + b₁.
        let m = model.quadrotor.mass;
        let lhs = id * m + a_below;
        let x_ddot = lhs
            .lu()
            .solve(&(e3g * m + external_force + b_below))
            .unwrap_or_else(|| Vec3::repeat(f64::NAN));

        // Forward pass: ω̇ᵢ = Kᵢ(rhsᵢ − Âᵢ ẍᵢ₋₁), then ẍᵢ.
        let mut acc = x_ddot;
        for i in 0..n {
            let q = state.links[i].q;
            let l = model.cable[i].length;
            let wd = self.k[i] * (self.rhs[i] - self.a_hat[i] * acc);
            link_omega_dot[i] = wd;
            acc += -(hat(&q) * wd) * l - q * (l * self.q_dot_sq[i]);
        }
        x_ddot
    }
}
