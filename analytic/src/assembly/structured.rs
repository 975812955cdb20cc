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
use slung_plant::{AssemblyState, LinkState};

use super::prepared::{vehicle_velocity, Flat, Prepared};
use crate::chain_joint_force::{ChainEnd, JointForceSolver};
use crate::lanes::{Lanes, Mat3Lanes, Vec3Lanes};

/// The model's constants of tension row k of two cables side by side (rod k + 1, from
/// point k to point k + 1), kept together so that a pair's rows are one slice (one bounds
/// check, not one per array).
#[derive(Clone, Copy, Debug, Default)]
struct RowConstants {
    /// The diagonal −(1/m_above + 1/m_below) before elimination (the attachment's mass
    /// not counted: its acceleration is kinematic).
    diag0: Lanes,
    /// 1/m of the point above (the vehicle for k = 0) and below (0 for the last rod,
    /// whose lower point is the attachment).
    inv_above: Lanes,
    inv_below: Lanes,
    /// l and 1/l of the rod.
    length: Lanes,
    inv_length: Lanes,
}

/// Row k of two cables' tension systems after the Thomas elimination.
#[derive(Clone, Copy, Debug, Default)]
struct EliminatedRow {
    /// 1/d of the eliminated diagonal.
    inv_diag: Lanes,
    /// The super-diagonal (= the next row's sub-diagonal: the matrix is symmetric).
    sup: Lanes,
    /// The eliminated right-hand side, then the tension, N.
    u: Lanes,
}

/// Two point-mass cables of one length whose tension systems are solved side by side,
/// one per lane (`lanes.rs`: each lane is the bits of solving its cable alone). A cable
/// with no partner of its length is paired with itself.
#[derive(Clone, Debug)]
struct CablePair {
    /// The two vehicles (the same one twice for a cable paired with itself).
    cables: [usize; 2],
    /// The model's constants of each row, and the rows after elimination (one per link).
    rows: Vec<RowConstants>,
    eliminated: Vec<EliminatedRow>,
}

