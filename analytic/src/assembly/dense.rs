//! The Ch. 4 equations in minimal generalised speeds, solved densely; the form that also
//! carries the link inertia jᵢⱼ (`CableLink::inertia`) an engine needs. docs/derivation-ch4.md §4.
//!
//! Speeds ν = (ẋ₀, Ω₀, β_ij) with ω_ij = S_ij β_ij, S_ij an orthonormal basis of the
//! tangent plane at q_ij (ω_ij ⊥ q_ij leaves two components per link). Every point mass
//! moves with ẋ_p = J_p ν: by eq. `xij`, point k of cable i (k = 0 the vehicle, eq. `xi`)
//! has ẋ_ik = ẋ₀ − R₀ρ̂ᵢΩ₀ + Σ_{a>k} l_ia q̂_ia ω_ia and
//! ẍ_ik = J_ik ν̇ + R₀Ω̂₀²ρᵢ + Σ_{a>k} l_ia‖q̇_ia‖² q_ia. Lagrange–d'Alembert
//! (Σ_p J_pᵀ(m_p ẍ_p − m_p g e₃ − F_p) + payload and link rotations = 0 for all δν) gives
//! M(q) ν̇ = h with the symmetric positive definite
//!
//!   M = diag(m₀I, J₀, j_ij I₂) + Σ_p m_p J_pᵀJ_p,
//!
//! whose blocks collect masses exactly as the kinetic energy does: M_iT for the payload
//! rows, M₀ᵢⱼ (the mass above link j, eq. `def3`) between the payload and link j, and
//! M₀,ᵢ,min(j,k) between links j and k of one cable — the coefficient the print gets
//! wrong (docs/derivation-ch4.md §7).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x2};
use slung_geometry::{hat, Vec3};
use slung_models::GRAVITY;
use slung_plant::AssemblyState;

use super::prepared::{vehicle_velocity, Flat, Prepared};
use crate::sphere::tangent_basis;

/// Scratch of the dense solve.
#[derive(Clone, Debug)]
pub(crate) struct Dense {
    m: DMatrix<f64>,
    h: DVector<f64>,
    /// B_ij = l_ij q̂_ij S_ij, 3×2, flat over links.
    b: Vec<Matrix3x2<f64>>,
    /// S_ij, flat.
    s: Vec<Matrix3x2<f64>>,
    /// M₀ᵢⱼ per link, kg.
    mass_above: Vec<f64>,
    /// l_ij‖q̇_ij‖² q_ij, m/s² · kg⁻⁰, flat.
    bias: Vec<Vec3>,
    /// Σ_b M₀,min(a,b) l_b‖q̇_b‖²q_b per link a, and the same over all points.
    bias_sum: Vec<Vec3>,
}

impl Dense {
    pub fn new(p: &Prepared) -> Self {
        let n = p.link_count();
        let dim = 6 + 2 * n;
        let mut mass_above = vec![0.0; n];
        for (i, c) in p.model.carriers.iter().enumerate() {
            let mut acc = c.quadrotor.mass;
            for (k, l) in c.cable.iter().enumerate() {
                mass_above[p.offsets[i] + k] = acc;
                acc += l.mass;
            }
        }
        Self {
            m: DMatrix::zeros(dim, dim),
            h: DVector::zeros(dim),
            b: vec![Matrix3x2::zeros(); n],
            s: vec![Matrix3x2::zeros(); n],
            mass_above,
            bias: vec![Vec3::zeros(); n],
            bias_sum: vec![Vec3::zeros(); n],
        }
    }

    /// ẍ₀, Ω̇₀ and every ω̇_ij into `out` for the vehicle forces `force`. False when the
    /// mass matrix is not positive definite or the result is not finite.
    pub fn solve(
        &mut self,
        p: &Prepared,
        state: &AssemblyState,
        force: &[Vec3],
        out: &mut Flat,
    ) -> bool {
        let ge3 = Vec3::new(0.0, 0.0, GRAVITY);
        let pay = &state.payload;
        let r0 = pay.r;
        let w0 = pay.omega;
        let m0 = p.model.payload.mass;
        let j0 = p.model.payload.inertia;
        self.m.fill(0.0);
        self.h.fill(0.0);
        let id = Matrix3::identity();

        // The payload's own rows: m₀ ẍ₀ = m₀ g e₃, J₀Ω̇₀ + Ω₀ × J₀Ω₀ = 0 (before the carriers).
        self.m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(id * m0));
        self.m.fixed_view_mut::<3, 3>(3, 3).copy_from(&j0);
        let mut h_x = ge3 * m0;
        let mut h_w = -w0.cross(&(j0 * w0));

