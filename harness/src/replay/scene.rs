//! The scene of a replay, from the model a run recorded in its `run.json`: each vehicle
//! as a body frame with four arms and rotors, each cable as its chain of links with their
//! point masses, the payload as its shape (a box or a rod for a rigid payload, a sphere
//! for the point mass at the end of a Ch. 3 cable). Meshes: [`super::meshes`].

use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde_json::{json, Value};
use slung_models::GRAVITY;

use crate::HarnessError;

/// The arm length drawn for a vehicle whose model has no rotor data, m: the thesis'
/// Ch. 2 vehicle (§2.5, d = 0.169 m).
pub const DEFAULT_ARM: f64 = 0.169;

/// Density of the spheres that stand for point masses, kg/m³ (water): a sphere's radius
/// is that of its mass at this density, at least [`MIN_BALL_RADIUS`].
pub const BALL_DENSITY: f64 = 1000.0;

/// The smallest sphere drawn for a point mass, m.
pub const MIN_BALL_RADIUS: f64 = 0.008;

/// Two principal moments within this relative difference are equal (a body of
/// revolution about the third axis).
const EQUAL_MOMENTS: f64 = 1e-6;

/// A body of revolution whose axial moment is below this fraction of the other two is
/// drawn as a rod (a solid cylinder); anything else as a box.
const ROD_RATIO: f64 = 0.05;

/// The shape of a rigid payload. The model records only its mass and inertia, so the
/// shape is the solid body of the same mass and inertia: a rod (solid cylinder) when the
/// inertia is that of a slender body of revolution, a box otherwise.
#[derive(Clone, Debug, PartialEq)]
pub enum PayloadShape {
    /// A solid box with edges `size` along the columns of `axes` (payload body frame).
    Box {
        /// Edge lengths, m.
        size: [f64; 3],
        /// Principal axes, payload body frame (columns).
        axes: Matrix3<f64>,
    },
    /// A solid cylinder along `axis` (payload body frame).
    Rod {
        /// Length, m.
        length: f64,
        /// Radius, m.
        radius: f64,
        /// Unit axis, payload body frame.
        axis: Vector3<f64>,
    },
}

impl PayloadShape {
    /// The shape of a solid body of mass `mass` with inertia `inertia` about its centre of
    /// mass (body frame).
    pub fn from_inertia(mass: f64, inertia: &Matrix3<f64>) -> Self {
        let diagonal = (0..3).all(|i| (0..3).all(|j| i == j || inertia[(i, j)] == 0.0));
        let (moments, axes) = if diagonal {
            (
                Vector3::new(inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]),
                Matrix3::identity(),
            )
        } else {
            let e = SymmetricEigen::new(inertia.symmetric_part());
            (e.eigenvalues, e.eigenvectors)
        };
        let equal = |a: f64, b: f64| (a - b).abs() <= EQUAL_MOMENTS * a.abs().max(b.abs());
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let (axial, across) = (moments[k], 0.5 * (moments[i] + moments[j]));
            if equal(moments[i], moments[j]) && axial < ROD_RATIO * across {
                let radius = (2.0 * axial.max(0.0) / mass).sqrt();
                let length = (12.0 * across / mass - 3.0 * radius * radius)
                    .max(0.0)
                    .sqrt();
                return PayloadShape::Rod {
                    length,
                    radius,
                    axis: axes.column(k).into_owned(),
                };
            }
        }
        let edge = |k: usize| {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            (6.0 * (moments[i] + moments[j] - moments[k]) / mass)
                .max(0.0)
                .sqrt()
        };
        PayloadShape::Box {
            size: [edge(0), edge(1), edge(2)],
            axes,
        }
    }

    /// How far the shape reaches below its centre along e₃ when the third row of its
    /// attitude R is `r3`, m.
    pub fn depth(&self, r3: &Vector3<f64>) -> f64 {
        match self {
            PayloadShape::Box { size, axes } => (0..3)
                .map(|k| 0.5 * size[k] * r3.dot(&axes.column(k)).abs())
                .sum(),
            PayloadShape::Rod {
                length,
                radius,
                axis,
            } => {
                let c = r3.dot(axis).abs().min(1.0);
                0.5 * length * c + radius * (1.0 - c * c).sqrt()
            }
        }
    }

    /// As recorded in `run.json` (`model.payload.shape`).
    pub fn to_json(&self) -> Value {
        let rows = |m: &Matrix3<f64>| {
            json!([
                [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                [m[(2, 0)], m[(2, 1)], m[(2, 2)]]
            ])
        };
        match self {
            PayloadShape::Box { size, axes } => json!({
                "kind": "box",
                "size": size,
                "axes": rows(axes),
                "from": "the solid box of the payload's mass and inertia",
            }),
            PayloadShape::Rod {
                length,
                radius,
                axis,
            } => json!({
                "kind": "rod",
                "length": length,
                "radius": radius,
                "axis": [axis.x, axis.y, axis.z],
                "from": "the solid cylinder of the payload's mass and inertia",
            }),
        }
    }
}

