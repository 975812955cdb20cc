//! The geometric adaptive controller of thesis Ch. 2 (§2.3–2.4) as a [`ControlLaw`]:
//! attitude mode (eqs. `aM`, `eI`) and position mode (eqs. `Rd3`, `f`, `M`,
//! `adaptivelawx`), sequenced by a [`FlightPlan`].
//!
//! Own state ζ = (θ̄_x, θ̄_R, active phase). θ̄_R adapts in every mode, θ̄_x whenever a
//! position reference is active (position mode, or attitude mode with
//! [`ThrustPolicy::Track`]). Without adaptation ([`GeometricController::adaptive`] =
//! `None`) the estimates stay at zero and the laws reduce to the PD tracking controllers.

use nalgebra::{DMatrix, DVector};
use slung_geometry::{Mat3, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Input, Regressor, State};

use crate::attitude::{attitude_moment, AttitudeGains, Feedforward};
use crate::attitude_command::{attitude_from_thrust, AttitudeCommand, Jet};
use crate::flight_modes::{FlightMode, FlightPlan, ThrustPolicy};
use crate::law::{ControlLaw, LawOutput};
use crate::mat_vec::{mat_vec3, tr_mat_vec3};
use crate::position::{
    project_onto_ball_in_place, translational_command, AdaptiveLawX, PositionGains,
    TranslationalCommand,
};
use crate::reference::HeadingSample;
use crate::Diagnostics;
use crate::{ControlError, Gain};

/// The adaptive parts of Ch. 2: γ_x, c₁, B_θ for θ_x (eq. `adaptivelawx`) and γ_R, c₂ for
/// θ_R (eq. `eI`). The thesis prints c₁ = c₂ = 0.1 for the flip but no γ or B_θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveGains {
    /// The law for θ_x.
    pub x: AdaptiveLawX,
    /// γ_R > 0.
    pub gamma_r: f64,
    /// c₂ > 0.
    pub c2: f64,
}

/// Own state of [`GeometricController`].
#[derive(Clone, Debug, PartialEq)]
pub struct GeometricState {
    /// θ̄_x.
    pub theta_x: DVector<f64>,
    /// θ̄_R.
    pub theta_r: DVector<f64>,
    /// Index of the active phase.
    pub phase: usize,
}

/// Rate of [`GeometricState`].
#[derive(Clone, Debug, PartialEq)]
pub struct GeometricRate {
    /// θ̄̇_x.
    pub theta_x: DVector<f64>,
    /// θ̄̇_R.
    pub theta_r: DVector<f64>,
    /// The phase active during this step.
    pub phase: usize,
}

/// The Ch. 2 controller: parameters only (the own state lives in [`GeometricState`]).
#[derive(Clone, Debug)]
pub struct GeometricController {
    /// Name for reports.
    pub name: String,
    /// m, kg (the controller's model; for a vehicle with a cable, the thesis Ch. 2 law
    /// ignores the cable).
    pub mass: f64,
    /// J, kg m².
    pub inertia: Mat3,
    /// k_x, k_v.
    pub position: PositionGains,
    /// k_R, k_Ω, G.
    pub attitude: AttitudeGains,
    /// Adaptive laws; `None` for the non-adaptive controller.
    pub adaptive: Option<AdaptiveGains>,
    /// W_x (known to the controller).
    pub regressor_x: Regressor,
    /// W_R (known to the controller).
    pub regressor_r: Regressor,
    /// Number of parameters P_x of θ_x.
    pub params_x: usize,
    /// Number of parameters P_R of θ_R.
    pub params_r: usize,
    /// The phases.
    pub plan: FlightPlan,
}

