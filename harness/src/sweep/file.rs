//! The sweep file as written and its checks (docs/sweeps.md): the base scenario, the
//! plants, the verdict's thresholds and the dimensions. Every table rejects unknown
//! keys; every error names the file and the key.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::plants::PlantKind;
use crate::HarnessError;

/// A sweep file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepSection {
    scenario: PathBuf,
    #[serde(default)]
    plants: Option<Vec<String>>,
    duration: Option<f64>,
    #[serde(default)]
    seed: u64,
    samples: Option<usize>,
    judge: JudgeSection,
    #[serde(default, rename = "dimension")]
    dimensions: Vec<DimensionSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JudgeSection {
    settle: f64,
    position: Option<f64>,
    payload_position: Option<f64>,
    psi: Option<f64>,
    target: Option<[f64; 3]>,
    payload_target: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DimensionSection {
    key: String,
    axis: Option<[f64; 3]>,
    linspace: Option<(f64, f64, usize)>,
    values: Option<Vec<f64>>,
    uniform: Option<[f64; 2]>,
    normal: Option<[f64; 2]>,
    lognormal: Option<[f64; 2]>,
    psi: Option<[f64; 2]>,
    vehicle: Option<usize>,
}

/// What a dimension changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// R(0) = exp(θ â), θ in rad.
    RotationAngle,
    /// R(0) = exp(θ â) with Ψ(R(0), I) = 1 − cos θ equal to the value (0 ≤ Ψ ≤ 2).
    Psi,
    /// R(0) a uniformly random rotation with Ψ(R(0), I) in bounds; the value is its Ψ.
    RandomRotation,
    /// Every link at this angle (rad) from e₃, tilted about `axis`, at rest.
    LinkDeflection,
    /// Ω(0) = value · â, rad/s.
    Omega,
    /// v(0) = value · â, m/s.
    Velocity,
    /// x(0) = x(0) of the scenario + value · â, m.
    PositionOffset,
    /// The plant's quadrotor mass times value.
    QuadrotorMass,
    /// The plant's quadrotor inertia times value.
    QuadrotorInertia,
    /// The plant's payload (the last link's mass) times value.
    PayloadMass,
    /// Every link mass of the plant times value.
    LinkMass,
    /// Every link length of the plant times value.
    LinkLength,
    /// Δ_x = value · â, N (replaces the scenario's).
    DisturbanceX,
    /// Δ_R = value · â, N m (replaces the scenario's).
    DisturbanceR,
    /// The payload's R₀(0) = exp(θ â) (Ch. 4), θ in rad.
    PayloadTilt,
    /// The plant's attachment point ρᵢ + value · â, m (Ch. 4; one vehicle or all).
    AttachmentOffset,
    /// The plant's rotors of one vehicle (or all) give value × the commanded f and M.
    ThrustScale,
    /// The controller's k_R × value (every vehicle's attitude loop).
    GainKR,
    /// The controller's k_Ω × value.
    GainKOmega,
    /// The controller's k_x × value (the Ch. 2 geometric controller).
    GainKx,
    /// The controller's k_v × value (the Ch. 2 geometric controller).
    GainKv,
}

/// Which systems a key applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Applies {
    /// One quadrotor with its cable (Ch. 2–3) only.
    Vehicle,
    /// The payload assembly (Ch. 4) only.
    Assembly,
    /// Both.
    Both,
}

impl Target {
    /// The systems this key applies to.
    pub fn applies(self) -> Applies {
        use Target::*;
        match self {
            RotationAngle | Psi | RandomRotation | Omega | DisturbanceX | DisturbanceR | GainKx
            | GainKv => Applies::Vehicle,
            PayloadTilt | AttachmentOffset => Applies::Assembly,
            LinkDeflection | Velocity | PositionOffset | QuadrotorMass | QuadrotorInertia
            | PayloadMass | LinkMass | LinkLength | ThrustScale | GainKR | GainKOmega => {
                Applies::Both
            }
        }
    }

