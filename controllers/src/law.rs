//! Controllers as pure functions, and the thin stateful wrapper that runs them.
//!
//! A [`ControlLaw`] is a pure map
//!
//! (parameters, own state ζ, measured state, t) ↦ (one (fᵢ, Mᵢ) per vehicle, ζ̇, diagnostics),
//!
//! where ζ is the controller's own state (adaptive estimates θ̄, integral terms e_I, e_𝐱,
//! the active flight mode). [`Integrated`] implements [`Controller`] on top of it for
//! every kind of system: at the start of each control step [t_k, t_k + dt) it evaluates
//! the law at the measured state, holds the resulting inputs over the step (the plant's
//! zero-order hold), and advances ζ over the *same* step by the explicit Euler rule
//! ζ_{k+1} = ζ_k + dt ζ̇(t_k) (then the law may project ζ back onto its admissible set,
//! e.g. ‖θ̄_x‖ ≤ B_θ). The integral terms are therefore left Riemann sums of their
//! integrands on the control grid: exactly what a sampled-data implementation computes,
//! first-order accurate in dt, and consistent with the held input (both use only the
//! state measured at t_k).
//!
//! When a vehicle has rotors, the wrapper can saturate each of its rotors (see
//! [`RotorMixer`]) so the plant receives the (f, M) the rotors can produce; the law's
//! own state is advanced with the rates it computed (which do not depend on the input).
//!
//! A law reads the coordinates of its kind of system ([`Measured`]): the Ch. 2–3 laws a
//! [`State`], the Ch. 4 law an [`AssemblyState`].

use std::fmt::Debug;

use slung_models::System;
use slung_plant::{AssemblyState, Input, State, SystemState};

use crate::{ControlError, Controller, RotorMixer};

/// The coordinates a law reads, taken out of the one [`SystemState`].
pub trait Measured {
    /// These coordinates of `state`, `None` when it is of the other kind.
    fn from_system(state: &SystemState) -> Option<&Self>;
    /// t, s.
    fn time(&self) -> f64;
}

impl Measured for State {
    fn from_system(state: &SystemState) -> Option<&Self> {
        state.as_vehicle()
    }
    fn time(&self) -> f64 {
        self.t
    }
}

impl Measured for AssemblyState {
    fn from_system(state: &SystemState) -> Option<&Self> {
        state.as_assembly()
    }
    fn time(&self) -> f64 {
        self.t
    }
}

/// The coordinates `M` of `state`, or the error of controller `name` for a state of
/// another kind of system than its law reads.
pub fn measured_as<'a, M: Measured + ?Sized>(
    name: &str,
    state: &'a SystemState,
) -> Result<&'a M, ControlError> {
    M::from_system(state).ok_or_else(|| ControlError::Failed {
        name: name.to_string(),
        t: state.t(),
        problem: "the measured state is of another kind of system than the law's".into(),
    })
}

/// One evaluation of a law.
#[derive(Clone, Debug)]
pub struct LawOutput<R, D> {
    /// The commanded (fᵢ, Mᵢ), one per vehicle in model order, before any rotor
    /// saturation.
    pub inputs: Vec<Input>,
    /// ζ̇ (and any discrete update, such as the next flight mode).
    pub rate: R,
    /// Errors and commands.
    pub diagnostics: D,
}

/// A controller as a pure function of its parameters (`self`), its own state, and the
/// measured state (which carries the time t).
pub trait ControlLaw {
    /// The controller's own state ζ.
    type Own: Clone + Debug;
    /// Its rate ζ̇ (with any discrete update).
    type Rate: Clone + Debug;
    /// What it reports besides the inputs.
    type Diagnostics: Clone + Debug;
    /// The coordinates it reads.
    type Measured: Measured + ?Sized;

    /// A short name for reports.
    fn name(&self) -> &str;

    /// ζ(0).
    fn initial_state(&self) -> Self::Own;

