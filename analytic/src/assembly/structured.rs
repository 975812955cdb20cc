//! The O(Σnᵢ) solve of the Ch. 4 equations: the thesis' point-mass cables (every link
//! inertia 0) as below; a cable whose links have inertia by the joint-force solve of
//! `chain_joint_force.rs`, which adds a full 3×3 effective mass at its attachment
//! instead of the rank-one one. docs/derivation-ch4.md §5.
//!
//! Cable i is a chain of point masses on massless rods: the vehicle (mass mᵢ, applied
//! force Fᵢ = −fᵢRᵢe₃ + Δ_xi), the link masses m_i1 … m_i,nᵢ−1, and the last link's mass
//! m_i,nᵢ, which sits at the attachment point aᵢ = x₀ + R₀ρᵢ (eq. `xij` with j = nᵢ) and so
//! moves with the payload. Rod k (direction q_ik, from point k−1 to point k, point 0 the
//! vehicle) carries a tension T_ik. Newton on each free point mass,
//!
//!   mᵢ ẍ_i0 = mᵢ g e₃ + Fᵢ + T_i1 q_i1,   m_ik ẍ_ik = m_ik g e₃ − T_ik q_ik + T_i,k+1 q_i,k+1,
//!
//! and the second derivative of every rod constraint, q_ik·(ẍ_ik − ẍ_i,k−1) = −l_ik‖q̇_ik‖²
//! with ẍ_i,nᵢ = äᵢ, give a symmetric tridiagonal system A Tᵢ = rᵢ − e_{nᵢ}(q_i,nᵢ·äᵢ). It is
//! irreducibly diagonally dominant (|q·q| ≤ 1, first row strict), so the Thomas algorithm
//! is stable without pivoting, and Tᵢ = uᵢ − wᵢ (q_i,nᵢ·äᵢ) with uᵢ = A⁻¹rᵢ, wᵢ = A⁻¹e_{nᵢ}.
//! The last rod therefore pulls the payload at aᵢ with
//!
//!   −T_i,nᵢ q_i,nᵢ = −u_i,nᵢ q_i,nᵢ − κᵢ q_i,nᵢ q_i,nᵢᵀ äᵢ,   κᵢ = −w_i,nᵢ > 0,
//!
//! a rank-one effective mass: the cable transmits tension only. With
//! äᵢ = ẍ₀ − R₀ρ̂ᵢΩ̇₀ + R₀Ω̂₀²ρᵢ the payload's Newton–Euler equations (payload plus the point
//! masses m_i,nᵢ fixed on it) are a symmetric positive definite 6×6 system in (R₀ᵀẍ₀, Ω̇₀),
//! the Schur complement of all tensions. Back-substitution gives every tension, every
//! point acceleration, and ω̇_ik = q_ik × (ẍ_ik − ẍ_i,k−1)/l_ik (from l q̈ = Δẍ and
//! q × q̈ = ω̇ for q·ω = 0).

use nalgebra::{Matrix3, Matrix6, Vector6};
use slung_geometry::{hat, Vec3};
use slung_models::GRAVITY;
use slung_plant::AssemblyState;

use super::prepared::{Flat, Prepared};
use crate::chain_joint_force::{ChainEnd, JointForceSolver};

/// The model's constants of tension row k of a cable (rod k + 1, from point k to point
/// k + 1), kept together so that a cable's rows are one slice (one bounds check, not one
/// per array).
#[derive(Clone, Copy, Debug, Default)]
struct RowConstants {
    /// The diagonal −(1/m_above + 1/m_below) before elimination (the attachment's mass
    /// not counted: its acceleration is kinematic).
    diag0: f64,
    /// 1/m of the point above (the vehicle for k = 0) and below (0 for the last rod,
    /// whose lower point is the attachment).
    inv_above: f64,
    inv_below: f64,
    /// l and 1/l of the rod.
    length: f64,
    inv_length: f64,
}

/// Row k of a cable's tension system after the Thomas elimination.
#[derive(Clone, Copy, Debug, Default)]
struct EliminatedRow {
    /// 1/d of the eliminated diagonal.
    inv_diag: f64,
    /// The super-diagonal (= the next row's sub-diagonal: the matrix is symmetric).
    sup: f64,
    /// The eliminated right-hand side, then the tension, N.
    u: f64,
}