    /// What the value is, with its unit, for a plot axis.
    pub fn label(self) -> &'static str {
        use Target::*;
        match self {
            RotationAngle => "θ of R(0) = exp(θ â), rad",
            Psi => "Ψ(R(0), I)",
            RandomRotation => "Ψ(R(0), I) of a random R(0)",
            LinkDeflection => "link deflection from e₃, rad",
            Omega => "Ω(0) along â, rad/s",
            Velocity => "v(0) along â, m/s",
            PositionOffset => "x(0) offset along â, m",
            QuadrotorMass => "quadrotor mass × (plant)",
            QuadrotorInertia => "quadrotor inertia × (plant)",
            PayloadMass => "payload mass × (plant)",
            LinkMass => "link mass × (plant)",
            LinkLength => "link length × (plant)",
            DisturbanceX => "Δ_x along â, N",
            DisturbanceR => "Δ_R along â, N m",
            PayloadTilt => "payload tilt θ, R₀(0) = exp(θ â), rad",
            AttachmentOffset => "attachment offset along â, m (plant)",
            ThrustScale => "rotor strength × (plant)",
            GainKR => "k_R × (controller)",
            GainKOmega => "k_Ω × (controller)",
            GainKx => "k_x × (controller)",
            GainKv => "k_v × (controller)",
        }
    }

    /// True for a key that takes `vehicle = i` (one vehicle of an assembly, or all).
    pub fn takes_vehicle(self) -> bool {
        matches!(self, Target::AttachmentOffset | Target::ThrustScale)
    }

    /// True for a key whose value scales a model quantity (must be > 0).
    pub fn is_scale(self) -> bool {
        matches!(
            self,
            Target::QuadrotorMass
                | Target::QuadrotorInertia
                | Target::PayloadMass
                | Target::LinkMass
                | Target::LinkLength
                | Target::ThrustScale
                | Target::GainKR
                | Target::GainKOmega
                | Target::GainKx
                | Target::GainKv
        )
    }

    /// True for a key that changes the controller (not the plant).
    pub fn is_gain(self) -> bool {
        matches!(
            self,
            Target::GainKR | Target::GainKOmega | Target::GainKx | Target::GainKv
        )
    }
}

/// Every key a dimension may name, with what it changes and whether it takes `axis`.
pub const KEYS: &[(&str, Target, bool)] = &[
    ("initial.rotation_angle", Target::RotationAngle, true),
    ("initial.psi", Target::Psi, true),
    ("initial.random_rotation", Target::RandomRotation, false),
    ("initial.link_deflection", Target::LinkDeflection, true),
    ("initial.Omega", Target::Omega, true),
    ("initial.v", Target::Velocity, true),
    ("initial.x_offset", Target::PositionOffset, true),
    ("model.quadrotor_mass", Target::QuadrotorMass, false),
    ("model.quadrotor_inertia", Target::QuadrotorInertia, false),
    ("model.payload_mass", Target::PayloadMass, false),
    ("model.link_mass", Target::LinkMass, false),
    ("model.link_length", Target::LinkLength, false),
    ("disturbance.delta_x", Target::DisturbanceX, true),
    ("disturbance.delta_R", Target::DisturbanceR, true),
    ("initial.payload_tilt", Target::PayloadTilt, true),
    ("model.attachment_offset", Target::AttachmentOffset, true),
    ("model.thrust_scale", Target::ThrustScale, false),
    ("gain.k_R", Target::GainKR, false),
    ("gain.k_Omega", Target::GainKOmega, false),
    ("gain.k_x", Target::GainKx, false),
    ("gain.k_v", Target::GainKv, false),
];

/// How a dimension's values come about.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// A grid: these values, every one combined with every other grid's.
    Grid(Vec<f64>),
    /// Uniform on [a, b).
    Uniform(f64, f64),
    /// Normal with mean and standard deviation.
    Normal(f64, f64),
    /// exp of a normal with these μ and σ.
    LogNormal(f64, f64),
    /// A uniformly random rotation with Ψ in [lo, hi].
    RotationPsi(f64, f64),
}