/// Scratch of the structured solve (allocated once).
#[derive(Clone, Debug, Default)]
pub(crate) struct Structured {
    pairs: Vec<CablePair>,
    /// Per point-mass cable: its pair and lane.
    lane_of: Vec<(usize, usize)>,
    /// Per vehicle: Ω₀×(Ω₀×ρᵢ), the centripetal part of äᵢ in the body frame (the
    /// payload system needs it), then, once the payload is solved, äᵢ itself (inertial;
    /// the back-substitution's).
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
        let carriers = &p.model.carriers;
        let inertial: Vec<Option<JointForceSolver>> = carriers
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
            .collect();
        // The model's constants of row k of cable i's tension system (link g = offset + k).
        let row = |i: usize, k: usize| {
            let g = p.offsets[i] + k;
            // The point below link g is the one above link g + 1, except at the
            // attachment (its acceleration is kinematic).
            let last = k + 1 == carriers[i].cable.len();
            let inv_below = if last { 0.0 } else { p.inv_mass_above[g + 1] };
            [
                -(p.inv_mass_above[g] + inv_below),
                p.inv_mass_above[g],
                inv_below,
                p.length[g],
                p.inv_length[g],
            ]
        };
        // Pairs in model order: each point-mass cable with the next unpaired one of its
        // length, or with itself.
        let mut pairs = Vec::new();
        let mut lane_of = vec![(usize::MAX, 0); carriers.len()];
        for i in 0..carriers.len() {
            if inertial[i].is_some() || lane_of[i].0 != usize::MAX {
                continue;
            }
            let links = carriers[i].cable.len();
            let partner = (i + 1..carriers.len())
                .find(|&j| {
                    inertial[j].is_none()
                        && lane_of[j].0 == usize::MAX
                        && carriers[j].cable.len() == links
                })
                .unwrap_or(i);
            lane_of[i] = (pairs.len(), 0);
            if partner != i {
                lane_of[partner] = (pairs.len(), 1);
            }
            let rows = (0..links)
                .map(|k| {
                    let (a, b) = (row(i, k), row(partner, k));
                    let lanes = |f: usize| Lanes::new(a[f], b[f]);
                    RowConstants {
                        diag0: lanes(0),
                        inv_above: lanes(1),
                        inv_below: lanes(2),
                        length: lanes(3),
                        inv_length: lanes(4),
                    }
                })
                .collect();
            pairs.push(CablePair {
                cables: [i, partner],
                rows,
                eliminated: vec![EliminatedRow::default(); links],
            });
        }
        Self {
            pairs,
            lane_of,
            centripetal: vec![Vec3::zeros(); carriers.len()],
            rigid_mass: p.model.payload.mass + carriers.iter().map(last_mass).sum::<f64>(),
            rigid_moment: carriers.iter().map(|c| c.attachment * last_mass(c)).sum(),
            rigid_inertia: p.model.payload.inertia
                - carriers
                    .iter()
                    .map(|c| hat(&c.attachment) * hat(&c.attachment) * last_mass(c))
                    .sum::<Matrix3<f64>>(),
            inertial,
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
        let lane_of = &self.lane_of[..vehicles];
        let pay = &state.payload;
        let r0 = pay.r;
        let w0 = pay.omega;
        let g_body = r0.transpose() * ge3;

        // Every point-mass cable's tension system, assembled and eliminated, two cables
        // at a time; on the way, each vehicle's velocity ẋᵢ = v₀ + R₀(Ω₀ × ρᵢ) − Σⱼ l_ij q̇_ij
        // (eq. `xi`, as `vehicle_velocity` sums it), for the power.
        let (v0, r0_lanes, w0_lanes) = (
            Vec3Lanes::splat(&pay.v),
            Mat3Lanes::new(&r0, &r0),
            Vec3Lanes::splat(&w0),
        );
        for pair in &mut self.pairs {
            let [a, b] = pair.cables;
            let cable_force = Vec3Lanes::new(&force[a], &force[b]);
            let rho = Vec3Lanes::new(
                &p.model.carriers[a].attachment,
                &p.model.carriers[b].attachment,
            );
            let mut velocity = v0 + r0_lanes.mul_vec(&w0_lanes.cross(&rho));
            eliminate(
                [&carriers[a].links, &carriers[b].links],
                &cable_force,
                &pair.rows,
                &mut pair.eliminated,
                &mut velocity,
            );
            out.vehicle_velocity[a] = velocity.lane(0);
            out.vehicle_velocity[b] = velocity.lane(1);
        }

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
                out.vehicle_velocity[i] = vehicle_velocity(p, state, i);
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
            // Last row: u_n = (A⁻¹rᵢ)_n = r̃_n/d_n and w_n = (A⁻¹e_n)_n = 1/d_n (r̃_n stays
            // for the back-substitution).
            let (pair, lane) = lane_of[i];
            // (Every cable has a link: `PayloadAssembly::validate`.)
            let Some(last) = self.pairs[pair].eliminated.last() else {
                continue;
            };
            let w_last = last.inv_diag.lane(lane);
            let u_last = last.u.lane(lane) * w_last;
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
        // äᵢ = R₀(a − ρᵢ × Ω̇₀ + Ω₀×(Ω₀×ρᵢ)), inertial, in place of its centripetal part.
        for (carrier, att) in p.model.carriers.iter().zip(centripetal_of.iter_mut()) {
            *att = r0 * (a_body - carrier.attachment.cross(&w0_dot) + *att);
        }
        let attachment_acceleration = &*centripetal_of;
        for (i, joints) in inertial.iter_mut().enumerate() {
            if let Some(joints) = joints {
                let (off, n) = (offsets[i], offsets[i + 1] - offsets[i]);
                joints.accelerations(
                    &carriers[i].links,
                    &attachment_acceleration[i],
                    &mut out.link_omega_dot[off..off + n],
                );
            }
        }
        for pair in &mut self.pairs {
            let [a, b] = pair.cables;
            let att = Vec3Lanes::new(&attachment_acceleration[a], &attachment_acceleration[b]);
            let cable_force = Vec3Lanes::new(&force[a], &force[b]);
            back_substitute(
                [&carriers[a].links, &carriers[b].links],
                &cable_force,
                &att,
                &pair.rows,
                &mut pair.eliminated,
                |k, w| {
                    out.link_omega_dot[offsets[a] + k] = w.lane(0);
                    out.link_omega_dot[offsets[b] + k] = w.lane(1);
                },
            );
        }
        out.payload_acceleration.iter().all(|v| v.is_finite())
            && w0_dot.iter().all(|v| v.is_finite())
    }
}

