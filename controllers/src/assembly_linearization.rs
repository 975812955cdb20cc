//! The linearised simplified model of thesis Prop. 4.2, derived in closed form from the
//! Lagrangian of §4.1: n quadrotors, each on a cable of nᵢ links, carrying one rigid body.
//!
//! **Simplified model.** Each thrust −fᵢRᵢe₃ is replaced by a free force uᵢ ∈ ℝ³ acting
//! at the vehicle xᵢ (thesis §4.2.1). **Equilibrium:** x₀ = x₀d, R₀ = I, q_ij = e₃, at rest,
//! uᵢ* = −fᵢ*e₃. **Coordinates** (D = 6 + 2Σnᵢ): 𝐱 = (δx₀, η₀, Cᵀξ_ij …) with
//! R₀ = exp(η̂₀), δq_ij = ξ_ij × e₃ = N Cᵀξ_ij, N = −ê₃C, C = [e₁ e₂]. The dynamics
//! linearise to 𝐌𝐱̈ + 𝐆𝐱 = 𝐁δu, δu = u − u* ∈ ℝ³ⁿ (eq. `EOMLin`).
//!
//! Derivation (docs/controllers.md §8.1). Every point mass p of cable i (the vehicle
//! and the link masses) sits at x_p = x₀ + R₀ρᵢ − Σ_{a∈S_p} l_ia q_ia (eqs. `xi`, `xij`),
//! S_p the links between p and the payload; link a of cable i is in S_p for the vehicle
//! and the masses m_ij with j < a, whose total is M₀ia = mᵢ + Σ_{j<a} m_ij (eq. `def3`).
//! To first order ẋ_p = ẋ₀ − ρ̂ᵢη̇₀ + Σ_{a∈S_p} l_ia ê₃C 𝐱̇_ia, so the kinetic energy at
//! the equilibrium gives the symmetric
//!
//! * 𝐌_xx = M_T I₃, 𝐌_xη = −Σ M_iT ρ̂ᵢ, 𝐌_ηη = J̄₀ = J₀ − Σ M_iT ρ̂ᵢ²;
//! * 𝐌_x,ij = M₀ij l_ij ê₃C, 𝐌_η,ij = M₀ij l_ij ρ̂ᵢê₃C;
//! * 𝐌_ij,ik = M₀i,min(j,k) l_ij l_ik I₂ (+ the link inertia on the diagonal), 0 between
//!   cables.
//!
//! The potential of gravity and of the constant equilibrium forces, U = −Σ m_p g e₃·x_p +
//! Σᵢ fᵢ* e₃·xᵢ, is stationary at the equilibrium (that is the static balance fixing fᵢ*),
//! so 𝐆 is its Hessian, in any chart: with R₀ρᵢ ≈ ρᵢ + η̂₀ρᵢ + ½η̂₀²ρᵢ and
//! e₃·q ≈ 1 − ½‖ξ‖²,
//!
//! * 𝐆_ηη = Σ tᵢ [sym(e₃ρᵢᵀ) − (e₃·ρᵢ) I₃], tᵢ = fᵢ* − M_iT g the force cable i holds
//!   the payload by;
//! * 𝐆_ij = l_ij (fᵢ* − M₀ij g) I₂, l_ij times the tension of link j;
//! * no other entry (x₀ enters U linearly, and R₀, q never multiply each other in U).
//!
//! The virtual work of δuᵢ at xᵢ gives the column block i of 𝐁: I₃ (x₀ rows), ρ̂ᵢ (η₀
//! rows), −l_ij Cᵀê₃ (rows of the links of cable i), 0 elsewhere.
//!
//! **Against the print** (each difference is listed in docs §8.1): the print divides
//! every link row by l_ij (its 𝐌_ix₀, 𝐌_qqi, 𝐆ᵢ, 𝐁_𝐁 are our rows over l_ij; we keep the
//! symmetric form); 𝐌_qqi's undefined coefficient M_ijk is M₀i,min(j,k); 𝐌_Ω₀i lacks the
//! ê₃ that its own appendix and its transpose 𝐌_iΩ₀ carry; 𝐆ᵢ has the wrong sign (the
//! appendix has the same term on the right-hand side) and a spurious factor e₃; 𝐆_Ω₀Ω₀
//! and fᵢ* use m₀/n, which is the balance only when the attachments are symmetric about
//! the centre of mass; our 𝐆_ηη is the symmetric part of the printed Σtᵢρ̂ᵢê₃ (equal to it
//! whenever the moments balance).
//!
//! **Rotation about an axis through every attachment** (the rod): when all ρᵢ lie on one
//! line through the centre of mass along the body axis a, the η₀ component along a has
//! zero stiffness, no input and no coupling — an uncontrollable double integrator. The
//! model can be built on the controllable subspace by dropping it ([`PayloadFreeAxis`]);
//! the payload is then described by the direction R₀a, as the thesis describes a rod by
//! q₀ ∈ S².