impl Values {
    /// True for a random draw (one per sample), false for a grid.
    pub fn is_random(&self) -> bool {
        !matches!(self, Values::Grid(_))
    }
}

/// One checked dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Dimension {
    /// Its key as written (the outcome table's column).
    pub key: String,
    /// What it changes.
    pub target: Target,
    /// The unit axis of a vector key (default e₁; e₂ for link_deflection).
    pub axis: [f64; 3],
    /// Its values.
    pub values: Values,
    /// For the keys that take one: the vehicle changed, from 0 (`vehicle = i` is
    /// 1-based in the file); `None` for every vehicle.
    pub vehicle: Option<usize>,
}

/// What a case must do to count as converged.
#[derive(Clone, Debug, PartialEq)]
pub struct Judge {
    /// s: every judged error must stay below its threshold from here to the end.
    pub settle: f64,
    /// m, ‖x − x_d‖ of the vehicle (x_d from the controller's diagnostics, else `target`).
    pub position: Option<f64>,
    /// m, ‖x_payload − payload_target‖ (default target + L e₃, L the plant's cable).
    pub payload_position: Option<f64>,
    /// Ψ of the vehicle (the controller's Ψ, else Ψ(R, I)).
    pub psi: Option<f64>,
    /// x_d when the controller reports none.
    pub target: [f64; 3],
    /// Where the payload should be, when given.
    pub payload_target: Option<[f64; 3]>,
}

/// A checked sweep file.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The sweep file.
    pub path: PathBuf,
    /// The base scenario, resolved against the sweep file's folder.
    pub scenario: PathBuf,
    /// The plants each case runs on, in order.
    pub plants: Vec<PlantKind>,
    /// The scenario's duration replaced, s.
    pub duration: Option<f64>,
    /// The seed of every random draw.
    pub seed: u64,
    /// Random draws per grid point (1 when no dimension is random).
    pub samples: usize,
    /// The verdict's thresholds.
    pub judge: Judge,
    /// The dimensions, in file order.
    pub dimensions: Vec<Dimension>,
}

impl Sweep {
    /// Reads and checks the sweep file at `path`.
    pub fn load(path: &Path) -> Result<Self, HarnessError> {
        let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Io {
            path: path.to_path_buf(),
            what: "reading the sweep file",
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and checks sweep text; `path` names it in errors and anchors the scenario.
    pub fn parse(text: &str, path: &Path) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(path, m);
        let file: SweepSection =
            toml::from_str(text).map_err(|e| err(e.to_string().trim_end().to_string()))?;
        check(file, path).map_err(err)
    }
}

fn positive(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{key} must be a finite number > 0, got {v}"))
    }
}

fn finite(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{key} must be a finite number, got {v}"))
    }
}

