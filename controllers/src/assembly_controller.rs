//! The Ch. 4 controller of Prop. 4.3 for n quadrotors on flexible cables carrying one
//! rigid payload, as an [`ControlLaw`].
//!
//! With (𝐱, 𝐱̇) the coordinates of [`AssemblyLinearization::coordinates`] about x₀d:
//!
//! * Aᵢ = uᵢ* − K_x,i𝐱 − K_ẋ,i𝐱̇ − k_z sat_σ(eᵤ,ᵢ) (eq. `Ai`; the last term only with the
//!   integral, [`AssemblyIntegral`]);
//! * b₃ᵢ = −Aᵢ/‖Aᵢ‖, R_ic from b₁ᵢ by the projection of §4.3, fᵢ = −Aᵢ·Rᵢe₃ (eq. `fi`);
//! * Mᵢ = −k_R e_Rᵢ − k_Ω e_Ωᵢ − k_I e_Iᵢ + (RᵢᵀR_icΩ_ic)^∧JᵢRᵢᵀR_icΩ_ic + JᵢRᵢᵀR_icΩ̇_ic
//!   (eq. `Mi`, the Ch. 2 feed-forward as printed), ė_Iᵢ = e_Ωᵢ + c₂e_Rᵢ (Ch. 3's
//!   eq. `integralterm`, per vehicle; k_I = 0 without the integral).
//!
//! **Ω_ic, Ω̇_ic.** R_ic depends on Aᵢ, so Ω_ic needs Ȧᵢ (𝐱̈) and Ω̇_ic needs Äᵢ (𝐱⃛). Both
//! are predicted from the linearised model with the thrust actually commanded,
//! 𝐱̈ = 𝐌⁻¹(𝐁δu + d̂ − 𝐆𝐱), δuᵢ = −fᵢRᵢe₃ − uᵢ*, and 𝐱⃛ = 𝐌⁻¹(𝐁δu̇ − 𝐆𝐱̇),
//! δu̇ᵢ = −ḟᵢRᵢe₃ − fᵢRᵢΩ̂ᵢe₃, ḟᵢ = −Ȧᵢ·Rᵢe₃ − Aᵢ·RᵢΩ̂ᵢe₃. d̂ is the generalised force the
//! linear model misses (external forces and every nonlinear term), estimated as the
//! residual of the linear model's generalised momentum 𝐩 = 𝐌𝐱̇ over the last step:
//! d̂_raw = (𝐩_k − 𝐩_{k−1})/Δt − (𝐁δū − 𝐆𝐱̄), δū with fᵢ,k−1 and the mean of Rᵢe₃ at both
//! ends, 𝐱̄ the mean of 𝐱, then a first-order filter of time constant τ. This generalises
//! Ch. 3's momentum estimate (whose exact nonlinear momentum has no counterpart in all D
//! coordinates): at any equilibrium 𝐩 is constant, so d̂ = 𝐆𝐱 − 𝐁δu exactly and the
//! prediction is 𝐱̈ = 0, Ȧ = 0, Ω_c = 0, whatever the disturbance and integral states — the
//! bias Ch. 3 found in the plain linear prediction cannot arise. Away from equilibria d̂
//! lags by about τ, and the attitude feedback absorbs the difference. d̂ is held constant
//! for 𝐱⃛.
//!
//! **In 𝐌⁻¹ coordinates.** Every prediction needs d̂ only as 𝐌⁻¹d̂, and 𝐌⁻¹𝐩 = 𝐱̇, so the
//! estimate is kept as ê = 𝐌⁻¹d̂, formed from ê_raw = (𝐱̇_k − 𝐱̇_{k−1})/Δt −
//! (𝐌⁻¹𝐁δū − ½(𝐌⁻¹𝐆𝐱_k + 𝐌⁻¹𝐆𝐱_{k−1})) with 𝐌⁻¹𝐁 and 𝐌⁻¹𝐆 formed once, and filtered
//! the same way (the filter is linear, so ê is 𝐌⁻¹ of the d̂ above): then
//! 𝐱̈ = 𝐌⁻¹𝐁δu + ê − 𝐌⁻¹𝐆𝐱 and 𝐱⃛ = 𝐌⁻¹𝐁δu̇ − 𝐌⁻¹𝐆𝐱̇. The same algebra, with 9.2k
//! multiply-adds a step instead of 17.7k for the 4 × 5-link box (D = 46): no product
//! with 𝐌, one with 𝐌⁻¹𝐆 per 𝐱 instead of 𝐆 twice and 𝐌⁻¹ once.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use slung_geometry::{ErrorWeight, Mat3, Vec3};
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyState, Input};

