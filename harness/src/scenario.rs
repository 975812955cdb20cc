//! Vehicle scenario files (TOML): what to simulate, from where, under which inputs, for how long.
//!
//! The format is documented in `docs/scenario-format.md`. Every table rejects unknown
//! keys; every number is checked finite; the resolved [`VehicleScenario`] holds only values that
//! a plant accepts.

use std::path::{Path, PathBuf};

use nalgebra::Matrix3;
use serde::Deserialize;
use slung_analytic::AnalyticOptions;
use slung_controllers::{OpenLoopSchedule, ScheduleSegment};
use slung_geometry::{exp_so3, Vec3};
use slung_models::{CableLink, Quadrotor, Rotors, System, VehicleModel};
use slung_plant::{Disturbance, Input, LinkState, RigidBodyState, State};

use crate::HarnessError;

/// Distance from SO(3) / S² / tangency that an initial state may have, from decimal
/// round-off in the file.
pub const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

// ---------------------------------------------------------------------------------
// The file as written.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    description: Option<String>,
    /// s
    duration: f64,
    /// s
    control_step: f64,
    /// s; default: every control step.
    output_step: Option<f64>,
    model: ModelSection,
    #[serde(default)]
    initial: InitialSection,
    #[serde(default)]
    disturbance: DisturbanceSection,
    input: Option<InputSection>,
    /// A closed-loop controller (exactly one of `input` and `controller`).
    controller: Option<crate::control::file::ControllerSection>,
    #[serde(default)]
    plant: PlantSection,
    #[serde(default)]
    crossval: CrossvalOptions,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelSection {
    /// A URDF file, relative to the scenario file.
    file: Option<PathBuf>,
    name: Option<String>,
    quadrotor: Option<QuadrotorSection>,
    #[serde(default)]
    cable: Vec<LinkSection>,
    uniform_cable: Option<UniformCableSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QuadrotorSection {
    name: Option<String>,
    mass: f64,
    inertia: Option<[[f64; 3]; 3]>,
    inertia_diagonal: Option<[f64; 3]>,
    rotors: Option<Rotors>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkSection {
    name: Option<String>,
    mass: f64,
    length: f64,
    #[serde(default)]
    inertia: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct UniformCableSection {
    links: usize,
    mass: f64,
    length: f64,
    #[serde(default)]
    inertia: f64,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialSection {
    x: Option<[f64; 3]>,
    v: Option<[f64; 3]>,
    #[serde(rename = "R")]
    r: Option<[[f64; 3]; 3]>,
    rotation_vector: Option<[f64; 3]>,
    #[serde(rename = "Omega")]
    omega: Option<[f64; 3]>,
    #[serde(default)]
    links: Vec<InitialLink>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialLink {
    q: [f64; 3],
    #[serde(default)]
    omega: [f64; 3],
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DisturbanceSection {
    delta_x: Option<[f64; 3]>,
    #[serde(rename = "delta_R")]
    delta_r: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputSection {
    segments: Vec<SegmentSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentSection {
    #[serde(default)]
    start: f64,
    f: Thrust,
    #[serde(rename = "M", default)]
    moment: [f64; 3],
}

/// A thrust value: newtons, or "hover" for the total weight M₀₀ g.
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

/// `[plant.analytic]` as written (the same keys for vehicles and assemblies).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AnalyticSection {
    substeps: Option<usize>,
    solver: Option<String>,
}

impl AnalyticSection {
    /// Writes the given substeps and solver (of the plant's own solver type) into the
    /// plant's defaults, or says which key is wrong.
    pub(crate) fn apply<S>(&self, substeps: &mut usize, solver: &mut S) -> Result<(), String>
    where
        S: std::str::FromStr,
        S::Err: std::fmt::Display,
    {
        if let Some(s) = self.substeps {
            if s == 0 {
                return Err("plant.analytic.substeps must be at least 1".into());
            }
            *substeps = s;
        }
        if let Some(name) = &self.solver {
            *solver = name
                .parse::<S>()
                .map_err(|e| format!("plant.analytic.solver: {e}"))?;
        }
        Ok(())
    }
}

/// A scenario's name: the one given, else the file stem.
pub(crate) fn scenario_name(given: Option<&str>, path: &Path) -> String {
    given.map(str::to_string).unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into())
    })
}

/// Options of the rapier engine plant (`[plant.rapier]`).
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RapierOptions {
    /// Engine steps per control step, ≥ 1 (default 16). rapier is first order: on the
    /// Ch. 3 swing at a 1 ms control step the payload error at 0.5 s is ≈ 6.4 mm at 1
    /// substep, 0.42 mm at 16, and 73 keep it under 0.1 mm over 1 s
    /// (docs/engine-convergence.md). Each substep re-applies thrust and moment along
    /// the current body axes.
    #[serde(default = "default_rapier_substeps")]
    pub substeps: usize,
    /// Perpendicular (and axial) moment of inertia the engine gives a cable link whose
    /// model inertia is zero, kg m² (DESIGN.md §4: a point mass needs a small positive
    /// inertia in any engine). Model the same value in the analytic plant when the two
    /// are compared: on the Ch. 3 swing, leaving it out moves the payload by 1.6e-5 m at
    /// 0.5 s, ±10 % of it by 1.6e-6 m (docs/engine-convergence.md).
    #[serde(default = "default_link_inertia")]
    pub link_inertia: f64,
}

fn default_rapier_substeps() -> usize {
    16
}

fn default_link_inertia() -> f64 {
    1e-7
}

impl Default for RapierOptions {
    fn default() -> Self {
        Self {
            substeps: default_rapier_substeps(),
            link_inertia: default_link_inertia(),
        }
    }
}

/// Options of `slung crossval` (`[crossval]`); every key optional. Tolerances left out
/// are derived (docs/crossval.md).
#[derive(Clone, Debug, Default, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrossvalOptions {
    /// Compare up to this time, s (default: derived from the reference's sensitivity).
    pub horizon: Option<f64>,
    /// Engine substep counts of the convergence ladder (default 1, 2, 4, 8, 16).
    pub ladder: Option<Vec<usize>>,
    /// Tolerance on the extrapolated gap of body positions, m.
    pub position: Option<f64>,
    /// … of attitude and link-direction angles, rad.
    pub angle: Option<f64>,
    /// … of velocities, m/s.
    pub velocity: Option<f64>,
    /// … of body and link angular velocities, rad/s.
    pub rate: Option<f64>,
}

// ---------------------------------------------------------------------------------
// The scenario as resolved.

/// What drives the vehicle.
#[derive(Clone, Debug)]
pub enum ControlSpec {
    /// A piecewise-constant input schedule.
    OpenLoop(OpenLoopSchedule),
    /// The Ch. 2 geometric controller (`[controller] kind = "geometric"`).
    Geometric(Box<crate::control::geometric::GeometricSpec>),
    /// The Ch. 3 flexible-cable controller (`[controller] kind = "flexible-cable"`).
    FlexibleCable(Box<crate::control::cable::CableSpec>),
}

/// A scenario ready to run: every value checked.
#[derive(Clone, Debug)]
pub struct VehicleScenario {
    /// The file it came from.
    pub path: PathBuf,
    /// Its name (file stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The vehicle.
    pub model: VehicleModel,
    /// The same model as the plant interface takes it (kept equal to `model`).
    pub system: System,
    /// Where the model came from: a URDF path, or "inline".
    pub model_source: String,
    /// The state at t = 0.
    pub initial: State,
    /// Δ_x (inertial, N) and Δ_R (body, N m).
    pub delta_x: Vec3,
    /// Δ_R, N m, body frame.
    pub delta_r: Vec3,
    /// The controller or schedule.
    pub control: ControlSpec,
    /// Simulated time, s.
    pub duration: f64,
    /// Control step (the input hold), s.
    pub control_step: f64,
    /// Number of control steps.
    pub steps: usize,
    /// A trace row every this many control steps.
    pub output_every: usize,
    /// Analytic plant options.
    pub analytic: AnalyticOptions,
    /// Engine plant options.
    pub rapier: RapierOptions,
    /// Cross-validation options.
    pub crossval: CrossvalOptions,
}

impl VehicleScenario {
    /// The same scenario run for `duration` s instead (same grid); `None` unless it is a
    /// whole number of control steps.
    pub fn with_duration(&self, duration: f64) -> Option<Self> {
        let steps = grid_count(duration, self.control_step)?;
        let mut s = self.clone();
        s.duration = duration;
        s.steps = steps;
        Some(s)
    }

    /// The disturbance as the plants take it.
    pub fn disturbance(&self) -> Disturbance {
        Disturbance::fixed(self.delta_x, self.delta_r)
    }

    /// Reads and checks the scenario at `path`.
    pub fn load(path: &Path) -> Result<Self, HarnessError> {
        let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Io {
            path: path.to_path_buf(),
            what: "cannot read the scenario",
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scenario text; `path` names it in errors and anchors relative model paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let file: ScenarioFile = toml::from_str(text).map_err(|e| err(toml_message(&e)))?;

        let (steps, output_every) =
            time_grid(file.duration, file.control_step, file.output_step).map_err(&err)?;

        let (model, model_source) = resolve_model(&file.model, path)?;
        model.validate().map_err(|e| err(format!("[model] {e}")))?;

        let initial = resolve_initial(&file.initial, &model).map_err(&err)?;
        initial
            .check(&model, INITIAL_STATE_TOLERANCE)
            .map_err(|e| err(format!("[initial] {e}")))?;

        let delta_x = vec3("disturbance.delta_x", file.disturbance.delta_x).map_err(&err)?;
        let delta_r = vec3("disturbance.delta_R", file.disturbance.delta_r).map_err(&err)?;

        let control = match (&file.input, &file.controller) {
            (Some(input), None) => ControlSpec::OpenLoop(
                resolve_schedule(input, &model, file.control_step).map_err(&err)?,
            ),
            (None, Some(c)) => {
                crate::control::resolve(c, &model, file.control_step).map_err(&err)?
            }
            (input, _) => return Err(err(crate::control::not_exactly_one(input.is_some()))),
        };

        let mut analytic = AnalyticOptions::default();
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
            system: System::Vehicle(model.clone()),
            model,
            model_source,
            initial,
            delta_x,
            delta_r,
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
}

/// toml's message: it names the line, the column and the key.
fn toml_message(e: &toml::de::Error) -> String {
    e.to_string().trim_end().to_string()
}

/// The time grid of a scenario (the same rules for vehicles and assemblies): the number
/// of control steps in `duration` and of control steps per output sample, or what is
/// wrong, naming the key.
pub(crate) fn time_grid(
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

/// `[plant.rapier]` values that the engine can run.
pub(crate) fn check_rapier(rapier: &RapierOptions) -> Result<(), String> {
    if rapier.substeps == 0 {
        return Err("plant.rapier.substeps must be at least 1".into());
    }
    if !(rapier.link_inertia.is_finite() && rapier.link_inertia > 0.0) {
        return Err(format!(
            "plant.rapier.link_inertia must be finite and positive, got {}",
            rapier.link_inertia
        ));
    }
    Ok(())
}

/// `[crossval]` values: positive finite tolerances and horizon, an increasing ladder.
pub(crate) fn check_crossval(cv: &CrossvalOptions) -> Result<(), String> {
    for (key, v) in [
        ("crossval.horizon", cv.horizon),
        ("crossval.position", cv.position),
        ("crossval.angle", cv.angle),
        ("crossval.velocity", cv.velocity),
        ("crossval.rate", cv.rate),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{key} must be finite and positive, got {v}"));
            }
        }
    }
    if let Some(l) = &cv.ladder {
        if l.len() < 2 || l.contains(&0) || l.windows(2).any(|w| w[1] <= w[0]) {
            return Err(format!(
                "crossval.ladder must list at least two increasing substep counts ≥ 1, got {l:?}"
            ));
        }
    }
    Ok(())
}

/// `a / b` as a whole number ≥ 1 when it is one (to 1e-9 relative).
pub(crate) fn grid_count(a: f64, b: f64) -> Option<usize> {
    let r = a / b;
    let n = r.round();
    if n >= 1.0 && (r - n).abs() <= 1e-9 * n.max(1.0) {
        Some(n as usize)
    } else {
        None
    }
}

pub(crate) fn finite(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{key} must be a finite number, got {v}"))
    }
}

fn vec3(key: &str, v: Option<[f64; 3]>) -> Result<Vec3, String> {
    let v = v.unwrap_or([0.0; 3]);
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *c)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

fn mat3(key: &str, m: [[f64; 3]; 3]) -> Result<Matrix3<f64>, String> {
    for (i, row) in m.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            finite(&format!("{key}[{i}][{j}]"), *c)?;
        }
    }
    // Rows as written (DESIGN.md §2: row-major in files).
    Ok(Matrix3::from_fn(|i, j| m[i][j]))
}

fn resolve_model(
    m: &ModelSection,
    scenario: &Path,
) -> Result<(VehicleModel, String), HarnessError> {
    let err = |s: String| HarnessError::scenario(scenario, s);
    if let Some(file) = &m.file {
        if m.quadrotor.is_some() || !m.cable.is_empty() || m.uniform_cable.is_some() {
            return Err(err(
                "[model] gives both a file and inline parameters; use one".into(),
            ));
        }
        let full = scenario
            .parent()
            .map(|d| d.join(file))
            .unwrap_or_else(|| file.clone());
        // The loader's errors already name the URDF file (and line and element).
        let model = slung_models::load_urdf(&full)
            .map_err(|e| HarnessError::scenario(scenario, format!("[model] file: {e}")))?;
        return Ok((model, full.display().to_string()));
    }
    let q = m.quadrotor.as_ref().ok_or_else(|| {
        err("[model] needs either file = \"….urdf\" or a [model.quadrotor] table".into())
    })?;
    finite("model.quadrotor.mass", q.mass).map_err(&err)?;
    let inertia = match (q.inertia, q.inertia_diagonal) {
        (Some(_), Some(_)) => {
            return Err(err(
                "[model.quadrotor] gives both inertia and inertia_diagonal; use one".into(),
            ))
        }
        (Some(j), None) => mat3("model.quadrotor.inertia", j).map_err(&err)?,
        (None, Some(d)) => Matrix3::from_diagonal(
            &vec3("model.quadrotor.inertia_diagonal", Some(d)).map_err(&err)?,
        ),
        (None, None) => {
            return Err(err(
                "[model.quadrotor] needs inertia (3×3, kg m²) or inertia_diagonal".into(),
            ))
        }
    };
    let name = q.name.clone().unwrap_or_else(|| "quadrotor".into());
    let quadrotor = Quadrotor {
        name: name.clone(),
        mass: q.mass,
        inertia,
        rotors: q.rotors.clone(),
        cable_attachment: Vec3::zeros(),
    };
    let mut links: Vec<(Option<String>, f64, f64, f64)> = m
        .cable
        .iter()
        .map(|l| (l.name.clone(), l.mass, l.length, l.inertia))
        .collect();
    if let Some(u) = &m.uniform_cable {
        if !links.is_empty() {
            return Err(err(
                "[model] gives both [[model.cable]] and [model.uniform_cable]; use one".into(),
            ));
        }
        if u.links == 0 {
            return Err(err("model.uniform_cable.links must be at least 1".into()));
        }
        links = vec![(None, u.mass, u.length, u.inertia); u.links];
    }
    let n = links.len();
    let cable = links
        .into_iter()
        .enumerate()
        .map(|(i, (nm, mass, length, inertia))| {
            for (k, v) in [("mass", mass), ("length", length), ("inertia", inertia)] {
                finite(&format!("model.cable[{i}].{k}"), v)?;
            }
            Ok(CableLink {
                name: nm.unwrap_or_else(|| {
                    if i + 1 == n {
                        "payload".into()
                    } else {
                        format!("link{}", i + 1)
                    }
                }),
                mass,
                length,
                inertia,
                axial_inertia: inertia,
                center_of_mass: length,
            })
        })
        .collect::<Result<Vec<_>, String>>()
        .map_err(&err)?;
    let model = VehicleModel {
        name: m.name.clone().unwrap_or_else(|| name.clone()),
        quadrotor,
        cable,
    };
    Ok((model, "inline".into()))
}

fn resolve_initial(s: &InitialSection, model: &VehicleModel) -> Result<State, String> {
    let r = match (s.r, s.rotation_vector) {
        (Some(_), Some(_)) => {
            return Err("[initial] gives both R and rotation_vector; use one".into())
        }
        (Some(r), None) => mat3("initial.R", r)?,
        (None, Some(v)) => exp_so3(&vec3("initial.rotation_vector", Some(v))?),
        (None, None) => Matrix3::identity(),
    };
    let body = RigidBodyState {
        x: vec3("initial.x", s.x)?,
        v: vec3("initial.v", s.v)?,
        r,
        omega: vec3("initial.Omega", s.omega)?,
    };
    let n = model.link_count();
    let links = if s.links.is_empty() {
        vec![
            LinkState {
                q: Vec3::z(),
                omega: Vec3::zeros()
            };
            n
        ]
    } else {
        if s.links.len() != n {
            return Err(format!(
                "[[initial.links]] has {} entries but the model has {n} cable links",
                s.links.len()
            ));
        }
        s.links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                Ok(LinkState {
                    q: vec3(&format!("initial.links[{i}].q"), Some(l.q))?,
                    omega: vec3(&format!("initial.links[{i}].omega"), Some(l.omega))?,
                })
            })
            .collect::<Result<Vec<_>, String>>()?
    };
    Ok(State {
        t: 0.0,
        body,
        links,
    })
}

