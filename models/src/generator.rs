//! Writing vehicles as URDF, so that nobody writes a 50-link chain by hand; and payload
//! assemblies of several vehicles (thesis Ch. 4, [`AssemblySpec`]).
//!
//! [`VehicleSpec`] is a builder: start from a thesis vehicle or an explicit quadrotor,
//! give the cable (uniform or per link), and get the [`VehicleModel`] or its URDF text.
//! [`write_urdf`] writes any valid model in the conventions of models/README.md, and
//! [`crate::parse_urdf`] reads it back to the same model (the upper triangle of the
//! inertia is what is written, so a model with an exactly symmetric J round-trips bit for
//! bit: numbers are written in Rust's shortest round-trip form).
//!
//! ```
//! use slung_models::generator::VehicleSpec;
//! use slung_models::thesis::ThesisVehicle;
//!
//! // The Ch. 3 quadrotor with a 50-link, 0.5 m, 0.5 kg cable and a 0.2 kg payload.
//! let spec = VehicleSpec::thesis(ThesisVehicle::Ch3)
//!     .named("ch3-fifty-links")
//!     .with_uniform_cable(50, 0.01, 0.01)
//!     .with_payload_mass(0.2);
//! let urdf = spec.to_urdf().unwrap();
//! let back = slung_models::parse_urdf(&urdf, "generated.urdf").unwrap();
//! assert_eq!(back.model, spec.build().unwrap());
//! assert_eq!(back.model.cable[49].name, "payload");
//! ```

use std::collections::HashSet;
use std::fmt::Write as _;

// Assemblies (thesis Ch. 4): their builder and writer.
#[path = "generator_assembly.rs"]
mod assembly;
pub use assembly::{
    write_assembly_urdf, write_assembly_urdf_with_notes, AssemblySpec, CarrierSpec, PayloadShape,
    PayloadSpec,
};
// The URDF elements (bodies, joints, rotors) and number forms both writers use.
#[path = "generator_elements.rs"]
mod elements;
use elements::{
    attr, cable_link, comment_safe, header, num, rigid_link, rotors, rounded, spherical_joint,
};

use slung_geometry::frames::convert_vector;

use crate::thesis::ThesisVehicle;
use crate::urdf::EXTENSION_NAMESPACE;
use crate::{CableLink, ModelError, Quadrotor, VehicleModel};

/// One cable link to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    /// URDF link name; default `link{i}`, the last one `payload`.
    pub name: Option<String>,
    /// mᵢ, kg.
    pub mass: f64,
    /// lᵢ, m.
    pub length: f64,
    /// Perpendicular moment of inertia about the point mass, kg m² (0: a point mass).
    pub inertia: f64,
    /// Axial moment of inertia, kg m².
    pub axial_inertia: f64,
    /// Distance of the centre of mass below the inboard joint, m; default: `length` (the
    /// thesis point mass at the outboard end).
    pub center_of_mass: Option<f64>,
}

impl LinkSpec {
    /// A thesis link: a point mass `mass` at the end of a massless rod of `length`.
    pub fn point_mass(mass: f64, length: f64) -> Self {
        Self {
            name: None,
            mass,
            length,
            inertia: 0.0,
            axial_inertia: 0.0,
            center_of_mass: None,
        }
    }
}

impl LinkSpec {
    /// The model's link: `name` unless this one has its own, its centre of mass at
    /// `length` from the vehicle end unless given (the thesis point mass, at the end away
    /// from the vehicle, in both chapters).
    fn cable_link(&self, name: impl FnOnce() -> String) -> CableLink {
        CableLink {
            name: self.name.clone().unwrap_or_else(name),
            mass: self.mass,
            length: self.length,
            inertia: self.inertia,
            axial_inertia: self.axial_inertia,
            center_of_mass: self.center_of_mass.unwrap_or(self.length),
        }
    }
}

