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
//! **Ω_c, Ω̇_c.** Ȧ, Ä need 𝐱̈ and 𝐱⃛. They are predicted with the linearised model (the
//! same model the gains come from) and the thrust actually commanded:
//! 𝐱̈ = 𝐌⁻¹(𝐁(δu + Δ̂) − 𝐆𝐱), δu = −fRe₃ + M₀₀ g e₃, and 𝐱⃛ = 𝐌⁻¹(𝐁 δu̇ − 𝐆𝐱̇),
//! δu̇ = −ḟRe₃ − fRΩ̂e₃, ḟ = −Ȧ·Re₃ − A·RΩ̂e₃. Δ̂ estimates the unknown external force Δ_x
//! from the balance of total linear momentum over the last control step
//! ([`AccelerationPrediction::MomentumEstimate`]), so at any equilibrium the prediction
//! is exactly 𝐱̈ = 0 and Ω_c = 0. Without Δ̂ (or with the position integral's
//! K_z sat_σ(e_𝐱) in its place, [`AccelerationPrediction::LinearModel`], the earlier
//! implementation) the prediction at rest is 𝐌⁻¹𝐁(estimate − Δ_x) ≠ 0: Ω_c ≈ 0.05 rad/s
//! while the vehicle is still, and the attitude integral then settles with
//! e_R = −e_Ω/c₂ ≠ 0 instead of removing the error (docs §5.2). Far from the
//! equilibrium Ω_c is a feed-forward and the attitude feedback absorbs the difference.
//!
//! **Q of the position integral.** Not printed. With Q = I the integrator's gain on δx is
//! q_x/(2k_x) = 0.039 (integral time ≈ 330 s); the default picks
//! Q = diag(q_x I₃, I, I, I) with the q_x that maximises the decay rate of the linearised
//! loop with the integral ([`PositionIntegral::best_position_weight`]).

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use slung_geometry::{ErrorWeight, Mat3, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Input, State};

use crate::attitude::{attitude_moment, AttitudeGains, Feedforward};
use crate::attitude_command::{attitude_from_thrust, Jet};
use crate::cable_gains::{block_gain, CableGains, LinkBlock, LqrWeights};
use crate::gain_design::{is_hurwitz, spectral_abscissa, DesignError, LyapunovSolver};
use crate::geometric::heading_jet;
use crate::law::{ControlLaw, LawOutput};
use crate::linearization::CableLinearization;
use crate::mat_vec::{mat_vec3, mat_vec_into};
use crate::reference::{FixedHeading, HeadingReference};
use crate::saturation::{advance_integral_into, sat};
use crate::scratch::carve;
use crate::Diagnostics;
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
    /// output stays pinned at ±k_zσ until e_𝐱 unwinds (docs §4.2). Default true.
    pub anti_windup: bool,
}

impl PositionIntegral {
    /// Q = diag(q_x I₃, I₂ₙ, I₃, I₂ₙ) on z₁ = (𝐱, 𝐱̇) for `n` links.
    ///
    /// The δx block of (P𝔹)ᵀ, the integrator's gain on the position error, is
    /// q_x/(2k_x) I₃ (exact on the vertical axis, which the links do not couple). With
    /// Q = I and the §3.5 k_x = 12.8 it is 0.039: an integral time 2k_x²/(k_z q_x) ≈ 330 s,
    /// while the same rows weight the link angles by up to 130, so e_𝐱 follows the swing
    /// of the chain rather than the position (docs §4.2).
    pub fn weighted_q(n: usize, q_x: f64) -> DMatrix<f64> {
        let d = 3 + 2 * n;
        let mut q = DMatrix::identity(2 * d, 2 * d);
        for k in 0..3 {
            q[(k, k)] = q_x;
        }
        q
    }

    /// The linearised loop with this integral, unsaturated and with the thrust direction
    /// following A exactly (the simplified model of §3.3, eqs. `zdot1`, `exterm`): state
    /// (z₁, e_𝐱,δx), ż₁ = 𝔸z₁ − 𝔹𝐁K_z e_𝐱, ė_𝐱 = (P𝔹)ᵀz₁. Only the e_𝐱 components
    /// K_z acts on (the first three) are kept: the others are integrators that feed
    /// nothing back, zero eigenvalues of no consequence.
    pub fn augmented_loop(&self, lin: &CableLinearization, gains: &CableGains) -> DMatrix<f64> {
        self.augmented_loop_of(lin, &gains.closed_loop(lin))
    }

