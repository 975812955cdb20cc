//! The one system description: everything the thesis treats, as one immutable type.
//!
//! A system is one or more quadrotors, each with a cable of zero or more links, and a
//! payload that is absent (Ch. 2: no cable), the point mass at the end of the one cable
//! (Ch. 3), or a rigid body carried by every cable (Ch. 4). The two kinds are two
//! rooted trees of one shape (DESIGN.md §4): the vehicle is the root of a Ch. 2–3
//! system, the rigid payload the root of a Ch. 4 one. Each kind keeps the description
//! its specialised solves need ([`VehicleModel`], [`PayloadAssembly`]); everything that
//! does not depend on the kind — loaders, plants, controllers, the harness — takes a
//! [`System`] and asks it through the methods below.

use std::path::Path;

use crate::{CableLink, ModelError, Payload, PayloadAssembly, Quadrotor, VehicleModel};

/// A vehicle system of either kind (thesis Ch. 2–3 or Ch. 4).
#[derive(Clone, Debug, PartialEq)]
pub enum System {
    /// One quadrotor with a cable of n ≥ 0 links hanging from it; the last link's point
    /// mass is the payload (Ch. 2 for n = 0, Ch. 3 otherwise). The vehicle is the root.
    Vehicle(VehicleModel),
    /// n ≥ 1 quadrotors, each on its own cable of nᵢ ≥ 1 links, carrying one rigid
    /// payload (Ch. 4). The payload is the root.
    Assembly(PayloadAssembly),
}

impl From<VehicleModel> for System {
    fn from(m: VehicleModel) -> Self {
        System::Vehicle(m)
    }
}

impl From<PayloadAssembly> for System {
    fn from(m: PayloadAssembly) -> Self {
        System::Assembly(m)
    }
}

impl System {
    /// Loads a URDF file of either kind (`crate::urdf_kind` tells which).
    pub fn load_urdf(path: &Path) -> Result<Self, ModelError> {
        match crate::urdf_kind(path)? {
            crate::UrdfKind::Vehicle => crate::load_urdf(path).map(System::Vehicle),
            crate::UrdfKind::Assembly => crate::load_assembly_urdf(path).map(System::Assembly),
        }
    }

    /// The model's name (for reports).
    pub fn name(&self) -> &str {
        match self {
            System::Vehicle(m) => &m.name,
            System::Assembly(m) => &m.name,
        }
    }