fn resolve_schedule(
    s: &InputSection,
    model: &VehicleModel,
    control_step: f64,
) -> Result<OpenLoopSchedule, String> {
    if s.segments.is_empty() {
        return Err("[input] needs at least one [[input.segments]]".into());
    }
    let mut segs = Vec::new();
    for (i, seg) in s.segments.iter().enumerate() {
        let key = format!("input.segments[{i}]");
        finite(&format!("{key}.start"), seg.start)?;
        if seg.start < 0.0 {
            return Err(format!(
                "{key}.start must not be negative, got {}",
                seg.start
            ));
        }
        if seg.start > 0.0 && grid_count(seg.start, control_step).is_none() {
            return Err(format!(
                "{key}.start = {} s is not on the control grid (a multiple of {} s): the \
                 input is held constant over each control step",
                seg.start, control_step
            ));
        }
        let f = match &seg.f {
            Thrust::Newtons(f) => {
                finite(&format!("{key}.f"), *f)?;
                *f
            }
            Thrust::Named(n) if n == "hover" => model.hover_thrust(),
            Thrust::Named(n) => {
                return Err(format!(
                    "{key}.f = \"{n}\": expected a number (N) or \"hover\""
                ))
            }
        };
        segs.push(ScheduleSegment {
            start: seg.start,
            inputs: vec![Input {
                f,
                moment: vec3(&format!("{key}.M"), Some(seg.moment))?,
            }],
        });
    }
    OpenLoopSchedule::new(segs)
}