/// The error for a link with an empty name, in `model` (no link of a written file may be
/// nameless: URDF names the joint's ends by name).
fn empty_link_name(model: &str) -> ModelError {
    ModelError::Invalid {
        element: model.to_string(),
        problem: "a link name is empty".into(),
    }
}

/// A vehicle to generate: the quadrotor and its cable.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleSpec {
    /// Model name (`<robot name>`).
    pub name: String,
    /// The quadrotor, thesis body frame (b₃ down), as in [`VehicleModel`].
    pub quadrotor: Quadrotor,
    /// The cable, vehicle to payload.
    pub links: Vec<LinkSpec>,
    /// Overrides the mass of the last link (the payload), kg.
    pub payload_mass: Option<f64>,
    /// Lines of a comment written at the top of the file.
    pub notes: Vec<String>,
}

impl VehicleSpec {
    /// A vehicle with no cable.
    pub fn new(name: &str, quadrotor: Quadrotor) -> Self {
        Self {
            name: name.to_string(),
            quadrotor,
            links: Vec::new(),
            payload_mass: None,
            notes: Vec::new(),
        }
    }

    /// A thesis vehicle with the cable of its example (none for Ch. 2).
    pub fn thesis(v: ThesisVehicle) -> Self {
        Self::new(v.model_name(), v.quadrotor()).with_cable(&v.cable())
    }

    /// Renames the model.
    pub fn named(mut self, name: &str) -> Self {
        self.name = name.to_string();
        self
    }

    /// Replaces the cable by `n` identical point-mass links of `mass` kg and `length` m.
    pub fn with_uniform_cable(mut self, n: usize, mass: f64, length: f64) -> Self {
        self.links = vec![LinkSpec::point_mass(mass, length); n];
        self
    }

    /// Replaces the cable by point-mass links of the given (mass kg, length m).
    pub fn with_cable(mut self, links: &[(f64, f64)]) -> Self {
        self.links = links
            .iter()
            .map(|&(m, l)| LinkSpec::point_mass(m, l))
            .collect();
        self
    }

    /// Replaces the cable by these links.
    pub fn with_links(mut self, links: Vec<LinkSpec>) -> Self {
        self.links = links;
        self
    }

    /// Sets the payload (last link) mass.
    pub fn with_payload_mass(mut self, mass: f64) -> Self {
        self.payload_mass = Some(mass);
        self
    }

    /// Gives every link the perpendicular and axial inertia `j`, kg m² (e.g. the small
    /// value an engine needs for a point mass, DESIGN.md §4).
    pub fn with_link_inertia(mut self, j: f64) -> Self {
        for l in &mut self.links {
            l.inertia = j;
            l.axial_inertia = j;
        }
        self
    }

    /// The model, checked ([`VehicleModel::validate`], unique non-empty names).
    pub fn build(&self) -> Result<VehicleModel, ModelError> {
        let n = self.links.len();
        let mut cable: Vec<CableLink> = self
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                l.cable_link(|| {
                    if i + 1 == n {
                        "payload".into()
                    } else {
                        format!("link{}", i + 1)
                    }
                })
            })
            .collect();
        if let Some(m) = self.payload_mass {
            let last = cable.last_mut().ok_or_else(|| ModelError::Invalid {
                element: self.name.clone(),
                problem: "a payload mass needs a cable of at least one link".into(),
            })?;
            last.mass = m;
        }
        let model = VehicleModel {
            name: self.name.clone(),
            quadrotor: self.quadrotor.clone(),
            cable,
        };
        let mut names = HashSet::new();
        for name in
            std::iter::once(&model.quadrotor.name).chain(model.cable.iter().map(|l| &l.name))
        {
            if name.trim().is_empty() {
                return Err(empty_link_name(&self.name));
            }
            if !names.insert(name.as_str()) {
                return Err(ModelError::Invalid {
                    element: name.clone(),
                    problem: "two links have this name".into(),
                });
            }
        }
        model.validate()?;
        Ok(model)
    }

    /// The URDF text of [`build`](Self::build), with the notes as a leading comment.
    pub fn to_urdf(&self) -> Result<String, ModelError> {
        let model = self.build()?;
        Ok(write_urdf_with_notes(&model, &self.notes))
    }
}

