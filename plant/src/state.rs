use slung_geometry::{orthogonality_error, unit_norm_error, Mat3, Vec3};
use slung_models::VehicleModel;

use crate::finite::{all_finite, Vectors};
use crate::{PlantError, PointMotion};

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
#[derive(Debug, PartialEq)]
pub struct State {
    /// t, s.
    pub t: f64,
    /// The quadrotor.
    pub body: RigidBodyState,
    /// The links, vehicle to payload.
    pub links: Vec<LinkState>,
}

/// By hand for `clone_from`: the derived one clones into a new `Vec` and drops the old,
/// an allocation a call, where a plant copies its state out at every step
/// (`Plant::read_state`); this one copies into the links already there.
impl Clone for State {
    fn clone(&self) -> Self {
        Self {
            t: self.t,
            body: self.body,
            links: self.links.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.t = source.t;
        self.body = source.body;
        self.links.clone_from(&source.links);
    }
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

    /// The joint where the cable hangs from the vehicle: x + Rρ_c and its velocity
    /// v + R(Ω × ρ_c), with ρ_c the model's `cable_attachment` (body frame; zero in the
    /// thesis, where the cable joins the centre of mass).
    pub fn cable_joint(&self, model: &VehicleModel) -> PointMotion {
        let b = &self.body;
        let rho = model.quadrotor.cable_attachment;
        if rho == Vec3::zeros() {
            // Exactly x and v (adding a zero offset could flip the sign of a −0).
            return PointMotion { x: b.x, v: b.v };
        }
        PointMotion {
            x: b.x + b.r * rho,
            v: b.v + b.r * b.omega.cross(&rho),
        }
    }

    /// xᵢ = x + Rρ_c + Σ_{a ≤ i} l_a q_a and ẋᵢ = v + R(Ω × ρ_c) + Σ_{a ≤ i} l_a q̇_a: the
    /// point mass of every link, vehicle to payload (thesis eq. `posvec33`, with the
    /// cable's joint on the vehicle at [`Self::cable_joint`]).
    pub fn link_points(&self, model: &VehicleModel) -> Vec<PointMotion> {
        let mut out = vec![self.cable_joint(model); self.links.len().min(model.cable.len())];
        self.visit_link_points(model, |j, p| out[j] = p);
        out
    }

    /// [`Self::link_points`] handed to `visit` one at a time as (index, point), vehicle
    /// to payload, without a vector (a trace row is written from them at every output
    /// step).
    pub fn visit_link_points(
        &self,
        model: &VehicleModel,
        mut visit: impl FnMut(usize, PointMotion),
    ) {
        let mut p = self.cable_joint(model);
        for (j, (s, l)) in self.links.iter().zip(&model.cable).enumerate() {
            p.x += s.q * l.length;
            p.v += s.q_dot() * l.length;
            visit(j, p);
        }
    }

    /// The positions of [`Self::link_points`], m.
    pub fn link_positions(&self, model: &VehicleModel) -> Vec<Vec3> {
        self.link_points(model).iter().map(|p| p.x).collect()
    }

    /// The velocities of [`Self::link_points`], m/s.
    pub fn link_velocities(&self, model: &VehicleModel) -> Vec<Vec3> {
        self.link_points(model).iter().map(|p| p.v).collect()
    }

    /// The payload (last point mass) position, or the vehicle's with no cable.
    pub fn payload_position(&self, model: &VehicleModel) -> Vec3 {
        self.link_positions(model)
            .last()
            .copied()
            .unwrap_or(self.body.x)
    }

    /// True when every number is finite (`finite.rs`: one pass).
    pub fn is_finite(&self) -> bool {
        all_finite(self)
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

impl Vectors for RigidBodyState {
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        f(&self.x);
        f(&self.v);
        self.r.each_vector(&mut f);
        f(&self.omega);
    }
}

impl Vectors for LinkState {
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        f(&self.q);
        f(&self.omega);
    }
}

impl Vectors for State {
    #[inline]
    fn each_vector(&self, mut f: impl FnMut(&Vec3)) {
        f(&Vec3::new(self.t, 0.0, 0.0));
        self.body.each_vector(&mut f);
        self.links.each_vector(&mut f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::{exp_s2, exp_so3};

    /// `clone_from` makes an equal state, into the links already there when the cable
    /// has as many, and into a state of another shape too.
    #[test]
    fn clone_from_copies_into_the_links_already_there() {
        let (_, source) = offset_case();
        let mut same = State {
            t: 3.0,
            body: RigidBodyState {
                x: Vec3::zeros(),
                v: Vec3::zeros(),
                r: slung_geometry::Mat3::identity(),
                omega: Vec3::zeros(),
            },
            links: vec![
                LinkState {
                    q: Vec3::z(),
                    omega: Vec3::zeros()
                };
                2
            ],
        };
        let buffer = same.links.as_ptr();
        same.clone_from(&source);
        assert_eq!(same, source);
        assert_eq!(same.links.as_ptr(), buffer, "the links were reallocated");
        let mut other = same.clone();
        other.links.truncate(1);
        other.clone_from(&source);
        assert_eq!(other, source);
        let mut longer = source.clone();
        longer.links.extend_from_slice(&source.links);
        longer.clone_from(&source);
        assert_eq!(longer, source);
    }

    /// A swinging Ch. 3 state whose cable hangs from a point off the centre of mass.
    fn offset_case() -> (VehicleModel, State) {
        let mut m = VehicleModel::quadrotor("q", 0.5, slung_geometry::Mat3::identity() * 0.01)
            .with_cable(&[(0.1, 0.2), (0.1, 0.3)]);
        m.quadrotor.cable_attachment = Vec3::new(0.05, -0.02, 0.1);
        let q1 = Vec3::new(0.3, 0.1, 1.0).normalize();
        let q2 = Vec3::new(-0.2, 0.4, 1.0).normalize();
        let w = |q: Vec3, a: Vec3| a - q * q.dot(&a);
        let s = State {
            t: 0.0,
            body: RigidBodyState {
                x: Vec3::new(1.0, -2.0, 0.5),
                v: Vec3::new(0.3, 0.2, -0.1),
                r: exp_so3(&Vec3::new(0.4, -0.3, 0.2)),
                omega: Vec3::new(1.5, -0.7, 2.0),
            },
            links: vec![
                LinkState {
                    q: q1,
                    omega: w(q1, Vec3::new(2.0, -1.0, 0.5)),
                },
                LinkState {
                    q: q2,
                    omega: w(q2, Vec3::new(-1.0, 3.0, 0.2)),
                },
            ],
        };
        (m, s)
    }

    #[test]
    fn link_points_start_at_the_offset_cable_joint() {
        let (m, s) = offset_case();
        let joint = s.body.x + s.body.r * m.quadrotor.cable_attachment;
        let p = s.link_points(&m);
        assert!((p[0].x - (joint + s.links[0].q * 0.2)).norm() < 1e-15);
        assert!((p[1].x - (p[0].x + s.links[1].q * 0.3)).norm() < 1e-15);
    }

    #[test]
    fn link_point_velocities_are_the_time_derivatives_of_their_positions() {
        // Advance the configuration along its own velocities (Ṙ = RΩ̂, q̇ = ω × q) by
        // ±ε and difference the positions: the central difference is O(ε²) accurate.
        let (m, s) = offset_case();
        let moved = |e: f64| {
            let mut s2 = s.clone();
            s2.body.x += s.body.v * e;
            s2.body.r = s.body.r * exp_so3(&(s.body.omega * e));
            for l in &mut s2.links {
                l.q = exp_s2(&(l.omega * e), &l.q);
            }
            s2.link_points(&m)
        };
        let e = 1e-6;
        let (a, b) = (moved(e), moved(-e));
        for (i, p) in s.link_points(&m).iter().enumerate() {
            let fd = (a[i].x - b[i].x) / (2.0 * e);
            assert!(
                (fd - p.v).norm() < 1e-8,
                "link {}: {fd:?} vs {:?}",
                i + 1,
                p.v
            );
        }
    }
}
