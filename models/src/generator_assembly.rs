//! Writing payload assemblies (thesis Ch. 4) as URDF.
//!
//! [`AssemblySpec`] is the builder: a payload (mass and a shape whose inertia is computed
//! from its dimensions, or an explicit inertia), and n carriers, each a quadrotor on a
//! cable of nᵢ links (masses and lengths per link) attached at ρᵢ. [`write_assembly_urdf`]
//! writes any valid [`PayloadAssembly`] in the conventions of models/README.md
//! ("Assemblies (thesis Ch. 4)"), and [`crate::parse_assembly_urdf`] reads it back to the
//! same model, bit for bit when every link's mass is at its payload end (as in the thesis).
//!
//! ```
//! use nalgebra::Vector3;
//! use slung_models::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec};
//! use slung_models::thesis_ch4::ch4_quadrotor;
//!
//! // Three vehicles on a 0.4 kg plate, cables of 2, 3 and 4 links.
//! let payload = PayloadSpec::solid("plate", 0.4, PayloadShape::Box { b1: 0.5, b2: 0.5, b3: 0.02 });
//! let spec = AssemblySpec::new("three", payload)
//!     .with_carrier(ch4_quadrotor(), vec![LinkSpec::point_mass(0.02, 0.3); 2], Vector3::new(0.25, 0.0, -0.01))
//!     .with_carrier(ch4_quadrotor(), vec![LinkSpec::point_mass(0.01, 0.2); 3], Vector3::new(-0.2, 0.2, -0.01))
//!     .with_carrier(ch4_quadrotor(), vec![LinkSpec::point_mass(0.01, 0.15); 4], Vector3::new(-0.2, -0.2, -0.01));
//! let back = slung_models::parse_assembly_urdf(&spec.to_urdf().unwrap(), "three.urdf").unwrap();
//! assert_eq!(back.model, spec.build().unwrap());
//! assert_eq!(back.model.carriers[2].cable[3].name, "cable3_link4");
//! ```

use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};
use slung_geometry::frames::convert_vector;

use super::elements::{
    attr, cable_link, comment_safe, header, num, rigid_link, rotors, rounded, spherical_joint,
};
use super::{empty_link_name, LinkSpec};
use crate::urdf::EXTENSION_NAMESPACE;
use crate::{Carrier, ModelError, Payload, PayloadAssembly, Quadrotor};

/// A solid, homogeneous payload shape, centred on the payload's centre of mass with its
/// axes along the payload body axes (thesis frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PayloadShape {
    /// A box with edge lengths along b₁, b₂, b₃, m.
    Box { b1: f64, b2: f64, b3: f64 },
    /// A rod along b₁: a solid cylinder of `length` and `radius`, m. Its moment about its
    /// own axis is the solid cylinder's ½ m r², not the 0 of an ideal thin rod: a rigid
    /// body needs a positive-definite inertia in both plants.
    Rod { length: f64, radius: f64 },
}

impl PayloadShape {
    /// J₀ about the centre of mass, kg m², thesis body frame, for a solid body of `mass`
    /// (closed form: box J₁₁ = m(b₂² + b₃²)/12 and cyclic; cylinder along b₁: J₁₁ = ½ m r²,
    /// J₂₂ = J₃₃ = m(3r² + L²)/12).
    pub fn inertia(&self, mass: f64) -> Matrix3<f64> {
        let d = match *self {
            Self::Box { b1, b2, b3 } => Vector3::new(
                mass * (b2 * b2 + b3 * b3) / 12.0,
                mass * (b1 * b1 + b3 * b3) / 12.0,
                mass * (b1 * b1 + b2 * b2) / 12.0,
            ),
            Self::Rod { length, radius } => {
                let perp = mass * (3.0 * radius * radius + length * length) / 12.0;
                Vector3::new(0.5 * mass * radius * radius, perp, perp)
            }
        };
        Matrix3::from_diagonal(&d)
    }

    /// One line for the file's comment.
    pub fn describe(&self) -> String {
        match *self {
            Self::Box { b1, b2, b3 } => format!(
                "solid box {} x {} x {} m (along b1, b2, b3)",
                num(b1),
                num(b2),
                num(b3)
            ),
            Self::Rod { length, radius } => format!(
                "rod along b1: solid cylinder of length {} m, radius {} m",
                num(length),
                num(radius)
            ),
        }
    }

    fn check(&self, element: &str) -> Result<(), ModelError> {
        let dims: Vec<(&'static str, f64)> = match *self {
            Self::Box { b1, b2, b3 } => vec![
                ("box b1 edge", b1),
                ("box b2 edge", b2),
                ("box b3 edge", b3),
            ],
            Self::Rod { length, radius } => vec![("rod length", length), ("rod radius", radius)],
        };
        for (what, v) in dims {
            crate::vehicle_model::positive(element, what, v)?;
        }
        Ok(())
    }
}