/// Assembles and Thomas-eliminates the tension systems of two cables of n links, one per
/// lane, into `eliminated`, and subtracts every l_k q̇_k from `velocity` in link order.
///
/// Rows k = 0…n−1 (rod k+1): point k above, point k+1 below (k+1 = n is the attachment,
/// whose acceleration is not an unknown of this system). The diagonal
/// −(1/m_above + 1/m_below) is the model's (`diag0`); the super-diagonal q_k·q_k+1/m_below
/// is the state's. Each row is assembled and eliminated in one pass (sub-diagonal = sup of
/// the row above); the right-hand side e_n of wᵢ is untouched by the elimination, so only
/// its last entry is ever needed, and the back-substitution waits for q·äᵢ.
fn eliminate(
    links: [&[LinkState]; 2],
    force: &Vec3Lanes,
    rows: &[RowConstants],
    eliminated: &mut [EliminatedRow],
    velocity: &mut Vec3Lanes,
) {
    let n = rows.len();
    let [la, lb] = links;
    let (la, lb, eliminated) = (&la[..n], &lb[..n], &mut eliminated[..n]);
    let (mut sup_above, mut inv_diag_above, mut u_above) =
        (Lanes::splat(0.0), Lanes::splat(1.0), Lanes::splat(0.0));
    let mut q = Vec3Lanes::new(&la[0].q, &lb[0].q);
    for k in 0..n {
        let row = &rows[k];
        let omega = Vec3Lanes::new(&la[k].omega, &lb[k].omega);
        // r_k = −l_k‖ω_k × q_k‖² (l‖q̇‖², the rod's centripetal term) …
        let q_dot = omega.cross(&q);
        let mut r = -row.length * q_dot.norm_squared();
        *velocity = *velocity - q_dot.scale(row.length);
        let (s_k, q_below) = if k + 1 < n {
            let q_below = Vec3Lanes::new(&la[k + 1].q, &lb[k + 1].q);
            (q.dot(&q_below) * row.inv_below, q_below)
        } else {
            // … gravity on the attachment side does not cancel: äᵢ is kinematic …
            r = r + q.z * Lanes::splat(GRAVITY);
            (Lanes::splat(0.0), q)
        };
        // … and the vehicle's applied force on the first rod.
        if k == 0 {
            r = r + q.dot(force) * row.inv_above;
        }
        // d_k = d_k⁰ − s_k−1²/d_k−1 and r_k − (s_k−1/d_k−1) r_k−1, with 1/d kept (one
        // division a row, none on the back-substitution's chain, as in chain_tension.rs).
        let d = row.diag0 - sup_above * sup_above * inv_diag_above;
        let r = r - sup_above * inv_diag_above * u_above;
        let inv_d = Lanes::splat(1.0) / d;
        eliminated[k] = EliminatedRow {
            inv_diag: inv_d,
            sup: s_k,
            u: r,
        };
        (sup_above, inv_diag_above, u_above) = (s_k, inv_d, r);
        q = q_below;
    }
}