    /// [`PositionIntegral::augmented_loop`] around the closed loop 𝔸 = `a`.
    fn augmented_loop_of(&self, lin: &CableLinearization, a: &DMatrix<f64>) -> DMatrix<f64> {
        let n = a.nrows();
        let mut m = DMatrix::<f64>::zeros(n + 3, n + 3);
        m.view_mut((0, 0), (n, n)).copy_from(a);
        let inj = -(lin.force_input() * &lin.b * self.k_z.columns(0, 3));
        m.view_mut((0, n), (n, 3)).copy_from(&inj);
        m.view_mut((n, 0), (3, n)).copy_from(&self.pb_t.rows(0, 3));
        m
    }

    /// The q_x of [`PositionIntegral::weighted_q`] that maximises the decay rate of the
    /// slowest mode of [`PositionIntegral::augmented_loop`] for integral gain k_z:
    /// a grid of q_x = 10^{k/5}, k = 0…30, then a golden-section search in log q_x
    /// around the best grid point. For the §3.5 gains and k_z = 1: q_x ≈ 190, slowest
    /// mode −0.34 s⁻¹ (Q = I: −0.002 s⁻¹).
    pub fn best_position_weight(
        lin: &CableLinearization,
        gains: &CableGains,
        k_z: f64,
    ) -> Result<f64, DesignError> {
        Self::best_position_weight_on(&ClosedLoop::new(lin, gains)?, lin, k_z)
    }

