//! The simulation loop: a controller and a plant stepped together on the control grid,
//! for every kind of system. One trace row (and, for a controller that reports them,
//! one diagnostics row) every output step.

use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use slung_controllers::Controller;
use slung_plant::{Input, Plant, SystemState};

use crate::HarnessError;

/// Distance of the root body (the rigid payload, or the vehicle) from where it started
/// beyond which a run is declared diverged, m: far outside any thesis manoeuvre, and
/// before an overflow turns the state into NaN.
pub const DIVERGENCE_DISTANCE: f64 = 1e3;

/// The position of the root body of `state`: the rigid payload, or the vehicle.
fn root_position(model: &slung_models::System, state: &SystemState) -> slung_geometry::Vec3 {
    match state.rigid_payload() {
        Some(p) => p.x,
        None => state.vehicle(model, 0).x,
    }
}

/// The time grid of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunGrid {
    /// The scenario's name (for the progress bar).
    pub name: String,
    /// Control steps.
    pub steps: usize,
    /// Control step (the input hold), s.
    pub control_step: f64,
    /// A sample every this many control steps.
    pub output_every: usize,
}

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Control steps taken.
    pub steps: usize,
    /// Wall-clock time of the loop, s.
    pub wall_seconds: f64,
    /// The state at the end.
    pub final_state: SystemState,
}

/// Runs `plant` under `controller` on `grid`. `sample` receives every output row: the
/// state at the start of a control step, the inputs held over it (one per vehicle, as
/// the plant received them) and the controller's diagnostics row (`None` for a
/// controller that reports none). The last row (t = steps · dt) repeats the last inputs,
/// as no step starts there, with the diagnostics the controller gives at that state
/// without stepping. A progress bar is drawn on stderr when `progress` is set.
pub fn simulate(
    grid: &RunGrid,
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    progress: bool,
    mut sample: impl FnMut(&SystemState, &[Input], Option<&[f64]>) -> Result<(), HarnessError>,
) -> Result<RunOutcome, HarnessError> {
    let dt = grid.control_step;
    let bar = if progress {
        let b = ProgressBar::new(grid.steps as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent:>3}% eta {eta}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_message(format!("{} on {}", grid.name, plant.name()));
        b
    } else {
        ProgressBar::hidden()
    };
    let start = Instant::now();
    let mut inputs = vec![Input::zero(); plant.model().vehicle_count()];
    // One state buffer for the whole run: no allocation per control step.
    let mut state = plant.state();
    let model = plant.model().clone();
    let start_position = root_position(&model, &state);
    let check = |s: &SystemState| {
        let diverged = |what: String| {
            HarnessError::Other(format!("the run diverged at t = {:.4} s: {what}", s.t()))
        };
        if !s.is_finite() {
            return Err(diverged("a state component is NaN or infinite".into()));
        }
        let d = (root_position(&model, s) - start_position).norm();
        if d > DIVERGENCE_DISTANCE {
            return Err(diverged(format!(
                "the {} is {d:.3e} m from where it started (limit {DIVERGENCE_DISTANCE} m)",
                if s.rigid_payload().is_some() {
                    "payload"
                } else {
                    "vehicle"
                }
            )));
        }
        Ok(())
    };
    for k in 0..grid.steps {
        // Time on the grid exactly, whatever the plant accumulated.
        let t = k as f64 * dt;
        if let Some(signal) = crate::interrupt::pending() {
            return Err(HarnessError::Interrupted { signal, t: Some(t) });
        }
        plant.read_state(&mut state);
        state.set_t(t);
        check(&state)?;
        controller.step(&state, dt, &mut inputs)?;
        if let Some((i, u)) = inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
            return Err(HarnessError::Other(format!(
                "controller {} gave a non-finite input for vehicle {} at t = {t} s: f = {}, \
                 M = {:?}",
                controller.name(),
                i + 1,
                u.f,
                u.moment
            )));
        }
        if k.is_multiple_of(grid.output_every) {
            sample(&state, &inputs, controller.last_diagnostics())?;
        }
        plant.step(&inputs, dt)?;
        if k.is_multiple_of(256) {
            bar.set_position(k as u64);
        }
    }
    let mut final_state = plant.state();
    final_state.set_t(grid.steps as f64 * dt);
    check(&final_state)?;
    if grid.steps.is_multiple_of(grid.output_every) {
        let row = controller.probe_diagnostics(&final_state)?;
        sample(&final_state, &inputs, row.as_deref())?;
    }
    bar.finish_and_clear();
    Ok(RunOutcome {
        steps: grid.steps,
        wall_seconds: start.elapsed().as_secs_f64(),
        final_state,
    })
}
