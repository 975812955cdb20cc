//! The state of a Ch. 4 payload assembly: the payload on SE(3), every cable link on S²
//! and every vehicle's attitude on SO(3). A vehicle's position is not a state: it
//! follows from the payload and its cable (thesis eq. `xi`).

use slung_geometry::{orthogonality_error, unit_norm_error, Mat3, Vec3};
use slung_models::PayloadAssembly;

use crate::finite::{all_finite, Vectors};
use crate::{LinkState, PlantError, RigidBodyState};

/// The attitude of vehicle i and the state of its cable.
#[derive(Debug, PartialEq)]
pub struct CarrierState {
    /// Rᵢ ∈ SO(3): vehicle body → inertial.
    pub r: Mat3,
    /// Ωᵢ: vehicle angular velocity, rad/s, its body frame.
    pub omega: Vec3,
    /// q_ij, ω_ij for j = 1…nᵢ, vehicle to payload; q_ij points from the vehicle toward
    /// the payload (thesis §4.1), ω_ij inertial with q_ij · ω_ij = 0.
    pub links: Vec<LinkState>,
}

/// The full state of an assembly at time t, thesis frame (e₃ down).
#[derive(Debug, PartialEq)]
pub struct AssemblyState {
    /// t, s.
    pub t: f64,
    /// x₀, v₀, R₀, Ω₀ of the payload.
    pub payload: RigidBodyState,
    /// One per vehicle, in model order.
    pub carriers: Vec<CarrierState>,
}

// By hand for `clone_from`: the derived ones clone into new `Vec`s and drop the old, an
// allocation per vehicle a call, where a plant copies its state out at every step
// (`Plant::read_state`); these copy into the vectors already there (`Vec::clone_from`
// calls each element's `clone_from`).
impl Clone for CarrierState {
    fn clone(&self) -> Self {
        Self {
            r: self.r,
            omega: self.omega,
            links: self.links.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.r = source.r;
        self.omega = source.omega;
        self.links.clone_from(&source.links);
    }
}

impl Clone for AssemblyState {
    fn clone(&self) -> Self {
        Self {
            t: self.t,
            payload: self.payload,
            carriers: self.carriers.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.t = source.t;
        self.payload = source.payload;
        self.carriers.clone_from(&source.carriers);
    }
}

/// Position and velocity of one point of the assembly, m and m/s, inertial frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMotion {
    /// Position, m.
    pub x: Vec3,
    /// Velocity, m/s.
    pub v: Vec3,
}

impl AssemblyState {
    /// Everything at rest, level (R₀ = Rᵢ = I), cables hanging straight up from the
    /// payload (q_ij = e₃: each link points down from its vehicle), payload at `x0`.
    pub fn hanging(model: &PayloadAssembly, x0: Vec3) -> Self {
        Self {
            t: 0.0,
            payload: RigidBodyState::at_rest(x0),
            carriers: model
                .carriers
                .iter()
                .map(|c| CarrierState {
                    r: Mat3::identity(),
                    omega: Vec3::zeros(),
                    links: vec![
                        LinkState {
                            q: Vec3::z(),
                            omega: Vec3::zeros(),
                        };
                        c.cable.len()
                    ],
                })
                .collect(),
        }
    }

    /// The attachment point x₀ + R₀ρᵢ of vehicle i and its velocity
    /// v₀ + R₀ Ω̂₀ ρᵢ.
    pub fn attachment(&self, model: &PayloadAssembly, i: usize) -> PointMotion {
        let p = &self.payload;
        let rho = model.carriers[i].attachment;
        PointMotion {
            x: p.x + p.r * rho,
            v: p.v + p.r * p.omega.cross(&rho),
        }
    }

    /// x_ij = x₀ + R₀ρᵢ − Σ_{a>j} l_ia q_ia and its velocity, j = 1…nᵢ (thesis eq.
    /// `xij`): the point masses of cable i, vehicle to payload.
    pub fn link_points(&self, model: &PayloadAssembly, i: usize) -> Vec<PointMotion> {
        let mut out = vec![self.attachment(model, i); model.carriers[i].cable.len()];
        self.visit_link_points(model, i, |j, p| out[j] = p);
        out
    }

    /// [`Self::link_points`] handed to `visit` one at a time as (index j, point), from
    /// the payload up (j = nᵢ−1 first: the sum runs from the attachment), without a
    /// vector (a trace row is written from them at every output step).
    pub fn visit_link_points(
        &self,
        model: &PayloadAssembly,
        i: usize,
        mut visit: impl FnMut(usize, PointMotion),
    ) {
        let cable = &model.carriers[i].cable;
        let links = &self.carriers[i].links;
        let mut p = self.attachment(model, i);
        for j in (0..cable.len()).rev() {
            visit(j, p);
            p.x -= links[j].q * cable[j].length;
            p.v -= links[j].q_dot() * cable[j].length;
        }
    }

    /// xᵢ = x₀ + R₀ρᵢ − Σ_a l_ia q_ia and its velocity (thesis eq. `xi`): vehicle i.
    pub fn vehicle_point(&self, model: &PayloadAssembly, i: usize) -> PointMotion {
        let cable = &model.carriers[i].cable;
        let links = &self.carriers[i].links;
        let mut p = self.attachment(model, i);
        for j in (0..cable.len()).rev() {
            p.x -= links[j].q * cable[j].length;
            p.v -= links[j].q_dot() * cable[j].length;
        }
        p
    }