/// One link of a cable as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkScene {
    /// Body name (trace prefix).
    pub name: String,
    /// Length, m.
    pub length: f64,
    /// Radius of the sphere of its point mass, m.
    pub radius: f64,
}

/// One vehicle as drawn: its body frame with arms and rotors, its cable.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleScene {
    /// Body name (trace prefix).
    pub name: String,
    /// Arm length d, m (rotor centres at ±d b₁, ±d b₂).
    pub arm_length: f64,
    /// True when the arm length is the model's rotor data, false for [`DEFAULT_ARM`].
    pub arm_from_model: bool,
    /// Where the cable hangs from, m, body frame.
    pub cable_attachment: Vector3<f64>,
    /// The cable, vehicle to payload.
    pub links: Vec<LinkScene>,
    /// The thrust that holds this vehicle's share of the system at rest, N (the scale of
    /// its thrust arrow).
    pub hover_thrust: f64,
}

/// The payload as drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum PayloadScene {
    /// No payload (Ch. 2: a quadrotor alone).
    None,
    /// The point mass of the last link of the cable (Ch. 3), drawn as a sphere.
    Point {
        /// The last link's name.
        name: String,
        /// Sphere radius, m.
        radius: f64,
    },
    /// A rigid payload (Ch. 4).
    Rigid {
        /// Body name (trace prefix).
        name: String,
        /// Its shape.
        shape: PayloadShape,
    },
}

/// Everything a replay draws that does not change with time.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The model's name.
    pub model: String,
    /// "vehicle" (Ch. 2–3) or "assembly" (Ch. 4).
    pub kind: &'static str,
    /// The vehicles, in model order.
    pub vehicles: Vec<VehicleScene>,
    /// The payload.
    pub payload: PayloadScene,
}

/// The radius of the sphere drawn for a point mass `mass`, m.
pub fn ball_radius(mass: f64) -> f64 {
    (3.0 * mass.max(0.0) / (4.0 * std::f64::consts::PI * BALL_DENSITY))
        .cbrt()
        .max(MIN_BALL_RADIUS)
}

fn num(v: &Value, key: &str, what: &dyn Fn(String) -> HarnessError) -> Result<f64, HarnessError> {
    v.get(key)
        .and_then(Value::as_f64)
        .ok_or_else(|| what(format!("`{key}` is missing or not a number")))
}

fn text(
    v: &Value,
    key: &str,
    what: &dyn Fn(String) -> HarnessError,
) -> Result<String, HarnessError> {
    v.get(key)
        .and_then(Value::as_str)
        .map(str::to_string)
        .ok_or_else(|| what(format!("`{key}` is missing or not a string")))
}

fn vec3(v: Option<&Value>) -> Option<Vector3<f64>> {
    let a = v?.as_array()?;
    if a.len() != 3 {
        return None;
    }
    Some(Vector3::new(a[0].as_f64()?, a[1].as_f64()?, a[2].as_f64()?))
}

fn mat3(v: Option<&Value>) -> Option<Matrix3<f64>> {
    let rows = v?.as_array()?;
    if rows.len() != 3 {
        return None;
    }
    let mut m = Matrix3::zeros();
    for (i, r) in rows.iter().enumerate() {
        let r = vec3(Some(r))?;
        for j in 0..3 {
            m[(i, j)] = r[j];
        }
    }
    Some(m)
}

