//! The flexible-cable controller of thesis Ch. 3 (§3.4, eqs. `A`, `exterm`, `b3c`, `fi`,
//! `Mi`, `integralterm`) for any number of links, as a [`ControlLaw`].
//!
//! With z₁ = (𝐱, 𝐱̇) the coordinates of [`CableLinearization::coordinates`]:
//!
//! * A = −K_x𝐱 − K_ẋ𝐱̇ − K_z sat_σ(e_𝐱) − M₀₀ g e₃ (the print has + M₀₀ g e₃: with it the
//!   hover command would be b₃c = −e₃, upside down, and f = −M₀₀g; see docs §4.1);
//! * ė_𝐱 = (P𝔹)ᵀ z₁ (eq. `exterm`), P the solution of 𝔸ᵀP + P𝔸 = −Q;
//! * b₃c = −A/‖A‖, b₁c from the projection of b₁d, f = −A·Re₃;
//! * M = −k_R e_R − k_Ω e_Ω − k_I e_I + Ω×JΩ − J(Ω̂RᵀR_cΩ_c − RᵀR_cΩ̇_c) (eq. `Mi`, G = I);
//! * ė_I = e_Ω + c₂ e_R (eq. `integralterm`).
//!
//! **Ω_c, Ω̇_c.** Ȧ, Ä need 𝐱̈ and 𝐱⃛. The controller has only the linearised model, so it
//! predicts them with it (the same model its gains come from): 𝐱̈ = 𝐌⁻¹(𝐁 δu − 𝐆𝐱) with
//! the thrust actually commanded, δu = −fRe₃ + M₀₀ g e₃ + K_z sat_σ(e_𝐱) (the last term
//! is the controller's estimate of Δ_x), and 𝐱⃛ = 𝐌⁻¹(𝐁 δu̇ − 𝐆𝐱̇) with
//! δu̇ = −ḟRe₃ − fRΩ̂e₃ + K_z d/dt sat_σ(e_𝐱), ḟ = −Ȧ·Re₃ − A·RΩ̂e₃. The prediction is
//! exact to first order about the hanging equilibrium; far from it Ω_c is only a
//! feed-forward and the attitude feedback absorbs the difference.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use slung_geometry::{ErrorWeight, Mat3, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Input, State};

use crate::attitude::{attitude_moment, AttitudeGains, Feedforward};
use crate::attitude_command::{attitude_from_thrust, Jet};
use crate::cable_gains::{block_gain, CableGains, LinkBlock, LqrWeights};
use crate::gain_design::{is_hurwitz, lyapunov, spectral_abscissa, DesignError};
use crate::geometric::heading_jet;
use crate::law::{ControlLaw, Diagnostics, LawOutput};
use crate::linearization::CableLinearization;
use crate::reference::{FixedHeading, HeadingReference};
use crate::{ControlError, Gain};

/// The attitude loop of eq. `Mi` with the integral of eq. `integralterm`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableAttitudeGains {
    /// k_R, N m.
    pub k_r: Gain,
    /// k_Ω, N m s.
    pub k_omega: Gain,
    /// k_I, N m / (rad s) (0 switches the attitude integral off).
    pub k_i: f64,
    /// c₂.
    pub c2: f64,
}

/// The saturated integral term of eqs. `A`, `exterm`.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionIntegral {
    /// K_z ∈ ℝ^{3×(3+2n)}.
    pub k_z: DMatrix<f64>,
    /// σ of sat_σ.
    pub sigma: f64,
    /// Q of 𝔸ᵀP + P𝔸 = −Q.
    pub q: DMatrix<f64>,
    /// P.
    pub p: DMatrix<f64>,
    /// (P𝔹)ᵀ ∈ ℝ^{(3+2n)×(6+4n)}.
    pub pb_t: DMatrix<f64>,
    /// Clamp the integrator state itself to [−σ, σ] (anti-windup). The print integrates
    /// e_𝐱 without bound and saturates only its output, so after a large transient the
    /// output stays pinned at ±k_zσ until e_𝐱 unwinds (docs §4.4). Default true.
    pub anti_windup: bool,
}