    /// Vehicle i as a rigid body state (position and velocity from the cable).
    pub fn vehicle(&self, model: &PayloadAssembly, i: usize) -> RigidBodyState {
        let p = self.vehicle_point(model, i);
        RigidBodyState {
            x: p.x,
            v: p.v,
            r: self.carriers[i].r,
            omega: self.carriers[i].omega,
        }
    }

    /// True when every number is finite (`finite.rs`: one pass).
    pub fn is_finite(&self) -> bool {
        all_finite(self)
    }

    /// Checks that the state fits the model and lies on the configuration manifold
    /// SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ} with tangent link rates, to `tol`.
    pub fn check(&self, model: &PayloadAssembly, tol: f64) -> Result<(), PlantError> {
        let err = |s: String| Err(PlantError::InitialState(s));
        if !self.is_finite() {
            return err("a component is NaN or infinite".into());
        }
        if self.carriers.len() != model.carriers.len() {
            return err(format!(
                "{} vehicle states for a model of {} vehicles",
                self.carriers.len(),
                model.carriers.len()
            ));
        }
        let on_so3 = |name: &str, r: &Mat3| -> Result<(), PlantError> {
            let e = orthogonality_error(r);
            if e > tol || r.determinant() < 0.0 {
                return Err(PlantError::InitialState(format!(
                    "{name}: R is not a rotation (‖RᵀR − I‖ = {e:.3e}, det = {:.6})",
                    r.determinant()
                )));
            }
            Ok(())
        };
        on_so3(&model.payload.name, &self.payload.r)?;
        for (c, m) in self.carriers.iter().zip(&model.carriers) {
            on_so3(&m.quadrotor.name, &c.r)?;
            if c.links.len() != m.cable.len() {
                return err(format!(
                    "{}: {} link states for a cable of {} links",
                    m.quadrotor.name,
                    c.links.len(),
                    m.cable.len()
                ));
            }
            for (l, lm) in c.links.iter().zip(&m.cable) {
                let e = unit_norm_error(&l.q);
                if e > tol {
                    return err(format!(
                        "{}: q is not a unit vector (|‖q‖ − 1| = {e:.3e})",
                        lm.name
                    ));
                }
                let along = l.q.dot(&l.omega);
                if along.abs() > tol * (1.0 + l.omega.norm()) {
                    return err(format!(
                        "{}: ω is not tangent to q (q·ω = {along:.3e})",
                        lm.name
                    ));
                }
            }
        }
        Ok(())
    }
}

impl Vectors for AssemblyState {
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        f(&Vec3::new(self.t, 0.0, 0.0));
        self.payload.each_vector(&mut f);
        for c in &self.carriers {
            c.r.each_vector(&mut f);
            f(&c.omega);
            c.links.each_vector(&mut f);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use slung_models::{CableLink, Carrier, Payload, Quadrotor};

    fn carrier(links: usize, x: f64) -> Carrier {
        Carrier {
            quadrotor: Quadrotor {
                name: format!("q{x}"),
                mass: 0.7,
                inertia: Matrix3::identity() * 1e-2,
                rotors: None,
                cable_attachment: Vec3::zeros(),
            },
            cable: (0..links)
                .map(|k| CableLink {
                    name: format!("l{k}"),
                    mass: 0.01,
                    length: 0.15,
                    inertia: 0.0,
                    axial_inertia: 0.0,
                    center_of_mass: 0.15,
                })
                .collect(),
            attachment: Vec3::new(x, 0.0, -0.1),
        }
    }

    fn model(cables: &[usize]) -> PayloadAssembly {
        PayloadAssembly {
            name: "m".into(),
            payload: Payload {
                name: "p".into(),
                mass: 0.5,
                inertia: Matrix3::identity() * 1e-2,
            },
            carriers: cables
                .iter()
                .enumerate()
                .map(|(i, &n)| carrier(n, i as f64 * 0.1))
                .collect(),
        }
    }

    /// `clone_from` makes an equal state, into the vectors already there when the shapes
    /// agree, and into a state of another shape too.
    #[test]
    fn clone_from_copies_into_the_vectors_already_there() {
        let m = model(&[3, 2, 4]);
        let mut source = AssemblyState::hanging(&m, Vec3::new(1.0, 2.0, 3.0));
        source.t = 0.25;
        source.payload.omega = Vec3::new(0.1, -0.2, 0.3);
        source.carriers[1].omega = Vec3::new(1.0, 0.0, -1.0);
        source.carriers[2].links[3].omega = Vec3::new(0.5, 0.5, 0.0);
        let mut same = AssemblyState::hanging(&m, Vec3::zeros());
        let buffers: Vec<_> = same.carriers.iter().map(|c| c.links.as_ptr()).collect();
        let outer = same.carriers.as_ptr();
        same.clone_from(&source);
        assert_eq!(same, source);
        assert_eq!(same.carriers.as_ptr(), outer);
        for (c, b) in same.carriers.iter().zip(&buffers) {
            assert_eq!(c.links.as_ptr(), *b, "a cable's links were reallocated");
        }
        for shape in [&[3, 2][..], &[1, 1, 1, 1], &[]] {
            let mut other = AssemblyState::hanging(&model(shape), Vec3::zeros());
            other.clone_from(&source);
            assert_eq!(other, source);
        }
    }
}