use nalgebra::{DMatrix, DVector, Matrix3};
use slung_geometry::{hat, vee, Mat3, Vec3};
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::AssemblyState;

use crate::linearization::tangent_basis;
use crate::second_order;

/// sym(A) = (A + Aᵀ)/2.
fn sym(a: &Mat3) -> Mat3 {
    (a + a.transpose()) * 0.5
}

/// How the payload's attitude enters the coordinates 𝐱.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PayloadFreeAxis {
    /// All three components of η₀ (a general rigid body).
    None,
    /// Drop the rotation about the payload body axis `a` (unit): a rod along a with every
    /// attachment on its axis. η₀ is replaced by its two components normal to a, measured
    /// as Pᵀ(a × R₀a) (invariant under spin about a; = Pᵀη₀ to first order).
    Axis(Vec3),
}

/// The static balance that fixes the equilibrium thrusts.
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumThrust {
    /// tᵢ: the vertical force with which cable i holds the payload, N (> 0: taut).
    pub tension: Vec<f64>,
    /// fᵢ* = M_iT g + tᵢ, N.
    pub thrust: Vec<f64>,
    /// uᵢ* = −fᵢ*e₃, N, inertial.
    pub force: Vec<Vec3>,
}

impl EquilibriumThrust {
    /// The minimum-norm tᵢ (Moore–Penrose) of the payload's static balance with hanging
    /// cables: Σtᵢ = m₀g (force) and Σ tᵢ ρᵢ × e₃ = 0 (moment about the centre of mass,
    /// the e₁ and e₂ rows; the e₃ row is identically 0). For attachments symmetric about
    /// the centre of mass it is the printed tᵢ = m₀g/n. Fails when no distribution
    /// balances the payload (e.g. its centre of mass outside the line or polygon of the
    /// attachments) or when the minimum-norm one needs a cable to push (tᵢ ≤ 0).
    pub fn minimum_norm(model: &PayloadAssembly) -> Result<Self, String> {
        let n = model.vehicle_count();
        let mut a = DMatrix::<f64>::zeros(3, n);
        for (i, c) in model.carriers.iter().enumerate() {
            a[(0, i)] = 1.0;
            a[(1, i)] = c.attachment.y;
            a[(2, i)] = -c.attachment.x;
        }
        let b = DVector::from_vec(vec![model.payload.mass * GRAVITY, 0.0, 0.0]);
        let scale = a.norm().max(1.0);
        let t = a
            .clone()
            .svd(true, true)
            .solve(&b, 1e-12 * scale)
            .map_err(|e| e.to_string())?;
        let res = (&a * &t - &b).norm();
        if res > 1e-9 * b.norm() {
            return Err(format!(
                "no vertical cable forces balance the payload (residual {res:.3e} N): its \
                 centre of mass is not above a point the attachments can hold"
            ));
        }
        Self::from_tensions(model, t.as_slice())
    }