/// The payload to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadSpec {
    /// URDF link name.
    pub name: String,
    /// m₀, kg.
    pub mass: f64,
    /// J₀, kg m², thesis body frame.
    pub inertia: Matrix3<f64>,
    /// The shape J₀ was computed from, when it was (written into the file's comment).
    pub shape: Option<PayloadShape>,
}

impl PayloadSpec {
    /// A solid payload of `shape`, its inertia from [`PayloadShape::inertia`].
    pub fn solid(name: &str, mass: f64, shape: PayloadShape) -> Self {
        Self {
            name: name.to_string(),
            mass,
            inertia: shape.inertia(mass),
            shape: Some(shape),
        }
    }

    /// A payload with an explicit inertia (thesis body frame).
    pub fn with_inertia(name: &str, mass: f64, inertia: Matrix3<f64>) -> Self {
        Self {
            name: name.to_string(),
            mass,
            inertia,
            shape: None,
        }
    }
}

/// One vehicle with its cable.
#[derive(Clone, Debug, PartialEq)]
pub struct CarrierSpec {
    /// The quadrotor (its name is the URDF link name; its `cable_attachment` must be 0).
    pub quadrotor: Quadrotor,
    /// Links j = 1…nᵢ, vehicle to payload (thesis order). A [`LinkSpec`]'s
    /// `center_of_mass` is measured from the link's vehicle end, so the default (its
    /// length) is the thesis point mass at the payload end; its default name is
    /// `cable{i}_link{j}`.
    pub links: Vec<LinkSpec>,
    /// ρᵢ, m, payload body frame (thesis frame).
    pub attachment: Vector3<f64>,
}

/// An assembly to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblySpec {
    /// Model name (`<robot name>`).
    pub name: String,
    /// The payload.
    pub payload: PayloadSpec,
    /// The vehicles, in model order.
    pub carriers: Vec<CarrierSpec>,
    /// Lines of a comment written at the top of the file.
    pub notes: Vec<String>,
}