/// Scratch of the structured solve, flat over all links (allocated once).
#[derive(Clone, Debug, Default)]
pub(crate) struct Structured {
    rows: Vec<RowConstants>,
    eliminated: Vec<EliminatedRow>,
    /// Per vehicle: Ω₀×(Ω₀×ρᵢ), the centripetal part of äᵢ in the body frame (the
    /// payload system and the back-substitution both need it).
    centripetal: Vec<Vec3>,
    /// The payload with the last link masses m_i,nᵢ fixed at ρᵢ, as one rigid body about
    /// x₀ (body frame, constant): mass m₀ + Σm_i,nᵢ, first moment c = Σ m_i,nᵢ ρᵢ, inertia
    /// J₀ − Σ m_i,nᵢ ρ̂ᵢ².
    rigid_mass: f64,
    rigid_moment: Vec3,
    rigid_inertia: Matrix3<f64>,
    /// Per vehicle: the joint-force solve of its cable when a link has inertia
    /// (`chain_joint_force.rs`), None for a cable of point masses (the tension solve here).
    inertial: Vec<Option<JointForceSolver>>,
}

impl Structured {
    pub fn new(p: &Prepared) -> Self {
        let n = p.link_count();
        Self {
            rows: (0..n)
                .map(|g| {
                    // The point below link g is the one above link g + 1, except at the
                    // attachment (its acceleration is kinematic).
                    let last = p.offsets.contains(&(g + 1));
                    let inv_below = if last { 0.0 } else { p.inv_mass_above[g + 1] };
                    RowConstants {
                        diag0: -(p.inv_mass_above[g] + inv_below),
                        inv_above: p.inv_mass_above[g],
                        inv_below,
                        length: p.length[g],
                        inv_length: p.inv_length[g],
                    }
                })
                .collect(),
            eliminated: vec![EliminatedRow::default(); n],
            centripetal: vec![Vec3::zeros(); p.model.carriers.len()],
            rigid_mass: p.model.payload.mass + p.model.carriers.iter().map(last_mass).sum::<f64>(),
            rigid_moment: p
                .model
                .carriers
                .iter()
                .map(|c| c.attachment * last_mass(c))
                .sum(),
            rigid_inertia: p.model.payload.inertia
                - p.model
                    .carriers
                    .iter()
                    .map(|c| hat(&c.attachment) * hat(&c.attachment) * last_mass(c))
                    .sum::<Matrix3<f64>>(),
            inertial: p
                .model
                .carriers
                .iter()
                .map(|c| {
                    c.cable.iter().any(|l| l.inertia != 0.0).then(|| {
                        let links: Vec<_> = c
                            .cable
                            .iter()
                            .map(|l| (l.mass, l.length, l.inertia))
                            .collect();
                        JointForceSolver::new(c.quadrotor.mass, &links, ChainEnd::Attached)
                    })
                })
                .collect(),
        }
    }

