//! Scenarios: what to simulate, from where, under which inputs, for how long
//! (docs/scenario-format.md).
//!
//! [`Scenario`] is the one interface over scenarios of every kind: what the run loop,
//! the trace, the run record, the commands and the library need of a scenario,
//! whichever TOML form it was read from. [`load`] reads either; the kind follows from
//! the model file ([`scenario_kind`]), as for `slung check-model`.
//!
//! * [`file`](mod@file): the parts every scenario file has (time grid, `[plant]`,
//!   `[crossval]`, open or closed loop), generic over the kind's own tables;
//! * [`values`]: checked numbers, vectors, rotations and thrusts; [`options`]: the
//!   plant and cross-validation options;
//! * [`vehicle`]: [`VehicleScenario`], one quadrotor with its cable (Ch. 2–3);
//! * [`assembly`]: [`AssemblyScenario`], several quadrotors carrying a rigid payload
//!   (Ch. 4): their `[model]`, `[initial]`, `[input]` and `[controller]` tables differ
//!   as the thesis' systems do.

pub mod assembly;
pub mod file;
pub mod options;
pub mod values;
pub mod vehicle;

pub use assembly::AssemblyScenario;
pub use options::{CrossvalOptions, RapierOptions};
pub use values::INITIAL_STATE_TOLERANCE;
pub use vehicle::{ControlSpec, VehicleScenario};

use std::path::{Path, PathBuf};

use slung_controllers::Controller;
use slung_models::System;
use slung_plant::{Plant, SystemState};

use serde::Deserialize;
use slung_models::UrdfKind;

use crate::control::payload_assembly::AssemblyControl;
use crate::plants::PlantKind;
use crate::run::RunGrid;
use crate::HarnessError;