impl AssemblySpec {
    /// An assembly with no vehicle yet.
    pub fn new(name: &str, payload: PayloadSpec) -> Self {
        Self {
            name: name.to_string(),
            payload,
            carriers: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Adds vehicle i = n + 1: `quadrotor` renamed `quadrotor{i}`, on `links`, at ρᵢ =
    /// `attachment` (thesis payload frame).
    pub fn with_carrier(
        mut self,
        quadrotor: Quadrotor,
        links: Vec<LinkSpec>,
        attachment: Vector3<f64>,
    ) -> Self {
        let i = self.carriers.len() + 1;
        self.carriers.push(CarrierSpec {
            quadrotor: Quadrotor {
                name: format!("quadrotor{i}"),
                ..quadrotor
            },
            links,
            attachment,
        });
        self
    }

    /// The model, checked ([`PayloadAssembly::validate`], non-empty names, a valid shape).
    pub fn build(&self) -> Result<PayloadAssembly, ModelError> {
        if let Some(shape) = &self.payload.shape {
            shape.check(&self.payload.name)?;
        }
        let carriers = self
            .carriers
            .iter()
            .enumerate()
            .map(|(i, c)| Carrier {
                quadrotor: c.quadrotor.clone(),
                cable: c
                    .links
                    .iter()
                    .enumerate()
                    .map(|(j, l)| l.cable_link(|| format!("cable{}_link{}", i + 1, j + 1)))
                    .collect(),
                attachment: c.attachment,
            })
            .collect();
        let model = PayloadAssembly {
            name: self.name.clone(),
            payload: Payload {
                name: self.payload.name.clone(),
                mass: self.payload.mass,
                inertia: self.payload.inertia,
            },
            carriers,
        };
        let names =
            std::iter::once(&model.payload.name).chain(model.carriers.iter().flat_map(|c| {
                std::iter::once(&c.quadrotor.name).chain(c.cable.iter().map(|l| &l.name))
            }));
        for name in names {
            if name.trim().is_empty() {
                return Err(empty_link_name(&self.name));
            }
        }
        model.validate()?;
        for c in &model.carriers {
            if c.quadrotor.cable_attachment != Vector3::zeros() {
                return Err(ModelError::Invalid {
                    element: c.quadrotor.name.clone(),
                    problem: "the cable of an assembly joins its quadrotor at the centre of \
                              mass (thesis eq. xi): cable_attachment must be zero"
                        .into(),
                });
            }
        }
        Ok(model)
    }

    /// The URDF text of [`build`](Self::build), with the notes (and the payload's shape)
    /// as a leading comment.
    pub fn to_urdf(&self) -> Result<String, ModelError> {
        let model = self.build()?;
        let mut notes = self.notes.clone();
        if let Some(shape) = &self.payload.shape {
            notes.push(format!(
                "Payload \"{}\": {}, inertia computed from the shape.",
                self.payload.name,
                shape.describe()
            ));
        }
        Ok(write_assembly_urdf_with_notes(&model, &notes))
    }
}

/// Writes `model` as URDF (conventions: models/README.md, "Assemblies (thesis Ch. 4)").
pub fn write_assembly_urdf(model: &PayloadAssembly) -> String {
    write_assembly_urdf_with_notes(model, &[])
}

/// [`write_assembly_urdf`] with extra comment lines at the top.
pub fn write_assembly_urdf_with_notes(model: &PayloadAssembly, notes: &[String]) -> String {
    let mut s = String::new();
    header(
        &mut s,
        &model.name,
        notes.iter().flat_map(|n| wrapped(&comment_safe(n), 88)),
        &format!(
            "{} quadrotor(s), {} cable link(s), total mass {} kg, total hover thrust {} N.",
            model.vehicle_count(),
            model.link_count(),
            rounded(model.total_mass()),
            rounded(model.hover_thrust())
        ),
        "  Conventions (models/README.md, \"Assemblies\"): URDF z up; the payload is the root\n  \
         link; each cable is a chain of spherical joints payload -> link n -> ... -> link 1 ->\n  \
         quadrotor (a leaf joined at its centre of mass). A cable link's frame origin is its\n  \
         payload-side joint, where its point mass sits; the joint toward the vehicle is at\n  \
         (0, 0, +l).\n-->\n",
    );
    let _ = writeln!(
        s,
        "  <slung:assembly xmlns:slung=\"{EXTENSION_NAMESPACE}\" payload=\"{}\">",
        attr(&model.payload.name)
    );
    for c in &model.carriers {
        let q = &c.quadrotor;
        let Some(r) = &q.rotors else {
            let _ = writeln!(s, "    <slung:vehicle link=\"{}\"/>", attr(&q.name));
            continue;
        };
        let _ = writeln!(s, "    <slung:vehicle link=\"{}\">", attr(&q.name));
        rotors(&mut s, "      ", r);
        s.push_str("    </slung:vehicle>\n");
    }
    s.push_str("  </slung:assembly>\n\n");

    let p = &model.payload;
    rigid_link(&mut s, &p.name, p.mass, &p.inertia);
    for (i, c) in model.carriers.iter().enumerate() {
        let _ = writeln!(
            s,
            "\n  <!-- cable {}: {} link(s) up to {} -->",
            i + 1,
            c.cable.len(),
            comment_safe(&c.quadrotor.name)
        );
        let mut parent = &p.name;
        let mut origin = convert_vector(&c.attachment);
        // Tree order, payload outward: link nᵢ first, each link's frame at its payload-side
        // joint, its mass at (0, 0, l − c) (c from the vehicle end), the joint toward the
        // vehicle at (0, 0, +l); the quadrotor last, joined at its centre of mass.
        for l in c.cable.iter().rev() {
            joint(&mut s, parent, &l.name, &origin);
            cable_link(
                &mut s,
                &l.name,
                l.length - l.center_of_mass,
                l.mass,
                l.inertia,
                l.axial_inertia,
            );
            parent = &l.name;
            origin = Vector3::new(0.0, 0.0, l.length);
        }
        let q = &c.quadrotor;
        joint(&mut s, parent, &q.name, &origin);
        rigid_link(&mut s, &q.name, q.mass, &q.inertia);
    }
    s.push_str("</robot>\n");
    s
}

/// `text` in lines of at most `width` characters where its words allow.
fn wrapped(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// An assembly's joints are named after their child: `{child}_joint`.
fn joint(s: &mut String, parent: &str, child: &str, origin: &Vector3<f64>) {
    spherical_joint(s, &format!("{child}_joint"), parent, child, origin);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_inertia_is_the_closed_form() {
        let j = PayloadShape::Box {
            b1: 0.6,
            b2: 0.8,
            b3: 0.2,
        }
        .inertia(0.5);
        // m(b2² + b3²)/12 = 0.5·0.68/12, m(b1² + b3²)/12 = 0.5·0.40/12, m(b1² + b2²)/12 = 0.5/12.
        assert!((j[(0, 0)] - 0.5 * 0.68 / 12.0).abs() < 1e-15);
        assert!((j[(1, 1)] - 0.5 * 0.40 / 12.0).abs() < 1e-15);
        assert!((j[(2, 2)] - 0.5 / 12.0).abs() < 1e-15);
        assert_eq!(j[(0, 1)], 0.0);
    }

    #[test]
    fn rod_has_the_cylinder_axial_moment() {
        let j = PayloadShape::Rod {
            length: 1.0,
            radius: 0.01,
        }
        .inertia(0.5);
        assert!((j[(0, 0)] - 0.5 * 0.5 * 1e-4).abs() < 1e-18);
        assert!((j[(1, 1)] - 0.5 * (3e-4 + 1.0) / 12.0).abs() < 1e-15);
        assert_eq!(j[(1, 1)], j[(2, 2)]);
    }

    #[test]
    fn a_shape_with_a_zero_edge_is_rejected() {
        let spec = AssemblySpec::new(
            "flat",
            PayloadSpec::solid(
                "payload",
                1.0,
                PayloadShape::Box {
                    b1: 1.0,
                    b2: 0.0,
                    b3: 0.1,
                },
            ),
        );
        let e = spec.build().unwrap_err().to_string();
        assert!(e.contains("box b2 edge"), "{e}");
    }
}
