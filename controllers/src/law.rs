//! Controllers as pure functions, and the thin stateful wrapper that runs them.
//!
//! A [`ControlLaw`] is a pure map
//!
//! (parameters, own state ζ, measured state, t) ↦ (f, M, ζ̇, diagnostics),
//!
//! where ζ is the controller's own state (adaptive estimates θ̄, integral terms e_I, e_𝐱,
//! the active flight mode). [`Integrated`] implements [`Controller`] on top of it: at the
//! start of each control step [t_k, t_k + dt) it evaluates the law at the measured state,
//! holds the resulting input over the step (the plant's zero-order hold), and advances ζ
//! over the *same* step by the explicit Euler rule ζ_{k+1} = ζ_k + dt ζ̇(t_k) (then the law
//! may project ζ back onto its admissible set, e.g. ‖θ̄_x‖ ≤ B_θ). The integral terms are
//! therefore left Riemann sums of their integrands on the control grid: exactly what a
//! sampled-data implementation computes, first-order accurate in dt, and consistent with
//! the held input (both use only the state measured at t_k).
//!
//! When the model has rotors, the wrapper saturates each rotor (see [`RotorMixer`]) so the
//! plant receives the (f, M) the rotors can produce; the law's own state is advanced with
//! the rates it computed (which do not depend on the input).

use std::fmt::Debug;

use slung_geometry::{AttitudeError, Mat3, Vec3};
use slung_plant::{Input, State};

use crate::{ControlError, Controller, RotorMixer};

/// What a law reports besides its input, for traces and tests.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics {
    /// Index of the active flight mode (0 for single-mode laws).
    pub mode: usize,
    /// Ψ, e_R, e_Ω against the commanded attitude.
    pub attitude: AttitudeError,
    /// R_c (or R_d in attitude mode).
    pub r_c: Mat3,
    /// Ω_c, rad/s.
    pub omega_c: Vec3,
    /// Ω̇_c, rad/s².
    pub omega_c_dot: Vec3,
    /// e_x = x − x_d, m, when a position reference is active.
    pub e_x: Option<Vec3>,
    /// e_v = v − ẋ_d, m/s, when a position reference is active.
    pub e_v: Option<Vec3>,
}

impl Diagnostics {
    /// Diagnostics with only the attitude part.
    pub fn attitude_only(mode: usize, attitude: AttitudeError, r_c: Mat3) -> Self {
        Self {
            mode,
            attitude,
            r_c,
            omega_c: Vec3::zeros(),
            omega_c_dot: Vec3::zeros(),
            e_x: None,
            e_v: None,
        }
    }
}

/// One evaluation of a law.
#[derive(Clone, Debug)]
pub struct LawOutput<R> {
    /// The commanded (f, M), before any rotor saturation.
    pub input: Input,
    /// ζ̇ (and any discrete update, such as the next flight mode).
    pub rate: R,
    /// Errors and commands.
    pub diagnostics: Diagnostics,
}

/// A controller as a pure function of its parameters (`self`), its own state, and the
/// measured state (which carries the time t).
pub trait ControlLaw {
    /// The controller's own state ζ.
    type Own: Clone + Debug;
    /// Its rate ζ̇ (with any discrete update).
    type Rate: Clone + Debug;

    /// A short name for reports.
    fn name(&self) -> &str;

    /// ζ(0).
    fn initial_state(&self) -> Self::Own;

    /// (f, M), ζ̇ and diagnostics at the measured state. Pure: no side effects.
    fn evaluate(
        &self,
        own: &Self::Own,
        measured: &State,
    ) -> Result<LawOutput<Self::Rate>, ControlError>;

    /// ζ advanced by `dt` with the rate `rate` (explicit Euler plus any projection).
    fn advance(&self, own: &Self::Own, rate: &Self::Rate, dt: f64) -> Self::Own;
}

/// What the wrapper did on the last step.
#[derive(Clone, Debug)]
pub struct StepRecord {
    /// The input the law commanded.
    pub commanded: Input,
    /// The input handed to the plant (after rotor saturation, if any).
    pub applied: Input,
    /// The rotor thrusts f₁…f₄ actually applied, when a mixer is present.
    pub rotors: Option<[f64; 4]>,
    /// True when a rotor was clamped.
    pub saturated: bool,
    /// The law's diagnostics.
    pub diagnostics: Diagnostics,
}

/// A [`ControlLaw`] with its own state, run in step with the plant; implements
/// [`Controller`].
#[derive(Clone, Debug)]
pub struct Integrated<L: ControlLaw> {
    law: L,
    own: L::Own,
    mixer: Option<RotorMixer>,
    last: Option<StepRecord>,
}

impl<L: ControlLaw> Integrated<L> {
    /// The law, starting from its initial state, without rotor saturation.
    pub fn new(law: L) -> Self {
        let own = law.initial_state();
        Self {
            law,
            own,
            mixer: None,
            last: None,
        }
    }

    /// Saturates every rotor through `mixer` before the input reaches the plant.
    pub fn with_mixer(mut self, mixer: RotorMixer) -> Self {
        self.mixer = Some(mixer);
        self
    }

    /// The law (parameters).
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The controller's own state now.
    pub fn own_state(&self) -> &L::Own {
        &self.own
    }

    /// What happened on the last step, if any.
    pub fn last_step(&self) -> Option<&StepRecord> {
        self.last.as_ref()
    }

    /// Back to the initial own state.
    pub fn reset(&mut self) {
        self.own = self.law.initial_state();
        self.last = None;
    }
}

impl<L: ControlLaw> Controller for Integrated<L> {
    fn name(&self) -> &str {
        self.law.name()
    }

    fn step(&mut self, measured: &State, dt: f64) -> Result<Input, ControlError> {
        let out = self.law.evaluate(&self.own, measured)?;
        if !out.input.is_finite() {
            return Err(ControlError::Failed {
                name: self.law.name().to_string(),
                t: measured.t,
                problem: format!(
                    "non-finite command f = {}, M = {:?}",
                    out.input.f, out.input.moment
                ),
            });
        }
        let (applied, rotors, saturated) = match &self.mixer {
            Some(m) => {
                let s = m.saturate(&out.input);
                (s.input, Some(s.rotors), s.clamped)
            }
            None => (out.input, None, false),
        };
        self.own = self.law.advance(&self.own, &out.rate, dt);
        self.last = Some(StepRecord {
            commanded: out.input,
            applied,
            rotors,
            saturated,
            diagnostics: out.diagnostics,
        });
        Ok(applied)
    }
}