use crate::assembly_gains::{AssemblyDesign, AssemblyGains, AssemblyIntegral, AssemblyLqrScales};
use crate::assembly_linearization::{AssemblyLinearization, PayloadFreeAxis};
use crate::attitude::{attitude_moment, AttitudeGains, Feedforward};
use crate::attitude_command::{attitude_from_thrust, Jet};
use crate::geometric::heading_jet;
use crate::law::{ControlLaw, LawOutput};
use crate::mat_vec::mat_vec_into;
use crate::reference::{FixedHeading, HeadingReference};
use crate::saturation::{advance_integral_into, sat};
use crate::scratch::carve;
use crate::{AssemblyDiagnostics, VehicleDiagnostics};
use crate::{ControlError, Gain};

/// The per-vehicle attitude loop (the same gains for every vehicle, as eq. `Mi` prints).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyAttitudeGains {
    /// k_R, N m.
    pub k_r: Gain,
    /// k_Ω, N m s.
    pub k_omega: Gain,
    /// k_I, N m/(rad s); 0 switches the attitude integral off.
    pub k_i: f64,
    /// c₂ of ė_I = e_Ω + c₂e_R.
    pub c2: f64,
}

impl Default for AssemblyAttitudeGains {
    /// k_R = 2.0 N m, k_Ω = 0.25 N m s, k_I = 4.5, c₂ = 0.7 (no Ch. 4 gains are printed).
    /// For the §4.5 vehicles, J = diag(0.557, 0.557, 1.05)·10⁻² kg m², that is a roll/pitch
    /// loop of √(k_R/J) = 19 rad/s with damping ratio 1.2. The §3.5 gains (k_R = 0.65,
    /// k_Ω = 0.11: 10.8 rad/s) carry the first box case, the rod, and the tilted box with
    /// cables curled by 0.1 rad per link, but lose the tilted box at 0.2 rad per link
    /// (diverged at 1.7 s; these gains: converged, docs §8.6). c₂ is §3.5's; k_I is
    /// §3.5's 1.5 scaled with k_R, so that the attitude integral settles at §3.5's rate
    /// ≈ c₂k_I/k_R = 1.6 s⁻¹ (with k_I = 1.5 it is 0.5 s⁻¹, and the rod run of the tests
    /// was still 0.9 mm off at 20 s).
    fn default() -> Self {
        Self {
            k_r: Gain::scalar(2.0),
            k_omega: Gain::scalar(0.25),
            k_i: 4.5,
            c2: 0.7,
        }
    }
}

/// How 𝐱̈ is predicted for Ȧᵢ, Ω_ic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AssemblyPrediction {
    /// 𝐱̈ = 𝐌⁻¹(𝐁δu + d̂ − 𝐆𝐱) with the generalised-momentum residual d̂ (module docs),
    /// filtered with time constant τ ≥ 0 s (0: no filter). Default, τ = 0.02 s.
    MomentumResidual {
        /// τ, s.
        tau: f64,
    },
    /// d̂ = 0: the bare linear model (biased at rest under a disturbance; kept for
    /// comparison).
    LinearModel,
}

impl Default for AssemblyPrediction {
    fn default() -> Self {
        AssemblyPrediction::MomentumResidual { tau: 0.02 }
    }
}

/// The previous step as the residual estimator needs it (in 𝐌⁻¹ coordinates: module
/// docs).
#[derive(Debug, PartialEq)]
pub struct ResidualSample {
    /// t, s.
    pub t: f64,
    /// 𝐱̇ = 𝐌⁻¹𝐩.
    pub x_dot: DVector<f64>,
    /// 𝐌⁻¹𝐆𝐱.
    pub minv_g_x: DVector<f64>,
    /// fᵢ commanded at t (held until the next step), N.
    pub f: Vec<f64>,
    /// Rᵢe₃ at t.
    pub b3: Vec<Vec3>,
    /// ê = 𝐌⁻¹d̂ at t.
    pub minv_d_hat: DVector<f64>,
}

