//! The payload assembly of thesis Ch. 4: n quadrotors, each on its own cable of nᵢ
//! links, carrying one rigid body. Immutable, like [`VehicleModel`](crate::VehicleModel);
//! both Ch. 4 plants are built from this one type.

use nalgebra::{Matrix3, Vector3};

use crate::vehicle_model::{check_inertia, positive};
use crate::{CableLink, ModelError, Quadrotor, GRAVITY};

/// The rigid payload: mass m₀ and inertia J₀ about its centre of mass (thesis §4.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// Body name (the URDF link name, and the column prefix in traces).
    pub name: String,
    /// m₀, kg.
    pub mass: f64,
    /// J₀, kg m², payload body frame (thesis frame, b₃ down).
    pub inertia: Matrix3<f64>,
}

/// Quadrotor i with its cable, hanging from the payload at ρᵢ.
#[derive(Clone, Debug, PartialEq)]
pub struct Carrier {
    /// The vehicle (its `cable_attachment` must be zero: the cable joins its centre of
    /// mass, thesis eq. `xi`).
    pub quadrotor: Quadrotor,
    /// Links j = 1…nᵢ, from the vehicle to the payload (thesis order). Link j is a
    /// massless rod of length l_ij with the point mass m_ij at its payload end
    /// (thesis eq. `xij`: x_ij = x₀ + R₀ρᵢ − Σ_{a>j} l_ia q_ia), so the mass of the last
    /// link sits at the attachment point.
    pub cable: Vec<CableLink>,
    /// ρᵢ: attachment point on the payload, m, payload body frame (thesis frame).
    pub attachment: Vector3<f64>,
}

impl Carrier {
    /// M_iT = m_i + Σ_j m_ij, kg (thesis eq. `def1`).
    pub fn total_mass(&self) -> f64 {
        self.quadrotor.mass + self.cable.iter().map(|l| l.mass).sum::<f64>()
    }

    /// Σ_j l_ij, m.
    pub fn cable_length(&self) -> f64 {
        self.cable.iter().map(|l| l.length).sum()
    }
}

/// n ≥ 1 carriers and the payload they hold (thesis Ch. 4).
#[derive(Clone, Debug, PartialEq)]
pub struct PayloadAssembly {
    /// Model name (for reports).
    pub name: String,
    /// The rigid body carried.
    pub payload: Payload,
    /// The vehicles with their cables, in model order.
    pub carriers: Vec<Carrier>,
}

impl PayloadAssembly {
    /// Number of vehicles n.
    pub fn vehicle_count(&self) -> usize {
        self.carriers.len()
    }

    /// Σᵢ nᵢ.
    pub fn link_count(&self) -> usize {
        self.carriers.iter().map(|c| c.cable.len()).sum()
    }

    /// M_T = m₀ + Σᵢ M_iT, kg (thesis eq. `def1`).
    pub fn total_mass(&self) -> f64 {
        self.payload.mass + self.carriers.iter().map(Carrier::total_mass).sum::<f64>()
    }

    /// The total thrust that holds the whole assembly at rest with hanging cables:
    /// M_T g, N (shared by the vehicles according to where they hold the payload).
    pub fn hover_thrust(&self) -> f64 {
        self.total_mass() * GRAVITY
    }

    /// Checks that every number can be simulated and that names are unique. Every
    /// plant calls this once.
    pub fn validate(&self) -> Result<(), ModelError> {
        let p = &self.payload;
        positive(&p.name, "mass", p.mass)?;
        check_inertia(&p.name, &p.inertia)?;
        if self.carriers.is_empty() {
            return Err(ModelError::Invalid {
                element: self.name.clone(),
                problem: "an assembly needs at least one quadrotor".into(),
            });
        }
        let mut names = vec![p.name.as_str()];
        for c in &self.carriers {
            // Reuse the single-vehicle checks for the vehicle and its links.
            let v = crate::VehicleModel {
                name: self.name.clone(),
                quadrotor: c.quadrotor.clone(),
                cable: c.cable.clone(),
            };
            v.validate()?;
            if c.cable.is_empty() {
                return Err(ModelError::Invalid {
                    element: c.quadrotor.name.clone(),
                    problem: "each quadrotor of an assembly hangs on a cable of at least one link"
                        .into(),
                });
            }
            if c.attachment.iter().any(|v| !v.is_finite()) {
                return Err(ModelError::Invalid {
                    element: c.quadrotor.name.clone(),
                    problem: "attachment point ρ has a non-finite component".into(),
                });
            }
            names.push(c.quadrotor.name.as_str());
            names.extend(c.cable.iter().map(|l| l.name.as_str()));
        }
        let mut sorted = names.clone();
        sorted.sort_unstable();
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(ModelError::Invalid {
                element: w[0].to_string(),
                problem: "two bodies of the assembly have this name".into(),
            });
        }
        Ok(())
    }

    /// Why the analytic plant (Prop. 4.1) cannot represent this model, if it cannot:
    /// every cable joins its vehicle at the centre of mass, every link's mass sits at its
    /// payload end. `None` when it can.
    pub fn analytic_limitation(&self) -> Option<String> {
        self.carriers.iter().find_map(|c| {
            crate::VehicleModel {
                name: self.name.clone(),
                quadrotor: c.quadrotor.clone(),
                cable: c.cable.clone(),
            }
            .analytic_limitation()
        })
    }
}