        for (i, carrier) in p.model.carriers.iter().enumerate() {
            let off = p.offsets[i];
            let n = carrier.cable.len();
            let links = &state.carriers[i].links;
            let total = carrier.total_mass();
            let rho = carrier.attachment;
            // ∂ẋ_p/∂Ω₀ = −R₀ρ̂ᵢ for every point of cable i.
            let jw = -(r0 * hat(&rho));
            let centripetal = r0 * w0.cross(&w0.cross(&rho));
            for (k, (link, spec)) in links.iter().zip(&carrier.cable).enumerate() {
                let q = link.q;
                let (s1, s2) = tangent_basis(&q);
                let s = Matrix3x2::from_columns(&[s1, s2]);
                let l = spec.length;
                self.s[off + k] = s;
                self.b[off + k] = hat(&q) * s * l;
                self.bias[off + k] = q * (l * link.omega.cross(&q).norm_squared());
            }
            // Σ_b M₀,min(a,b) bias_b, for each a (O(n²); this is the reference solve).
            let mut bias_all = Vec3::zeros();
            for a in 0..n {
                let mut acc = Vec3::zeros();
                for b in 0..n {
                    acc += self.bias[off + b] * self.mass_above[off + a.min(b)];
                }
                self.bias_sum[off + a] = acc;
                bias_all += self.bias[off + a] * self.mass_above[off + a];
            }
            // Payload rows: every point of the cable (mass M_iT) moves with ä_i.
            {
                let mut blk = self.m.fixed_view_mut::<3, 3>(0, 0);
                blk += id * total;
            }
            {
                let mut blk = self.m.fixed_view_mut::<3, 3>(0, 3);
                blk += jw * total;
            }
            {
                let mut blk = self.m.fixed_view_mut::<3, 3>(3, 0);
                blk += jw.transpose() * total;
            }
            {
                let mut blk = self.m.fixed_view_mut::<3, 3>(3, 3);
                blk += jw.transpose() * jw * total;
            }
            let phi_all = ge3 * total + force[i] - centripetal * total - bias_all;
            h_x += phi_all;
            h_w += jw.transpose() * phi_all;
            for a in 0..n {
                let col = 6 + 2 * (off + a);
                let ma = self.mass_above[off + a];
                let ba = self.b[off + a];
                let xb = ba * ma;
                self.m.fixed_view_mut::<3, 2>(0, col).copy_from(&xb);
                self.m
                    .fixed_view_mut::<2, 3>(col, 0)
                    .copy_from(&xb.transpose());
                let wb = jw.transpose() * xb;
                self.m.fixed_view_mut::<3, 2>(3, col).copy_from(&wb);
                self.m
                    .fixed_view_mut::<2, 3>(col, 3)
                    .copy_from(&wb.transpose());
                for b in 0..n {
                    let colb = 6 + 2 * (off + b);
                    let mut blk =
                        ba.transpose() * self.b[off + b] * self.mass_above[off + a.min(b)];
                    if a == b {
                        let j = carrier.cable[a].inertia;
                        blk[(0, 0)] += j;
                        blk[(1, 1)] += j;
                    }
                    self.m.fixed_view_mut::<2, 2>(col, colb).copy_from(&blk);
                }
                // Everything above link a (mass M₀ᵢₐ) is moved by it.
                let phi = ge3 * ma + force[i] - centripetal * ma - self.bias_sum[off + a];
                let ha = ba.transpose() * phi;
                self.h[col] = ha[0];
                self.h[col + 1] = ha[1];
            }
        }
        self.h.fixed_rows_mut::<3>(0).copy_from(&h_x);
        self.h.fixed_rows_mut::<3>(3).copy_from(&h_w);
        let Some(chol) = self.m.clone().cholesky() else {
            return false;
        };
        let sol = chol.solve(&self.h);
        out.payload_acceleration = Vec3::new(sol[0], sol[1], sol[2]);
        out.payload_angular_acceleration = Vec3::new(sol[3], sol[4], sol[5]);
        for g in 0..self.s.len() {
            let beta = nalgebra::Vector2::new(sol[6 + 2 * g], sol[7 + 2 * g]);
            out.link_omega_dot[g] = self.s[g] * beta;
        }
        for (i, v) in out.vehicle_velocity.iter_mut().enumerate() {
            *v = vehicle_velocity(p, state, i);
        }
        sol.iter().all(|v| v.is_finite())
    }
}
