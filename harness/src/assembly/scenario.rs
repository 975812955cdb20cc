//! Assembly scenario files (thesis Ch. 4): the same top-level keys as a vehicle scenario
//! (docs/scenario-format.md, "Assemblies (thesis Ch. 4)"), with a payload and one entry
//! per vehicle where a vehicle scenario has one body. Every table rejects unknown keys;
//! every number is checked; errors name the file, the key and the problem.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use slung_analytic::assembly::AssemblyOptions;
use slung_geometry::{exp_so3, Mat3, Vec3};
use slung_models::{PayloadAssembly, System};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, LinkState};

use crate::scenario::{
    check_crossval, check_rapier, scenario_name, time_grid, AnalyticSection, CrossvalOptions,
    RapierOptions, INITIAL_STATE_TOLERANCE,
};
pub(crate) use crate::scenario::{finite, grid_count};
use crate::HarnessError;

use super::control::{resolve_controller, AssemblyControl, ControllerSection};

// ---------------------------------------------------------------------------------
// The file as written.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    description: Option<String>,
    duration: f64,
    control_step: f64,
    output_step: Option<f64>,
    model: ModelSection,
    #[serde(default)]
    initial: InitialSection,
    #[serde(default)]
    disturbance: DisturbanceSection,
    input: Option<InputSection>,
    controller: Option<ControllerSection>,
    #[serde(default)]
    plant: PlantSection,
    #[serde(default)]
    crossval: CrossvalOptions,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelSection {
    /// An assembly URDF, relative to the scenario file.
    file: PathBuf,
}