/// The tensions, the point accelerations and every ω̇_k of two eliminated cables, one per
/// lane, given their attachments' accelerations äᵢ; `omega_dot(k, ω̇_k)` takes each link's.
///
/// Tᵢ = A⁻¹(rᵢ − s e_n) = uᵢ − wᵢ s, s = q_n·äᵢ: the elimination of rᵢ − s e_n differs from
/// that of rᵢ only in its last entry, r̃_n − s, so one Thomas back-substitution of the
/// eliminated rows gives them, in place. Then Newton on each point mass gives its
/// acceleration and ω̇_k = q_k × (ẍ_k − ẍ_k−1)/l_k.
fn back_substitute(
    links: [&[LinkState]; 2],
    force: &Vec3Lanes,
    attachment: &Vec3Lanes,
    rows: &[RowConstants],
    eliminated: &mut [EliminatedRow],
    mut omega_dot: impl FnMut(usize, Vec3Lanes),
) {
    let n = rows.len();
    let [la, lb] = links;
    let (la, lb, eliminated) = (&la[..n], &lb[..n], &mut eliminated[..n]);
    let s = Vec3Lanes::new(&la[n - 1].q, &lb[n - 1].q).dot(attachment);
    let last = &mut eliminated[n - 1];
    let mut below = (last.u - s) * last.inv_diag;
    last.u = below;
    for e in eliminated[..n - 1].iter_mut().rev() {
        below = (e.u - e.sup * below) * e.inv_diag;
        e.u = below;
    }
    let ge3 = Vec3Lanes::splat(&Vec3::new(0.0, 0.0, GRAVITY));
    // Rod k's pull T_k q_k, carried from the point above it to the point below.
    let mut q = Vec3Lanes::new(&la[0].q, &lb[0].q);
    let mut pull = q.scale(eliminated[0].u);
    let mut above = ge3 + (*force + pull).scale(rows[0].inv_above);
    for k in 0..n {
        let row = &rows[k];
        let (below, q_below) = if k + 1 < n {
            let q_below = Vec3Lanes::new(&la[k + 1].q, &lb[k + 1].q);
            let pull_below = q_below.scale(eliminated[k + 1].u);
            let b = ge3 + (pull_below - pull).scale(row.inv_below);
            pull = pull_below;
            (b, q_below)
        } else {
            (*attachment, q)
        };
        omega_dot(k, q.cross(&(below - above)).scale(row.inv_length));
        above = below;
        q = q_below;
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
    use nalgebra::Vector3;
    use slung_models::{CableLink, Carrier, Payload, PayloadAssembly, Quadrotor};

    /// An assembly whose cable i has `links[i].0` links, with link inertia when
    /// `links[i].1`; masses, lengths and attachments differ from link to link.
    fn model(links: &[(usize, bool)]) -> PayloadAssembly {
        let carriers = links
            .iter()
            .enumerate()
            .map(|(i, &(n, inertia))| Carrier {
                quadrotor: Quadrotor {
                    name: format!("q{i}"),
                    mass: 0.7 + 0.05 * i as f64,
                    inertia: Matrix3::from_diagonal(&Vector3::new(5e-3, 6e-3, 1.1e-2)),
                    rotors: None,
                    cable_attachment: Vec3::zeros(),
                },
                cable: (0..n)
                    .map(|k| {
                        let length = 0.1 + 0.013 * (i + 2 * k) as f64;
                        CableLink {
                            name: format!("q{i}_link{k}"),
                            mass: 0.01 + 0.002 * (3 * i + k) as f64,
                            length,
                            inertia: if inertia { 1e-6 } else { 0.0 },
                            axial_inertia: if inertia { 1e-6 } else { 0.0 },
                            center_of_mass: length,
                        }
                    })
                    .collect(),
                attachment: Vector3::new(0.3 * (i as f64).cos(), 0.3 * (i as f64).sin(), -0.1),
            })
            .collect();
        PayloadAssembly {
            name: "pairs".into(),
            payload: Payload {
                name: "payload".into(),
                mass: 0.5,
                inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.04, 0.05)),
            },
            carriers,
        }
    }

    /// Each point-mass cable is paired with the next unpaired one of its length, in model
    /// order, or with itself; cables with link inertia are in no pair.
    /// Cables of three lengths, one with link inertia, one length odd in number.
    const MIXED_CABLES: [(usize, bool); 7] = [
        (3, false),
        (5, false),
        (3, true),
        (3, false),
        (5, false),
        (5, false),
        (2, false),
    ];

    #[test]
    fn cables_pair_by_length_in_model_order() {
        let p = Prepared::new(model(&MIXED_CABLES)).unwrap();
        let s = Structured::new(&p);
        let plan: Vec<_> = s
            .pairs
            .iter()
            .map(|c| (c.cables, c.rows.len(), c.eliminated.len()))
            .collect();
        assert_eq!(
            plan,
            [
                ([0, 3], 3, 3),
                ([1, 4], 5, 5),
                ([5, 5], 5, 5),
                ([6, 6], 2, 2)
            ]
        );
        assert_eq!(s.lane_of[3], (0, 1));
        assert_eq!(s.lane_of[5], (2, 0));
        assert!(s.inertial[2].is_some() && s.inertial.iter().filter(|j| j.is_some()).count() == 1);
    }

    /// A lane's numbers are those of its cable solved alone: cable a beside cable b gives,
    /// in lane 0, the bits of cable a beside itself, in the elimination and in the
    /// back-substitution.
    #[test]
    fn a_lane_is_its_cable_alone_to_the_bit() {
        let p = Prepared::new(model(&[(4, false), (4, false)])).unwrap();
        let s = Structured::new(&p);
        let rows = &s.pairs[0].rows;
        let w = |k: usize| Vec3::new((k as f64 * 0.7).sin(), (k as f64 * 1.3).cos(), 0.4);
        let link = |k: usize| {
            let q = Vec3::new(0.1 * w(k).x, 0.1 * w(k).y, 1.0).normalize();
            LinkState {
                q,
                omega: q.cross(&w(k + 10)),
            }
        };
        let a: Vec<_> = (0..4).map(link).collect();
        let b: Vec<_> = (4..8).map(link).collect();
        let (fa, fb) = (Vec3::new(0.1, -0.2, -7.5), Vec3::new(-0.3, 0.05, -8.1));
        let (att_a, att_b) = (Vec3::new(0.2, 0.1, -0.3), Vec3::new(-0.1, 0.4, 0.2));
        let solve = |other: &[LinkState], f_other: &Vec3, att_other: &Vec3| {
            // Lane 0 always cable a; lane 1 the other cable. The rows' constants are cable
            // 0's and 1's, which differ: lane 0 must not see lane 1's.
            let mut eliminated = vec![EliminatedRow::default(); 4];
            let force = Vec3Lanes::new(&fa, f_other);
            let att = Vec3Lanes::new(&att_a, att_other);
            let mut velocity = Vec3Lanes::splat(&Vec3::zeros());
            eliminate([&a, other], &force, rows, &mut eliminated, &mut velocity);
            let mut omega_dot = [Vec3::zeros(); 4];
            back_substitute([&a, other], &force, &att, rows, &mut eliminated, |k, w| {
                omega_dot[k] = w.lane(0)
            });
            let tensions: Vec<u64> = eliminated.iter().map(|e| e.u.lane(0).to_bits()).collect();
            let bits: Vec<u64> = omega_dot
                .iter()
                .flat_map(|v| v.iter().map(|c| c.to_bits()))
                .collect();
            (tensions, bits)
        };
        assert_eq!(solve(&b, &fb, &att_b), solve(&a, &fa, &att_a));
    }

    /// The vehicle velocities the solve sums on its way, paired cables and a cable with
    /// link inertia alike, are `vehicle_velocity`'s to the bit (so the power is).
    #[test]
    fn the_solve_sums_each_vehicle_velocity_as_alone() {
        let p = Prepared::new(model(&MIXED_CABLES)).unwrap();
        let mut s = Structured::new(&p);
        let mut state = AssemblyState::hanging(&p.model, Vec3::new(0.1, -0.2, 0.3));
        let w = |k: usize| Vec3::new((k as f64 * 0.7).sin(), (k as f64 * 1.3).cos(), 0.4);
        state.payload.v = w(1);
        state.payload.omega = w(2) * 0.3;
        state.payload.r = slung_geometry::exp_so3(&w(3));
        let mut k = 4;
        for c in &mut state.carriers {
            for l in &mut c.links {
                l.q = (l.q + w(k) * 0.2).normalize();
                l.omega = l.q.cross(&w(k + 100));
                k += 1;
            }
        }
        let force: Vec<Vec3> = (0..MIXED_CABLES.len())
            .map(|i| w(200 + i) - Vec3::z() * 8.0)
            .collect();
        let mut out = Flat::sized(&p);
        assert!(s.solve(&p, &state, &force, &mut out));
        for (i, v) in out.vehicle_velocity.iter().enumerate() {
            let alone = vehicle_velocity(&p, &state, i);
            assert!(
                v.iter()
                    .zip(alone.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "vehicle {i}: {v:?} against {alone:?}"
            );
        }
    }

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
