//! Controllers of a Ch. 4 payload assembly (n vehicles, one input each), in the same
//! two layers as [`law`](crate::law): a pure [`AssemblyControlLaw`] and the stateful
//! [`IntegratedAssembly`] that runs it in step with an
//! [`AssemblyPlant`](slung_plant::AssemblyPlant) and implements [`AssemblyController`].
//!
//! The wrapper evaluates the law at the state measured at the start of each control
//! step, holds the inputs over the step, advances the law's own state by explicit Euler
//! over the same step, and — per vehicle, when its model has rotors — saturates each
//! rotor through a [`RotorMixer`].

use std::fmt::Debug;

use slung_geometry::{AttitudeError, Mat3, Vec3};
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyState, Input};

use crate::{ControlError, RotorMixer};

/// What the law reports about one vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleDiagnostics {
    /// Ψᵢ, e_Rᵢ, e_Ωᵢ against R_ic.
    pub attitude: AttitudeError,
    /// R_ic.
    pub r_c: Mat3,
    /// Ω_ic, rad/s.
    pub omega_c: Vec3,
    /// Ω̇_ic, rad/s².
    pub omega_c_dot: Vec3,
    /// Aᵢ, the ideal thrust vector, N, inertial.
    pub a: Vec3,
    /// fᵢ = −Aᵢ·Rᵢe₃ as commanded (before any rotor saturation), N.
    pub f: f64,
}

/// The quantities of the thesis' §4.5 panels, per control step.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyDiagnostics {
    /// e_x₀ = x₀ − x₀d, m.
    pub e_x0: Vec3,
    /// ė_x₀ = v₀, m/s (a fixed set point).
    pub e_v0: Vec3,
    /// Ψ₀ = ½tr(I − R₀) (R₀d = I); for a rod along a, 1 − a·R₀a (its direction error).
    pub psi0: f64,
    /// Ω₀, rad/s.
    pub omega0: Vec3,
    /// e_q = Σᵢⱼ ‖q_ij − e₃‖.
    pub e_q: f64,
    /// e_ω = Σᵢⱼ ‖ω_ij‖, rad/s.
    pub e_omega: f64,
    /// One per vehicle.
    pub vehicles: Vec<VehicleDiagnostics>,
}

/// One evaluation of an assembly law.
#[derive(Clone, Debug)]
pub struct AssemblyLawOutput<R> {
    /// (fᵢ, Mᵢ) for each vehicle, before rotor saturation.
    pub inputs: Vec<Input>,
    /// ζ̇ (with any discrete update).
    pub rate: R,
    /// Errors and commands.
    pub diagnostics: AssemblyDiagnostics,
}

/// A controller of an assembly as a pure function of its parameters, its own state and
/// the measured state (which carries t).
pub trait AssemblyControlLaw {
    /// Own state ζ.
    type Own: Clone + Debug;
    /// Its rate ζ̇ (with any discrete update).
    type Rate: Clone + Debug;

    /// A short name for reports.
    fn name(&self) -> &str;

    /// ζ(0).
    fn initial_state(&self) -> Self::Own;

    /// The inputs, ζ̇ and diagnostics at the measured state. Pure.
    fn evaluate(
        &self,
        own: &Self::Own,
        measured: &AssemblyState,
    ) -> Result<AssemblyLawOutput<Self::Rate>, ControlError>;

    /// ζ advanced by `dt` with `rate`.
    fn advance(&self, own: &Self::Own, rate: &Self::Rate, dt: f64) -> Self::Own;
}

/// A controller of an assembly: given the state measured at the start of a control
/// step, one input per vehicle (model order) held over [t, t + dt).
pub trait AssemblyController {
    /// A short name for reports.
    fn name(&self) -> &str;

    /// The inputs held over [measured.t, measured.t + dt).
    fn step(&mut self, measured: &AssemblyState, dt: f64) -> Result<Vec<Input>, ControlError>;

    /// What happened on the last step, if any.
    fn last_step(&self) -> Option<&AssemblyStepRecord>;
}

/// The wrapper's record of one step.
#[derive(Clone, Debug)]
pub struct AssemblyStepRecord {
    /// The inputs the law commanded.
    pub commanded: Vec<Input>,
    /// The inputs handed to the plant (after per-vehicle rotor saturation).
    pub applied: Vec<Input>,
    /// Per vehicle: true when one of its rotors was clamped.
    pub saturated: Vec<bool>,
    /// The law's diagnostics.
    pub diagnostics: AssemblyDiagnostics,
}

/// An [`AssemblyControlLaw`] with its own state; implements [`AssemblyController`].
#[derive(Clone, Debug)]
pub struct IntegratedAssembly<L: AssemblyControlLaw> {
    law: L,
    own: L::Own,
    mixers: Vec<Option<RotorMixer>>,
    last: Option<AssemblyStepRecord>,
}

impl<L: AssemblyControlLaw> IntegratedAssembly<L> {
    /// The law from its initial state, without saturation.
    pub fn new(law: L) -> Self {
        let own = law.initial_state();
        Self {
            law,
            own,
            mixers: Vec::new(),
            last: None,
        }
    }

    /// Saturates the rotors of every vehicle of `model` that has rotor data.
    pub fn with_rotors_of(mut self, model: &PayloadAssembly) -> Self {
        self.mixers = model
            .carriers
            .iter()
            .map(|c| c.quadrotor.rotors.as_ref().map(RotorMixer::new))
            .collect();
        self
    }

    /// The law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The own state now.
    pub fn own_state(&self) -> &L::Own {
        &self.own
    }

    /// Back to the initial own state.
    pub fn reset(&mut self) {
        self.own = self.law.initial_state();
        self.last = None;
    }
}

impl<L: AssemblyControlLaw> AssemblyController for IntegratedAssembly<L> {
    fn name(&self) -> &str {
        self.law.name()
    }

    fn step(&mut self, measured: &AssemblyState, dt: f64) -> Result<Vec<Input>, ControlError> {
        let out = self.law.evaluate(&self.own, measured)?;
        if let Some((i, u)) = out.inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
            return Err(ControlError::Failed {
                name: self.law.name().to_string(),
                t: measured.t,
                problem: format!(
                    "non-finite command for vehicle {i}: f = {}, M = {:?}",
                    u.f, u.moment
                ),
            });
        }
        let mut applied = Vec::with_capacity(out.inputs.len());
        let mut saturated = Vec::with_capacity(out.inputs.len());
        for (i, u) in out.inputs.iter().enumerate() {
            match self.mixers.get(i).and_then(|m| m.as_ref()) {
                Some(m) => {
                    let s = m.saturate(u);
                    applied.push(s.input);
                    saturated.push(s.clamped);
                }
                None => {
                    applied.push(*u);
                    saturated.push(false);
                }
            }
        }
        self.own = self.law.advance(&self.own, &out.rate, dt);
        self.last = Some(AssemblyStepRecord {
            commanded: out.inputs,
            applied: applied.clone(),
            saturated,
            diagnostics: out.diagnostics,
        });
        Ok(applied)
    }

    fn last_step(&self) -> Option<&AssemblyStepRecord> {
        self.last.as_ref()
    }
}