fn links(
    v: &Value,
    what: &dyn Fn(String) -> HarnessError,
) -> Result<Vec<(LinkScene, f64)>, HarnessError> {
    let cable = v
        .get("cable")
        .and_then(Value::as_array)
        .ok_or_else(|| what("`cable` is missing or not a list".into()))?;
    cable
        .iter()
        .map(|l| {
            let mass = num(l, "mass", what)?;
            Ok((
                LinkScene {
                    name: text(l, "name", what)?,
                    length: num(l, "length", what)?,
                    radius: ball_radius(mass),
                },
                mass,
            ))
        })
        .collect()
}

fn arm(rotors: Option<&Value>) -> (f64, bool) {
    match rotors
        .and_then(|r| r.get("arm_length"))
        .and_then(Value::as_f64)
    {
        Some(d) if d.is_finite() && d > 0.0 => (d, true),
        _ => (DEFAULT_ARM, false),
    }
}

impl Scene {
    /// The scene of the model in `run` (the contents of `path`, a run.json).
    pub fn from_run_json(path: &Path, run: &Value) -> Result<Self, HarnessError> {
        let what = |m: String| HarnessError::Other(format!("{}: {m}", path.display()));
        let scenario = run
            .get("scenario")
            .ok_or_else(|| what("no `scenario` (not a run.json of slung run?)".into()))?;
        let model = scenario
            .get("model")
            .ok_or_else(|| what("no `scenario.model`".into()))?;
        let name = text(model, "name", &what)?;
        if scenario.get("kind").and_then(Value::as_str) == Some("assembly") {
            let p = model
                .get("payload")
                .ok_or_else(|| what("no `scenario.model.payload`".into()))?;
            let mass = num(p, "mass", &what)?;
            let inertia = mat3(p.get("inertia")).ok_or_else(|| {
                what("`scenario.model.payload.inertia` is not a 3×3 matrix".into())
            })?;
            let vehicles = model
                .get("vehicles")
                .and_then(Value::as_array)
                .ok_or_else(|| what("`scenario.model.vehicles` is missing".into()))?;
            let total = num(model, "total_mass", &what)?;
            let share = total * GRAVITY / vehicles.len().max(1) as f64;
            let vehicles = vehicles
                .iter()
                .map(|v| {
                    let (arm_length, arm_from_model) = arm(v.get("rotors"));
                    Ok(VehicleScene {
                        name: text(v, "name", &what)?,
                        arm_length,
                        arm_from_model,
                        cable_attachment: Vector3::zeros(),
                        links: links(v, &what)?.into_iter().map(|(l, _)| l).collect(),
                        hover_thrust: share,
                    })
                })
                .collect::<Result<Vec<_>, HarnessError>>()?;
            Ok(Scene {
                model: name,
                kind: "assembly",
                vehicles,
                payload: PayloadScene::Rigid {
                    name: text(p, "name", &what)?,
                    shape: PayloadShape::from_inertia(mass, &inertia),
                },
            })
        } else {
            let q = model
                .get("quadrotor")
                .ok_or_else(|| what("no `scenario.model.quadrotor`".into()))?;
            let (arm_length, arm_from_model) = arm(q.get("rotors"));
            let cable = links(model, &what)?;
            let payload = match cable.last() {
                Some((l, mass)) => PayloadScene::Point {
                    name: l.name.clone(),
                    radius: ball_radius(*mass).max(2.0 * MIN_BALL_RADIUS),
                },
                None => PayloadScene::None,
            };
            let hover = model
                .get("hover_thrust")
                .and_then(Value::as_f64)
                .unwrap_or_else(|| num(model, "total_mass", &what).unwrap_or(0.0) * GRAVITY);
            Ok(Scene {
                model: name,
                kind: "vehicle",
                vehicles: vec![VehicleScene {
                    name: text(q, "name", &what)?,
                    arm_length,
                    arm_from_model,
                    cable_attachment: vec3(q.get("cable_attachment"))
                        .unwrap_or_else(Vector3::zeros),
                    links: cable.into_iter().map(|(l, _)| l).collect(),
                    hover_thrust: hover,
                }],
                payload,
            })
        }
    }

