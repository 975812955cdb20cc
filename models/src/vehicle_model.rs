use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::{ModelError, GRAVITY};

/// Rotor geometry and limits (thesis §2.1): thrusts f₁…f₄ along −b₃ at distance d on the
/// ±b₁, ±b₂ axes, reaction torques τᵢ = (−1)ⁱ c_τf fᵢ about b₃.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotors {
    /// d: distance from the centre of mass to each rotor centre, m.
    pub arm_length: f64,
    /// c_τf: reaction torque per unit thrust, m.
    pub torque_coefficient: f64,
    /// Lowest thrust one rotor can give, N (usually 0).
    #[serde(default)]
    pub thrust_min: f64,
    /// Highest thrust one rotor can give, N.
    pub thrust_max: f64,
}

/// The quadrotor body: mass m and inertia J about its centre of mass, body frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Quadrotor {
    /// Body name (the URDF link name, and the column prefix in traces).
    pub name: String,
    /// m, kg.
    pub mass: f64,
    /// J, kg m², body frame.
    pub inertia: Matrix3<f64>,
    /// Rotor layout and limits, when the model gives them.
    pub rotors: Option<Rotors>,
    /// Where the first cable joint sits, m, body frame (thesis frame, b₃ down). The
    /// thesis attaches the cable at the centre of mass (zero); only the engine plant can
    /// run an offset attachment.
    pub cable_attachment: nalgebra::Vector3<f64>,
}

/// Link i of the cable: a massless rod of length lᵢ with a point mass mᵢ at its outboard
/// end (thesis §3.1; the last mass is the payload).
#[derive(Clone, Debug, PartialEq)]
pub struct CableLink {
    /// Body name (the URDF link name, and the column prefix in traces).
    pub name: String,
    /// mᵢ, kg.
    pub mass: f64,
    /// lᵢ, m.
    pub length: f64,
    /// Moment of inertia of the link about axes through its point mass perpendicular to
    /// the link, kg m². The thesis has 0; an engine needs a small positive value, and the
    /// analytic plant models the same value so that both simulate one system
    /// (DESIGN.md §4). Inertia about the link axis never matters: the joints transmit no
    /// torque about it, so a link that starts without spin keeps none.
    pub inertia: f64,
    /// Moment of inertia about the link axis, kg m². Irrelevant to the dynamics of a
    /// link without spin; engines need it positive.
    pub axial_inertia: f64,
    /// Distance of the link's centre of mass from its inboard joint along the link, m.
    /// The thesis puts the point mass at the outboard end (= `length`); only the engine
    /// plant can run any other value.
    pub center_of_mass: f64,
}

/// One quadrotor with a cable of n ≥ 0 links hanging from its centre of mass.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleModel {
    /// Model name (for reports).
    pub name: String,
    /// The vehicle.
    pub quadrotor: Quadrotor,
    /// The links from the vehicle to the payload; empty for a bare quadrotor.
    pub cable: Vec<CableLink>,
}

impl VehicleModel {
    /// A bare quadrotor (thesis Ch. 2).
    pub fn quadrotor(name: &str, mass: f64, inertia: Matrix3<f64>) -> Self {
        Self {
            name: name.to_string(),
            quadrotor: Quadrotor {
                name: name.to_string(),
                mass,
                inertia,
                rotors: None,
                cable_attachment: nalgebra::Vector3::zeros(),
            },
            cable: Vec::new(),
        }
    }

    /// Adds a cable of links with the given (mass, length), named `link1`…`linkn`, the
    /// last one `payload`.
    pub fn with_cable(mut self, links: &[(f64, f64)]) -> Self {
        let n = links.len();
        self.cable = links
            .iter()
            .enumerate()
            .map(|(i, &(mass, length))| CableLink {
                name: if i + 1 == n {
                    "payload".to_string()
                } else {
                    format!("link{}", i + 1)
                },
                mass,
                length,
                inertia: 0.0,
                axial_inertia: 0.0,
                center_of_mass: length,
            })
            .collect();
        self
    }

    /// Number of cable links n.
    pub fn link_count(&self) -> usize {
        self.cable.len()
    }

    /// M₀₀ = m + Σ mᵢ, kg.
    pub fn total_mass(&self) -> f64 {
        self.quadrotor.mass + self.cable.iter().map(|l| l.mass).sum::<f64>()
    }

    /// The thrust that holds the whole vehicle at rest, hanging straight: M₀₀ g, N.
    pub fn hover_thrust(&self) -> f64 {
        self.total_mass() * GRAVITY
    }

    /// Why the analytic plant (thesis Ch. 2–3) cannot represent this model, if it cannot:
    /// it needs the cable attached at the centre of mass and every link's mass at its
    /// outboard end. `None` when it can.
    pub fn analytic_limitation(&self) -> Option<String> {
        let a = self.quadrotor.cable_attachment;
        if !self.cable.is_empty() && a.norm() > 0.0 {
            return Some(format!(
                "{}: the cable is attached at [{}, {}, {}] m from the centre of mass; the \
                 analytic plant (Prop. 3.1) needs it at the centre of mass",
                self.quadrotor.name, a.x, a.y, a.z
            ));
        }
        for l in &self.cable {
            if (l.center_of_mass - l.length).abs() > 1e-12 * l.length {
                return Some(format!(
                    "{}: centre of mass {} m from the inboard joint, not at the outboard end \
                     ({} m); the analytic plant models each link as a point mass at its end",
                    l.name, l.center_of_mass, l.length
                ));
            }
        }
        None
    }