    /// ẍ₀, Ω̇₀ and every ω̇_ij into `out` for the vehicle forces `force`. False when the
    /// payload system is not positive definite (a non-physical state).
    pub fn solve(
        &mut self,
        p: &Prepared,
        state: &AssemblyState,
        force: &[Vec3],
        out: &mut Flat,
    ) -> bool {
        let ge3 = Vec3::new(0.0, 0.0, GRAVITY);
        // Every per-vehicle slice cut to the vehicle count once, so that indexing them by
        // a vehicle's number needs no further bounds check.
        let vehicles = p.model.carriers.len();
        let (offsets, carriers, force) = (
            &p.offsets[..=vehicles],
            &state.carriers[..vehicles],
            &force[..vehicles],
        );
        let inertial = &mut self.inertial[..vehicles];
        let centripetal_of = &mut self.centripetal[..vehicles];
        let pay = &state.payload;
        let r0 = pay.r;
        let w0 = pay.omega;
        let g_body = r0.transpose() * ge3;

        // The payload system in its body frame, unknowns a = R₀ᵀẍ₀ and Ω̇₀. The payload
        // with the point masses m_i,nᵢ at ρᵢ is one rigid body about x₀ (mass m̄, first
        // moment c, inertia J̄ — constant in the body frame):
        //   [m̄I  −ĉ; ĉ  J̄] [a; Ω̇₀] = [m̄g_b − Ω₀×(Ω₀×c); c×g_b − Ω₀×J̄Ω₀] + cable terms.
        // (J̄ already holds the point masses' −Σmρ̂², and Σ m ρ̂Ω̂²ρ = −Ω̂(Σ −mρ̂²)Ω.)
        let c = self.rigid_moment;
        let c_hat = hat(&c);
        let mut lhs = Matrix6::<f64>::zeros();
        lhs.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.rigid_mass));
        lhs.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-c_hat));
        lhs.fixed_view_mut::<3, 3>(3, 0).copy_from(&c_hat);
        lhs.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.rigid_inertia);
        let mut lin = g_body * self.rigid_mass - w0.cross(&w0.cross(&c));
        let mut ang = c.cross(&g_body) - w0.cross(&(self.rigid_inertia * w0));
        let mut rhs = Vector6::<f64>::zeros();

        for (i, carrier) in p.model.carriers.iter().enumerate() {
            let off = offsets[i];
            let n = carrier.cable.len();
            let links = &carriers[i].links;
            let rho = carrier.attachment;
            let centripetal = w0.cross(&w0.cross(&rho));
            centripetal_of[i] = centripetal;
            if let Some(joints) = &mut inertial[i] {
                // A cable with link inertia: f = σ − M äᵢ (chain_joint_force.rs), in the body
                // frame with äᵢ = Z[a; Ω̇₀] + Ω₀×(Ω₀×ρᵢ), Z = [I −ρ̂ᵢ]: the wrench
                // Zᵀ(σ − M äᵢ) adds ZᵀMZ to the left and Zᵀ(σ − M Ω₀×(Ω₀×ρᵢ)) to the right.
                if joints.solve(links, &force[i]).is_err() {
                    return false;
                }
                let (sigma, m) = joints.payload_force();
                let m_b = r0.tr_mul(&(m * r0));
                let f_b = r0.tr_mul(&sigma) - m_b * centripetal;
                let rho_hat = hat(&rho);
                let m_rho = m_b * rho_hat;
                let mut block = lhs.fixed_view_mut::<3, 3>(0, 0);
                block += m_b;
                let mut block = lhs.fixed_view_mut::<3, 3>(0, 3);
                block -= m_rho;
                let mut block = lhs.fixed_view_mut::<3, 3>(3, 0);
                block += rho_hat * m_b;
                let mut block = lhs.fixed_view_mut::<3, 3>(3, 3);
                block -= rho_hat * m_rho;
                lin += f_b;
                ang += rho.cross(&f_b);
                continue;
            }
            let links = &links[..n];
            let rows = &self.rows[off..off + n];
            let eliminated = &mut self.eliminated[off..off + n];
            // Rows k = 0…n−1 (rod k+1): point k above, point k+1 below (k+1 = n is the
            // attachment, whose acceleration is not an unknown of this system). The
            // diagonal −(1/m_above + 1/m_below) is the model's (`diag0`); the
            // super-diagonal q_k·q_k+1/m_below is the state's. Each row is assembled and
            // Thomas-eliminated in one pass (sub-diagonal = sup of the row above); the
            // right-hand side e_n of wᵢ is untouched by the elimination, so only its last
            // entry is ever needed, and the back-substitution waits for q·äᵢ (below).
            let (mut sup_above, mut inv_diag_above, mut u_above) = (0.0, 1.0, 0.0);
            for k in 0..n {
                let (q, row) = (links[k].q, &rows[k]);
                let mut r = -row.length * links[k].omega.cross(&q).norm_squared();
                let s_k = if k + 1 < n {
                    q.dot(&links[k + 1].q) * row.inv_below
                } else {
                    // Gravity on the attachment side does not cancel: äᵢ is kinematic.
                    r += q.z * GRAVITY;
                    0.0
                };
                if k == 0 {
                    r += q.dot(&force[i]) * row.inv_above;
                }
                // d_k = d_k⁰ − s_k−1²/d_k−1 and r_k − (s_k−1/d_k−1) r_k−1, with 1/d kept
                // (one division a row, none on the back-substitution's chain, as in
                // chain_tension.rs).
                let d = row.diag0 - sup_above * sup_above * inv_diag_above;
                let r = r - sup_above * inv_diag_above * u_above;
                let inv_d = 1.0 / d;
                eliminated[k] = EliminatedRow {
                    inv_diag: inv_d,
                    sup: s_k,
                    u: r,
                };
                (sup_above, inv_diag_above, u_above) = (s_k, inv_d, r);
            }
            // Last row: u_n = (A⁻¹rᵢ)_n = r̃_n/d_n and w_n = (A⁻¹e_n)_n = 1/d_n (r̃_n stays
            // for the back-substitution).
            let w_last = eliminated[n - 1].inv_diag;
            let u_last = eliminated[n - 1].u * w_last;
            // Cable i pulls the payload at ρᵢ with −T_n q = −(u_n − w_n q·äᵢ) q, i.e. an
            // effective mass κᵢ along the last link (κᵢ = −w_n > 0) plus a force. In the
            // body frame, with äᵢ = a − ρ̂ᵢΩ̇₀ + Ω₀×(Ω₀×ρᵢ), its wrench about x₀ is
            // −κᵢ zᵢ zᵢᵀ[a; Ω̇₀] + σᵢ zᵢ, zᵢ = [q; ρᵢ × q] (the Plücker coordinates of the
            // link's line), σᵢ = −u_n − κᵢ q·(Ω₀×(Ω₀×ρᵢ)): a rank-one update.
            let q_body = r0.transpose() * links[n - 1].q;
            let moment_arm = rho.cross(&q_body);
            let kappa = -w_last;
            let sigma = -u_last - kappa * q_body.dot(&centripetal);
            let z = Vector6::new(
                q_body.x,
                q_body.y,
                q_body.z,
                moment_arm.x,
                moment_arm.y,
                moment_arm.z,
            );
            // Only the lower triangle: solve_spd6 reads no more.
            for j in 0..6 {
                let kz = kappa * z[j];
                for i in j..6 {
                    lhs[(i, j)] += kz * z[i];
                }
            }
            lin += q_body * sigma;
            ang += moment_arm * sigma;
        }
        rhs.fixed_rows_mut::<3>(0).copy_from(&lin);
        rhs.fixed_rows_mut::<3>(3).copy_from(&ang);
        let Some(sol) = solve_spd6(&lhs, &rhs) else {
            return false;
        };
        let a_body = Vec3::new(sol[0], sol[1], sol[2]);
        let w0_dot = Vec3::new(sol[3], sol[4], sol[5]);
        out.payload_acceleration = r0 * a_body;
        out.payload_angular_acceleration = w0_dot;

        // Back-substitution: tensions, point accelerations, link angular accelerations.
        for (i, carrier) in p.model.carriers.iter().enumerate() {
            let off = offsets[i];
            let n = carrier.cable.len();
            let links = &carriers[i].links;
            let rho = carrier.attachment;
            let att = r0 * (a_body - rho.cross(&w0_dot) + centripetal_of[i]);
            if let Some(joints) = &mut inertial[i] {
                joints.accelerations(links, &att, &mut out.link_omega_dot[off..off + n]);
                continue;
            }
            // The tensions Tᵢ = A⁻¹(rᵢ − s e_n) = uᵢ − wᵢ s, s = q_n·äᵢ: the elimination
            // of rᵢ − s e_n differs from that of rᵢ only in its last entry, r̃_n − s, so
            // one Thomas back-substitution of the eliminated rows gives them, in place.
            let links = &links[..n];
            let s = links[n - 1].q.dot(&att);
            let rows = &self.rows[off..off + n];
            let eliminated = &mut self.eliminated[off..off + n];
            let last = &mut eliminated[n - 1];
            let mut below = (last.u - s) * last.inv_diag;
            last.u = below;
            for e in eliminated[..n - 1].iter_mut().rev() {
                below = (e.u - e.sup * below) * e.inv_diag;
                e.u = below;
            }
            let omega_dot = &mut out.link_omega_dot[off..off + n];
            // Rod k's pull T_k q_k, carried from the point above it to the point below.
            let mut pull = links[0].q * eliminated[0].u;
            let mut above = ge3 + (force[i] + pull) * rows[0].inv_above;
            for k in 0..n {
                let (q, row) = (links[k].q, &rows[k]);
                let below = if k + 1 < n {
                    let pull_below = links[k + 1].q * eliminated[k + 1].u;
                    let b = ge3 + (pull_below - pull) * row.inv_below;
                    pull = pull_below;
                    b
                } else {
                    att
                };
                omega_dot[k] = q.cross(&(below - above)) * row.inv_length;
                above = below;
            }
        }
        out.payload_acceleration.iter().all(|v| v.is_finite())
            && w0_dot.iter().all(|v| v.is_finite())
    }
}

