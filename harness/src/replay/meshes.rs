//! The triangle meshes of a replay, from parry3d's shapes (`to_trimesh`, through
//! `rapier3d_f64::parry`): the payload at its size, each vehicle's frame and rotors at its
//! arm length (body frame, thesis axes: b₃ down), and unit shapes that the page scales
//! per frame (the spheres of point masses, cable segments, thrust arrows).

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::parry::math::Vector;
use rapier3d_f64::parry::shape::{Ball, Cone, Cuboid, Cylinder};
use serde_json::{json, Map, Value};

use super::scene::{PayloadScene, PayloadShape, Scene};

/// Segments around a cylinder, cone or sphere.
const ROUND: u32 = 24;

/// A triangle mesh: vertices (m, the frame of its body) and triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub points: Vec<Vector3<f64>>,
    /// Triangles, indices into `points`.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    fn from_parry((points, triangles): (Vec<Vector>, Vec<[u32; 3]>)) -> Self {
        Self {
            points: points.iter().map(|p| Vector3::new(p.x, p.y, p.z)).collect(),
            triangles,
        }
    }

    /// This mesh with every vertex mapped by `a` then moved by `offset`.
    fn placed(mut self, a: &Matrix3<f64>, offset: Vector3<f64>) -> Self {
        for p in &mut self.points {
            *p = a * *p + offset;
        }
        self
    }

    /// Appends `other`.
    fn merge(mut self, other: Mesh) -> Self {
        let base = self.points.len() as u32;
        self.points.extend(other.points);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
        self
    }

    /// As the page reads it: `p` the flat vertex coordinates (rounded to 10 µm), `i` the
    /// flat triangle indices.
    pub fn to_json(&self) -> Value {
        let round = |v: f64| (v * 1e5).round() / 1e5;
        json!({
            "p": self.points.iter().flat_map(|p| [round(p.x), round(p.y), round(p.z)]).collect::<Vec<_>>(),
            "i": self.triangles.iter().flatten().collect::<Vec<_>>(),
        })
    }
}

fn cuboid(half: Vector3<f64>) -> Mesh {
    Mesh::from_parry(Cuboid::new(Vector::new(half.x, half.y, half.z)).to_trimesh())
}

/// A cylinder of `radius`, `half_height` along parry's y axis.
fn cylinder(half_height: f64, radius: f64) -> Mesh {
    Mesh::from_parry(Cylinder::new(half_height, radius).to_trimesh(ROUND))
}

/// The rotation taking parry's y axis (of its cylinders and cones) to `axis` (unit).
fn y_to(axis: &Vector3<f64>) -> Matrix3<f64> {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    // Columns: the images of parry's x, y, z; c₁ × axis = c₃ as e₁ × e₂ = e₃.
    let c1 = helper.cross(axis).normalize();
    let c3 = c1.cross(axis);
    Matrix3::from_columns(&[c1, *axis, c3])
}

/// The payload mesh of a rigid payload, payload body frame.
pub fn payload(shape: &PayloadShape) -> Mesh {
    match shape {
        PayloadShape::Box { size, axes } => {
            cuboid(Vector3::new(size[0], size[1], size[2]) * 0.5).placed(axes, Vector3::zeros())
        }
        PayloadShape::Rod {
            length,
            radius,
            axis,
        } => cylinder(0.5 * length, *radius).placed(&y_to(axis), Vector3::zeros()),
    }
}

/// The frame of a vehicle of arm length `d`, body frame: a flat hub and two arms along
/// b₁ and b₂.
pub fn vehicle_frame(d: f64) -> Mesh {
    cuboid(Vector3::new(0.22 * d, 0.22 * d, 0.07 * d))
        .merge(cuboid(Vector3::new(d, 0.035 * d, 0.035 * d)))
        .merge(cuboid(Vector3::new(0.035 * d, d, 0.035 * d)))
}

/// Rotor discs of a vehicle of arm length `d`, body frame, on the arms' ends a little
/// above the hub (−b₃): the one on +b₁ alone when `front`, else the other three.
pub fn vehicle_rotors(d: f64, front: bool) -> Mesh {
    let disc = || cylinder(0.02 * d, 0.45 * d).placed(&y_to(&Vector3::z()), Vector3::zeros());
    let up = Vector3::new(0.0, 0.0, -0.12 * d);
    let at = [
        Vector3::new(d, 0.0, 0.0),
        Vector3::new(0.0, d, 0.0),
        Vector3::new(-d, 0.0, 0.0),
        Vector3::new(0.0, -d, 0.0),
    ];
    let chosen: Vec<Vector3<f64>> = if front {
        at[..1].to_vec()
    } else {
        at[1..].to_vec()
    };
    chosen.into_iter().fold(Mesh::default(), |m, p| {
        m.merge(disc().placed(&Matrix3::identity(), p + up))
    })
}

/// Every mesh the page draws, by name: `payload` (a rigid payload's), `vehicle{i}.frame`,
/// `vehicle{i}.rotors`, `vehicle{i}.front` for each vehicle, and the unit shapes `ball`
/// (radius 1), `cylinder` (radius 1, height 1 along y, centred) and `cone` (radius 1,
/// height 1 along y, centred, apex at +y).
pub fn meshes(scene: &Scene) -> Value {
    let mut m = Map::new();
    if let PayloadScene::Rigid { shape, .. } = &scene.payload {
        m.insert("payload".into(), payload(shape).to_json());
    }
    for (i, v) in scene.vehicles.iter().enumerate() {
        let d = v.arm_length;
        m.insert(format!("vehicle{i}.frame"), vehicle_frame(d).to_json());
        m.insert(
            format!("vehicle{i}.rotors"),
            vehicle_rotors(d, false).to_json(),
        );
        m.insert(
            format!("vehicle{i}.front"),
            vehicle_rotors(d, true).to_json(),
        );
    }
    m.insert(
        "ball".into(),
        Mesh::from_parry(Ball::new(1.0).to_trimesh(ROUND, ROUND / 2)).to_json(),
    );
    m.insert("cylinder".into(), cylinder(0.5, 1.0).to_json());
    m.insert(
        "cone".into(),
        Mesh::from_parry(Cone::new(0.5, 1.0).to_trimesh(ROUND)).to_json(),
    );
    Value::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rod_mesh_lies_along_its_axis() {
        let m = payload(&PayloadShape::Rod {
            length: 1.0,
            radius: 0.01,
            axis: Vector3::x(),
        });
        let (lo, hi) = m.points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
        assert!(
            (lo + 0.5).abs() < 1e-12 && (hi - 0.5).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert!(m.points.iter().all(|p| p.y.abs() <= 0.01 + 1e-12));
        let r = y_to(&Vector3::new(0.3, -0.4, 0.5).normalize());
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn rotor_discs_sit_on_the_arm_ends_above_the_hub() {
        let front = vehicle_rotors(0.2, true);
        assert!(front.points.iter().all(|p| p.x > 0.1 && p.z < 0.0));
        let rest = vehicle_rotors(0.2, false);
        assert_eq!(rest.triangles.len(), 3 * front.triangles.len());
    }
}