impl PositionIntegral {
    /// The integral term for gains `gains` on `lin`: K_z = [k_z I₃, 0, …, 0] (the proof's
    /// potential ∫(𝐁K_z sat(μ) − 𝐁Δ_x)·dμ exists only when 𝐁K_z sat is a gradient, i.e.
    /// without link blocks), saturation level σ, and Q (I when `None`).
    pub fn design(
        lin: &CableLinearization,
        gains: &CableGains,
        k_z: f64,
        sigma: f64,
        q: Option<DMatrix<f64>>,
    ) -> Result<Self, DesignError> {
        let a = gains.closed_loop(lin);
        if !is_hurwitz(&a) {
            return Err(DesignError::NotStabilizable(format!(
                "the closed loop 𝔸 is not Hurwitz (max Re λ = {:.4}); no P exists",
                spectral_abscissa(&a)
            )));
        }
        let d2 = a.nrows();
        let q = q.unwrap_or_else(|| DMatrix::identity(d2, d2));
        let p = lyapunov(&a, &q)?;
        let pb_t = (&p * lin.force_input()).transpose();
        Ok(Self {
            k_z: block_gain(k_z, &vec![0.0; lin.n], LinkBlock::Printed),
            sigma,
            q,
            p,
            pb_t,
            anti_windup: true,
        })
    }
}

/// Own state of [`FlexibleCableController`]: e_𝐱 ∈ ℝ^{3+2n} and e_I ∈ ℝ³.
#[derive(Clone, Debug, PartialEq)]
pub struct CableState {
    /// e_𝐱 = ∫(P𝔹)ᵀz₁ dt.
    pub e_x: DVector<f64>,
    /// e_I = ∫ e_Ω + c₂e_R dt.
    pub e_i: Vec3,
}

/// The Ch. 3 controller (parameters only).
#[derive(Clone, Debug)]
pub struct FlexibleCableController {
    /// Name for reports.
    pub name: String,
    /// 𝐌, 𝐆, 𝐁 of the vehicle.
    pub lin: CableLinearization,
    /// J, kg m².
    pub inertia: Mat3,
    /// x_d, m (a fixed hover point: the linearisation is about it).
    pub x_d: Vec3,
    /// b₁d(t).
    pub heading: Arc<dyn HeadingReference>,
    /// K_x, K_ẋ.
    pub gains: CableGains,
    /// The saturated position integral; `None` switches it off.
    pub integral: Option<PositionIntegral>,
    /// k_R, k_Ω, k_I, c₂.
    pub attitude: CableAttitudeGains,
}

fn sat(v: f64, s: f64) -> f64 {
    v.clamp(-s, s)
}

impl FlexibleCableController {
    /// A controller for `model` hovering at `x_d`, with heading b₁d = e₁.
    pub fn new(
        model: &VehicleModel,
        x_d: Vec3,
        gains: CableGains,
        integral: Option<PositionIntegral>,
        attitude: CableAttitudeGains,
    ) -> Result<Self, String> {
        let lin = CableLinearization::new(model);
        let d = lin.dim();
        if gains.kx.shape() != (3, d) || gains.kxdot.shape() != (3, d) {
            return Err(format!(
                "gains are {:?} and {:?}; a {}-link cable needs 3×{d}",
                gains.kx.shape(),
                gains.kxdot.shape(),
                lin.n
            ));
        }
        if let Some(i) = &integral {
            if i.k_z.shape() != (3, d)
                || i.pb_t.shape() != (d, 2 * d)
                || i.sigma.is_nan()
                || i.sigma <= 0.0
            {
                return Err("the integral term does not fit this model".into());
            }
        }
        Ok(Self {
            name: "flexible-cable".into(),
            lin,
            inertia: model.quadrotor.inertia,
            x_d,
            heading: Arc::new(FixedHeading(Vec3::x())),
            gains,
            integral,
            attitude,
        })
    }