    /// A given distribution tᵢ, checked against the static balance to 1e-9 relative.
    pub fn from_tensions(model: &PayloadAssembly, tension: &[f64]) -> Result<Self, String> {
        if tension.len() != model.vehicle_count() {
            return Err(format!(
                "{} tensions for {} vehicles",
                tension.len(),
                model.vehicle_count()
            ));
        }
        let w = model.payload.mass * GRAVITY;
        let mut force = 0.0;
        let mut moment = Vec3::zeros();
        for (c, t) in model.carriers.iter().zip(tension) {
            force += t;
            moment += c.attachment.cross(&Vec3::z()) * *t;
        }
        if (force - w).abs() > 1e-9 * w || moment.norm() > 1e-9 * w {
            return Err(format!(
                "the tensions do not balance the payload: Σtᵢ − m₀g = {:.3e} N, \
                 Σ tᵢρᵢ×e₃ = {moment:?} N m",
                force - w
            ));
        }
        if let Some((i, t)) = tension.iter().enumerate().find(|(_, t)| **t <= 0.0) {
            return Err(format!(
                "cable {i} would have to push on the payload (tension {t:.4} N)"
            ));
        }
        let thrust: Vec<f64> = model
            .carriers
            .iter()
            .zip(tension)
            .map(|(c, t)| c.total_mass() * GRAVITY + t)
            .collect();
        Ok(Self {
            tension: tension.to_vec(),
            force: thrust.iter().map(|f| -Vec3::z() * *f).collect(),
            thrust,
        })
    }
}

/// 𝐌, 𝐆, 𝐁 of Prop. 4.2 (derived, symmetric form) with the first-order forms built on them.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyLinearization {
    /// nᵢ for each vehicle.
    pub links: Vec<usize>,
    /// The equilibrium.
    pub equilibrium: EquilibriumThrust,
    /// Whether a payload rotation is dropped.
    pub free_axis: PayloadFreeAxis,
    /// P ∈ ℝ^{3×k}: η₀ = P 𝐱_η (k = 3, P = I, or k = 2, an orthonormal basis of a⊥).
    pub eta_basis: DMatrix<f64>,
    /// 𝐌 ∈ ℝ^{D×D}, symmetric positive definite.
    pub m: DMatrix<f64>,
    /// 𝐆 ∈ ℝ^{D×D}, symmetric.
    pub g: DMatrix<f64>,
    /// 𝐁 ∈ ℝ^{D×3n}.
    pub b: DMatrix<f64>,
    /// 𝐌⁻¹.
    pub m_inv: DMatrix<f64>,
}

impl AssemblyLinearization {
    /// The full model (all three η₀ components) with the minimum-norm equilibrium.
    pub fn new(model: &PayloadAssembly) -> Result<Self, String> {
        Self::with_equilibrium(
            model,
            EquilibriumThrust::minimum_norm(model)?,
            PayloadFreeAxis::None,
        )
    }

    /// The model on the controllable subspace of a rod-like payload: the rotation about
    /// body axis `axis` dropped (minimum-norm equilibrium).
    pub fn rod(model: &PayloadAssembly, axis: Vec3) -> Result<Self, String> {
        Self::with_equilibrium(
            model,
            EquilibriumThrust::minimum_norm(model)?,
            PayloadFreeAxis::Axis(axis),
        )
    }

