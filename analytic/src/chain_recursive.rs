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

use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2};
use slung_geometry::Vec3;
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::State;

use crate::sphere::tangent_basis;

type Mat3 = Matrix3<f64>;

/// Per-link results of the backward pass that the forward pass needs.
#[derive(Clone, Copy, Debug)]
struct LinkPass {
    /// Âᵢ = mᵢ I + Aᵢ₊₁, kg.
    a_hat: Mat3,
    /// rhsᵢ = cᵢ + lᵢ‖q̇ᵢ‖² Âᵢ qᵢ, N, with cᵢ = mᵢ g e₃ + bᵢ₊₁.
    rhs: Vec3,
    /// An orthonormal basis Sᵢ of the tangent plane at qᵢ.
    s: Matrix3x2<f64>,
    /// Dᵢ⁻¹ with Dᵢ = jᵢ I₂ + lᵢ² Sᵢᵀ Âᵢ Sᵢ (2×2, SPD).
    d_inv: Matrix2<f64>,
    /// ‖q̇ᵢ‖², 1/s².
    q_dot_sq: f64,
    /// ẍᵢ from the forward pass, m/s².
    acc: Vec3,
}

impl Default for LinkPass {
    fn default() -> Self {
        Self {
            a_hat: Mat3::zeros(),
            rhs: Vec3::zeros(),
            s: Matrix3x2::zeros(),
            d_inv: Matrix2::zeros(),
            q_dot_sq: 0.0,
            acc: Vec3::zeros(),
        }
    }
}

/// Scratch space for the recursion; reuse one per plant so evaluations do not allocate.
#[derive(Clone, Debug, Default)]
pub struct ChainSolver {
    pass: Vec<LinkPass>,
    residual: f64,
}