    /// [`PositionIntegral::best_position_weight`] on a closed loop already checked and
    /// factorised: its sixty-odd designs differ only in Q.
    fn best_position_weight_on(
        closed: &ClosedLoop,
        lin: &CableLinearization,
        k_z: f64,
    ) -> Result<f64, DesignError> {
        let rate = |log_q: f64| -> Result<f64, DesignError> {
            let q = Self::weighted_q(lin.n, 10f64.powf(log_q));
            let i = Self::design_on(closed, lin, k_z, 1.0, q)?;
            Ok(-spectral_abscissa(&i.augmented_loop_of(lin, &closed.a)))
        };
        // The grid's 31 designs are independent: over the cores (rayon keeps their
        // order), then the first best and the first error exactly as one after another.
        let grid: Vec<(f64, Result<f64, DesignError>)> = (0..=30)
            .into_par_iter()
            .map(|k| {
                let lq = k as f64 / 5.0;
                (lq, rate(lq))
            })
            .collect();
        let mut best = (0.0, f64::NEG_INFINITY);
        for (lq, r) in grid {
            let r = r?;
            if r > best.1 {
                best = (lq, r);
            }
        }
        let (mut lo, mut hi) = (best.0 - 0.2, best.0 + 0.2);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut r1, mut r2) = (rate(x1)?, rate(x2)?);
        for _ in 0..25 {
            if r1 > r2 {
                hi = x2;
                x2 = x1;
                r2 = r1;
                x1 = hi - g * (hi - lo);
                r1 = rate(x1)?;
            } else {
                lo = x1;
                x1 = x2;
                r1 = r2;
                x2 = lo + g * (hi - lo);
                r2 = rate(x2)?;
            }
        }
        let (lq, r) = if r1 > r2 { (x1, r1) } else { (x2, r2) };
        Ok(10f64.powf(if r >= best.1 { lq } else { best.0 }))
    }

    /// The integral term for gains `gains` on `lin`: K_z = [k_z I₃, 0, …, 0] (the proof's
    /// potential ∫(𝐁K_z sat(μ) − 𝐁Δ_x)·dμ exists only when 𝐁K_z sat is a gradient, i.e.
    /// without link blocks), saturation level σ (the proof needs ‖Δ_x‖_∞ < k_zσ), and Q.
    /// When `q` is `None`, Q = [`PositionIntegral::weighted_q`] with
    /// [`PositionIntegral::best_position_weight`]; `Some(I)` gives the identity (an
    /// integral time of minutes for the §3.5 gains).
    pub fn design(
        lin: &CableLinearization,
        gains: &CableGains,
        k_z: f64,
        sigma: f64,
        q: Option<DMatrix<f64>>,
    ) -> Result<Self, DesignError> {
        let closed = ClosedLoop::new(lin, gains)?;
        let q = match q {
            Some(q) => q,
            None => Self::weighted_q(lin.n, Self::best_position_weight_on(&closed, lin, k_z)?),
        };
        Self::design_on(&closed, lin, k_z, sigma, q)
    }

    /// [`PositionIntegral::design`] with Q given, on `closed`.
    fn design_on(
        closed: &ClosedLoop,
        lin: &CableLinearization,
        k_z: f64,
        sigma: f64,
        q: DMatrix<f64>,
    ) -> Result<Self, DesignError> {
        let p = closed.lyapunov.solve(&q)?;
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

/// The closed loop 𝔸 of K_x, K_ẋ on a cable's linearisation, checked Hurwitz (else no P
/// exists) and with its Schur form for the Lyapunov solves of every Q tried.
struct ClosedLoop {
    /// 𝔸.
    a: DMatrix<f64>,
    /// 𝔸ᵀP + P𝔸 = −Q for any Q.
    lyapunov: LyapunovSolver,
}

impl ClosedLoop {
    fn new(lin: &CableLinearization, gains: &CableGains) -> Result<Self, DesignError> {
        let a = gains.closed_loop(lin);
        if !is_hurwitz(&a) {
            return Err(DesignError::NotStabilizable(format!(
                "the closed loop 𝔸 is not Hurwitz (max Re λ = {:.4}); no P exists",
                spectral_abscissa(&a)
            )));
        }
        let lyapunov = LyapunovSolver::new(&a)?;
        Ok(Self { a, lyapunov })
    }
}

/// Own state of [`FlexibleCableController`]: e_𝐱 ∈ ℝ^{3+2n}, e_I ∈ ℝ³ and the last
/// sample of the external-force estimator.
#[derive(Clone, Debug, PartialEq)]
pub struct CableState {
    /// e_𝐱 = ∫(P𝔹)ᵀz₁ dt.
    pub e_x: DVector<f64>,
    /// e_I = ∫ e_Ω + c₂e_R dt.
    pub e_i: Vec3,
    /// The sample of the previous control step (None before the first step and for
    /// [`AccelerationPrediction::LinearModel`]). In a rate: this step's sample, copied
    /// into the next own state by `advance` (a discrete update).
    pub momentum: Option<MomentumSample>,
}

/// One sample of the momentum-based estimate of the external force on the vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumSample {
    /// t, s.
    pub t: f64,
    /// Total linear momentum p = M₀₀v + Σᵢ M₀ᵢ ωᵢ × qᵢ, kg m/s.
    pub p: Vec3,
    /// The thrust magnitude f commanded at t (held until the next step), N.
    pub f: f64,
    /// b₃ = Re₃ at t.
    pub b3: Vec3,
    /// The (filtered) estimate Δ̂ of the unknown external force at t, N, inertial frame.
    pub delta: Vec3,
}

/// How 𝐱̈ (and so Ȧ, Ω_c) is predicted; 𝐱⃛ always comes from the linear model (a constant
/// external force drops out of it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AccelerationPrediction {
    /// 𝐱̈ = 𝐌⁻¹(𝐁(δu + Δ̂) − 𝐆𝐱) with Δ̂ from the balance of total linear momentum,
    /// ṗ = −fRe₃ + M₀₀ge₃ + Δ_x, differenced over the last control step:
    /// Δ̂_raw = (p_k − p_{k−1})/(t_k − t_{k−1}) + f_{k−1}(b₃,k−1 + b₃,k)/2 − M₀₀ge₃, then
    /// Δ̂_k = Δ̂_{k−1} + min(1, Δt/τ)(Δ̂_raw − Δ̂_{k−1}) (τ = 0: no filter). The balance is
    /// exact for the full nonlinear chain, so at any equilibrium 𝐱̈ = 0 and Ω_c = 0
    /// exactly, whatever the integral states are. f_{k−1} is the *commanded* thrust: a
    /// rotor saturation shows up in Δ̂ as an external force (which it is, for the
    /// prediction). Default, τ = 0.02 s.
    MomentumEstimate {
        /// τ of the first-order filter on Δ̂, s (≥ 0).
        tau: f64,
    },
    /// 𝐱̈ = 𝐌⁻¹(𝐁(δu + K_z sat_σ(e_𝐱)) − 𝐆𝐱): the position integral's output as the only
    /// estimate of Δ_x. Biased at rest by 𝐌⁻¹𝐁(K_z sat_σ(e_𝐱) − Δ_x) until e_𝐱 has
    /// converged, and it carries e_𝐱's saturation switching into Ω̇_c (docs §5.2). The
    /// implementation before the momentum estimate; kept for comparison.
    LinearModel,
}

