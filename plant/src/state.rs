use slung_geometry::{orthogonality_error, unit_norm_error, Mat3, Vec3};
use slung_models::VehicleModel;

use crate::PlantError;

/// Position, velocity, attitude and body rate of a rigid body (thesis §2.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBodyState {
    /// x: centre of mass, m, thesis inertial frame (e₃ down).
    pub x: Vec3,
    /// v = ẋ, m/s, thesis inertial frame.
    pub v: Vec3,
    /// R ∈ SO(3): body → inertial.
    pub r: Mat3,
    /// Ω: angular velocity, rad/s, body frame.
    pub omega: Vec3,
}

impl RigidBodyState {
    /// At rest, level (R = I), at `x`.
    pub fn at_rest(x: Vec3) -> Self {
        Self {
            x,
            v: Vec3::zeros(),
            r: Mat3::identity(),
            omega: Vec3::zeros(),
        }
    }
}

/// Direction and angular velocity of one cable link (thesis §3.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkState {
    /// qᵢ ∈ S²: unit vector from the inboard joint toward the payload, inertial frame.
    pub q: Vec3,
    /// ωᵢ: angular velocity of the link, rad/s, inertial frame, with qᵢ · ωᵢ = 0.
    pub omega: Vec3,
}

impl LinkState {
    /// q̇ᵢ = ωᵢ × qᵢ, 1/s (thesis eq. `qidot`).
    pub fn q_dot(&self) -> Vec3 {
        self.omega.cross(&self.q)
    }
}

/// The full state of a vehicle with its cable, at time t.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// t, s.
    pub t: f64,
    /// The quadrotor.
    pub body: RigidBodyState,
    /// The links, vehicle to payload.
    pub links: Vec<LinkState>,
}

impl State {
    /// The vehicle at rest at `x`, level, every link hanging straight down (qᵢ = e₃).
    pub fn hanging(model: &VehicleModel, x: Vec3) -> Self {
        Self {
            t: 0.0,
            body: RigidBodyState::at_rest(x),
            links: vec![
                LinkState {
                    q: Vec3::z(),
                    omega: Vec3::zeros(),
                };
                model.link_count()
            ],
        }
    }

    /// xᵢ = x + Σ_{a ≤ i} l_a q_a: the point mass of every link, m (thesis eq. `posvec33`).
    pub fn link_positions(&self, model: &VehicleModel) -> Vec<Vec3> {
        let mut p = self.body.x;
        self.links
            .iter()
            .zip(&model.cable)
            .map(|(s, l)| {
                p += s.q * l.length;
                p
            })
            .collect()
    }

    /// ẋᵢ = ẋ + Σ_{a ≤ i} l_a q̇_a, m/s.
    pub fn link_velocities(&self, model: &VehicleModel) -> Vec<Vec3> {
        let mut p = self.body.v;
        self.links
            .iter()
            .zip(&model.cable)
            .map(|(s, l)| {
                p += s.q_dot() * l.length;
                p
            })
            .collect()
    }

    /// The payload (last point mass) position, or the vehicle's with no cable.
    pub fn payload_position(&self, model: &VehicleModel) -> Vec3 {
        self.link_positions(model)
            .last()
            .copied()
            .unwrap_or(self.body.x)
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        let b = &self.body;
        let fin = |v: &Vec3| v.iter().all(|c| c.is_finite());
        self.t.is_finite()
            && fin(&b.x)
            && fin(&b.v)
            && b.r.iter().all(|c| c.is_finite())
            && fin(&b.omega)
            && self.links.iter().all(|l| fin(&l.q) && fin(&l.omega))
    }

    /// Checks that the state fits the model and lies on SO(3) × ℝ³ × (S²)ⁿ with
    /// tangent link rates, to `tol`. Plants call this on their initial state.
    pub fn check(&self, model: &VehicleModel, tol: f64) -> Result<(), PlantError> {
        let err = |s: String| Err(PlantError::InitialState(s));
        if !self.is_finite() {
            return err("a component is NaN or infinite".into());
        }
        if self.links.len() != model.link_count() {
            return err(format!(
                "{} link states for a model with {} cable links",
                self.links.len(),
                model.link_count()
            ));
        }
        let e = orthogonality_error(&self.body.r);
        if e > tol || self.body.r.determinant() < 0.0 {
            return err(format!(
                "R is not a rotation (‖RᵀR − I‖ = {e:.3e}, det R = {:.6})",
                self.body.r.determinant()
            ));
        }
        for (i, (l, c)) in self.links.iter().zip(&model.cable).enumerate() {
            let e = unit_norm_error(&l.q);
            if e > tol {
                return err(format!(
                    "link {} ({}): q is not a unit vector (‖q‖ − 1 = {e:.3e})",
                    i + 1,
                    c.name
                ));
            }
            let along = l.q.dot(&l.omega);
            if along.abs() > tol * (1.0 + l.omega.norm()) {
                return err(format!(
                    "link {} ({}): ω is not tangent to q (q·ω = {along:.3e}); the link \
                     angular velocity must be perpendicular to the link",
                    i + 1,
                    c.name
                ));
            }
        }
        Ok(())
    }
}