/// A scenario ready to run: every value checked.
pub trait Scenario: Send + Sync {
    /// The file it came from.
    fn path(&self) -> &Path;
    /// Its name (file stem unless given).
    fn name(&self) -> &str;
    /// Its free-text description.
    fn description(&self) -> &str;
    /// The system simulated.
    fn system(&self) -> &System;
    /// The state at t = 0.
    fn initial_state(&self) -> SystemState;
    /// Simulated time, s.
    fn duration(&self) -> f64;
    /// The time grid.
    fn grid(&self) -> RunGrid;
    /// The same scenario run for `duration` s instead (same grid); `None` unless it is a
    /// whole number of control steps.
    fn with_duration(&self, duration: f64) -> Option<Box<dyn Scenario>>;
    /// The same scenario with an output sample at every control step (so that a trace
    /// holds every input it was run with: the MuJoCo peer replays them, `crate::peer`).
    fn every_control_step(&self) -> Box<dyn Scenario>;
    /// A plant of `kind` simulating `system` (the scenario's own, or e.g. its
    /// [`engine_equivalent`](Scenario::engine_equivalent) as a reference) from the
    /// initial state under the scenario's disturbance and plant options, at `substeps`
    /// RKMK4 steps or engine steps per control step.
    fn build_plant_with(
        &self,
        kind: PlantKind,
        system: &System,
        substeps: usize,
    ) -> Result<Box<dyn Plant>, HarnessError>;
    /// The substeps per control step `[plant.analytic]` or `[plant.rapier]` gives `kind`.
    fn substeps(&self, kind: PlantKind) -> usize;
    /// The engine plant's options.
    fn rapier(&self) -> &RapierOptions;
    /// The cross-validation options.
    fn crossval(&self) -> &CrossvalOptions;
    /// A plant of `kind` at the initial state, with the scenario's disturbance and plant
    /// options.
    fn build_plant(&self, kind: PlantKind) -> Result<Box<dyn Plant>, HarnessError> {
        self.build_plant_with(kind, self.system(), self.substeps(kind))
    }
    /// The system the engine plant actually simulates (its link inertia given to
    /// point-mass links), for an analytic reference of the same system.
    fn engine_equivalent(&self) -> System {
        crate::plants::engine_equivalent(self.system(), self.rapier())
    }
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

/// What every scenario form answers in the same way from the fields it has in common:
/// reading the file, the output step, and the same scenario on a shorter or longer run.
macro_rules! common_methods {
    ($form:ty) => {
        impl $form {
            /// Reads and checks the scenario at `path`.
            pub fn load(path: &Path) -> Result<Self, HarnessError> {
                Self::parse(&file::read_text(path)?, path)
            }

            /// The output step, s.
            pub fn output_step(&self) -> f64 {
                self.control_step * self.output_every as f64
            }

            /// The error for a plant asked to simulate a system of another kind.
            fn other_kind(&self, system: &System) -> HarnessError {
                HarnessError::scenario(
                    &self.path,
                    format!(
                        "a scenario of {} cannot simulate {} (a {})",
                        self.system.name(),
                        system.name(),
                        system.kind()
                    ),
                )
            }

            /// The same scenario run for `duration` s instead (same grid); `None` unless
            /// it is a whole number of control steps.
            pub fn with_duration(&self, duration: f64) -> Option<Self> {
                let steps = values::grid_count(duration, self.control_step)?;
                let mut s = self.clone();
                s.duration = duration;
                s.steps = steps;
                Some(s)
            }

            /// The same scenario with an output sample at every control step.
            pub fn every_control_step(&self) -> Self {
                let mut s = self.clone();
                s.output_every = 1;
                s
            }
        }
    };
}

common_methods!(VehicleScenario);
common_methods!(AssemblyScenario);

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
        fn description(&self) -> &str {
            &self.description
        }
        fn system(&self) -> &System {
            &self.system
        }
        fn duration(&self) -> f64 {
            self.duration
        }
        fn substeps(&self, kind: PlantKind) -> usize {
            match kind {
                PlantKind::Analytic => self.analytic.substeps,
                PlantKind::Rapier => self.rapier.substeps,
            }
        }
        fn rapier(&self) -> &RapierOptions {
            &self.rapier
        }
        fn crossval(&self) -> &CrossvalOptions {
            &self.crossval
        }
        fn with_duration(&self, duration: f64) -> Option<Box<dyn Scenario>> {
            Self::with_duration(self, duration).map(|s| Box::new(s) as Box<dyn Scenario>)
        }
        fn every_control_step(&self) -> Box<dyn Scenario> {
            Box::new(Self::every_control_step(self))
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
    fn build_plant_with(
        &self,
        kind: PlantKind,
        system: &System,
        substeps: usize,
    ) -> Result<Box<dyn Plant>, HarnessError> {
        let model = system.as_vehicle().ok_or_else(|| self.other_kind(system))?;
        crate::plants::vehicle_plant(kind, self, model, substeps)
    }
    fn controller(&self) -> Box<dyn Controller> {
        crate::control::controller_for(self)
    }
    fn is_closed_loop(&self) -> bool {
        !matches!(self.control, ControlSpec::OpenLoop(_))
    }
    fn resolved_json(&self) -> serde_json::Value {
        crate::run_record::vehicle_json(self)
    }
}

impl Scenario for AssemblyScenario {
    common_accessors!();
    fn initial_state(&self) -> SystemState {
        SystemState::Assembly(self.initial.clone())
    }
    fn build_plant_with(
        &self,
        kind: PlantKind,
        system: &System,
        substeps: usize,
    ) -> Result<Box<dyn Plant>, HarnessError> {
        let model = system
            .as_assembly()
            .ok_or_else(|| self.other_kind(system))?;
        crate::plants::assembly_plant(kind, self, model, substeps)
    }
    fn controller(&self) -> Box<dyn Controller> {
        crate::control::payload_assembly::controller_for(self)
    }
    fn is_closed_loop(&self) -> bool {
        matches!(self.control, AssemblyControl::PayloadAssembly(_))
    }
    fn resolved_json(&self) -> serde_json::Value {
        crate::run_record::assembly_json(self)
    }
}

/// Which kind of scenario a file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioKind {
    /// One quadrotor with its cable ([`crate::scenario::VehicleScenario`]).
    Vehicle,
    /// Several quadrotors carrying a payload ([`AssemblyScenario`]).
    Assembly,
}

#[derive(Deserialize)]
struct Peek {
    model: Option<PeekModel>,
}

#[derive(Deserialize)]
struct PeekModel {
    file: Option<PathBuf>,
}

/// The kind of the scenario at `path`: an assembly when its `[model] file` is an assembly
/// URDF (`slung_models::urdf_kind`), a vehicle otherwise (inline models are vehicles).
/// Only the model's kind is read here; the loader of that kind checks everything else.
pub fn scenario_kind(path: &Path) -> Result<ScenarioKind, HarnessError> {
    let text = file::read_text(path)?;
    // Lenient on everything but the model: the full parse reports the rest.
    let peek: Peek = toml::from_str(&text)
        .map_err(|e| HarnessError::scenario(path, e.to_string().trim_end().to_string()))?;
    let Some(file) = peek.model.and_then(|m| m.file) else {
        return Ok(ScenarioKind::Vehicle);
    };
    let full = file::model_path(path, &file);
    match slung_models::urdf_kind(&full) {
        Ok(UrdfKind::Assembly) => Ok(ScenarioKind::Assembly),
        Ok(UrdfKind::Vehicle) => Ok(ScenarioKind::Vehicle),
        Err(e) => Err(HarnessError::scenario(path, format!("[model] file: {e}"))),
    }
}
