//! The controller a closed-loop run steps: an [`Integrated`] law from
//! `slung_controllers`, wrapped so that every step leaves a row of diagnostics (the
//! columns of `control.csv`, docs/trace-format.md) that the run loop reads through
//! [`Controller::last_diagnostics`]. The last trace row (at the end time, where no step
//! starts) is filled by [`Controller::probe_diagnostics`], which evaluates the pure law
//! at that state without advancing it. One wrapper for every law; what a row holds is
//! the law's ([`DiagnosticRow`]: `vehicle_diagnostics.rs` for Ch. 2–3,
//! `assembly_diagnostics.rs` for Ch. 4).

use slung_controllers::{
    measured_as, ControlError, ControlLaw, Controller, Integrated, RotorMixer, StepRecord,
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
    /// The row of the last step.
    row: Vec<f64>,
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
            row: Vec::new(),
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
        let state: &L::Measured = measured_as(self.inner.name(), measured)?;
        self.inner.step(measured, dt, inputs)?;
        // The row is of the own state the step started from, which the wrapper keeps.
        let (Some(own), Some(step)) = (
            self.inner.own_state_before_last_step(),
            self.inner.last_step(),
        ) else {
            return Err(ControlError::Failed {
                name: self.inner.name().to_string(),
                t: measured.t(),
                problem: "the controller kept no record of its step".into(),
            });
        };
        self.inner
            .law()
            .diagnostic_row(state, own, step, &self.allocation, &mut self.row);
        Ok(())
    }

    fn diagnostic_columns(&self) -> Vec<String> {
        self.inner.law().diagnostic_columns(&self.system)
    }

    fn last_diagnostics(&self) -> Option<&[f64]> {
        (!self.row.is_empty()).then_some(self.row.as_slice())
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
