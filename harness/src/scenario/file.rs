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
        // The text is TOML (it just deserialised): every number and table in it, by key.
        if let Ok(raw) = toml::from_str::<toml::Table>(text) {
            check_raw(&raw, "", "").map_err(&err)?;
        }
        let (steps, output_every) =
            time_grid(file.duration, file.control_step, file.output_step).map_err(&err)?;
        check_rapier(&file.plant.rapier).map_err(&err)?;
        check_crossval(&file.crossval).map_err(&err)?;
        check_plant_steps(
            steps,
            &[
                ("plant.analytic.substeps", file.plant.analytic.substeps()),
                ("plant.rapier.substeps", Some(file.plant.rapier.substeps)),
                (
                    "crossval.ladder",
                    file.crossval
                        .ladder
                        .as_ref()
                        .and_then(|l| l.iter().max().copied()),
                ),
            ],
        )
        .map_err(&err)?;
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
        format!(
            "duration {duration} s is not a whole number of control steps (control_step = \
             {control_step} s)"
        )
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
                    "output_step {o} s is not a whole number of control steps (control_step \
                     = {control_step} s)"
                )
            })?
        }
    };
    Ok((steps, output_every))
}

/// The tables of a scenario file of either kind, by key without indices. serde reads a
/// table from an array of its values in field order (`plant.rapier = [4, 1e-7]`, and
/// `plant = []` as every default), which no one writing TOML means: an array where
/// one of these is expected is refused.
const TABLES: [&str; 20] = [
    "model",
    "model.quadrotor",
    "model.quadrotor.rotors",
    "model.uniform_cable",
    "initial",
    "initial.rotation",
    "initial.vehicles.rotation",
    "disturbance",
    "input",
    "controller",
    "controller.lqr",
    "controller.phases.attitude",
    "controller.phases.attitude.roll",
    "controller.phases.attitude.pitch",
    "controller.phases.attitude.yaw",
    "controller.phases.position",
    "plant",
    "plant.analytic",
    "plant.rapier",
    "crossval",
];

/// The arrays of tables (`[[initial.links]]`, …): each entry must be a table.
const TABLE_ARRAYS: [&str; 7] = [
    "model.cable",
    "initial.links",
    "initial.vehicles",
    "disturbance.vehicles",
    "input.segments",
    "input.vehicles",
    "controller.phases",
];

/// Every number of a scenario file within ±[`slung_models::MAX_MAGNITUDE`], and every
/// table a table ([`TABLES`], [`TABLE_ARRAYS`]), or the first key that is
/// not, named as the loaders name keys (`initial.vehicles[1].links[0][2]`). `prefix` is
/// the key of `table`, `shape` the same without indices. NaN and infinities are left to
/// the checks of each key, which name them too.
fn check_raw(table: &toml::Table, prefix: &str, shape: &str) -> Result<(), String> {
    for (k, v) in table {
        let join = |p: &str| {
            if p.is_empty() {
                k.clone()
            } else {
                format!("{p}.{k}")
            }
        };
        check_value(v, &join(prefix), &join(shape))?;
    }
    Ok(())
}

fn check_value(v: &toml::Value, key: &str, shape: &str) -> Result<(), String> {
    let limit = slung_models::MAX_MAGNITUDE;
    let beyond = |shown: String| {
        Err(format!(
            "{key} = {shown} is beyond ±{limit:e}, the largest magnitude slung reads (every \
             quantity of these models is far below it)"
        ))
    };
    let is_table = TABLES.contains(&shape);
    match v {
        toml::Value::Float(f) if f.is_finite() && f.abs() > limit => beyond(format!("{f:e}")),
        toml::Value::Integer(i) if (*i as f64).abs() > limit => beyond(i.to_string()),
        toml::Value::Array(_) if is_table => Err(format!(
            "{key} is an array, but it is a table: write [{shape}] and its keys"
        )),
        toml::Value::Array(a) => a.iter().enumerate().try_for_each(|(i, e)| {
            let key = format!("{key}[{i}]");
            if TABLE_ARRAYS.contains(&shape) && !e.is_table() {
                return Err(format!(
                    "{key} is not a table: each entry of {shape} is a [[{shape}]] table"
                ));
            }
            check_value(e, &key, shape)
        }),
        toml::Value::Table(t) => check_raw(t, key, shape),
        _ => Ok(()),
    }
}

/// Every plant runs at most [`MAX_STEPS`] of its own steps: control steps times the
/// substeps of `[plant.analytic]`, `[plant.rapier]` and the largest rung of the
/// `[crossval]` ladder, each (key, value) when given.
fn check_plant_steps(steps: usize, substeps: &[(&str, Option<usize>)]) -> Result<(), String> {
    for (key, s) in substeps {
        let Some(s) = *s else { continue };
        let total = steps as f64 * s as f64;
        if total > MAX_STEPS {
            return Err(format!(
                "{key} = {s} at {steps} control steps is {total:.3e} plant steps, more than \
                 the {MAX_STEPS:e} slung runs"
            ));
        }
    }
    Ok(())
}