fn check(file: SweepSection, path: &Path) -> Result<Sweep, String> {
    let base = path.parent().unwrap_or(Path::new("."));
    let scenario = base.join(&file.scenario);
    let plants = match file.plants {
        None => vec![PlantKind::Analytic],
        Some(p) if p.is_empty() => {
            return Err("plants is empty: name analytic, rapier or both".into())
        }
        Some(p) => {
            let mut kinds = Vec::new();
            for (i, name) in p.iter().enumerate() {
                let kind = match name.as_str() {
                    "analytic" => PlantKind::Analytic,
                    "rapier" => PlantKind::Rapier,
                    other => {
                        return Err(format!(
                            "plants[{i}] = \"{other}\": expected \"analytic\" or \"rapier\""
                        ))
                    }
                };
                if kinds.contains(&kind) {
                    return Err(format!("plants[{i}] = \"{name}\" is named twice"));
                }
                kinds.push(kind);
            }
            kinds
        }
    };
    if let Some(d) = file.duration {
        positive("duration", d)?;
    }
    let j = file.judge;
    positive("judge.settle", j.settle)?;
    for (key, v) in [
        ("judge.position", j.position),
        ("judge.payload_position", j.payload_position),
        ("judge.psi", j.psi),
    ] {
        if let Some(v) = v {
            positive(key, v)?;
        }
    }
    if j.position.is_none() && j.payload_position.is_none() && j.psi.is_none() {
        return Err(
            "judge: give at least one threshold (position, payload_position or psi)".into(),
        );
    }
    for (key, v) in [
        ("judge.target", j.target),
        ("judge.payload_target", j.payload_target),
    ] {
        if let Some(v) = v {
            for (i, c) in v.iter().enumerate() {
                finite(&format!("{key}[{i}]"), *c)?;
            }
        }
    }
    if j.payload_target.is_some() && j.payload_position.is_none() {
        return Err("judge.payload_target is not used without judge.payload_position".into());
    }
    let judge = Judge {
        settle: j.settle,
        position: j.position,
        payload_position: j.payload_position,
        psi: j.psi,
        target: j.target.unwrap_or([0.0; 3]),
        payload_target: j.payload_target,
    };
    if file.dimensions.is_empty() {
        return Err("no [[dimension]]: a sweep needs at least one".into());
    }
    let mut dimensions: Vec<Dimension> = Vec::new();
    for (i, d) in file.dimensions.into_iter().enumerate() {
        let dim = check_dimension(d, i)?;
        if dimensions.iter().any(|o| o.key == dim.key) {
            return Err(format!(
                "dimension[{i}].key = \"{}\" is swept twice",
                dim.key
            ));
        }
        dimensions.push(dim);
    }
    let random = dimensions.iter().any(|d| d.values.is_random());
    let samples = match (file.samples, random) {
        (Some(0), _) => return Err("samples must be ≥ 1".into()),
        (Some(n), true) => n,
        (None, true) => return Err("samples: required when a dimension is a random draw".into()),
        (Some(_), false) => return Err("samples is not used: no dimension is a random draw".into()),
        (None, false) => 1,
    };
    Ok(Sweep {
        path: path.to_path_buf(),
        scenario,
        plants,
        duration: file.duration,
        seed: file.seed,
        samples,
        judge,
        dimensions,
    })
}

