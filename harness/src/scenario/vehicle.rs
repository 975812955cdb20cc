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

use super::file::{model_path, Drive, ScenarioFile};
use super::options::{CrossvalOptions, RapierOptions};
use super::values::{
    finite, grid_count, mat3, vec3, ForceAndMoment, Thrust, INITIAL_STATE_TOLERANCE,
};
use crate::HarnessError;

// ---------------------------------------------------------------------------------
// The file as written.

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

/// `[disturbance]`: Δ_x and Δ_R on the vehicle.
type DisturbanceSection = ForceAndMoment;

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

/// A vehicle scenario file as written.
type File = ScenarioFile<
    ModelSection,
    InitialSection,
    DisturbanceSection,
    InputSection,
    crate::control::file::ControllerSection,
>;

impl VehicleScenario {
    /// The disturbance as the plants take it.
    pub fn disturbance(&self) -> Disturbance {
        Disturbance::fixed(self.delta_x, self.delta_r)
    }

    /// Parses scenario text; `path` names it in errors and anchors relative model paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let (file, header) = File::parse(text, path)?;

        let (model, model_source) = resolve_model(&file.model, path)?;
        model.validate().map_err(|e| {
            if model_source == INLINE {
                err(format!("{}: {e}", inline_key(&e, &model, &file.model)))
            } else {
                err(format!("[model] {e}"))
            }
        })?;

        let initial = resolve_initial(&file.initial, &model).map_err(&err)?;
        initial
            .check(&model, INITIAL_STATE_TOLERANCE)
            .map_err(|e| err(format!("[initial] {e}")))?;

        let (delta_x, delta_r) = file.disturbance.resolve("disturbance").map_err(&err)?;

        let control = match file.drive("[[input.segments]]").map_err(&err)? {
            Drive::OpenLoop(input) => ControlSpec::OpenLoop(
                resolve_schedule(input, &model, header.control_step).map_err(&err)?,
            ),
            Drive::ClosedLoop(c) => {
                crate::control::resolve(c, &model, header.control_step).map_err(&err)?
            }
        };

        let mut analytic = AnalyticOptions::default();
        header
            .analytic
            .apply(&mut analytic.substeps, &mut analytic.solver)
            .map_err(&err)?;

        Ok(Self {
            path: path.to_path_buf(),
            name: header.name,
            description: header.description,
            system: System::Vehicle(model.clone()),
            model,
            model_source,
            initial,
            delta_x,
            delta_r,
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
        let full = model_path(scenario, file);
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
        if u.links > MAX_UNIFORM_LINKS {
            return Err(err(format!(
                "model.uniform_cable.links = {} is more than the {MAX_UNIFORM_LINKS} links an \
                 inline cable may have (write a longer cable as a URDF file with `slung model`)",
                u.links
            )));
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
    Ok((model, INLINE.into()))
}

/// `model_source` of an inline model.
const INLINE: &str = "inline";

/// The most links `[model.uniform_cable]` makes: beyond it one number in a file would
/// ask for gigabytes (the analytic plant takes ≈ 30 µs a step at 100 links).
const MAX_UNIFORM_LINKS: usize = 100_000;

/// The key of an inline model that a model error is about (`model.quadrotor.mass`,
/// `model.quadrotor.rotors.arm_length`, `model.cable[2].length`, …).
fn inline_key(e: &slung_models::ModelError, model: &VehicleModel, m: &ModelSection) -> String {
    use slung_models::ModelError;
    let (element, what) = match e {
        ModelError::NotPositive {
            element, quantity, ..
        } => (element, *quantity),
        ModelError::BadInertia { element, .. } => (element, "inertia"),
        ModelError::Invalid { element, problem } if problem.contains("thrust range") => {
            (element, "rotor thrust range")
        }
        ModelError::Invalid { element, .. } => (element, ""),
        _ => return "[model]".into(),
    };
    if *element == model.quadrotor.name {
        let inertia = match m.quadrotor.as_ref().map(|q| q.inertia.is_some()) {
            Some(true) => "model.quadrotor.inertia",
            _ => "model.quadrotor.inertia_diagonal",
        };
        return match what {
            "mass" => "model.quadrotor.mass",
            "inertia" => inertia,
            "rotor arm length" => "model.quadrotor.rotors.arm_length",
            "rotor torque coefficient" => "model.quadrotor.rotors.torque_coefficient",
            "rotor thrust limit" => "model.quadrotor.rotors.thrust_max",
            "rotor thrust range" => "model.quadrotor.rotors.thrust_min",
            _ => "model.quadrotor",
        }
        .into();
    }
    let Some(i) = model.cable.iter().position(|l| &l.name == element) else {
        return "[model]".into();
    };
    let table = if m.uniform_cable.is_some() {
        "model.uniform_cable".to_string()
    } else {
        format!("model.cable[{i}]")
    };
    match what {
        "mass" | "length" | "inertia" => format!("{table}.{what}"),
        _ => table,
    }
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
                let key = format!("initial.links[{i}]");
                let q = vec3(&format!("{key}.q"), Some(l.q))?;
                let omega = vec3(&format!("{key}.omega"), Some(l.omega))?;
                // The state's own check (below) says the same without the key.
                let link = format!("link {} (\"{}\")", i + 1, model.cable[i].name);
                let e = (q.norm() - 1.0).abs();
                if e > INITIAL_STATE_TOLERANCE {
                    return Err(format!(
                        "{key}.q of {link} is not a unit vector (|‖q‖ − 1| = {e:.3e})"
                    ));
                }
                let along = q.dot(&omega);
                if along.abs() > INITIAL_STATE_TOLERANCE * (1.0 + omega.norm()) {
                    return Err(format!(
                        "{key}.omega of {link} is not tangent to its q (q·ω = {along:.3e}): \
                         the link angular velocity must be perpendicular to the link"
                    ));
                }
                Ok(LinkState { q, omega })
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
        let f = seg
            .f
            .resolve(&format!("{key}.f"), || Ok(model.hover_thrust()))?;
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
