//! The simulation loop of an assembly scenario: the controller (or the held open-loop
//! inputs) and a plant stepped together on the control grid, one trace row and one
//! diagnostics row every output step.

use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use slung_controllers::{
    AssemblyControlLaw, AssemblyController, AssemblyControllerState, AssemblyDiagnostics,
    IntegratedAssembly, PayloadAssemblyController,
};
use slung_plant::{AssemblyPlant, AssemblyState, Input};

use super::control::{AssemblyControl, AssemblyControllerSpec};
use super::scenario::AssemblyScenario;
use crate::HarnessError;

/// Payload distance from the set point (or from its start, open loop) beyond which a run
/// is declared diverged, m: far outside any thesis manoeuvre, and before an
/// overflow turns the state into NaN.
pub const DIVERGENCE_DISTANCE: f64 = 1e3;

/// What a finished assembly run reports.
#[derive(Clone, Debug)]
pub struct AssemblyRunOutcome {
    /// Control steps taken.
    pub steps: usize,
    /// Wall-clock time of the loop, s.
    pub wall_seconds: f64,
    /// The state at the end.
    pub final_state: AssemblyState,
}

/// The names of the diagnostics columns (`control.csv`) of a closed-loop scenario, `None`
/// for open loop. Per sample: `t`; `ex1..3` = x₀ − x₀d, m; `ev1..3` = v₀, m/s; `x0d1..3`;
/// `Psi0` (½tr(I − R₀), for a rod 1 − a·R₀a); `W0_1..3` = Ω₀, rad/s; `e_q` = Σ‖q_ij − e₃‖;
/// `e_omega` = Σ‖ω_ij‖, rad/s; per vehicle i = 1…n: `Psi{i}`, `eR{i}_1..3`, `eW{i}_1..3`
/// (rad/s), `Wc{i}_1..3` (Ω_ic, rad/s), `A{i}_1..3` (the ideal thrust vector Aᵢ, N,
/// inertial), `f{i}` (commanded thrust, N), `sat{i}` (1 when a rotor was clamped),
/// `eu{i}_1..3` (position integral eᵤ,ᵢ, N s) and `eI{i}_1..3` (attitude integral).
pub fn control_columns(s: &AssemblyScenario) -> Option<Vec<String>> {
    match &s.control {
        AssemblyControl::OpenLoop(_) => None,
        AssemblyControl::PayloadAssembly(_) => Some(diagnostic_columns(s.model.vehicle_count())),
    }
}

fn diagnostic_columns(n: usize) -> Vec<String> {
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

enum Driver {
    Open(Vec<Input>),
    Closed(Box<IntegratedAssembly<PayloadAssemblyController>>),
}

fn check_state(
    s: &AssemblyScenario,
    state: &AssemblyState,
    plant: &str,
) -> Result<(), HarnessError> {
    let diverged = |what: String| {
        HarnessError::Other(format!(
            "{}: {plant} plant: the run diverged at t = {:.4} s: {what}",
            s.path.display(),
            state.t
        ))
    };
    if !state.is_finite() {
        return Err(diverged("a state component is NaN or infinite".into()));
    }
    let reference = match &s.control {
        AssemblyControl::PayloadAssembly(c) => c.law.x0_d,
        AssemblyControl::OpenLoop(_) => s.initial.payload.x,
    };
    let d = (state.payload.x - reference).norm();
    if d > DIVERGENCE_DISTANCE {
        return Err(diverged(format!(
            "the payload is {d:.3e} m away (limit {DIVERGENCE_DISTANCE} m)"
        )));
    }
    Ok(())
}

/// Runs `s` on `plant` (built by [`build_plant`](super::build_plant)). `sample` receives
/// every output row: the state at the start of a control step, the inputs held over it
/// (one per vehicle, after any rotor saturation) and the controller's diagnostics row
/// ([`control_columns`]; `None` for open loop). The last row (t = duration) repeats the
/// last inputs, as no step starts there, with diagnostics evaluated at that state. A
/// progress bar is drawn on stderr when `progress` is set.
pub fn simulate(
    s: &AssemblyScenario,
    plant: &mut dyn AssemblyPlant,
    progress: bool,
    mut sample: impl FnMut(&AssemblyState, &[Input], Option<&[f64]>) -> Result<(), HarnessError>,
) -> Result<AssemblyRunOutcome, HarnessError> {
    let dt = s.control_step;
    let name = plant.name();
    let bar = if progress {
        let b = ProgressBar::new(s.steps as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent:>3}% eta {eta}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_message(format!("{} on {name}", s.name));
        b
    } else {
        ProgressBar::hidden()
    };
    let mut driver = match &s.control {
        AssemblyControl::OpenLoop(u) => Driver::Open(u.clone()),
        AssemblyControl::PayloadAssembly(c) => {
            Driver::Closed(Box::new(AssemblyControllerSpec::controller(c, &s.model)))
        }
    };
    let start = Instant::now();
    let mut row = Vec::new();
    let mut inputs: Vec<Input> = Vec::new();
    let fail = |e: String, t: f64| {
        HarnessError::Other(format!(
            "{}: {name} plant at t = {t:.4} s: {e}",
            s.path.display()
        ))
    };
    for k in 0..s.steps {
        let mut state = plant.state();
        state.t = k as f64 * dt;
        check_state(s, &state, name)?;
        let diag = match &mut driver {
            Driver::Open(u) => {
                inputs.clone_from(u);
                false
            }
            Driver::Closed(c) => {
                let own = c.own_state().clone();
                inputs = c
                    .step(&state, dt)
                    .map_err(|e| fail(e.to_string(), state.t))?;
                if k.is_multiple_of(s.output_every) {
                    let rec = c.last_step().ok_or_else(|| {
                        fail("the controller kept no record of its step".into(), state.t)
                    })?;
                    diagnostic_row(
                        state.t,
                        c.law(),
                        &own,
                        &rec.diagnostics,
                        &rec.saturated,
                        &mut row,
                    );
                }
                true
            }
        };
        if let Some((i, u)) = inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
            return Err(fail(
                format!(
                    "non-finite input for vehicle {}: f = {}, M = {:?}",
                    i + 1,
                    u.f,
                    u.moment
                ),
                state.t,
            ));
        }
        if k.is_multiple_of(s.output_every) {
            sample(&state, &inputs, diag.then_some(row.as_slice()))?;
        }
        plant
            .step(&inputs, dt)
            .map_err(|e| fail(e.to_string(), state.t))?;
        if k.is_multiple_of(256) {
            bar.set_position(k as u64);
        }
    }
    let mut final_state = plant.state();
    final_state.t = s.steps as f64 * dt;
    check_state(s, &final_state, name)?;
    if s.steps.is_multiple_of(s.output_every) {
        match &driver {
            Driver::Open(_) => sample(&final_state, &inputs, None)?,
            Driver::Closed(c) => {
                // The law is pure: evaluating it at the end state does not advance it.
                let out = c
                    .law()
                    .evaluate(c.own_state(), &final_state)
                    .map_err(|e| fail(e.to_string(), final_state.t))?;
                let sat = c
                    .last_step()
                    .map(|r| r.saturated.clone())
                    .unwrap_or_default();
                diagnostic_row(
                    final_state.t,
                    c.law(),
                    c.own_state(),
                    &out.diagnostics,
                    &sat,
                    &mut row,
                );
                sample(&final_state, &inputs, Some(&row))?;
            }
        }
    }
    bar.finish_and_clear();
    Ok(AssemblyRunOutcome {
        steps: s.steps,
        wall_seconds: start.elapsed().as_secs_f64(),
        final_state,
    })
}