    /// The name of the body the camera follows: the payload, else the vehicle.
    pub fn followed(&self) -> &str {
        match &self.payload {
            PayloadScene::Rigid { name, .. } | PayloadScene::Point { name, .. } => name,
            PayloadScene::None => &self.vehicles[0].name,
        }
    }

    /// Every body name, trace order: the rigid payload, then each vehicle and its links.
    pub fn bodies(&self) -> Vec<&str> {
        let mut out = Vec::new();
        if let PayloadScene::Rigid { name, .. } = &self.payload {
            out.push(name.as_str());
        }
        for v in &self.vehicles {
            out.push(v.name.as_str());
            out.extend(v.links.iter().map(|l| l.name.as_str()));
        }
        out
    }

    /// A bound on the distance of any drawn point of a body from its trace position, m
    /// (for the ground plane and the camera's first view).
    pub fn body_radius(&self, body: &str) -> f64 {
        match &self.payload {
            PayloadScene::Rigid { name, shape } if name == body => match shape {
                PayloadShape::Box { size, .. } => {
                    0.5 * (size[0] * size[0] + size[1] * size[1] + size[2] * size[2]).sqrt()
                }
                PayloadShape::Rod { length, radius, .. } => 0.5 * length + radius,
            },
            _ => self
                .vehicles
                .iter()
                .find_map(|v| {
                    if v.name == body {
                        Some(1.5 * v.arm_length)
                    } else {
                        v.links.iter().find(|l| l.name == body).map(|l| l.radius)
                    }
                })
                .unwrap_or(0.0),
        }
    }

    /// The scene as the page reads it (mesh names refer to [`super::meshes::meshes`]).
    pub fn to_json(&self) -> Value {
        let payload = match &self.payload {
            PayloadScene::None => json!({"kind": "none"}),
            PayloadScene::Point { name, radius } => {
                json!({"kind": "point", "name": name, "radius": radius})
            }
            PayloadScene::Rigid { name, shape } => {
                json!({"kind": "rigid", "name": name, "shape": shape.to_json(), "mesh": "payload"})
            }
        };
        json!({
            "model": self.model,
            "kind": self.kind,
            "followed": self.followed(),
            "payload": payload,
            "vehicles": self.vehicles.iter().enumerate().map(|(i, v)| json!({
                "name": v.name,
                "arm_length": v.arm_length,
                "arm_source": if v.arm_from_model { "model".to_string() } else {
                    format!("default ({DEFAULT_ARM} m: the model has no rotor data)")
                },
                "mesh": format!("vehicle{i}"),
                "cable_attachment": [v.cable_attachment.x, v.cable_attachment.y, v.cable_attachment.z],
                "hover_thrust": v.hover_thrust,
                "links": v.links.iter().map(|l| json!({
                    "name": l.name, "length": l.length, "radius": l.radius,
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ch4_box_is_a_box_of_its_printed_size() {
        let j = Matrix3::from_diagonal(&Vector3::new(
            0.02833333333333334,
            0.016666666666666666,
            0.041666666666666664,
        ));
        match PayloadShape::from_inertia(0.5, &j) {
            PayloadShape::Box { size, axes } => {
                for (a, b) in size.iter().zip([0.6, 0.8, 0.2]) {
                    assert!((a - b).abs() < 1e-12, "{size:?}");
                }
                assert_eq!(axes, Matrix3::identity());
            }
            s => panic!("not a box: {s:?}"),
        }
    }

    #[test]
    fn the_ch4_rod_is_a_rod_along_b1() {
        let j = Matrix3::from_diagonal(&Vector3::new(
            2.5e-5,
            0.04167916666666666,
            0.04167916666666666,
        ));
        match PayloadShape::from_inertia(0.5, &j) {
            PayloadShape::Rod {
                length,
                radius,
                axis,
            } => {
                assert!((length - 1.0).abs() < 1e-9 && (radius - 0.01).abs() < 1e-12);
                assert_eq!(axis, Vector3::x());
            }
            s => panic!("not a rod: {s:?}"),
        }
    }

    #[test]
    fn a_point_mass_sphere_has_the_density_of_water() {
        let r = ball_radius(0.1);
        let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * BALL_DENSITY;
        assert!((m - 0.1).abs() < 1e-12);
        assert_eq!(ball_radius(1e-9), MIN_BALL_RADIUS);
    }
}