impl Clone for ResidualSample {
    fn clone(&self) -> Self {
        Self {
            t: self.t,
            x_dot: self.x_dot.clone(),
            minv_g_x: self.minv_g_x.clone(),
            f: self.f.clone(),
            b3: self.b3.clone(),
            minv_d_hat: self.minv_d_hat.clone(),
        }
    }

    /// Into the vectors already there (the controller's own state, advanced every step).
    fn clone_from(&mut self, source: &Self) {
        self.t = source.t;
        self.x_dot.clone_from(&source.x_dot);
        self.minv_g_x.clone_from(&source.minv_g_x);
        self.f.clone_from(&source.f);
        self.b3.clone_from(&source.b3);
        self.minv_d_hat.clone_from(&source.minv_d_hat);
    }
}

/// Own state: eᵤ ∈ ℝ³ⁿ, e_Iᵢ, and the last residual sample (a discrete update, copied
/// through the rate).
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyControllerState {
    /// eᵤ = ∫Lz₁ dt, N s.
    pub e_u: DVector<f64>,
    /// e_Iᵢ = ∫e_Ωᵢ + c₂e_Rᵢ dt.
    pub e_i: Vec<Vec3>,
    /// The sample of the previous step.
    pub sample: Option<ResidualSample>,
}

/// The Ch. 4 controller (parameters only).
#[derive(Clone, Debug)]
pub struct PayloadAssemblyController {
    /// Name for reports.
    pub name: String,
    /// 𝐌, 𝐆, 𝐁, uᵢ*.
    pub lin: AssemblyLinearization,
    /// Jᵢ, kg m².
    pub inertia: Vec<Mat3>,
    /// x₀d, m.
    pub x0_d: Vec3,
    /// b₁ᵢ(t) per vehicle.
    pub headings: Vec<Arc<dyn HeadingReference>>,
    /// K_x, K_ẋ.
    pub gains: AssemblyGains,
    /// The saturated position integral; `None` switches it off.
    pub integral: Option<AssemblyIntegral>,
    /// k_R, k_Ω, k_I, c₂.
    pub attitude: AssemblyAttitudeGains,
    /// How 𝐱̈ is predicted.
    pub prediction: AssemblyPrediction,
    /// 𝐌⁻¹𝐁 and 𝐌⁻¹𝐆 of `lin`, formed once (module docs).
    minv_b: DMatrix<f64>,
    minv_g: DMatrix<f64>,
}

impl PayloadAssemblyController {
    /// A controller from its parts; checks that they fit together.
    pub fn new(
        model: &PayloadAssembly,
        lin: AssemblyLinearization,
        x0_d: Vec3,
        gains: AssemblyGains,
        integral: Option<AssemblyIntegral>,
        attitude: AssemblyAttitudeGains,
    ) -> Result<Self, String> {
        let d = lin.dim();
        let m = 3 * lin.vehicles();
        if model.vehicle_count() != lin.vehicles() {
            return Err("the linearisation is of another model".into());
        }
        if gains.kx.shape() != (m, d) || gains.kxdot.shape() != (m, d) {
            return Err(format!(
                "gains are {:?}, {:?}; this model needs {m}×{d}",
                gains.kx.shape(),
                gains.kxdot.shape()
            ));
        }
        if let Some(i) = &integral {
            if i.l.shape() != (m, 2 * d) || i.sigma.is_nan() || i.sigma <= 0.0 {
                return Err("the integral term does not fit this model".into());
            }
        }
        let heading: Arc<dyn HeadingReference> = Arc::new(FixedHeading(Vec3::x()));
        let minv_b = &lin.m_inv * &lin.b;
        let minv_g = &lin.m_inv * &lin.g;
        Ok(Self {
            minv_b,
            minv_g,
            name: if integral.is_some() {
                "assembly-integral".into()
            } else {
                "assembly".into()
            },
            inertia: model.carriers.iter().map(|c| c.quadrotor.inertia).collect(),
            headings: vec![heading; lin.vehicles()],
            lin,
            x0_d,
            gains,
            integral,
            attitude,
            prediction: AssemblyPrediction::default(),
        })
    }

