//! The `control.csv` columns of the Ch. 4 controller (docs/trace-format.md,
//! "Assemblies"): the thesis' §4.5 quantities — the payload errors e_x₀, e_v₀, its
//! attitude error Ψ₀ and rate Ω₀, the link errors e_q, e_ω — and per vehicle the
//! attitude errors, the commanded rate Ω_ic, the ideal thrust vector Aᵢ (Eq. 4.39), the
//! thrust, the rotor saturation and the integrals.

use slung_controllers::{PayloadAssemblyController, RotorMixer, StepRecord};
use slung_models::System;
use slung_plant::AssemblyState;

use super::instrumented::DiagnosticRow;

impl DiagnosticRow for PayloadAssemblyController {
    fn diagnostic_columns(&self, _system: &System) -> Vec<String> {
        diagnostic_columns(self.lin.vehicles())
    }

    fn diagnostic_row(
        &self,
        state: &AssemblyState,
        own: &Self::Own,
        step: &StepRecord<Self::Diagnostics>,
        _allocation: &[Option<RotorMixer>],
        out: &mut Vec<f64>,
    ) {
        let (d, saturated, law) = (&step.diagnostics, &step.saturated, self);
        out.clear();
        out.push(state.t);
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