fn check_dimension(d: DimensionSection, i: usize) -> Result<Dimension, String> {
    let name = format!("dimension[{i}] (key = \"{}\")", d.key);
    let Some(&(_, target, takes_axis)) = KEYS.iter().find(|(k, _, _)| *k == d.key) else {
        let known: Vec<&str> = KEYS.iter().map(|(k, _, _)| *k).collect();
        return Err(format!(
            "dimension[{i}].key = \"{}\" is not a sweep key; known: {}",
            d.key,
            known.join(", ")
        ));
    };
    let default_axis = if target == Target::LinkDeflection {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let axis = match d.axis {
        None => default_axis,
        Some(_) if !takes_axis => return Err(format!("{name}: axis is not used by this key")),
        Some(a) => {
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if !n.is_finite() || n < 1e-12 {
                return Err(format!(
                    "{name}: axis must be a finite non-zero vector, got {a:?}"
                ));
            }
            if target == Target::LinkDeflection && (a[2] / n).abs() > 1.0 - 1e-9 {
                return Err(format!(
                    "{name}: axis must not be along e₃ (the hanging cable)"
                ));
            }
            [a[0] / n, a[1] / n, a[2] / n]
        }
    };
    let vehicle = match d.vehicle {
        None => None,
        Some(_) if !target.takes_vehicle() => {
            return Err(format!("{name}: vehicle is not used by this key"))
        }
        Some(0) => {
            return Err(format!(
                "{name}: vehicle = 0: vehicles are numbered from 1, in model order"
            ))
        }
        Some(i) => Some(i - 1),
    };
    let mut given = Vec::new();
    if let Some((a, b, n)) = d.linspace {
        finite(&format!("{name}: linspace[0]"), a)?;
        finite(&format!("{name}: linspace[1]"), b)?;
        if n == 0 {
            return Err(format!(
                "{name}: linspace = [{a}, {b}, 0] is an empty dimension"
            ));
        }
        let v = if n == 1 {
            vec![a]
        } else {
            (0..n)
                .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
                .collect()
        };
        given.push(("linspace", Values::Grid(v)));
    }
    if let Some(v) = d.values {
        if v.is_empty() {
            return Err(format!("{name}: values = [] is an empty dimension"));
        }
        for (k, x) in v.iter().enumerate() {
            finite(&format!("{name}: values[{k}]"), *x)?;
        }
        given.push(("values", Values::Grid(v)));
    }
    if let Some([a, b]) = d.uniform {
        finite(&format!("{name}: uniform[0]"), a)?;
        finite(&format!("{name}: uniform[1]"), b)?;
        if a >= b {
            return Err(format!("{name}: uniform = [{a}, {b}] needs a < b"));
        }
        given.push(("uniform", Values::Uniform(a, b)));
    }
    if let Some([m, s]) = d.normal {
        finite(&format!("{name}: normal[0] (mean)"), m)?;
        positive(&format!("{name}: normal[1] (standard deviation)"), s)?;
        given.push(("normal", Values::Normal(m, s)));
    }
    if let Some([m, s]) = d.lognormal {
        finite(&format!("{name}: lognormal[0] (mu)"), m)?;
        positive(&format!("{name}: lognormal[1] (sigma)"), s)?;
        given.push(("lognormal", Values::LogNormal(m, s)));
    }
    if let Some([lo, hi]) = d.psi {
        if target != Target::RandomRotation {
            return Err(format!("{name}: psi is only for initial.random_rotation"));
        }
        if !(0.0..=2.0).contains(&lo) || !(0.0..=2.0).contains(&hi) || lo >= hi {
            return Err(format!("{name}: psi = [{lo}, {hi}] needs 0 ≤ lo < hi ≤ 2"));
        }
        given.push(("psi", Values::RotationPsi(lo, hi)));
    }
    let values = match given.len() {
        0 => {
            return Err(format!(
                "{name}: give one of linspace, values, uniform, normal, lognormal{}",
                if target == Target::RandomRotation {
                    " (psi for this key)"
                } else {
                    ""
                }
            ))
        }
        1 => given
            .pop()
            .map(|(_, v)| v)
            .unwrap_or(Values::Grid(Vec::new())),
        _ => {
            let names: Vec<&str> = given.iter().map(|(n, _)| *n).collect();
            return Err(format!("{name}: give only one of {}", names.join(", ")));
        }
    };
    if target == Target::RandomRotation && !matches!(values, Values::RotationPsi(..)) {
        return Err(format!(
            "{name}: initial.random_rotation takes psi = [lo, hi]"
        ));
    }
    if target.is_scale() {
        if let Values::Grid(v) = &values {
            if let Some(x) = v.iter().find(|x| **x <= 0.0) {
                return Err(format!("{name}: a scale factor must be > 0, got {x}"));
            }
        }
        if let Values::Uniform(a, _) = values {
            if a <= 0.0 {
                return Err(format!(
                    "{name}: a scale factor must be > 0: uniform from {a}"
                ));
            }
        }
    }
    if target == Target::Psi {
        match &values {
            Values::Grid(v) => {
                if let Some(x) = v.iter().find(|x| !(0.0..=2.0).contains(*x)) {
                    return Err(format!("{name}: Ψ must be in [0, 2], got {x}"));
                }
            }
            Values::Uniform(a, b) if *a >= 0.0 && *b <= 2.0 => {}
            _ => {
                return Err(format!(
                    "{name}: Ψ takes a grid or a uniform draw within [0, 2]"
                ))
            }
        }
    }
    Ok(Dimension {
        key: d.key,
        target,
        axis,
        values,
        vehicle,
    })
}