impl GeometricController {
    /// A controller for `model`'s quadrotor with W_x = W_R = I (P = 3, the thesis'
    /// examples), G = I.
    pub fn new(
        model: &VehicleModel,
        position: PositionGains,
        k_r: Gain,
        k_omega: Gain,
        adaptive: Option<AdaptiveGains>,
        plan: FlightPlan,
    ) -> Self {
        Self {
            name: if adaptive.is_some() {
                "geometric-adaptive".into()
            } else {
                "geometric".into()
            },
            mass: model.quadrotor.mass,
            inertia: model.quadrotor.inertia,
            position,
            attitude: AttitudeGains {
                k_r,
                k_omega,
                weight: Default::default(),
            },
            adaptive,
            regressor_x: Regressor::Identity,
            regressor_r: Regressor::Identity,
            params_x: 3,
            params_r: 3,
            plan,
        }
    }

    /// The thesis §2.5 flip controller: k_x = 6, k_v = 3, k_R = 0.7, k_Ω = 0.12, and, when
    /// `adaptive`, c₁ = c₂ = 0.1 with the given γ_x, γ_R, B_θ (not printed in the thesis).
    pub fn thesis_flip(model: &VehicleModel, adaptive: Option<(f64, f64, f64)>) -> Self {
        Self::new(
            model,
            PositionGains {
                k_x: Gain::scalar(6.0),
                k_v: Gain::scalar(3.0),
            },
            Gain::scalar(0.7),
            Gain::scalar(0.12),
            adaptive.map(|(gamma_x, gamma_r, bound)| AdaptiveGains {
                x: AdaptiveLawX {
                    gamma: gamma_x,
                    c1: 0.1,
                    bound,
                },
                gamma_r,
                c2: 0.1,
            }),
            FlightPlan::thesis_flip(),
        )
    }

    fn regressors(&self, state: &State) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
        let wx = self.regressor_x.evaluate(state);
        let wr = self.regressor_r.evaluate(state);
        if wx.shape() != (3, self.params_x) || wr.shape() != (3, self.params_r) {
            return Err(self.fail(
                state.t,
                format!(
                    "regressors are {:?} and {:?}, expected 3×{} and 3×{}",
                    wx.shape(),
                    wr.shape(),
                    self.params_x,
                    self.params_r
                ),
            ));
        }
        Ok((wx, wr))
    }

    fn evaluate_phase(
        &self,
        phase: usize,
        own: &GeometricState,
        state: &State,
        wx: &DMatrix<f64>,
        wr: &DMatrix<f64>,
    ) -> Result<LawOutput<GeometricRate, Diagnostics>, ControlError> {
        let body = &state.body;
        let t = state.t;
        let adaptive_x = self.adaptive.as_ref().map(|a| &a.x);
        let translational = |reference: &dyn crate::reference::PositionReference| {
            translational_command(
                self.mass,
                &self.position,
                adaptive_x,
                wx,
                &own.theta_x,
                &reference.sample(t),
                body,
            )
        };
        let (cmd, f, mut trans): (AttitudeCommand, f64, Option<TranslationalCommand>) =
            match &self.plan.phases()[phase].mode {
                FlightMode::Attitude { reference, thrust } => {
                    let s = reference.sample(t);
                    let cmd = AttitudeCommand {
                        r: s.r,
                        omega: s.omega,
                        omega_dot: s.omega_dot,
                    };
                    match thrust {
                        ThrustPolicy::Constant(f) => (cmd, *f, None),
                        ThrustPolicy::Track(p) => {
                            let tc = translational(p.as_ref());
                            (cmd, tc.f, Some(tc))
                        }
                    }
                }
                FlightMode::Position { reference, heading } => {
                    let tc = translational(reference.as_ref());
                    let h = heading.sample(t);
                    let cmd = attitude_from_thrust(&tc.a, &heading_jet(&h))
                        .map_err(|e| self.fail(t, e.to_string()))?;
                    (cmd, tc.f, Some(tc))
                }
            };
        let cancel = mat_vec3(wr, own.theta_r.as_slice());
        let att = attitude_moment(
            &self.attitude,
            Feedforward::Ch2,
            &self.inertia,
            &cmd,
            &body.r,
            &body.omega,
            &cancel,
        );
        let mut theta_r_rate = DVector::zeros(self.params_r);
        if let Some(a) = &self.adaptive {
            // W_Rᵀ(e_Ω + c₂e_R) γ_R.
            let e = att.error.e_omega + att.error.e_r * a.c2;
            tr_mat_vec3(wr, &e, theta_r_rate.as_mut_slice());
            theta_r_rate.apply(|v| *v *= a.gamma_r);
        }
        // The translational command's θ̄̇_x, moved out (its e_x, e_v stay for the
        // diagnostics).
        let theta_x_rate = match trans.as_mut() {
            Some(tc) if self.adaptive.is_some() => {
                std::mem::replace(&mut tc.theta_rate, DVector::zeros(0))
            }
            _ => DVector::zeros(self.params_x),
        };
        Ok(LawOutput {
            inputs: vec![Input {
                f,
                moment: att.moment,
            }],
            rate: GeometricRate {
                theta_x: theta_x_rate,
                theta_r: theta_r_rate,
                phase,
            },
            diagnostics: Diagnostics {
                mode: phase,
                attitude: att.error,
                r_c: cmd.r,
                omega_c: cmd.omega,
                omega_c_dot: cmd.omega_dot,
                e_x: trans.as_ref().map(|c| c.e_x),
                e_v: trans.as_ref().map(|c| c.e_v),
            },
        })
    }
}