impl Default for AccelerationPrediction {
    fn default() -> Self {
        AccelerationPrediction::MomentumEstimate { tau: 0.02 }
    }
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
    /// How 𝐱̈ is predicted for Ȧ, Ä (default: [`AccelerationPrediction::MomentumEstimate`]).
    pub prediction: AccelerationPrediction,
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
            prediction: AccelerationPrediction::default(),
        })
    }

    /// The §3.5 controller: the printed gains under the reading of their link blocks that
    /// is Hurwitz ([`LinkBlock::AlongDeflection`], docs §4.3), k_R = 0.65, k_Ω = 0.11, c₂ = 0.7,
    /// and, when `with_integral`, k_I = 1.5 and the position integral with k_z, σ (not
    /// printed in the thesis) and the default Q of [`PositionIntegral::design`]
    /// (q_x ≈ 193 for k_z = 1). Without it, k_I = 0 and no e_𝐱.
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
    /// (k_z, σ) and the default Q of [`PositionIntegral::design`] when given, and the
    /// attitude gains `attitude`.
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

    /// Total linear momentum of vehicle and chain, p = M₀₀v + Σᵢ M₀ᵢ ωᵢ × qᵢ (point masses
    /// at the link ends, M₀ᵢ = lᵢ Σ_{a≥i} m_a, read from 𝐌_xq,i = M₀ᵢ(−ê₃C)).
    pub fn momentum(&self, state: &State) -> Vec3 {
        let mut p = state.body.v * self.lin.total_mass;
        for (i, l) in state.links.iter().enumerate().take(self.lin.n) {
            let m0i = self.lin.m[(0, 3 + 2 * i + 1)];
            p += l.omega.cross(&l.q) * m0i;
        }
        p
    }
}

impl ControlLaw for FlexibleCableController {
    type Own = CableState;
    type Rate = CableState;
    type Diagnostics = Diagnostics;
    type Measured = State;

    fn name(&self) -> &str {
        &self.name
    }

    fn initial_state(&self) -> CableState {
        CableState {
            e_x: DVector::zeros(self.lin.dim()),
            e_i: Vec3::zeros(),
            momentum: None,
        }
    }