    /// The model about a given equilibrium, with or without a dropped payload axis.
    pub fn with_equilibrium(
        model: &PayloadAssembly,
        equilibrium: EquilibriumThrust,
        free_axis: PayloadFreeAxis,
    ) -> Result<Self, String> {
        model.validate().map_err(|e| e.to_string())?;
        let links: Vec<usize> = model.carriers.iter().map(|c| c.cable.len()).collect();
        let nl: usize = links.iter().sum();
        let n = links.len();
        let dim = 6 + 2 * nl;
        let e3 = Vec3::z();
        let e3h = hat(&e3);
        let c = tangent_basis();
        let e3c = e3h * c; // ê₃C
        let mut m = DMatrix::<f64>::zeros(dim, dim);
        let mut g = DMatrix::<f64>::zeros(dim, dim);
        let mut b = DMatrix::<f64>::zeros(dim, 3 * n);
        let put3 = |mat: &mut DMatrix<f64>, r: usize, col: usize, blk: &Mat3| {
            mat.view_mut((r, col), (3, 3)).copy_from(blk);
        };

        let mt = model.total_mass();
        put3(&mut m, 0, 0, &(Mat3::identity() * mt));
        let mut m_x_eta = Mat3::zeros();
        let mut j_bar = model.payload.inertia;
        let mut g_eta = Mat3::zeros();
        let mut off = 6;
        for (i, carrier) in model.carriers.iter().enumerate() {
            let rho = carrier.attachment;
            let rh = hat(&rho);
            let mit = carrier.total_mass();
            m_x_eta -= rh * mit;
            j_bar -= rh * rh * mit;
            let t_i = equilibrium.tension[i];
            g_eta += (sym(&(e3 * rho.transpose())) - Mat3::identity() * rho.z) * t_i;
            // B column block i: x₀ and η₀ rows.
            put3(&mut b, 0, 3 * i, &Mat3::identity());
            put3(&mut b, 3, 3 * i, &rh);
            // M₀ij = mᵢ + Σ_{a<j} m_ia.
            let mut m0 = Vec::with_capacity(carrier.cable.len());
            let mut acc = carrier.quadrotor.mass;
            for l in &carrier.cable {
                m0.push(acc);
                acc += l.mass;
            }
            let f_star = equilibrium.thrust[i];
            let rh_e3c = rh * e3c;
            for (j, lj) in carrier.cable.iter().enumerate() {
                let rj = off + 2 * j;
                let k0 = m0[j] * lj.length;
                let mx = e3c * k0;
                let meta = rh_e3c * k0;
                m.view_mut((0, rj), (3, 2)).copy_from(&mx);
                m.view_mut((rj, 0), (2, 3)).copy_from(&mx.transpose());
                m.view_mut((3, rj), (3, 2)).copy_from(&meta);
                m.view_mut((rj, 3), (2, 3)).copy_from(&meta.transpose());
                for (k, lk) in carrier.cable.iter().enumerate() {
                    let rk = off + 2 * k;
                    let v = m0[j.min(k)] * lj.length * lk.length
                        + if j == k { lj.inertia } else { 0.0 };
                    m[(rj, rk)] = v;
                    m[(rj + 1, rk + 1)] = v;
                }
                let tension = lj.length * (f_star - m0[j] * GRAVITY);
                g[(rj, rj)] = tension;
                g[(rj + 1, rj + 1)] = tension;
                // Virtual work of δuᵢ through ∂xᵢ/∂𝐱_ij = l_ij ê₃C: (l_ij ê₃C)ᵀ = −l_ij Cᵀê₃.
                let bq = -(c.transpose() * e3h) * lj.length;
                b.view_mut((rj, 3 * i), (2, 3)).copy_from(&bq);
            }
            off += 2 * carrier.cable.len();
        }
        put3(&mut m, 0, 3, &m_x_eta);
        put3(&mut m, 3, 0, &m_x_eta.transpose());
        put3(&mut m, 3, 3, &j_bar);
        put3(&mut g, 3, 3, &g_eta);

        // Restriction to the retained coordinates: 𝐱_full = T 𝐱.
        let eta_basis = match free_axis {
            PayloadFreeAxis::None => DMatrix::identity(3, 3),
            PayloadFreeAxis::Axis(a) => {
                let a = a
                    .try_normalize(1e-12)
                    .ok_or("the free payload axis must be non-zero")?;
                let helper = if a.x.abs() < 0.9 {
                    Vec3::x()
                } else {
                    Vec3::y()
                };
                let p1 = a.cross(&helper).normalize();
                let p2 = a.cross(&p1);
                DMatrix::from_columns(&[
                    DVector::from_column_slice(p1.as_slice()),
                    DVector::from_column_slice(p2.as_slice()),
                ])
            }
        };
        let k = eta_basis.ncols();
        let red = dim - 3 + k;
        let mut t = DMatrix::<f64>::zeros(dim, red);
        for r in 0..3 {
            t[(r, r)] = 1.0;
        }
        t.view_mut((3, 3), (3, k)).copy_from(&eta_basis);
        for r in 6..dim {
            t[(r, r - 3 + k)] = 1.0;
        }
        // Symmetric by construction; the products ρ̂ρ̂ and TᵀMT leave round-off asymmetry.
        let m = t.transpose() * &m * &t;
        let m = (&m + m.transpose()) * 0.5;
        let g = t.transpose() * &g * &t;
        let g = (&g + g.transpose()) * 0.5;
        let b = t.transpose() * &b;
        let m_inv = second_order::mass_inverse(&m)
            .ok_or("the linearised mass matrix is not positive definite")?;
        Ok(Self {
            links,
            equilibrium,
            free_axis,
            eta_basis,
            m,
            g,
            b,
            m_inv,
        })
    }