    /// The inputs, ζ̇ and diagnostics at the measured state. Pure: no side effects.
    fn evaluate(
        &self,
        own: &Self::Own,
        measured: &Self::Measured,
    ) -> Result<LawOutput<Self::Rate, Self::Diagnostics>, ControlError>;

    /// ζ advanced by `dt` with the rate `rate` (explicit Euler plus any projection),
    /// written into `next`: an own state no longer needed, whose storage the law reuses
    /// ([`Integrated`] passes the one of two steps ago, so a step allocates nothing for
    /// it). Every part of `next` is overwritten.
    fn advance_into(&self, own: &Self::Own, rate: &Self::Rate, dt: f64, next: &mut Self::Own);

    /// ζ advanced by `dt` with the rate `rate`, as a new own state ([`advance_into`]
    /// into a blank one).
    ///
    /// [`advance_into`]: Self::advance_into
    fn advance(&self, own: &Self::Own, rate: &Self::Rate, dt: f64) -> Self::Own {
        let mut next = self.initial_state();
        self.advance_into(own, rate, dt, &mut next);
        next
    }

    /// The error of this law at time `t`: it is reported under the law's name.
    fn fail(&self, t: f64, problem: String) -> ControlError {
        ControlError::Failed {
            name: self.name().to_string(),
            t,
            problem,
        }
    }
}

/// What the wrapper did on the last step, per vehicle.
#[derive(Clone, Debug)]
pub struct StepRecord<D> {
    /// The inputs the law commanded.
    pub commanded: Vec<Input>,
    /// The inputs handed to the plant (after rotor saturation, if any).
    pub applied: Vec<Input>,
    /// The rotor thrusts f₁…f₄ actually applied, for each vehicle with a mixer.
    pub rotors: Vec<Option<[f64; 4]>>,
    /// True for each vehicle of which a rotor was clamped.
    pub saturated: Vec<bool>,
    /// The law's diagnostics.
    pub diagnostics: D,
}

/// A [`ControlLaw`] with its own state, run in step with the plant; implements
/// [`Controller`].
#[derive(Clone, Debug)]
pub struct Integrated<L: ControlLaw> {
    law: L,
    own: L::Own,
    /// The own state the last step started from (kept, instead of dropped, so that a
    /// caller reporting on that step need not copy it before the step).
    previous: Option<L::Own>,
    mixers: Vec<Option<RotorMixer>>,
    last: Option<StepRecord<L::Diagnostics>>,
}

impl<L: ControlLaw> Integrated<L> {
    /// The law, starting from its initial state, without rotor saturation.
    pub fn new(law: L) -> Self {
        let own = law.initial_state();
        Self {
            law,
            own,
            previous: None,
            mixers: Vec::new(),
            last: None,
        }
    }

    /// Saturates the rotors of vehicle i through `mixers[i]` (none where `None`) before
    /// the inputs reach the plant.
    pub fn with_mixers(mut self, mixers: Vec<Option<RotorMixer>>) -> Self {
        self.mixers = mixers;
        self
    }