    /// The §3.5 controller: the printed gains under the reading of their link blocks that
    /// is Hurwitz ([`LinkBlock::AlongDeflection`], docs §4.3), k_R = 0.65, k_Ω = 0.11, c₂ = 0.7,
    /// and, when `with_integral`, k_I = 1.5 and the position integral with k_z, σ (not
    /// printed in the thesis) and Q = I. Without it, k_I = 0 and no e_𝐱.
    pub fn thesis_ch3(
        model: &VehicleModel,
        with_integral: Option<(f64, f64)>,
    ) -> Result<Self, String> {
        let lin = CableLinearization::new(model);
        if lin.n != 5 {
            return Err(format!(
                "the §3.5 gains are for 5 links, the model has {}",
                lin.n
            ));
        }
        let gains = CableGains::thesis_ch3(LinkBlock::AlongDeflection);
        let integral = match with_integral {
            Some((k_z, sigma)) => Some(
                PositionIntegral::design(&lin, &gains, k_z, sigma, None)
                    .map_err(|e| e.to_string())?,
            ),
            None => None,
        };
        let attitude = CableAttitudeGains {
            k_r: Gain::scalar(0.65),
            k_omega: Gain::scalar(0.11),
            k_i: if with_integral.is_some() { 1.5 } else { 0.0 },
            c2: 0.7,
        };
        let mut c = Self::new(model, Vec3::zeros(), gains, integral, attitude)?;
        c.name = if with_integral.is_some() {
            "flexible-cable-integral".into()
        } else {
            "flexible-cable".into()
        };
        Ok(c)
    }

    /// A controller for any vehicle: K_x, K_ẋ by LQR on its linearisation with `weights`
    /// ([`LqrWeights::default`] documents the default Q, R), the position integral with
    /// (k_z, σ) and Q = I when given, and the attitude gains `attitude`.
    pub fn lqr(
        model: &VehicleModel,
        x_d: Vec3,
        weights: &LqrWeights,
        integral: Option<(f64, f64)>,
        attitude: CableAttitudeGains,
    ) -> Result<Self, String> {
        let lin = CableLinearization::new(model);
        let (gains, _) = CableGains::lqr(&lin, weights).map_err(|e| e.to_string())?;
        let integral = match integral {
            Some((k_z, sigma)) => Some(
                PositionIntegral::design(&lin, &gains, k_z, sigma, None)
                    .map_err(|e| e.to_string())?,
            ),
            None => None,
        };
        let mut c = Self::new(model, x_d, gains, integral, attitude)?;
        c.name = "flexible-cable-lqr".into();
        Ok(c)
    }

    fn fail(&self, t: f64, problem: String) -> ControlError {
        ControlError::Failed {
            name: self.name.clone(),
            t,
            problem,
        }
    }
}

impl ControlLaw for FlexibleCableController {
    type Own = CableState;
    type Rate = CableState;

    fn name(&self) -> &str {
        &self.name
    }

    fn initial_state(&self) -> CableState {
        CableState {
            e_x: DVector::zeros(self.lin.dim()),
            e_i: Vec3::zeros(),
        }
    }