    /// The thesis' name of this kind of system: `quadrotor` (Ch. 2),
    /// `quadrotor_cable` (Ch. 3) or `multi_quad_payload` (Ch. 4).
    pub fn kind(&self) -> &'static str {
        match self {
            System::Vehicle(m) if m.cable.is_empty() => "quadrotor",
            System::Vehicle(_) => "quadrotor_cable",
            System::Assembly(_) => "multi_quad_payload",
        }
    }

    /// The Ch. 2–3 description, when this is one.
    pub fn as_vehicle(&self) -> Option<&VehicleModel> {
        match self {
            System::Vehicle(m) => Some(m),
            System::Assembly(_) => None,
        }
    }

    /// The Ch. 4 description, when this is one.
    pub fn as_assembly(&self) -> Option<&PayloadAssembly> {
        match self {
            System::Assembly(m) => Some(m),
            System::Vehicle(_) => None,
        }
    }

    /// Number of quadrotors (each takes one input).
    pub fn vehicle_count(&self) -> usize {
        match self {
            System::Vehicle(_) => 1,
            System::Assembly(m) => m.carriers.len(),
        }
    }

    /// Quadrotor `i` (model order), `None` past the last.
    pub fn quadrotor(&self, i: usize) -> Option<&Quadrotor> {
        match self {
            System::Vehicle(m) => (i == 0).then_some(&m.quadrotor),
            System::Assembly(m) => m.carriers.get(i).map(|c| &c.quadrotor),
        }
    }

    /// Every quadrotor, in model order.
    pub fn quadrotors(&self) -> impl Iterator<Item = &Quadrotor> {
        (0..self.vehicle_count()).filter_map(move |i| self.quadrotor(i))
    }

    /// The cable of vehicle `i`, vehicle to payload (empty past the last vehicle).
    pub fn cable(&self, i: usize) -> &[CableLink] {
        match self {
            System::Vehicle(m) if i == 0 => &m.cable,
            System::Vehicle(_) => &[],
            System::Assembly(m) => m.carriers.get(i).map_or(&[], |c| c.cable.as_slice()),
        }
    }

    /// Σᵢ nᵢ: every cable link of the system.
    pub fn link_count(&self) -> usize {
        (0..self.vehicle_count()).map(|i| self.cable(i).len()).sum()
    }

    /// The rigid payload (Ch. 4); `None` for a Ch. 2–3 system, whose payload, if any,
    /// is the point mass of its last link.
    pub fn rigid_payload(&self) -> Option<&Payload> {
        match self {
            System::Vehicle(_) => None,
            System::Assembly(m) => Some(&m.payload),
        }
    }

    /// Total mass, kg (M₀₀ of Ch. 3, M_T of Ch. 4).
    pub fn total_mass(&self) -> f64 {
        match self {
            System::Vehicle(m) => m.total_mass(),
            System::Assembly(m) => m.total_mass(),
        }
    }

    /// The total thrust that holds the system at rest with hanging cables, N.
    pub fn hover_thrust(&self) -> f64 {
        match self {
            System::Vehicle(m) => m.hover_thrust(),
            System::Assembly(m) => m.hover_thrust(),
        }
    }

    /// Every body name in trace order: the rigid payload (if any), then per vehicle the
    /// quadrotor and its links, vehicle to payload.
    pub fn body_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self
            .rigid_payload()
            .map(|p| p.name.as_str())
            .into_iter()
            .collect();
        for (i, q) in self.quadrotors().enumerate() {
            names.push(&q.name);
            names.extend(self.cable(i).iter().map(|l| l.name.as_str()));
        }
        names
    }

    /// Checks that every number can be simulated. Every plant calls this once.
    pub fn validate(&self) -> Result<(), ModelError> {
        match self {
            System::Vehicle(m) => m.validate(),
            System::Assembly(m) => m.validate(),
        }
    }

    /// Why the analytic plant cannot represent this system, if it cannot (cable joined
    /// away from a vehicle's centre of mass, link masses away from the link ends).
    pub fn analytic_limitation(&self) -> Option<String> {
        match self {
            System::Vehicle(m) => m.analytic_limitation(),
            System::Assembly(m) => m.analytic_limitation(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn a_ch3_vehicle_is_one_quadrotor_with_its_cable() {
        let m = VehicleModel::quadrotor("quad", 0.5, Matrix3::identity() * 0.01)
            .with_cable(&[(0.1, 0.1); 3]);
        let s = System::from(m);
        assert_eq!(s.kind(), "quadrotor_cable");
        assert_eq!(s.vehicle_count(), 1);
        assert_eq!(s.link_count(), 3);
        assert!(s.rigid_payload().is_none());
        assert_eq!(s.body_names(), ["quad", "link1", "link2", "payload"]);
        assert!(s.quadrotor(1).is_none() && s.cable(1).is_empty());
        assert!((s.total_mass() - 0.8).abs() < 1e-15);
    }

    #[test]
    fn an_assembly_lists_its_payload_first() {
        let v = |name: &str| VehicleModel::quadrotor(name, 0.5, Matrix3::identity() * 0.01);
        let carrier = |name: &str, link: &str, x: f64| crate::Carrier {
            quadrotor: v(name).quadrotor,
            cable: {
                let mut c = v(name).with_cable(&[(0.1, 1.0)]).cable;
                c[0].name = link.into();
                c
            },
            attachment: Vector3::new(x, 0.0, 0.0),
        };
        let s = System::from(PayloadAssembly {
            name: "pair".into(),
            payload: Payload {
                name: "rod".into(),
                mass: 1.0,
                inertia: Matrix3::identity() * 0.1,
            },
            carriers: vec![carrier("q1", "c1", -0.5), carrier("q2", "c2", 0.5)],
        });
        s.validate().unwrap();
        assert_eq!(s.kind(), "multi_quad_payload");
        assert_eq!(s.body_names(), ["rod", "q1", "c1", "q2", "c2"]);
        assert_eq!(s.vehicle_count(), 2);
        assert!((s.total_mass() - 2.2).abs() < 1e-15);
    }
}