    /// Checks that every number can be simulated. Every plant calls this once.
    pub fn validate(&self) -> Result<(), ModelError> {
        let q = &self.quadrotor;
        positive(&q.name, "mass", q.mass)?;
        check_inertia(&q.name, &q.inertia)?;
        if let Some(r) = &q.rotors {
            positive(&q.name, "rotor arm length", r.arm_length)?;
            if !r.torque_coefficient.is_finite() || r.torque_coefficient <= 0.0 {
                return Err(ModelError::NotPositive {
                    element: q.name.clone(),
                    quantity: "rotor torque coefficient",
                    value: r.torque_coefficient,
                });
            }
            positive(&q.name, "rotor thrust limit", r.thrust_max)?;
            if !r.thrust_min.is_finite() || r.thrust_min < 0.0 || r.thrust_min >= r.thrust_max {
                return Err(ModelError::Invalid {
                    element: q.name.clone(),
                    problem: format!(
                        "rotor thrust range [{}, {}] N is empty or negative",
                        r.thrust_min, r.thrust_max
                    ),
                });
            }
        }
        for l in &self.cable {
            positive(&l.name, "mass", l.mass)?;
            positive(&l.name, "length", l.length)?;
            for (what, j) in [("perpendicular", l.inertia), ("axial", l.axial_inertia)] {
                if !j.is_finite() || j < 0.0 {
                    return Err(ModelError::BadInertia {
                        element: l.name.clone(),
                        problem: format!("{what} moment must be finite and non-negative, got {j}"),
                    });
                }
            }
            if !l.center_of_mass.is_finite()
                || l.center_of_mass < 0.0
                || l.center_of_mass > l.length * (1.0 + 1e-12)
            {
                return Err(ModelError::Invalid {
                    element: l.name.clone(),
                    problem: format!(
                        "centre of mass at {} m from the inboard joint is outside the link (length {} m)",
                        l.center_of_mass, l.length
                    ),
                });
            }
        }
        Ok(())
    }
}

pub(crate) fn positive(
    element: &str,
    quantity: &'static str,
    value: f64,
) -> Result<(), ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NotPositive {
            element: element.to_string(),
            quantity,
            value,
        })
    }
}

/// A rigid body's inertia must be symmetric positive definite with principal moments
/// obeying the triangle inequality (each at most the sum of the other two).
pub(crate) fn check_inertia(element: &str, j: &Matrix3<f64>) -> Result<(), ModelError> {
    let bad = |problem: String| ModelError::BadInertia {
        element: element.to_string(),
        problem,
    };
    if j.iter().any(|v| !v.is_finite()) {
        return Err(bad("has a non-finite entry".into()));
    }
    let scale = j.norm().max(f64::MIN_POSITIVE);
    if (j - j.transpose()).norm() > 1e-12 * scale {
        return Err(bad("is not symmetric".into()));
    }
    let eig = SymmetricEigen::new(*j).eigenvalues;
    let (mut e0, mut e1, mut e2) = (eig[0], eig[1], eig[2]);
    if e0 > e1 {
        std::mem::swap(&mut e0, &mut e1);
    }
    if e1 > e2 {
        std::mem::swap(&mut e1, &mut e2);
    }
    if e0 > e1 {
        std::mem::swap(&mut e0, &mut e1);
    }
    if e0 <= 0.0 {
        return Err(bad(format!(
            "is not positive definite (principal moments {e0:.6e}, {e1:.6e}, {e2:.6e})"
        )));
    }
    if e2 > (e0 + e1) * (1.0 + 1e-12) {
        return Err(bad(format!(
            "violates the triangle inequality: {e2:.6e} > {e0:.6e} + {e1:.6e}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ch3() -> VehicleModel {
        VehicleModel::quadrotor(
            "quadrotor",
            0.5,
            Matrix3::from_diagonal(&nalgebra::Vector3::new(0.557e-2, 0.557e-2, 1.05e-2)),
        )
        .with_cable(&[(0.1, 0.1); 5])
    }

    #[test]
    fn ch3_vehicle_totals() {
        let m = ch3();
        m.validate().unwrap();
        assert!((m.total_mass() - 1.0).abs() < 1e-15);
        assert!((m.hover_thrust() - 9.81).abs() < 1e-12);
        assert_eq!(m.cable[4].name, "payload");
    }

    #[test]
    fn rejects_non_positive_link_length() {
        let mut m = ch3();
        m.cable[2].length = 0.0;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("link3") && e.contains("length"), "{e}");
    }

    #[test]
    fn rejects_nan_mass() {
        let mut m = ch3();
        m.quadrotor.mass = f64::NAN;
        assert!(m.validate().unwrap_err().to_string().contains("mass"));
    }

    #[test]
    fn rejects_inertia_breaking_the_triangle_inequality() {
        let mut m = ch3();
        m.quadrotor.inertia = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 3.0));
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("triangle"), "{e}");
    }
}
