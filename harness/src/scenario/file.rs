//! The parts every scenario file has, whatever it simulates (docs/scenario-format.md):
//! name and description, the time grid (`duration`, `control_step`, `output_step`),
//! `[plant]` and `[crossval]`, and the rule that a scenario is either open loop
//! (`[input]`) or closed loop (`[controller]`). The kind of system only decides what
//! `[model]`, `[initial]`, `[disturbance]`, `[input]` and `[controller]` hold: those are
//! the type parameters of `ScenarioFile`, read by `vehicle.rs` and `assembly.rs`.

use std::path::Path;

use serde::Deserialize;

use super::options::{
    check_crossval, check_rapier, AnalyticSection, CrossvalOptions, RapierOptions,
};
use super::values::{finite, grid_count};
use crate::HarnessError;

/// A scenario file as written, with its kind's sections `M` (`[model]`), `I`
/// (`[initial]`), `D` (`[disturbance]`), `U` (`[input]`) and `C` (`[controller]`). Every
/// table rejects unknown keys.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(deserialize = "M: Deserialize<'de>, I: Deserialize<'de> + Default, \
                         D: Deserialize<'de> + Default, U: Deserialize<'de>, C: Deserialize<'de>")
)]
pub(crate) struct ScenarioFile<M, I, D, U, C> {
    name: Option<String>,
    description: Option<String>,
    /// s
    duration: f64,
    /// s
    control_step: f64,
    /// s; default: every control step.
    output_step: Option<f64>,
    pub model: M,
    #[serde(default)]
    pub initial: I,
    #[serde(default)]
    pub disturbance: D,
    pub input: Option<U>,
    /// A closed-loop controller (exactly one of `input` and `controller`).
    pub controller: Option<C>,
    #[serde(default)]
    plant: PlantSection,
    #[serde(default)]
    crossval: CrossvalOptions,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlantSection {
    #[serde(default)]
    analytic: AnalyticSection,
    #[serde(default)]
    rapier: RapierOptions,
}

/// The resolved common part of a scenario: every value checked.
#[derive(Clone, Debug)]
pub(crate) struct Header {
    pub name: String,
    pub description: String,
    pub duration: f64,
    pub control_step: f64,
    pub steps: usize,
    pub output_every: usize,
    pub analytic: AnalyticSection,
    pub rapier: RapierOptions,
    pub crossval: CrossvalOptions,
}

/// What drives a scenario's system: exactly one of an `[input]` and a `[controller]`.
pub(crate) enum Drive<'a, U, C> {
    OpenLoop(&'a U),
    ClosedLoop(&'a C),
}

impl<M, I, D, U, C> ScenarioFile<M, I, D, U, C>
where
    Self: for<'de> Deserialize<'de>,
{
    /// Reads the file text and checks its common part; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<(Self, Header), HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let file: Self = toml::from_str(text).map_err(|e| err(toml_message(&e)))?;
        let (steps, output_every) =
            time_grid(file.duration, file.control_step, file.output_step).map_err(&err)?;
        check_rapier(&file.plant.rapier).map_err(&err)?;
        check_crossval(&file.crossval).map_err(&err)?;
        let header = Header {
            name: scenario_name(file.name.as_deref(), path),
            description: file.description.clone().unwrap_or_default(),
            duration: file.duration,
            control_step: file.control_step,
            steps,
            output_every,
            analytic: file.plant.analytic.clone(),
            rapier: file.plant.rapier.clone(),
            crossval: file.crossval.clone(),
        };
        Ok((file, header))
    }

    /// The open-loop `[input]` or the closed-loop `[controller]`, or what is wrong;
    /// `open_loop_tables` says what an open-loop file of this kind writes.
    pub fn drive(&self, open_loop_tables: &str) -> Result<Drive<'_, U, C>, String> {
        match (&self.input, &self.controller) {
            (Some(u), None) => Ok(Drive::OpenLoop(u)),
            (None, Some(c)) => Ok(Drive::ClosedLoop(c)),
            (Some(_), Some(_)) => Err(format!(
                "both [input] and [controller]: a scenario is open loop ({open_loop_tables}) \
                 or closed loop ([controller]), not both"
            )),
            (None, None) => Err(format!(
                "no [input] and no [controller]: an open-loop scenario needs \
                 {open_loop_tables}, a closed-loop one a [controller] table"
            )),
        }
    }
}

/// The model file a scenario names, relative to the scenario's directory.
pub(crate) fn model_path(scenario: &Path, file: &Path) -> std::path::PathBuf {
    scenario
        .parent()
        .map(|d| d.join(file))
        .unwrap_or_else(|| file.to_path_buf())
}

/// Reads the scenario file at `path`.
pub(crate) fn read_text(path: &Path) -> Result<String, HarnessError> {
    std::fs::read_to_string(path).map_err(|source| HarnessError::Io {
        path: path.to_path_buf(),
        what: "cannot read the scenario",
        source,
    })
}

/// toml's message: it names the line, the column and the key.
pub(crate) fn toml_message(e: &toml::de::Error) -> String {
    e.to_string().trim_end().to_string()
}

/// A scenario's name: the one given, else the file stem.
fn scenario_name(given: Option<&str>, path: &Path) -> String {
    given.map(str::to_string).unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into())
    })
}

/// The most control steps a scenario may have: beyond this a run is a mistake (at a
/// microsecond a step it would take hours) and step counts near usize or f64 precision
/// limits stop being exact.
pub const MAX_STEPS: f64 = 1e10;

/// The time grid of a scenario: the number of control steps in `duration` and of
/// control steps per output sample, or what is wrong, naming the key.
fn time_grid(
    duration: f64,
    control_step: f64,
    output_step: Option<f64>,
) -> Result<(usize, usize), String> {
    finite("duration", duration)?;
    finite("control_step", control_step)?;
    if duration <= 0.0 {
        return Err(format!("duration must be positive, got {duration}"));
    }
    if control_step <= 0.0 {
        return Err(format!("control_step must be positive, got {control_step}"));
    }
    let ratio = duration / control_step;
    if ratio > MAX_STEPS {
        return Err(format!(
            "duration {duration} s at control_step {control_step} s is {ratio:.3e} control \
             steps, more than the {MAX_STEPS:e} slung runs; give a shorter duration or a \
             longer control_step"
        ));
    }
    let steps = grid_count(duration, control_step).ok_or_else(|| {
        format!("duration {duration} s is not a whole number of control steps of {control_step} s")
    })?;
    let output_every = match output_step {
        None => 1,
        Some(o) => {
            finite("output_step", o)?;
            if o <= 0.0 {
                return Err(format!("output_step must be positive, got {o}"));
            }
            grid_count(o, control_step).ok_or_else(|| {
                format!(
                    "output_step {o} s is not a whole number of control steps of {control_step} s"
                )
            })?
        }
    };
    Ok((steps, output_every))
}
