//! The Ch. 4 controller of a closed-loop assembly run: the [`Integrated`]
//! [`PayloadAssemblyController`], wrapped so that every step leaves a row of the thesis'
//! §4.5 quantities (the columns of `control.csv`, docs/trace-format.md "Assemblies")
//! for the run loop ([`Controller::last_diagnostics`]); the last row, where no step
//! starts, evaluates the pure law at the end state ([`Controller::probe_diagnostics`]).

use slung_controllers::{
    measured_as, AssemblyControllerState, AssemblyDiagnostics, ControlError, ControlLaw,
    Controller, Integrated, PayloadAssemblyController,
};
use slung_plant::{AssemblyState, Input, SystemState};

/// The Ch. 4 law with its diagnostics.
pub struct InstrumentedAssembly {
    inner: Integrated<PayloadAssemblyController>,
    row: Vec<f64>,
}

impl InstrumentedAssembly {
    /// Runs `inner`, recording its diagnostics.
    pub fn new(inner: Integrated<PayloadAssemblyController>) -> Self {
        Self {
            inner,
            row: Vec::new(),
        }
    }

    /// The wrapped controller (own state, last step).
    pub fn inner(&self) -> &Integrated<PayloadAssemblyController> {
        &self.inner
    }
}

impl Controller for InstrumentedAssembly {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(
        &mut self,
        measured: &SystemState,
        dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let t = measured.t();
        let own = self.inner.own_state().clone();
        self.inner.step(measured, dt, inputs)?;
        let rec = self.inner.last_step().ok_or_else(|| ControlError::Failed {
            name: self.inner.name().to_string(),
            t,
            problem: "the controller kept no record of its step".into(),
        })?;
        diagnostic_row(
            t,
            self.inner.law(),
            &own,
            &rec.diagnostics,
            &rec.saturated,
            &mut self.row,
        );
        Ok(())
    }

    fn diagnostic_columns(&self) -> Vec<String> {
        diagnostic_columns(self.inner.law().lin.vehicles())
    }

    fn last_diagnostics(&self) -> Option<&[f64]> {
        (!self.row.is_empty()).then_some(self.row.as_slice())
    }

    fn probe_diagnostics(&self, measured: &SystemState) -> Result<Option<Vec<f64>>, ControlError> {
        let state: &AssemblyState = measured_as(self.inner.name(), measured)?;
        // The law is pure: evaluating it at the end state does not advance it.
        let out = self.inner.law().evaluate(self.inner.own_state(), state)?;
        let sat = self
            .inner
            .last_step()
            .map(|r| r.saturated.clone())
            .unwrap_or_default();
        let mut row = Vec::new();
        diagnostic_row(
            state.t,
            self.inner.law(),
            self.inner.own_state(),
            &out.diagnostics,
            &sat,
            &mut row,
        );
        Ok(Some(row))
    }
}

/// The names of the diagnostics columns (`control.csv`) of the Ch. 4 controller on `n`
/// vehicles. Per sample: `t`; `ex1..3` = x₀ − x₀d, m; `ev1..3` = v₀, m/s; `x0d1..3`;
/// `Psi0` (½tr(I − R₀), for a rod 1 − a·R₀a); `W0_1..3` = Ω₀, rad/s; `e_q` = Σ‖q_ij − e₃‖;
/// `e_omega` = Σ‖ω_ij‖, rad/s; per vehicle i = 1…n: `Psi{i}`, `eR{i}_1..3`, `eW{i}_1..3`
/// (rad/s), `Wc{i}_1..3` (Ω_ic, rad/s), `A{i}_1..3` (the ideal thrust vector Aᵢ, N,
/// inertial), `f{i}` (commanded thrust, N), `sat{i}` (1 when a rotor was clamped),
/// `eu{i}_1..3` (position integral eᵤ,ᵢ, N s) and `eI{i}_1..3` (attitude integral).
pub fn diagnostic_columns(n: usize) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    for p in ["ex", "ev", "x0d"] {
        for k in 1..=3 {
            c.push(format!("{p}{k}"));
        }
    }
    c.push("Psi0".into());
    for k in 1..=3 {
        c.push(format!("W0_{k}"));
    }
    c.push("e_q".into());
    c.push("e_omega".into());
    for i in 1..=n {
        c.push(format!("Psi{i}"));
        for p in ["eR", "eW", "Wc", "A"] {
            for k in 1..=3 {
                c.push(format!("{p}{i}_{k}"));
            }
        }
        c.push(format!("f{i}"));
        c.push(format!("sat{i}"));
        for p in ["eu", "eI"] {
            for k in 1..=3 {
                c.push(format!("{p}{i}_{k}"));
            }
        }
    }
    c
}

fn diagnostic_row(
    t: f64,
    law: &PayloadAssemblyController,
    own: &AssemblyControllerState,
    d: &AssemblyDiagnostics,
    saturated: &[bool],
    out: &mut Vec<f64>,
) {
    out.clear();
    out.push(t);
    out.extend(d.e_x0.iter());
    out.extend(d.e_v0.iter());
    out.extend(law.x0_d.iter());
    out.push(d.psi0);
    out.extend(d.omega0.iter());
    out.push(d.e_q);
    out.push(d.e_omega);
    for (i, v) in d.vehicles.iter().enumerate() {
        out.push(v.attitude.psi);
        out.extend(v.attitude.e_r.iter());
        out.extend(v.attitude.e_omega.iter());
        out.extend(v.omega_c.iter());
        out.extend(v.a.iter());
        out.push(v.f);
        out.push(if saturated.get(i).copied().unwrap_or(false) {
            1.0
        } else {
            0.0
        });
        for k in 0..3 {
            out.push(own.e_u.get(3 * i + k).copied().unwrap_or(0.0));
        }
        out.extend(own.e_i[i].iter());
    }
}