/// Writes `model` as URDF (conventions: models/README.md).
pub fn write_urdf(model: &VehicleModel) -> String {
    write_urdf_with_notes(model, &[])
}

/// [`write_urdf`] with extra comment lines at the top.
pub fn write_urdf_with_notes(model: &VehicleModel, notes: &[String]) -> String {
    let q = &model.quadrotor;
    let mut s = String::new();
    header(
        &mut s,
        &model.name,
        notes.iter().map(|n| comment_safe(n)),
        &format!(
            "{} cable link(s), total mass {} kg, hover thrust {} N.",
            model.link_count(),
            rounded(model.total_mass()),
            rounded(model.hover_thrust())
        ),
        "  Conventions (models/README.md): URDF z up, body x forward / y left / z up; each\n  \
         cable link's frame origin is its inboard spherical joint, its point mass (inertial\n  \
         origin) at (0, 0, -c), the next joint at (0, 0, -l).\n-->\n",
    );

    // Extension.
    let cable_end = model
        .cable
        .last()
        .filter(|last| last.center_of_mass != last.length);
    let _ = write!(
        s,
        "  <slung:vehicle xmlns:slung=\"{EXTENSION_NAMESPACE}\" link=\"{}\"",
        attr(&q.name)
    );
    if q.rotors.is_none() && cable_end.is_none() {
        s.push_str("/>\n\n");
    } else {
        s.push_str(">\n");
    }
    if let Some(r) = &q.rotors {
        rotors(&mut s, "    ", r);
    }
    if let Some(last) = cable_end {
        let _ = writeln!(
            s,
            "    <slung:cable_end link=\"{}\" length=\"{}\"/>",
            attr(&last.name),
            num(last.length)
        );
    }
    if q.rotors.is_some() || cable_end.is_some() {
        s.push_str("  </slung:vehicle>\n\n");
    }

    // The quadrotor at the root, then the cable hanging from it: each link's frame at its
    // inboard joint, its mass at (0, 0, −c), the next joint at (0, 0, −l).
    rigid_link(&mut s, &q.name, q.mass, &q.inertia);
    let mut parent = &q.name;
    let mut origin = convert_vector(&q.cable_attachment);
    for (i, l) in model.cable.iter().enumerate() {
        s.push('\n');
        spherical_joint(&mut s, &format!("joint{}", i + 1), parent, &l.name, &origin);
        cable_link(
            &mut s,
            &l.name,
            -l.center_of_mass,
            l.mass,
            l.inertia,
            l.axial_inertia,
        );
        parent = &l.name;
        origin = nalgebra::Vector3::new(0.0, 0.0, -l.length);
    }
    s.push_str("</robot>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly() {
        for v in [
            0.1, 5.5711e-2, -6.1785e-4, 1e-10, 0.7, 3.2, 1.0, 12345.678, -0.0,
        ] {
            let s = num(v);
            let back: f64 = s.parse().unwrap();
            assert_eq!(back, v, "{s}");
            assert!(!s.starts_with("-0") || v != 0.0, "{s}");
        }
    }

    #[test]
    fn payload_mass_needs_a_cable() {
        let e = VehicleSpec::thesis(ThesisVehicle::Ch2)
            .with_payload_mass(0.1)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("payload mass"), "{e}");
    }

    #[test]
    fn names_are_escaped() {
        let mut q = ThesisVehicle::Ch3.quadrotor();
        q.name = "quad<&\"1\">".into();
        let spec = VehicleSpec::new("a--b", q).with_uniform_cable(2, 0.1, 0.2);
        let text = spec.to_urdf().unwrap();
        let back = crate::parse_urdf(&text, "x.urdf").unwrap();
        assert_eq!(back.model, spec.build().unwrap());
    }
}