    fn evaluate(
        &self,
        own: &CableState,
        measured: &State,
    ) -> Result<LawOutput<CableState>, ControlError> {
        let t = measured.t;
        if measured.links.len() != self.lin.n {
            return Err(self.fail(
                t,
                format!(
                    "{} links measured, controller built for {}",
                    measured.links.len(),
                    self.lin.n
                ),
            ));
        }
        let d = self.lin.dim();
        let e3 = Vec3::z();
        let to3 = |v: DVector<f64>| Vec3::new(v[0], v[1], v[2]);
        let body = &measured.body;
        let z = self.lin.coordinates(measured, &self.x_d);
        let xb = z.rows(0, d).clone_owned();
        let xb_dot = z.rows(d, d).clone_owned();
        let weight = self.lin.total_mass * GRAVITY;

        // Integral term and its derivatives along the linear prediction.
        let (int_term, e_dot, pb_t) = match &self.integral {
            Some(i) => (Some(i), &i.pb_t * &z, Some(&i.pb_t)),
            None => (None, DVector::zeros(d), None),
        };
        let (sat_e, sat_mask) = match int_term {
            Some(i) => {
                let s = own.e_x.map(|v| sat(v, i.sigma));
                let mask = own.e_x.map(|v| if v.abs() < i.sigma { 1.0 } else { 0.0 });
                (s, mask)
            }
            None => (DVector::zeros(d), DVector::zeros(d)),
        };
        let kz_sat = |v: &DVector<f64>| match int_term {
            Some(i) => to3(&i.k_z * v),
            None => Vec3::zeros(),
        };
        let delta_hat = kz_sat(&sat_e);

        let a0 =
            -to3(&self.gains.kx * &xb) - to3(&self.gains.kxdot * &xb_dot) - delta_hat - e3 * weight;
        let b3: Vec3 = body.r.column(2).into();
        let b3_dot: Vec3 = body.r * body.omega.cross(&e3);
        let f = -a0.dot(&b3);
        let force = |v: Vec3| {
            let mut g = DVector::<f64>::zeros(d);
            g[0] = v.x;
            g[1] = v.y;
            g[2] = v.z;
            g
        };
        // 𝐱̈ predicted by the linear model.
        let du = -b3 * f + e3 * weight + delta_hat;
        let xb_ddot = &self.lin.m_inv * (force(du) - &self.lin.g * &xb);
        let sat_dot = e_dot.component_mul(&sat_mask);
        let a1 =
            -to3(&self.gains.kx * &xb_dot) - to3(&self.gains.kxdot * &xb_ddot) - kz_sat(&sat_dot);
        let f_dot = -a1.dot(&b3) - a0.dot(&b3_dot);
        let du_dot = -b3 * f_dot - b3_dot * f + kz_sat(&sat_dot);
        let xb_dddot = &self.lin.m_inv * (force(du_dot) - &self.lin.g * &xb_dot);
        let sat_ddot = match pb_t {
            Some(pb) => {
                let mut zd = DVector::<f64>::zeros(2 * d);
                zd.rows_mut(0, d).copy_from(&xb_dot);
                zd.rows_mut(d, d).copy_from(&xb_ddot);
                (pb * zd).component_mul(&sat_mask)
            }
            None => DVector::zeros(d),
        };
        let a2 = -to3(&self.gains.kx * &xb_ddot)
            - to3(&self.gains.kxdot * &xb_dddot)
            - kz_sat(&sat_ddot);
        let a = Jet::new(a0, a1, a2);

        let h = self.heading.sample(t);
        let cmd =
            attitude_from_thrust(&a, &heading_jet(&h)).map_err(|e| self.fail(t, e.to_string()))?;
        let gains = AttitudeGains {
            k_r: self.attitude.k_r,
            k_omega: self.attitude.k_omega,
            weight: ErrorWeight::default(),
        };
        let att = attitude_moment(
            &gains,
            Feedforward::Ch3,
            &self.inertia,
            &cmd,
            &body.r,
            &body.omega,
            &(own.e_i * self.attitude.k_i),
        );
        let e_i_dot = if self.attitude.k_i != 0.0 {
            att.error.e_omega + att.error.e_r * self.attitude.c2
        } else {
            Vec3::zeros()
        };
        Ok(LawOutput {
            input: Input {
                f,
                moment: att.moment,
            },
            rate: CableState {
                e_x: e_dot,
                e_i: e_i_dot,
            },
            diagnostics: Diagnostics {
                mode: 0,
                attitude: att.error,
                r_c: cmd.r,
                omega_c: cmd.omega,
                omega_c_dot: cmd.omega_dot,
                e_x: Some(body.x - self.x_d),
                e_v: Some(body.v),
            },
        })
    }

    fn advance(&self, own: &CableState, rate: &CableState, dt: f64) -> CableState {
        let mut e_x = &own.e_x + &rate.e_x * dt;
        if let Some(i) = &self.integral {
            if i.anti_windup {
                e_x.apply(|v| *v = sat(*v, i.sigma));
            }
        }
        CableState {
            e_x,
            e_i: own.e_i + rate.e_i * dt,
        }
    }
}
