//! The one interface over scenarios of every kind: what the run loop, the trace, the
//! run record, the commands and the library need of a scenario, whichever TOML form it
//! was read from (a vehicle scenario, [`VehicleScenario`], or an assembly scenario,
//! [`AssemblyScenario`]: their `[initial]`, `[input]` and `[controller]` tables differ
//! as the thesis' systems do). [`load`] reads either; the kind follows from the model
//! file, as for `slung check-model`.

use std::path::Path;

use slung_controllers::{Controller, Integrated, OpenLoopSchedule};
use slung_models::System;
use slung_plant::{Plant, SystemState};

use crate::assembly::instrumented::InstrumentedAssembly;
use crate::assembly::{scenario_kind, AssemblyControl, AssemblyScenario, ScenarioKind};
use crate::plants::PlantKind;
use crate::run::RunGrid;
use crate::scenario::VehicleScenario;
use crate::HarnessError;

/// A scenario ready to run: every value checked.
pub trait Scenario: Send + Sync {
    /// The file it came from.
    fn path(&self) -> &Path;
    /// Its name (file stem unless given).
    fn name(&self) -> &str;
    /// The system simulated.
    fn system(&self) -> &System;
    /// The state at t = 0.
    fn initial_state(&self) -> SystemState;
    /// Simulated time, s.
    fn duration(&self) -> f64;
    /// The time grid.
    fn grid(&self) -> RunGrid;
    /// A plant of `kind` at the initial state, with the scenario's disturbance and plant
    /// options.
    fn build_plant(&self, kind: PlantKind) -> Result<Box<dyn Plant>, HarnessError>;
    /// A fresh controller at its initial own state: the scenario's closed-loop law with
    /// its diagnostics, or its open-loop schedule.
    fn controller(&self) -> Box<dyn Controller>;
    /// True when the scenario has a `[controller]` (and so a `control.csv`).
    fn is_closed_loop(&self) -> bool;
    /// The scenario as resolved, for `run.json` (thesis frame).
    fn resolved_json(&self) -> serde_json::Value;
}

/// Reads and checks the scenario at `path`, of whichever kind its model file is.
pub fn load(path: &Path) -> Result<Box<dyn Scenario>, HarnessError> {
    Ok(match scenario_kind(path)? {
        ScenarioKind::Vehicle => Box::new(VehicleScenario::load(path)?),
        ScenarioKind::Assembly => Box::new(AssemblyScenario::load(path)?),
    })
}

/// The accessors both scenario forms answer from the fields they share (path, name,
/// system, duration and the time grid).
macro_rules! common_accessors {
    () => {
        fn path(&self) -> &Path {
            &self.path
        }
        fn name(&self) -> &str {
            &self.name
        }
        fn system(&self) -> &System {
            &self.system
        }
        fn duration(&self) -> f64 {
            self.duration
        }
        fn grid(&self) -> RunGrid {
            RunGrid {
                name: self.name.clone(),
                steps: self.steps,
                control_step: self.control_step,
                output_every: self.output_every,
            }
        }
    };
}

impl Scenario for VehicleScenario {
    common_accessors!();
    fn initial_state(&self) -> SystemState {
        SystemState::Vehicle(self.initial.clone())
    }
    fn build_plant(&self, kind: PlantKind) -> Result<Box<dyn Plant>, HarnessError> {
        crate::plants::build(kind, self)
            .map_err(|e| HarnessError::scenario(&self.path, format!("{} plant: {e}", kind.name())))
    }
    fn controller(&self) -> Box<dyn Controller> {
        crate::control::controller_for(self)
    }
    fn is_closed_loop(&self) -> bool {
        !matches!(self.control, crate::scenario::ControlSpec::OpenLoop(_))
    }
    fn resolved_json(&self) -> serde_json::Value {
        crate::run_record::scenario_json(self)
    }
}

impl Scenario for AssemblyScenario {
    common_accessors!();
    fn initial_state(&self) -> SystemState {
        SystemState::Assembly(self.initial.clone())
    }
    fn build_plant(&self, kind: PlantKind) -> Result<Box<dyn Plant>, HarnessError> {
        crate::assembly::build_plant(kind, self)
    }
    fn controller(&self) -> Box<dyn Controller> {
        match &self.control {
            AssemblyControl::OpenLoop(u) => Box::new(OpenLoopSchedule::constant(u.clone())),
            AssemblyControl::PayloadAssembly(c) => {
                let inner = Integrated::new(c.law.clone());
                let inner = if c.mixer {
                    inner.with_rotors_of(&self.system)
                } else {
                    inner
                };
                Box::new(InstrumentedAssembly::new(inner))
            }
        }
    }
    fn is_closed_loop(&self) -> bool {
        matches!(self.control, AssemblyControl::PayloadAssembly(_))
    }
    fn resolved_json(&self) -> serde_json::Value {
        crate::assembly::record::scenario_json(self)
    }
}