/// Solves A x = b for a symmetric positive definite 6×6 A by an unrolled LDLᵀ
/// factorisation (reads the lower triangle). None when A is not positive definite.
/// Why not nalgebra's Cholesky: its generic factorisation and triangular solves were ~8 %
/// of an assembly step; at this size the loop overhead dominates. Why LDLᵀ and not
/// Cholesky: the columns are a chain (column j needs every earlier one), and LDLᵀ puts
/// one division on it per column where Cholesky puts a square root and a division
/// (docs/performance.md, "Latency"); it is as stable for a positive definite matrix.
/// Index loops, because they spell the formulas Dⱼ = Aⱼⱼ − Σₖ Lⱼₖ²Dₖ,
/// Lᵢⱼ = (Aᵢⱼ − Σₖ LᵢₖLⱼₖDₖ)/Dⱼ (k < j < i). Every loop runs over the full 0..6 with the
/// triangle as a guard: constant trip counts, so the compiler unrolls them completely
/// (triangular bounds it left as loops); the guarded-off terms are never evaluated, so
/// the arithmetic is exactly that of the triangular loops.
#[allow(clippy::needless_range_loop)]
fn solve_spd6(a: &Matrix6<f64>, b: &Vector6<f64>) -> Option<Vector6<f64>> {
    // l[i][k] = Lᵢₖ (k < i, the unit diagonal implied), ld[j][k] = LⱼₖDₖ.
    let mut l = [[0.0f64; 6]; 6];
    let mut ld = [[0.0f64; 6]; 6];
    let mut d = [0.0f64; 6];
    let mut inv_d = [0.0f64; 6];
    for j in 0..6 {
        let mut dj = a[(j, j)];
        for k in 0..6 {
            if k < j {
                ld[j][k] = l[j][k] * d[k];
                dj -= l[j][k] * ld[j][k];
            }
        }
        if !(dj > 0.0 && dj.is_finite()) {
            return None;
        }
        d[j] = dj;
        inv_d[j] = 1.0 / dj;
        for i in 0..6 {
            if i > j {
                let mut s = a[(i, j)];
                for k in 0..6 {
                    if k < j {
                        s -= l[i][k] * ld[j][k];
                    }
                }
                l[i][j] = s * inv_d[j];
            }
        }
    }
    // L y = b, then Lᵀ x = D⁻¹ y.
    let mut y = [0.0f64; 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..6 {
            if k < i {
                s -= l[i][k] * y[k];
            }
        }
        y[i] = s;
    }
    let mut x = Vector6::zeros();
    for i in (0..6).rev() {
        let mut s = y[i] * inv_d[i];
        for k in 0..6 {
            if k > i {
                s -= l[k][i] * x[k];
            }
        }
        x[i] = s;
    }
    Some(x)
}

/// m_i,nᵢ: the mass at the attachment point.
fn last_mass(c: &slung_models::Carrier) -> f64 {
    c.cable.last().map_or(0.0, |l| l.mass)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spd6_solve_matches_nalgebra() {
        let m = Matrix6::from_fn(|i, j| ((i * 6 + j) as f64 * 0.37).sin());
        let a = m * m.transpose() + Matrix6::identity() * 0.5;
        let b = Vector6::from_fn(|i, _| (i as f64).cos());
        let x = solve_spd6(&a, &b).unwrap();
        let y = a.cholesky().unwrap().solve(&b);
        assert!((x - y).norm() < 1e-13 * y.norm());
        assert!(solve_spd6(&(-a), &b).is_none());
    }
}