impl ChainSolver {
    /// A solver for chains of `n` links.
    pub fn new(n: usize) -> Self {
        Self {
            pass: vec![LinkPass::default(); n],
            residual: 0.0,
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
        if self.pass.len() != n {
            *self = Self::new(n);
        }
        let e3g = Vec3::new(0.0, 0.0, GRAVITY);
        let id = Mat3::identity();

        // Backward pass. With ω̇ᵢ = (Sᵢαᵢ) × qᵢ, i.e. q̂ᵢω̇ᵢ = Sᵢαᵢ, the torque balance
        // jᵢω̇ᵢ = lᵢ q̂ᵢFᵢ in the basis Sᵢ reads jᵢαᵢ = −lᵢSᵢᵀFᵢ, and
        // ẍᵢ = ẍᵢ₋₁ − lᵢSᵢαᵢ − lᵢ‖q̇ᵢ‖²qᵢ, Fᵢ = cᵢ − Âᵢẍᵢ. Eliminating αᵢ:
        //   Dᵢ αᵢ = −lᵢ Sᵢᵀ(rhsᵢ − Âᵢẍᵢ₋₁),
        //   Aᵢ = Âᵢ − lᵢ² (ÂᵢSᵢ) Dᵢ⁻¹ (ÂᵢSᵢ)ᵀ,  bᵢ = rhsᵢ − lᵢ² ÂᵢSᵢ Dᵢ⁻¹ Sᵢᵀ rhsᵢ.
        let mut a_below = Mat3::zeros();
        let mut b_below = Vec3::zeros();
        for i in (0..n).rev() {
            let link = &model.cable[i];
            let q = state.links[i].q;
            let w2 = state.links[i].omega.cross(&q).norm_squared();
            let l = link.length;
            let a_hat = id * link.mass + a_below;
            let c = e3g * link.mass + b_below;
            let rhs = c + a_hat * q * (l * w2);
            let (s1, s2) = tangent_basis(&q);
            let s = Matrix3x2::from_columns(&[s1, s2]);
            let as_ = a_hat * s;
            let d = Matrix2::identity() * link.inertia + s.transpose() * as_ * (l * l);
            let d_inv = d.try_inverse().unwrap_or_else(|| Matrix2::repeat(f64::NAN));
            let g = as_ * d_inv * (l * l);
            a_below = a_hat - g * as_.transpose();
            b_below = rhs - g * (s.transpose() * rhs);
            self.pass[i] = LinkPass {
                a_hat,
                rhs,
                s,
                d_inv,
                q_dot_sq: w2,
                acc: Vec3::zeros(),
            };
        }

        // The quadrotor: (m I + A₁) ẍ = m g e₃ + F_ext + b₁.
        let m = model.quadrotor.mass;
        let lhs = id * m + a_below;
        let x_ddot = lhs
            .try_inverse()
            .map(|inv| inv * (e3g * m + external_force + b_below))
            .unwrap_or_else(|| Vec3::repeat(f64::NAN));

        // Forward pass: αᵢ, then ω̇ᵢ and ẍᵢ.
        let mut acc = x_ddot;
        for (i, p) in self.pass.iter_mut().enumerate() {
            let q = state.links[i].q;
            let l = model.cable[i].length;
            let alpha: Vector2<f64> = -(p.d_inv * (p.s.transpose() * (p.rhs - p.a_hat * acc))) * l;
            let s_alpha = p.s * alpha;
            link_omega_dot[i] = s_alpha.cross(&q);
            acc += -s_alpha * l - q * (l * p.q_dot_sq);
            p.acc = acc;
        }
        self.residual =
            self.newton_euler_residual(model, state, external_force, &x_ddot, link_omega_dot);
        x_ddot
    }

    /// The relative residual of the last solve in the Newton–Euler equations themselves
    /// (docs/derivation-ch3.md §5): walking up from the payload, Fᵢ = mᵢ g e₃ + Fᵢ₊₁ − mᵢ ẍᵢ,
    /// then each link's torque balance jᵢ ω̇ᵢ − lᵢ qᵢ × Fᵢ and the vehicle's
    /// m ẍ − (m g e₃ + F_ext + F₁), each relative to the forces involved.
    ///
    /// Why: the forward pass maps ẍᵢ₋₁ → ẍᵢ through rank-one oblique projectors whose
    /// norms reach 1/sin θ at a kink of angle θ, so on long, strongly bent chains of light
    /// links round-off grows geometrically along the chain (measured: 2e-12 at n = 20,
    /// 1e-4 N at n = 50, 18 N at n = 100 for kinks of ~0.5 rad). The residual detects it
    /// in O(n); the vector field then falls back to the dense solve.
    pub fn last_residual(&self) -> f64 {
        self.residual
    }

    fn newton_euler_residual(
        &self,
        model: &VehicleModel,
        state: &State,
        external_force: &Vec3,
        x_ddot: &Vec3,
        link_omega_dot: &[Vec3],
    ) -> f64 {
        let e3g = Vec3::new(0.0, 0.0, GRAVITY);
        let mut f_below = Vec3::zeros();
        let mut worst: f64 = 0.0;
        for i in (0..self.pass.len()).rev() {
            let link = &model.cable[i];
            let f = e3g * link.mass + f_below - self.pass[i].acc * link.mass;
            let torque = state.links[i].q.cross(&f) * link.length;
            let r = link_omega_dot[i] * link.inertia - torque;
            let scale = link.length * (f.norm() + link.mass * GRAVITY)
                + link.inertia * link_omega_dot[i].norm()
                + f64::MIN_POSITIVE;
            let rel = r.norm() / scale;
            // NaN must not hide behind f64::max.
            worst = if rel.is_nan() {
                f64::INFINITY
            } else {
                worst.max(rel)
            };
            f_below = f;
        }
        let m = model.quadrotor.mass;
        let r0 = x_ddot * m - (e3g * m + external_force + f_below);
        let scale0 = m * (GRAVITY + x_ddot.norm()) + external_force.norm() + f_below.norm();
        let rel0 = r0.norm() / scale0;
        if rel0.is_nan() || !x_ddot.iter().all(|v| v.is_finite()) {
            f64::INFINITY
        } else {
            worst.max(rel0)
        }
    }
}