/// b₁d as a jet; missing derivatives are zero (the documented fallback).
pub(crate) fn heading_jet(h: &HeadingSample) -> Jet {
    Jet::new(
        h.b1d,
        h.b1d_dot.unwrap_or_else(Vec3::zeros),
        h.b1d_ddot.unwrap_or_else(Vec3::zeros),
    )
}

impl ControlLaw for GeometricController {
    type Own = GeometricState;
    type Rate = GeometricRate;
    type Diagnostics = Diagnostics;
    type Measured = State;

    fn name(&self) -> &str {
        &self.name
    }

    fn initial_state(&self) -> GeometricState {
        GeometricState {
            theta_x: DVector::zeros(self.params_x),
            theta_r: DVector::zeros(self.params_r),
            phase: 0,
        }
    }

    fn evaluate(
        &self,
        own: &GeometricState,
        measured: &State,
    ) -> Result<LawOutput<GeometricRate, Diagnostics>, ControlError> {
        let (wx, wr) = self.regressors(measured)?;
        let phases = self.plan.phases();
        let mut phase = own.phase.min(phases.len() - 1);
        loop {
            let out = self.evaluate_phase(phase, own, measured, &wx, &wr)?;
            let ends = phases[phase]
                .until
                .as_ref()
                .is_some_and(|c| c.holds(measured, &out.diagnostics));
            if ends && phase + 1 < phases.len() {
                phase += 1;
                continue;
            }
            return Ok(out);
        }
    }

    fn advance_into(
        &self,
        own: &GeometricState,
        rate: &GeometricRate,
        dt: f64,
        next: &mut GeometricState,
    ) {
        euler_step(&own.theta_x, &rate.theta_x, dt, &mut next.theta_x);
        if let Some(a) = &self.adaptive {
            project_onto_ball_in_place(&mut next.theta_x, a.x.bound);
        }
        euler_step(&own.theta_r, &rate.theta_r, dt, &mut next.theta_r);
        next.phase = rate.phase;
    }
}

/// θ + θ̇ dt component by component into `next` (resized when its length differs).
fn euler_step(theta: &DVector<f64>, rate: &DVector<f64>, dt: f64, next: &mut DVector<f64>) {
    assert_eq!(
        theta.len(),
        rate.len(),
        "an estimate and its rate differ in length"
    );
    if next.len() != theta.len() {
        *next = DVector::zeros(theta.len());
    }
    for ((n, t), r) in next.iter_mut().zip(theta.iter()).zip(rate.iter()) {
        *n = t + r * dt;
    }
}