    /// The controller for any assembly: the linearisation about x₀d with the
    /// minimum-norm equilibrium (dropping the payload rotation about `free_axis`, for a
    /// rod), LQR gains with `scales`, and, when `integral`, the position integral
    /// ([`AssemblyIntegral::from_lqr`], k_z by [`AssemblyIntegral::best_gain`], σ = 1 N s)
    /// with the attitude integral of `attitude`; without it k_I is set to 0.
    pub fn design(
        model: &PayloadAssembly,
        free_axis: PayloadFreeAxis,
        x0_d: Vec3,
        scales: &AssemblyLqrScales,
        attitude: AssemblyAttitudeGains,
        integral: bool,
    ) -> Result<Self, String> {
        Self::design_with_k_z(model, free_axis, x0_d, scales, attitude, integral, None)
    }

    /// [`design`](Self::design) with k_z given (`Some`) instead of searched for.
    pub fn design_with_k_z(
        model: &PayloadAssembly,
        free_axis: PayloadFreeAxis,
        x0_d: Vec3,
        scales: &AssemblyLqrScales,
        mut attitude: AssemblyAttitudeGains,
        integral: bool,
        k_z: Option<f64>,
    ) -> Result<Self, String> {
        let lin = AssemblyLinearization::with_equilibrium(
            model,
            crate::assembly_linearization::EquilibriumThrust::minimum_norm(model)?,
            free_axis,
        )?;
        let design: AssemblyDesign = AssemblyGains::lqr(&lin, scales).map_err(|e| e.to_string())?;
        let int = if integral {
            let mut i =
                AssemblyIntegral::from_lqr(&lin, &design, 1.0, 1.0).map_err(|e| e.to_string())?;
            i.k_z = match k_z {
                Some(k) => k,
                None => i.best_gain(&lin, &design.gains)?,
            };
            Some(i)
        } else {
            attitude.k_i = 0.0;
            None
        };
        Self::new(model, lin, x0_d, design.gains, int, attitude)
    }
}

impl ControlLaw for PayloadAssemblyController {
    type Own = AssemblyControllerState;
    type Rate = AssemblyControllerState;
    type Diagnostics = AssemblyDiagnostics;
    type Measured = AssemblyState;

    fn name(&self) -> &str {
        &self.name
    }

    fn initial_state(&self) -> AssemblyControllerState {
        AssemblyControllerState {
            e_u: DVector::zeros(3 * self.lin.vehicles()),
            e_i: vec![Vec3::zeros(); self.lin.vehicles()],
            sample: None,
        }
    }

