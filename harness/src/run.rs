//! The simulation loop: a controller and a plant stepped together on the control grid.

use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use slung_controllers::{
    Controller, FlexibleCableController, GeometricController, OpenLoopSchedule,
};
use slung_plant::{Input, Plant, State};

use crate::control::cable::CableSpec;
use crate::control::geometric::GeometricSpec;
use crate::control::instrumented::{Instrumented, InstrumentedController};
use crate::scenario::{ControlSpec, Scenario};
use crate::HarnessError;

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Control steps taken.
    pub steps: usize,
    /// Wall-clock time of the loop, s.
    pub wall_seconds: f64,
    /// The state at the end.
    pub final_state: State,
}

/// The controller a scenario asks for, from its initial own state.
pub fn controller_for(scenario: &Scenario) -> Box<dyn Controller> {
    match &scenario.control {
        ControlSpec::OpenLoop(s) => Box::new(OpenLoopSchedule::clone(s)),
        ControlSpec::Geometric(g) => geometric(g, scenario),
        ControlSpec::FlexibleCable(c) => cable(c, scenario),
    }
}

/// The closed-loop controller of a scenario with its diagnostics
/// ([`InstrumentedController`]); `None` for an open-loop scenario.
pub fn instrumented_controller_for(scenario: &Scenario) -> Option<Box<dyn InstrumentedController>> {
    match &scenario.control {
        ControlSpec::OpenLoop(_) => None,
        ControlSpec::Geometric(g) => Some(geometric(g, scenario)),
        ControlSpec::FlexibleCable(c) => Some(cable(c, scenario)),
    }
}

fn geometric(g: &GeometricSpec, s: &Scenario) -> Box<Instrumented<GeometricController>> {
    Box::new(Instrumented::new(g.law.clone(), g.mixer, &s.model))
}

fn cable(c: &CableSpec, s: &Scenario) -> Box<Instrumented<FlexibleCableController>> {
    Box::new(Instrumented::new(c.law.clone(), c.mixer, &s.model))
}

/// Runs `scenario` on `plant`. `sample` receives every output row: the state at the
/// start of a control step and the input held over it (the last row repeats the last
/// input, as no step starts there). A progress bar is drawn on stderr when `progress`
/// is set and stderr is a terminal.
pub fn simulate(
    scenario: &Scenario,
    plant: &mut dyn Plant,
    controller: &mut dyn Controller,
    progress: bool,
    mut sample: impl FnMut(&State, &Input) -> Result<(), HarnessError>,
) -> Result<RunOutcome, HarnessError> {
    let dt = scenario.control_step;
    let bar = if progress {
        let b = ProgressBar::new(scenario.steps as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent:>3}% eta {eta}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_message(format!("{} on {}", scenario.name, plant.name()));
        b
    } else {
        ProgressBar::hidden()
    };
    let start = Instant::now();
    let mut input = Input::zero();
    // One state buffer for the whole run: no allocation per control step.
    let mut state = plant.state();
    for k in 0..scenario.steps {
        plant.read_state(&mut state);
        // Time on the grid exactly, whatever the plant accumulated.
        state.t = k as f64 * dt;
        input = controller.step(&state, dt)?;
        if !input.is_finite() {
            return Err(HarnessError::Other(format!(
                "controller {} gave a non-finite input at t = {} s",
                controller.name(),
                state.t
            )));
        }
        if k.is_multiple_of(scenario.output_every) {
            sample(&state, &input)?;
        }
        plant.step(&input, dt)?;
        if k.is_multiple_of(256) {
            bar.set_position(k as u64);
        }
    }
    let mut final_state = plant.state();
    final_state.t = scenario.steps as f64 * dt;
    if scenario.steps.is_multiple_of(scenario.output_every) {
        sample(&final_state, &input)?;
    }
    bar.finish_and_clear();
    Ok(RunOutcome {
        steps: scenario.steps,
        wall_seconds: start.elapsed().as_secs_f64(),
        final_state,
    })
}
