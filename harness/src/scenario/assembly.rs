//! Assembly scenario files (thesis Ch. 4): the same top-level keys as a vehicle scenario
//! (docs/scenario-format.md, "Assemblies (thesis Ch. 4)"), with a payload and one entry
//! per vehicle where a vehicle scenario has one body. Every table rejects unknown keys;
//! every number is checked; errors name the file, the key and the problem.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use slung_analytic::assembly::AssemblyOptions;
use slung_geometry::Vec3;
use slung_models::{PayloadAssembly, System};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, LinkState};

use super::file::{model_path, Drive, ScenarioFile};
use super::options::{CrossvalOptions, RapierOptions};
use super::values::{
    rotation, vec3, ForceAndMoment, MatrixValue, RotationSection, Thrust, INITIAL_STATE_TOLERANCE,
};
use crate::control::payload_assembly::{resolve_controller, AssemblyControl, ControllerSection};
use crate::HarnessError;

// ---------------------------------------------------------------------------------
// The file as written.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelSection {
    /// An assembly URDF, relative to the scenario file.
    file: PathBuf,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialSection {
    x: Option<[f64; 3]>,
    v: Option<[f64; 3]>,
    #[serde(rename = "R")]
    r: Option<MatrixValue>,
    rotation: Option<RotationSection>,
    #[serde(rename = "Omega")]
    omega: Option<[f64; 3]>,
    #[serde(default)]
    vehicles: Vec<InitialVehicle>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialVehicle {
    #[serde(rename = "R")]
    r: Option<MatrixValue>,
    rotation: Option<RotationSection>,
    #[serde(rename = "Omega")]
    omega: Option<[f64; 3]>,
    links: Option<Vec<[f64; 3]>>,
    omegas: Option<Vec<[f64; 3]>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DisturbanceSection {
    #[serde(default)]
    vehicles: Vec<ForceAndMoment>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputSection {
    #[serde(default)]
    vehicles: Vec<InputVehicle>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputVehicle {
    #[serde(default = "hover")]
    f: Thrust,
    #[serde(rename = "M", default)]
    moment: [f64; 3],
}

fn hover() -> Thrust {
    Thrust::Named("hover".into())
}

// ---------------------------------------------------------------------------------
// The scenario as resolved.

/// A Ch. 4 assembly scenario ready to run: every value checked.
#[derive(Clone, Debug)]
pub struct AssemblyScenario {
    /// The file it came from.
    pub path: PathBuf,
    /// Its name (file stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The assembly (from the URDF of `[model] file`).
    pub model: PayloadAssembly,
    /// The same model as the plant interface takes it (kept equal to `model`).
    pub system: System,
    /// The URDF path as resolved.
    pub model_source: String,
    /// The state at t = 0 (thesis frame).
    pub initial: AssemblyState,
    /// Fixed force (inertial, N) and moment (vehicle body frame, N m) on each vehicle.
    pub disturbance: AssemblyDisturbance,
    /// Open-loop inputs or the Ch. 4 controller.
    pub control: AssemblyControl,
    /// Simulated time, s.
    pub duration: f64,
    /// Control step (the input hold), s.
    pub control_step: f64,
    /// Number of control steps.
    pub steps: usize,
    /// A trace row every this many control steps.
    pub output_every: usize,
    /// Analytic plant options (RKMK4 substeps per control step, solver).
    pub analytic: AssemblyOptions,
    /// Engine plant options.
    pub rapier: RapierOptions,
    /// Cross-validation options.
    pub crossval: CrossvalOptions,
}

/// An assembly scenario file as written.
type File =
    ScenarioFile<ModelSection, InitialSection, DisturbanceSection, InputSection, ControllerSection>;

impl AssemblyScenario {
    /// Parses scenario text; `path` names it in errors and anchors the model path.
    pub fn parse(text: &str, path: &Path) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let (file, header) = File::parse(text, path)?;

        let full = model_path(path, &file.model.file);
        let model = slung_models::load_assembly_urdf(&full)
            .map_err(|e| err(format!("[model] file: {e}")))?;
        model
            .validate()
            .map_err(|e| err(format!("[model] file: {e}")))?;

        let initial = resolve_initial(&file.initial, &model).map_err(&err)?;
        initial
            .check(&model, INITIAL_STATE_TOLERANCE)
            .map_err(|e| err(format!("[initial] {e}")))?;
        let disturbance = resolve_disturbance(&file.disturbance, &model).map_err(&err)?;

        let control = match file
            .drive("[input] (with [[input.vehicles]])")
            .map_err(&err)?
        {
            Drive::OpenLoop(i) => {
                AssemblyControl::OpenLoop(resolve_inputs(i, &model).map_err(&err)?)
            }
            Drive::ClosedLoop(c) => resolve_controller(c, &model).map_err(&err)?,
        };

        let mut analytic = AssemblyOptions::default();
        header
            .analytic
            .apply(&mut analytic.substeps, &mut analytic.solver)
            .map_err(&err)?;

        Ok(Self {
            path: path.to_path_buf(),
            name: header.name,
            description: header.description,
            system: System::Assembly(model.clone()),
            model,
            model_source: full.display().to_string(),
            initial,
            disturbance,
            control,
            duration: header.duration,
            control_step: header.control_step,
            steps: header.steps,
            output_every: header.output_every,
            analytic,
            rapier: header.rapier,
            crossval: header.crossval,
        })
    }
}

fn resolve_initial(s: &InitialSection, model: &PayloadAssembly) -> Result<AssemblyState, String> {
    let n = model.vehicle_count();
    let mut state = AssemblyState::hanging(model, vec3("initial.x", s.x)?);
    state.payload.v = vec3("initial.v", s.v)?;
    state.payload.r = rotation("initial", &s.r, &s.rotation)?;
    state.payload.omega = vec3("initial.Omega", s.omega)?;
    if !s.vehicles.is_empty() && s.vehicles.len() != n {
        return Err(format!(
            "[[initial.vehicles]] has {} entries but the model has {n} vehicles (give one per \
             vehicle, in model order, or none for all level and at rest with hanging cables)",
            s.vehicles.len()
        ));
    }
    for (i, v) in s.vehicles.iter().enumerate() {
        let key = format!("initial.vehicles[{i}]");
        let c = &mut state.carriers[i];
        c.r = rotation(&key, &v.r, &v.rotation)?;
        c.omega = vec3(&format!("{key}.Omega"), v.omega)?;
        let links = model.carriers[i].cable.len();
        let qs = match &v.links {
            None => {
                if v.omegas.is_some() {
                    return Err(format!(
                        "{key}.omegas given without {key}.links (the link directions)"
                    ));
                }
                continue;
            }
            Some(q) => q,
        };
        if qs.len() != links {
            return Err(format!(
                "{key}.links has {} directions but cable {} has {links} links",
                qs.len(),
                i + 1
            ));
        }
        let ws = v.omegas.clone().unwrap_or_else(|| vec![[0.0; 3]; links]);
        if ws.len() != links {
            return Err(format!(
                "{key}.omegas has {} entries but cable {} has {links} links",
                ws.len(),
                i + 1
            ));
        }
        for j in 0..links {
            let q = vec3(&format!("{key}.links[{j}]"), Some(qs[j]))?;
            let e = (q.norm() - 1.0).abs();
            if e > INITIAL_STATE_TOLERANCE {
                return Err(format!(
                    "{key}.links[{j}] is not a unit vector (|‖q‖ − 1| = {e:.3e})"
                ));
            }
            let w = vec3(&format!("{key}.omegas[{j}]"), Some(ws[j]))?;
            let along = q.dot(&w);
            if along.abs() > INITIAL_STATE_TOLERANCE * (1.0 + w.norm()) {
                return Err(format!(
                    "{key}.omegas[{j}] is not normal to its link (q·ω = {along:.3e})"
                ));
            }
            c.links[j] = LinkState { q, omega: w };
        }
    }
    Ok(state)
}

fn resolve_disturbance(
    s: &DisturbanceSection,
    model: &PayloadAssembly,
) -> Result<AssemblyDisturbance, String> {
    let n = model.vehicle_count();
    if s.vehicles.is_empty() {
        return Ok(AssemblyDisturbance::default());
    }
    if s.vehicles.len() != n {
        return Err(format!(
            "[[disturbance.vehicles]] has {} entries but the model has {n} vehicles",
            s.vehicles.len()
        ));
    }
    let mut d = AssemblyDisturbance::default();
    for (i, v) in s.vehicles.iter().enumerate() {
        let (force, moment) = v.resolve(&format!("disturbance.vehicles[{i}]"))?;
        d.vehicle_force.push(force);
        d.vehicle_moment.push(moment);
    }
    Ok(d)
}

fn resolve_inputs(s: &InputSection, model: &PayloadAssembly) -> Result<Vec<Input>, String> {
    let n = model.vehicle_count();
    let hover = slung_controllers::EquilibriumThrust::minimum_norm(model)
        .map(|e| e.thrust)
        .map_err(|e| format!("[input]: no hover distribution for this model: {e}"));
    if s.vehicles.is_empty() {
        return Ok(hover?
            .into_iter()
            .map(|f| Input {
                f,
                moment: Vec3::zeros(),
            })
            .collect());
    }
    if s.vehicles.len() != n {
        return Err(format!(
            "[[input.vehicles]] has {} entries but the model has {n} vehicles",
            s.vehicles.len()
        ));
    }
    s.vehicles
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let key = format!("input.vehicles[{i}]");
            let f = v.f.resolve(&format!("{key}.f"), || Ok(hover.clone()?[i]))?;
            Ok(Input {
                f,
                moment: vec3(&format!("{key}.M"), Some(v.moment))?,
            })
        })
        .collect()
}