    /// Number of vehicles n.
    pub fn vehicles(&self) -> usize {
        self.links.len()
    }

    /// dim 𝐱 (6 + 2Σnᵢ, or one less with a dropped payload axis).
    pub fn dim(&self) -> usize {
        self.m.nrows()
    }

    /// Number of retained η₀ components (3, or 2 for a rod).
    pub fn eta_dim(&self) -> usize {
        self.eta_basis.ncols()
    }

    /// Index in 𝐱 of the first coordinate of link j of cable i.
    pub fn link_index(&self, i: usize, j: usize) -> usize {
        3 + self.eta_dim() + 2 * (self.links[..i].iter().sum::<usize>() + j)
    }

    /// The open loop ż₁ = A z₁ + B_u δu on z₁ = (𝐱, 𝐱̇): A = [0, I; −𝐌⁻¹𝐆, 0],
    /// B_u = [0; 𝐌⁻¹𝐁] (module `second_order`).
    pub fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        second_order::open_loop(&self.m_inv, &self.g, &self.b)
    }

    /// 𝔸 = [0, I; −𝐌⁻¹(𝐆 + 𝐁K_x), −𝐌⁻¹𝐁K_ẋ]: the closed loop under δu = −K_x𝐱 − K_ẋ𝐱̇.
    pub fn closed_loop(&self, kx: &DMatrix<f64>, kxdot: &DMatrix<f64>) -> DMatrix<f64> {
        second_order::closed_loop(&self.m_inv, &self.g, &self.b, kx, kxdot)
    }

    /// The coordinates (𝐱, 𝐱̇) of a measured state about the payload set point `x0_d`,
    /// as the controller uses them. Each is a smooth function on the configuration
    /// manifold equal to the linearisation's coordinate to first order, and 𝐱̇ is its
    /// exact time derivative (so the D term acts on the rate of the P term's signal):
    ///
    /// * δx₀ = x₀ − x₀d, rate v₀;
    /// * η₀ = ½(R₀ − R₀ᵀ)^∨ (the thesis' e_R₀ with R₀d = I; = log(R₀)^∨ to first order,
    ///   bounded for large tilts), rate ½(tr(R₀)I − R₀ᵀ)Ω₀; for a dropped axis a,
    ///   η₀ = Pᵀ(a × R₀a), rate Pᵀ(a × R₀(Ω₀ × a));
    /// * Cᵀ(e₃ × q_ij) (= Cᵀξ_ij to first order, as in Ch. 3's eq. `delu`), rate
    ///   Cᵀ(e₃ × (ω_ij × q_ij)).
    pub fn coordinates(
        &self,
        state: &AssemblyState,
        x0_d: &Vec3,
    ) -> Result<(DVector<f64>, DVector<f64>), String> {
        let d = self.dim();
        let mut x = DVector::<f64>::zeros(d);
        let mut xd = DVector::<f64>::zeros(d);
        self.coordinates_into(state, x0_d, x.as_mut_slice(), xd.as_mut_slice())?;
        Ok((x, xd))
    }

    /// [`AssemblyLinearization::coordinates`] into `x` and `xd` (D entries each, every
    /// one written).
    pub fn coordinates_into(
        &self,
        state: &AssemblyState,
        x0_d: &Vec3,
        x: &mut [f64],
        xd: &mut [f64],
    ) -> Result<(), String> {
        if state.carriers.len() != self.vehicles()
            || state
                .carriers
                .iter()
                .zip(&self.links)
                .any(|(c, n)| c.links.len() != *n)
        {
            return Err("the measured state does not fit the linearised model".into());
        }
        let d = self.dim();
        assert!(
            x.len() == d && xd.len() == d,
            "coordinates: x, ẋ have {} and {} entries, not {d}",
            x.len(),
            xd.len()
        );
        let p = &state.payload;
        let dx = p.x - x0_d;
        for k in 0..3 {
            x[k] = dx[k];
            xd[k] = p.v[k];
        }
        let (eta, eta_dot) = match self.free_axis {
            PayloadFreeAxis::None => (
                vee(&(p.r - p.r.transpose())) * 0.5,
                (Mat3::identity() * p.r.trace() - p.r.transpose()) * p.omega * 0.5,
            ),
            PayloadFreeAxis::Axis(a) => {
                let a = a.normalize();
                (a.cross(&(p.r * a)), a.cross(&(p.r * p.omega.cross(&a))))
            }
        };
        // Pᵀη, Pᵀη̇: row r of Pᵀ is column r of P, summed in the order of the product
        // Pᵀ · η (its first column's term, then the others added one by one).
        for r in 0..self.eta_dim() {
            let column = self.eta_basis.column(r);
            let (mut er, mut erd) = (column[0] * eta[0], column[0] * eta_dot[0]);
            for c in 1..3 {
                er += column[c] * eta[c];
                erd += column[c] * eta_dot[c];
            }
            x[3 + r] = er;
            xd[3 + r] = erd;
        }
        let e3 = Vec3::z();
        for (i, c) in state.carriers.iter().enumerate() {
            for (j, l) in c.links.iter().enumerate() {
                let r = self.link_index(i, j);
                let v = e3.cross(&l.q);
                let vd = e3.cross(&l.omega.cross(&l.q));
                x[r] = v.x;
                x[r + 1] = v.y;
                xd[r] = vd.x;
                xd[r + 1] = vd.y;
            }
        }
        Ok(())
    }

    /// The 3-vector δuᵢ from the stacked δu.
    pub fn vehicle_force(du: &DVector<f64>, i: usize) -> Vec3 {
        Vec3::new(du[3 * i], du[3 * i + 1], du[3 * i + 2])
    }

    /// The stacked δu ∈ ℝ³ⁿ of per-vehicle forces (the inverse of [`Self::vehicle_force`]).
    pub fn stacked_forces(forces: &[Vec3]) -> DVector<f64> {
        let mut u = DVector::<f64>::zeros(3 * forces.len());
        Self::stack_forces_into(forces, u.as_mut_slice());
        u
    }

    /// [`Self::stacked_forces`] into `u` (3n entries).
    pub fn stack_forces_into(forces: &[Vec3], u: &mut [f64]) {
        assert_eq!(u.len(), 3 * forces.len(), "stacked forces: 3n entries");
        for (s, f) in u.chunks_exact_mut(3).zip(forces) {
            s.copy_from_slice(f.as_slice());
        }
    }
}

/// The printed 𝐆_Ω₀Ω₀ = Σ (m₀/n) g ρ̂ᵢê₃ of Prop. 4.2, for comparison with the derived
/// 𝐆_ηη (tests and docs).
pub fn printed_g_eta(model: &PayloadAssembly) -> Matrix3<f64> {
    let n = model.vehicle_count() as f64;
    model
        .carriers
        .iter()
        .map(|c| hat(&c.attachment) * hat(&Vec3::z()) * (model.payload.mass / n * GRAVITY))
        .sum()
}