    fn evaluate(
        &self,
        own: &AssemblyControllerState,
        measured: &AssemblyState,
    ) -> Result<LawOutput<AssemblyControllerState, AssemblyDiagnostics>, ControlError> {
        let t = measured.t;
        let n = self.lin.vehicles();
        let d = self.lin.dim();
        let m = 3 * n;
        // One scratch for the evaluation's vectors (one allocation, where each product,
        // sum and difference allocated its own): [𝐱 | 𝐱̇ | 𝐱̈] side by side, so z₁ = (𝐱, 𝐱̇)
        // and ż₁ = (𝐱̇, 𝐱̈) are slices of it; then 𝐱⃛, two D-vectors of products, and the
        // 3n-vectors. The vectors the rate keeps are its own.
        let lengths = [3 * d, d, d, d, m, m, m, m, m, m, m, m, n];
        let mut scratch = vec![0.0; lengths.iter().sum()];
        let [jets, x_ddd, prod_d, prod_d2, sat_e, mask, e_ddot, pd, prod_m, forces, sat1, sat2, f_dot] =
            carve(&mut scratch, lengths);
        {
            let (x, rest) = jets.split_at_mut(d);
            self.lin
                .coordinates_into(measured, &self.x0_d, x, &mut rest[..d])
                .map_err(|e| self.fail(t, e))?;
        }
        let e3 = Vec3::z();
        let u_star = &self.lin.equilibrium.force;
        let at = |v: &[f64], i: usize| Vec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        // y = A x + B w (both products, then their sum), into `y`, with `tmp` for B w.
        let sum_of_products = |a: &DMatrix<f64>,
                               x: &[f64],
                               b: &DMatrix<f64>,
                               w: &[f64],
                               y: &mut [f64],
                               tmp: &mut [f64]| {
            mat_vec_into(a, x, y);
            mat_vec_into(b, w, tmp);
            for (y, t) in y.iter_mut().zip(tmp.iter()) {
                *y += t;
            }
        };
        // 𝐌⁻¹𝐁 δu for per-vehicle forces δu, into `y` (`stacked` holds δu stacked).
        let minv_b = |du: &[Vec3], stacked: &mut [f64], y: &mut [f64]| {
            AssemblyLinearization::stack_forces_into(du, stacked);
            mat_vec_into(&self.minv_b, stacked, y);
        };

        // Integral term, its rate and the saturation mask.
        let mut e_dot = DVector::<f64>::zeros(m);
        if let Some(i) = &self.integral {
            mat_vec_into(&i.l, &jets[..2 * d], e_dot.as_mut_slice());
            for ((s, k), v) in sat_e
                .iter_mut()
                .zip(mask.iter_mut())
                .zip(own.e_u.as_slice())
            {
                *s = sat(*v, i.sigma) * i.k_z;
                *k = if v.abs() < i.sigma { i.k_z } else { 0.0 };
            }
        }

        // Aᵢ and fᵢ.
        let (x, rest) = jets.split_at(d);
        let xd_slice = &rest[..d];
        sum_of_products(&self.gains.kx, x, &self.gains.kxdot, xd_slice, pd, prod_m);
        let b3: Vec<Vec3> = measured
            .carriers
            .iter()
            .map(|c| c.r.column(2).into())
            .collect();
        let mut vectors = vec![Vec3::zeros(); 5 * n];
        let [b3_dot, a0, a1, du, du_other] = carve(&mut vectors, [n; 5]);
        for (bd, c) in b3_dot.iter_mut().zip(&measured.carriers) {
            *bd = c.r * c.omega.cross(&e3);
        }
        for i in 0..n {
            a0[i] = u_star[i] - at(pd, i) - at(sat_e, i);
        }
        let f: Vec<f64> = (0..n).map(|i| -a0[i].dot(&b3[i])).collect();

        // 𝐱̈ predicted with the residual estimate ê = 𝐌⁻¹d̂ (module docs).
        let mut minv_g_x = DVector::<f64>::zeros(d);
        mat_vec_into(&self.minv_g, x, minv_g_x.as_mut_slice());
        for i in 0..n {
            du[i] = -b3[i] * f[i] - u_star[i];
        }
        let minv_d_hat = match self.prediction {
            AssemblyPrediction::LinearModel => DVector::zeros(d),
            AssemblyPrediction::MomentumResidual { tau } => match &own.sample {
                Some(prev) if t > prev.t => {
                    let h = t - prev.t;
                    for i in 0..n {
                        du_other[i] = -(prev.b3[i] + b3[i]) * (0.5 * prev.f[i]) - u_star[i];
                    }
                    minv_b(du_other, forces, prod_d);
                    let alpha = if tau > 0.0 { (h / tau).min(1.0) } else { 1.0 };
                    // 𝐌⁻¹ of (𝐩_k − 𝐩_{k−1})/Δt − (𝐁δū − 𝐆𝐱̄), 𝐱̄ the mean of 𝐱, filtered.
                    let mut hat = DVector::<f64>::zeros(d);
                    for k in 0..d {
                        let minv_g_x_bar = (minv_g_x[k] + prev.minv_g_x[k]) * 0.5;
                        let raw = (xd_slice[k] - prev.x_dot[k]) / h - (prod_d[k] - minv_g_x_bar);
                        hat[k] = prev.minv_d_hat[k] + (raw - prev.minv_d_hat[k]) * alpha;
                    }
                    hat
                }
                Some(prev) => prev.minv_d_hat.clone(),
                None => DVector::zeros(d),
            },
        };
        minv_b(du, forces, prod_d);
        {
            let (_, rest) = jets.split_at_mut(2 * d);
            for (k, x_dd) in rest.iter_mut().enumerate() {
                *x_dd = prod_d[k] + minv_d_hat[k] - minv_g_x[k];
            }
        }
        if let Some(i) = &self.integral {
            mat_vec_into(&i.l, &jets[d..], e_ddot);
        }

        // Ȧᵢ, then ḟᵢ, δu̇ᵢ, 𝐱⃛ and Äᵢ.
        let (xd_slice, x_dd) = jets[d..].split_at(d);
        // pd1 = K_x 𝐱̇ + K_ẋ 𝐱̈ into `pd` (A₀'s no longer needed).
        sum_of_products(
            &self.gains.kx,
            xd_slice,
            &self.gains.kxdot,
            x_dd,
            pd,
            prod_m,
        );
        for ((s, e), k) in sat1.iter_mut().zip(e_dot.as_slice()).zip(mask.iter()) {
            *s = e * k;
        }
        for i in 0..n {
            a1[i] = -at(pd, i) - at(sat1, i);
            f_dot[i] = -a1[i].dot(&b3[i]) - a0[i].dot(&b3_dot[i]);
            du_other[i] = -b3[i] * f_dot[i] - b3_dot[i] * f[i];
        }
        minv_b(du_other, forces, prod_d);
        mat_vec_into(&self.minv_g, xd_slice, prod_d2);
        for ((y, b), g) in x_ddd.iter_mut().zip(prod_d.iter()).zip(prod_d2.iter()) {
            *y = b - g;
        }
        // pd2 = K_x 𝐱̈ + K_ẋ 𝐱⃛ into `pd`.
        sum_of_products(&self.gains.kx, x_dd, &self.gains.kxdot, x_ddd, pd, prod_m);
        for ((s, e), k) in sat2.iter_mut().zip(e_ddot.iter()).zip(mask.iter()) {
            *s = e * k;
        }
        let gains = AttitudeGains {
            k_r: self.attitude.k_r,
            k_omega: self.attitude.k_omega,
            weight: ErrorWeight::default(),
        };
        let mut inputs = Vec::with_capacity(n);
        let mut vehicles = Vec::with_capacity(n);
        let mut e_i_dot = Vec::with_capacity(n);
        for i in 0..n {
            let a2 = -at(pd, i) - at(sat2, i);
            let a = Jet::new(a0[i], a1[i], a2);
            let h = self.headings[i].sample(t);
            let cmd = attitude_from_thrust(&a, &heading_jet(&h))
                .map_err(|e| self.fail(t, format!("vehicle {i}: {e}")))?;
            let c = &measured.carriers[i];
            let att = attitude_moment(
                &gains,
                Feedforward::Ch2,
                &self.inertia[i],
                &cmd,
                &c.r,
                &c.omega,
                &(own.e_i[i] * self.attitude.k_i),
            );
            e_i_dot.push(if self.attitude.k_i != 0.0 {
                att.error.e_omega + att.error.e_r * self.attitude.c2
            } else {
                Vec3::zeros()
            });
            inputs.push(Input {
                f: f[i],
                moment: att.moment,
            });
            vehicles.push(VehicleDiagnostics {
                attitude: att.error,
                r_c: cmd.r,
                omega_c: cmd.omega,
                omega_c_dot: cmd.omega_dot,
                a: a0[i],
                f: f[i],
            });
        }
        // This step's sample for the next one's residual, from the vectors themselves.
        let sample = match self.prediction {
            AssemblyPrediction::LinearModel => None,
            AssemblyPrediction::MomentumResidual { .. } => Some(ResidualSample {
                t,
                x_dot: DVector::from_column_slice(xd_slice),
                minv_g_x,
                f,
                b3,
                minv_d_hat,
            }),
        };

        let pl = &measured.payload;
        let psi0 = match self.lin.free_axis {
            PayloadFreeAxis::None => 0.5 * (Mat3::identity() - pl.r).trace(),
            PayloadFreeAxis::Axis(a) => {
                let a = a.normalize();
                1.0 - a.dot(&(pl.r * a))
            }
        };
        let (mut e_q, mut e_omega) = (0.0, 0.0);
        for c in &measured.carriers {
            for l in &c.links {
                e_q += (l.q - e3).norm();
                e_omega += l.omega.norm();
            }
        }
        Ok(LawOutput {
            inputs,
            rate: AssemblyControllerState {
                e_u: e_dot,
                e_i: e_i_dot,
                sample,
            },
            diagnostics: AssemblyDiagnostics {
                e_x0: pl.x - self.x0_d,
                e_v0: pl.v,
                psi0,
                omega0: pl.omega,
                e_q,
                e_omega,
                vehicles,
            },
        })
    }

    fn advance_into(
        &self,
        own: &AssemblyControllerState,
        rate: &AssemblyControllerState,
        dt: f64,
        next: &mut AssemblyControllerState,
    ) {
        let anti_windup = self.integral.as_ref().filter(|i| i.anti_windup);
        let sigma = anti_windup.map(|i| i.sigma);
        advance_integral_into(&own.e_u, &rate.e_u, dt, sigma, &mut next.e_u);
        next.e_i.clear();
        next.e_i
            .extend(own.e_i.iter().zip(&rate.e_i).map(|(e, r)| e + r * dt));
        next.sample.clone_from(&rate.sample);
    }
}