    /// Saturates the rotors of every vehicle of `model` that has rotor data.
    pub fn with_rotors_of(self, model: &System) -> Self {
        let mixers = model
            .quadrotors()
            .map(|q| q.rotors.as_ref().map(RotorMixer::new))
            .collect();
        self.with_mixers(mixers)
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
    pub fn last_step(&self) -> Option<&StepRecord<L::Diagnostics>> {
        self.last.as_ref()
    }

    /// The own state the last step started from, if there was one.
    pub fn own_state_before_last_step(&self) -> Option<&L::Own> {
        self.previous.as_ref()
    }

    /// Back to the initial own state.
    pub fn reset(&mut self) {
        self.own = self.law.initial_state();
        self.previous = None;
        self.last = None;
    }

    /// The inputs held over [t, t + dt) at `measured` in the law's own coordinates,
    /// with ζ advanced over the step.
    pub fn step_measured(
        &mut self,
        measured: &L::Measured,
        dt: f64,
    ) -> Result<&[Input], ControlError> {
        let out = self.law.evaluate(&self.own, measured)?;
        if let Some((i, u)) = out.inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
            return Err(self.law.fail(
                measured.time(),
                format!(
                    "non-finite command for vehicle {}: f = {}, M = {:?}",
                    i + 1,
                    u.f,
                    u.moment
                ),
            ));
        }
        // ζ_{k+1} into the storage of ζ_{k−1}, and this step's record into the last
        // one's: a step allocates nothing here once the first has run.
        let next = match self.previous.take() {
            Some(mut spare) => {
                self.law.advance_into(&self.own, &out.rate, dt, &mut spare);
                spare
            }
            None => self.law.advance(&self.own, &out.rate, dt),
        };
        self.previous = Some(std::mem::replace(&mut self.own, next));
        if let Some(record) = &mut self.last {
            fill_record(&self.mixers, record, out.inputs, out.diagnostics);
        } else {
            self.last = Some(self.record_of(out.inputs, out.diagnostics));
        }
        Ok(self.last.as_ref().map_or(&[], |r| r.applied.as_slice()))
    }

    /// What a step commanding `commanded` would apply: each vehicle's command through
    /// its mixer (rotor thrusts clamped, Ch. 2 §2.4) where it has one, as it is
    /// otherwise. Pure, so that the end state's diagnostics can be evaluated without a
    /// step.
    pub fn record_of(
        &self,
        commanded: Vec<Input>,
        diagnostics: L::Diagnostics,
    ) -> StepRecord<L::Diagnostics> {
        let n = commanded.len();
        let mut record = StepRecord {
            commanded: Vec::new(),
            applied: Vec::with_capacity(n),
            rotors: Vec::with_capacity(n),
            saturated: Vec::with_capacity(n),
            diagnostics,
        };
        fill_applied(&self.mixers, &mut record, &commanded);
        record.commanded = commanded;
        record
    }
}

/// `record` made the record of a step commanding `commanded` ([`Integrated::record_of`]),
/// in the vectors it has.
fn fill_record<D>(
    mixers: &[Option<RotorMixer>],
    record: &mut StepRecord<D>,
    commanded: Vec<Input>,
    diagnostics: D,
) {
    fill_applied(mixers, record, &commanded);
    record.commanded = commanded;
    record.diagnostics = diagnostics;
}

/// `record`'s applied inputs, rotor thrusts and saturation flags for `commanded`: each
/// vehicle's command through its mixer where it has one, as it is otherwise.
fn fill_applied<D>(mixers: &[Option<RotorMixer>], record: &mut StepRecord<D>, commanded: &[Input]) {
    record.applied.clear();
    record.rotors.clear();
    record.saturated.clear();
    for (i, u) in commanded.iter().enumerate() {
        match mixers.get(i).and_then(Option::as_ref) {
            Some(m) => {
                let s = m.saturate(u);
                record.applied.push(s.input);
                record.rotors.push(Some(s.rotors));
                record.saturated.push(s.clamped);
            }
            None => {
                record.applied.push(*u);
                record.rotors.push(None);
                record.saturated.push(false);
            }
        }
    }
}

impl<L: ControlLaw> Controller for Integrated<L> {
    fn name(&self) -> &str {
        self.law.name()
    }

    fn step(
        &mut self,
        measured: &SystemState,
        dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let m = measured_as::<L::Measured>(self.law.name(), measured)?;
        let applied = self.step_measured(m, dt)?;
        if applied.len() != inputs.len() {
            let given = applied.len();
            return Err(ControlError::Failed {
                name: self.law.name().to_string(),
                t: measured.t(),
                problem: format!("the law gave {given} inputs for {} vehicles", inputs.len()),
            });
        }
        inputs.copy_from_slice(applied);
        Ok(())
    }
}