/// A rotation as written: `R = [9 numbers]` (row-major; a 3×3 array is accepted too) or
/// `rotation = { axis = "x", degrees = 30 }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum MatrixValue {
    Flat(Vec<f64>),
    Rows(Vec<Vec<f64>>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RotationSection {
    axis: AxisValue,
    degrees: Option<f64>,
    radians: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum AxisValue {
    Named(String),
    Vector([f64; 3]),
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
    vehicles: Vec<DisturbanceVehicle>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DisturbanceVehicle {
    delta_x: Option<[f64; 3]>,
    #[serde(rename = "delta_R")]
    delta_r: Option<[f64; 3]>,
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

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Thrust {
    Newtons(f64),
    Named(String),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlantSection {
    #[serde(default)]
    analytic: AnalyticSection,
    #[serde(default)]
    rapier: RapierOptions,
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

impl AssemblyScenario {
    /// Reads and checks the scenario at `path`.
    pub fn load(path: &Path) -> Result<Self, HarnessError> {
        let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Io {
            path: path.to_path_buf(),
            what: "cannot read the scenario",
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scenario text; `path` names it in errors and anchors the model path.
    pub fn parse(text: &str, path: &Path) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let file: File =
            toml::from_str(text).map_err(|e| err(e.to_string().trim_end().to_string()))?;
        let (steps, output_every) =
            time_grid(file.duration, file.control_step, file.output_step).map_err(&err)?;

        let full = path
            .parent()
            .map(|d| d.join(&file.model.file))
            .unwrap_or_else(|| file.model.file.clone());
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

        let control = match (&file.input, &file.controller) {
            (Some(i), None) => AssemblyControl::OpenLoop(resolve_inputs(i, &model).map_err(&err)?),
            (None, Some(c)) => resolve_controller(c, &model).map_err(&err)?,
            (Some(_), Some(_)) => {
                return Err(err(
                    "both [input] and [controller]: a scenario is open loop or closed loop, \
                     not both"
                        .into(),
                ))
            }
            (None, None) => {
                return Err(err(
                    "no [input] and no [controller]: an open-loop assembly scenario needs \
                     [input] (with [[input.vehicles]]), a closed-loop one a [controller] table"
                        .into(),
                ))
            }
        };

        let mut analytic = AssemblyOptions::default();
        file.plant
            .analytic
            .apply(&mut analytic.substeps, &mut analytic.solver)
            .map_err(&err)?;
        let rapier = file.plant.rapier;
        check_rapier(&rapier).map_err(&err)?;
        check_crossval(&file.crossval).map_err(&err)?;

        let name = scenario_name(file.name.as_deref(), path);
        Ok(Self {
            path: path.to_path_buf(),
            name,
            description: file.description.unwrap_or_default(),
            system: System::Assembly(model.clone()),
            model,
            model_source: full.display().to_string(),
            initial,
            disturbance,
            control,
            duration: file.duration,
            control_step: file.control_step,
            steps,
            output_every,
            analytic,
            rapier,
            crossval: file.crossval,
        })
    }

    /// The output step, s.
    pub fn output_step(&self) -> f64 {
        self.control_step * self.output_every as f64
    }

    /// The same scenario run for `duration` s instead (same grid); `None` unless it is a
    /// whole number of control steps.
    pub fn with_duration(&self, duration: f64) -> Option<Self> {
        let steps = grid_count(duration, self.control_step)?;
        let mut s = self.clone();
        s.duration = duration;
        s.steps = steps;
        Some(s)
    }
}

pub(crate) fn vec3(key: &str, v: Option<[f64; 3]>) -> Result<Vec3, String> {
    let v = v.unwrap_or([0.0; 3]);
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *c)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// A rotation from `R` or `rotation` under `key` (identity when neither is given).
pub(crate) fn rotation(
    key: &str,
    r: &Option<MatrixValue>,
    rot: &Option<RotationSection>,
) -> Result<Mat3, String> {
    match (r, rot) {
        (Some(_), Some(_)) => Err(format!("[{key}] gives both R and rotation; use one")),
        (None, None) => Ok(Mat3::identity()),
        (Some(m), None) => {
            let flat: Vec<f64> = match m {
                MatrixValue::Flat(v) => v.clone(),
                MatrixValue::Rows(rows) => {
                    if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
                        return Err(format!(
                            "{key}.R must be 9 numbers (row-major) or 3 rows of 3"
                        ));
                    }
                    rows.iter().flatten().copied().collect()
                }
            };
            if flat.len() != 9 {
                return Err(format!(
                    "{key}.R must be 9 numbers (row-major), got {}",
                    flat.len()
                ));
            }
            for (k, v) in flat.iter().enumerate() {
                finite(&format!("{key}.R[{k}]"), *v)?;
            }
            let m = Mat3::from_row_slice(&flat);
            let e = slung_geometry::orthogonality_error(&m);
            if e > INITIAL_STATE_TOLERANCE || m.determinant() < 0.0 {
                return Err(format!(
                    "{key}.R is not a rotation (‖RᵀR − I‖ = {e:.3e}, det = {:.6})",
                    m.determinant()
                ));
            }
            Ok(m)
        }
        (None, Some(s)) => {
            let axis = match &s.axis {
                AxisValue::Named(n) => match n.as_str() {
                    "x" => Vec3::x(),
                    "y" => Vec3::y(),
                    "z" => Vec3::z(),
                    other => {
                        return Err(format!(
                            "{key}.rotation.axis = \"{other}\": expected \"x\", \"y\", \"z\" or \
                             a vector [a, b, c]"
                        ))
                    }
                },
                AxisValue::Vector(v) => {
                    let a = vec3(&format!("{key}.rotation.axis"), Some(*v))?;
                    if a.norm() < 1e-12 {
                        return Err(format!("{key}.rotation.axis must not be zero"));
                    }
                    a.normalize()
                }
            };
            let angle = match (s.degrees, s.radians) {
                (Some(d), None) => {
                    finite(&format!("{key}.rotation.degrees"), d)?;
                    d.to_radians()
                }
                (None, Some(r)) => {
                    finite(&format!("{key}.rotation.radians"), r)?;
                    r
                }
                _ => {
                    return Err(format!(
                        "{key}.rotation needs exactly one of degrees and radians"
                    ))
                }
            };
            Ok(exp_so3(&(axis * angle)))
        }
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
        d.vehicle_force.push(vec3(
            &format!("disturbance.vehicles[{i}].delta_x"),
            v.delta_x,
        )?);
        d.vehicle_moment.push(vec3(
            &format!("disturbance.vehicles[{i}].delta_R"),
            v.delta_r,
        )?);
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
            let f = match &v.f {
                Thrust::Newtons(f) => {
                    finite(&format!("{key}.f"), *f)?;
                    *f
                }
                Thrust::Named(h) if h == "hover" => hover.clone()?[i],
                Thrust::Named(h) => {
                    return Err(format!(
                        "{key}.f = \"{h}\": expected a number (N) or \"hover\""
                    ))
                }
            };
            Ok(Input {
                f,
                moment: vec3(&format!("{key}.M"), Some(v.moment))?,
            })
        })
        .collect()
}
