//! The controller a closed-loop run steps: an [`Integrated`] law from
//! `slung_controllers`, wrapped so that every step leaves a row of diagnostics (the
//! columns of `control.csv`, docs/trace-format.md) that the run loop reads through
//! [`Controller::last_diagnostics`]. The row is built when it is read, from the
//! measured state the wrapper keeps a copy of: a run writes one every output step, and
//! building it at every control step cost the Ch. 3 loop 1.6k instructions a step
//! (callgrind), a copy of the state ≈ 0.1k. The last trace row (at the end time, where no step
//! starts) is filled by [`Controller::probe_diagnostics`], which evaluates the pure law
//! at that state without advancing it. One wrapper for every law; what a row holds is
//! the law's ([`DiagnosticRow`]: `vehicle_diagnostics.rs` for Ch. 2–3,
//! `assembly_diagnostics.rs` for Ch. 4).

use std::cell::{Cell, OnceCell};

use slung_controllers::{
    measured_as, ControlError, ControlLaw, Controller, Integrated, Measured, RotorMixer, StepRecord,
};
use slung_models::System;
use slung_plant::{Input, SystemState};

/// A law whose steps leave a row of `control.csv`.
pub trait DiagnosticRow: ControlLaw {
    /// The column names on `system`.
    fn diagnostic_columns(&self, system: &System) -> Vec<String>;
    /// The row of a step at `measured` from own state `own` that did `step`, into
    /// `out`; `allocation` holds each vehicle's rotor allocation where its model has
    /// rotor data (rotor thrusts are reported without a mixer too).
    fn diagnostic_row(
        &self,
        measured: &Self::Measured,
        own: &Self::Own,
        step: &StepRecord<Self::Diagnostics>,
        allocation: &[Option<RotorMixer>],
        out: &mut Vec<f64>,
    );
}

/// An [`Integrated`] law that records its diagnostics.
pub struct Instrumented<L: ControlLaw> {
    inner: Integrated<L>,
    system: System,
    allocation: Vec<Option<RotorMixer>>,
    /// The state the last step measured (copied into the same vectors each step).
    measured: Option<SystemState>,
    /// The row of the last step, built on its first read.
    row: OnceCell<Vec<f64>>,
    /// An earlier row's storage, for the next row to be built in.
    spare: Cell<Vec<f64>>,
}

impl<L: DiagnosticRow> Instrumented<L> {
    /// `inner` (with its mixers) controlling `system`.
    pub fn new(inner: Integrated<L>, system: &System) -> Self {
        Self {
            inner,
            allocation: system
                .quadrotors()
                .map(|q| q.rotors.as_ref().map(RotorMixer::new))
                .collect(),
            system: system.clone(),
            measured: None,
            row: OnceCell::new(),
            spare: Cell::new(Vec::new()),
        }
    }

    /// The wrapped controller (own state, last step).
    pub fn inner(&self) -> &Integrated<L> {
        &self.inner
    }
}

impl<L: DiagnosticRow> Controller for Instrumented<L> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(
        &mut self,
        measured: &SystemState,
        dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        self.inner.step(measured, dt, inputs)?;
        match &mut self.measured {
            Some(m) => m.clone_from(measured),
            None => self.measured = Some(measured.clone()),
        }
        if let Some(row) = self.row.take() {
            self.spare.set(row);
        }
        Ok(())
    }

    fn diagnostic_columns(&self) -> Vec<String> {
        self.inner.law().diagnostic_columns(&self.system)
    }

    fn last_diagnostics(&self) -> Option<&[f64]> {
        // The row is of the own state the step started from, which the wrapper keeps.
        let measured = self.measured.as_ref()?;
        let state = L::Measured::from_system(measured)?;
        let own = self.inner.own_state_before_last_step()?;
        let step = self.inner.last_step()?;
        let row = self.row.get_or_init(|| {
            let mut row = self.spare.take();
            self.inner
                .law()
                .diagnostic_row(state, own, step, &self.allocation, &mut row);
            row
        });
        (!row.is_empty()).then_some(row.as_slice())
    }

    fn probe_diagnostics(&self, measured: &SystemState) -> Result<Option<Vec<f64>>, ControlError> {
        let state: &L::Measured = measured_as(self.inner.name(), measured)?;
        let own = self.inner.own_state();
        // The law is pure: evaluating it at the end state does not advance it.
        let out = self.inner.law().evaluate(own, state)?;
        let step = self.inner.record_of(out.inputs, out.diagnostics);
        let mut row = Vec::with_capacity(64);
        self.inner
            .law()
            .diagnostic_row(state, own, &step, &self.allocation, &mut row);
        Ok(Some(row))
    }
}