    fn evaluate(
        &self,
        own: &CableState,
        measured: &State,
    ) -> Result<LawOutput<CableState, Diagnostics>, ControlError> {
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
        let body = &measured.body;
        let weight = self.lin.total_mass * GRAVITY;
        // One scratch for every d-vector of the evaluation (one allocation, where each
        // product and difference used to allocate its own): [𝐱 | 𝐱̇ | 𝐱̈] side by side,
        // so z₁ = (𝐱, 𝐱̇) and its derivative (𝐱̇, 𝐱̈) are slices of it, then
        // sat_σ(e_𝐱), its mask, 𝐆·, the right-hand sides, 𝐱⃛ and the saturated rates.
        let mut scratch = vec![0.0; 10 * d];
        let [jets, sat_e, sat_mask, g_x, rhs, xb_dddot, sat_dot, sat_ddot] =
            carve(&mut scratch, [3 * d, d, d, d, d, d, d, d]);
        self.lin
            .coordinates_into(measured, &self.x_d, &mut jets[..2 * d]);

        // Integral term and its derivatives along the linear prediction.
        let mut e_dot = DVector::<f64>::zeros(d);
        if let Some(i) = &self.integral {
            mat_vec_into(&i.pb_t, &jets[..2 * d], e_dot.as_mut_slice());
            for ((s, m), v) in sat_e.iter_mut().zip(sat_mask.iter_mut()).zip(&own.e_x) {
                *s = sat(*v, i.sigma);
                *m = if v.abs() < i.sigma { 1.0 } else { 0.0 };
            }
        }
        let kz_sat = |v: &[f64]| match &self.integral {
            Some(i) => mat_vec3(&i.k_z, v),
            None => Vec3::zeros(),
        };
        let delta_hat = kz_sat(sat_e);

        let a0 = -mat_vec3(&self.gains.kx, &jets[..d])
            - mat_vec3(&self.gains.kxdot, &jets[d..2 * d])
            - delta_hat
            - e3 * weight;
        let b3: Vec3 = body.r.column(2).into();
        let b3_dot: Vec3 = body.r * body.omega.cross(&e3);
        let f = -a0.dot(&b3);
        // 𝐁v − 𝐆 y for a force v on the vehicle (𝐁 = [I₃ 0]ᵀ), into `rhs`: the
        // right-hand side 𝐌 ÿ of the linear model.
        let force_minus = |v: Vec3, g_y: &[f64], rhs: &mut [f64]| {
            for (k, (r, gy)) in rhs.iter_mut().zip(g_y).enumerate() {
                let force = if k < 3 { v[k] } else { 0.0 };
                *r = force - gy;
            }
        };
        // 𝐱̈ predicted by the linear model, with an estimate of the external force.
        let (delta_pred, sample) = match self.prediction {
            AccelerationPrediction::LinearModel => (delta_hat, None),
            AccelerationPrediction::MomentumEstimate { tau } => {
                let p = self.momentum(measured);
                let delta = match &own.momentum {
                    Some(prev) if t > prev.t => {
                        let h = t - prev.t;
                        let raw = (p - prev.p) / h + (prev.b3 + b3) * (0.5 * prev.f) - e3 * weight;
                        let alpha = if tau > 0.0 { (h / tau).min(1.0) } else { 1.0 };
                        prev.delta + (raw - prev.delta) * alpha
                    }
                    Some(prev) => prev.delta,
                    None => Vec3::zeros(),
                };
                (delta, Some(MomentumSample { t, p, f, b3, delta }))
            }
        };
        let du = -b3 * f + e3 * weight + delta_pred;
        let (xb, derivatives) = jets.split_at_mut(d);
        let (xb_dot, xb_ddot) = derivatives.split_at_mut(d);
        mat_vec_into(&self.lin.g, xb, g_x);
        force_minus(du, g_x, rhs);
        mat_vec_into(&self.lin.m_inv, rhs, xb_ddot);
        for ((s, e), m) in sat_dot.iter_mut().zip(e_dot.iter()).zip(sat_mask.iter()) {
            *s = e * m;
        }
        let a1 = -mat_vec3(&self.gains.kx, xb_dot)
            - mat_vec3(&self.gains.kxdot, xb_ddot)
            - kz_sat(sat_dot);
        let f_dot = -a1.dot(&b3) - a0.dot(&b3_dot);
        // δu̇ of the prediction: the estimate Δ̂ is held constant; the linear-model form
        // carries the derivative of its estimate K_z sat_σ(e_𝐱).
        let du_dot = match self.prediction {
            AccelerationPrediction::MomentumEstimate { .. } => -b3 * f_dot - b3_dot * f,
            AccelerationPrediction::LinearModel => -b3 * f_dot - b3_dot * f + kz_sat(sat_dot),
        };
        mat_vec_into(&self.lin.g, xb_dot, g_x);
        force_minus(du_dot, g_x, rhs);
        mat_vec_into(&self.lin.m_inv, rhs, xb_dddot);
        if let Some(i) = &self.integral {
            // (P𝔹)ᵀ ż₁ with ż₁ = (𝐱̇, 𝐱̈), masked where e_𝐱 is saturated.
            mat_vec_into(&i.pb_t, &jets[d..], sat_ddot);
            for (s, m) in sat_ddot.iter_mut().zip(sat_mask.iter()) {
                *s *= m;
            }
        }
        let a2 = -mat_vec3(&self.gains.kx, &jets[2 * d..])
            - mat_vec3(&self.gains.kxdot, xb_dddot)
            - kz_sat(sat_ddot);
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
            inputs: vec![Input {
                f,
                moment: att.moment,
            }],
            rate: CableState {
                e_x: e_dot,
                e_i: e_i_dot,
                momentum: sample,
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

    fn advance_into(&self, own: &CableState, rate: &CableState, dt: f64, next: &mut CableState) {
        let anti_windup = self.integral.as_ref().filter(|i| i.anti_windup);
        let sigma = anti_windup.map(|i| i.sigma);
        advance_integral_into(&own.e_x, &rate.e_x, dt, sigma, &mut next.e_x);
        next.e_i = own.e_i + rate.e_i * dt;
        next.momentum = rate.momentum;
    }
}
