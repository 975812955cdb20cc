//! The one state of a [`System`]: named bodies as the trace names them — rigid bodies
//! (the quadrotors and a rigid payload) with x, v, R, Ω, and cable links with q, ω and
//! the position and velocity of their point masses.
//!
//! Each kind keeps the coordinates its integrator works in (DESIGN.md §8: one state
//! type a user reads, the solves behind it): a Ch. 2–3 state is the vehicle on SE(3)
//! and its links on S² ([`State`]); a Ch. 4 state is the payload on SE(3), the links and
//! the vehicle attitudes ([`AssemblyState`]), the vehicle positions following from the
//! cable (thesis eq. `xi`). The accessors below give every body in the same terms for
//! both, computed along the tree from its root (the vehicle, or the payload) exactly as
//! the thesis' position equations do.

use slung_models::System;

use crate::{AssemblyState, LinkState, PlantError, PointMotion, RigidBodyState, State};

/// The state of a system of either kind at time t, thesis frame (e₃ down).
#[derive(Debug, PartialEq)]
pub enum SystemState {
    /// A vehicle with its cable (thesis Ch. 2–3).
    Vehicle(State),
    /// Several vehicles carrying a rigid payload (thesis Ch. 4).
    Assembly(AssemblyState),
}

impl Clone for SystemState {
    fn clone(&self) -> Self {
        match self {
            SystemState::Vehicle(s) => SystemState::Vehicle(s.clone()),
            SystemState::Assembly(s) => SystemState::Assembly(s.clone()),
        }
    }

    /// Into the vectors already there when both are of one kind (a copy kept every
    /// control step allocates nothing); a state of the other kind is replaced.
    fn clone_from(&mut self, source: &Self) {
        match (self, source) {
            (SystemState::Vehicle(s), SystemState::Vehicle(o)) => s.clone_from(o),
            (SystemState::Assembly(s), SystemState::Assembly(o)) => s.clone_from(o),
            (s, o) => *s = o.clone(),
        }
    }
}

impl From<State> for SystemState {
    fn from(s: State) -> Self {
        SystemState::Vehicle(s)
    }
}

impl From<AssemblyState> for SystemState {
    fn from(s: AssemblyState) -> Self {
        SystemState::Assembly(s)
    }
}

impl SystemState {
    /// Everything at rest and level, every cable hanging straight down (qᵢ = e₃), the
    /// root body — the vehicle of a Ch. 2–3 system, the payload of a Ch. 4 one — at `x`.
    pub fn hanging(model: &System, x: slung_geometry::Vec3) -> Self {
        match model {
            System::Vehicle(m) => SystemState::Vehicle(State::hanging(m, x)),
            System::Assembly(m) => SystemState::Assembly(AssemblyState::hanging(m, x)),
        }
    }

    /// t, s.
    pub fn t(&self) -> f64 {
        match self {
            SystemState::Vehicle(s) => s.t,
            SystemState::Assembly(s) => s.t,
        }
    }

    /// Sets t, s (the harness puts samples exactly on the control grid).
    pub fn set_t(&mut self, t: f64) {
        match self {
            SystemState::Vehicle(s) => s.t = t,
            SystemState::Assembly(s) => s.t = t,
        }
    }

    /// The Ch. 2–3 coordinates, when this is such a state.
    pub fn as_vehicle(&self) -> Option<&State> {
        match self {
            SystemState::Vehicle(s) => Some(s),
            SystemState::Assembly(_) => None,
        }
    }

    /// The Ch. 4 coordinates, when this is such a state.
    pub fn as_assembly(&self) -> Option<&AssemblyState> {
        match self {
            SystemState::Assembly(s) => Some(s),
            SystemState::Vehicle(_) => None,
        }
    }

    /// Number of vehicles.
    pub fn vehicle_count(&self) -> usize {
        match self {
            SystemState::Vehicle(_) => 1,
            SystemState::Assembly(s) => s.carriers.len(),
        }
    }

    /// Quadrotor `i` as a rigid body: its centre of mass, velocity, attitude and body
    /// rate (for a Ch. 4 vehicle the position follows from the payload and the cable,
    /// thesis eq. `xi`).
    pub fn vehicle(&self, model: &System, i: usize) -> RigidBodyState {
        match (self, model) {
            (SystemState::Vehicle(s), _) => s.body,
            (SystemState::Assembly(s), System::Assembly(m)) => s.vehicle(m, i),
            (SystemState::Assembly(s), System::Vehicle(_)) => RigidBodyState {
                r: s.carriers[i].r,
                omega: s.carriers[i].omega,
                ..RigidBodyState::at_rest(slung_geometry::Vec3::repeat(f64::NAN))
            },
        }
    }

    /// The rigid payload (Ch. 4); `None` for a Ch. 2–3 state.
    pub fn rigid_payload(&self) -> Option<&RigidBodyState> {
        match self {
            SystemState::Vehicle(_) => None,
            SystemState::Assembly(s) => Some(&s.payload),
        }
    }

    /// q, ω of the links of vehicle `i`'s cable, vehicle to payload.
    pub fn links(&self, i: usize) -> &[LinkState] {
        match self {
            SystemState::Vehicle(s) if i == 0 => &s.links,
            SystemState::Vehicle(_) => &[],
            SystemState::Assembly(s) => s.carriers.get(i).map_or(&[], |c| c.links.as_slice()),
        }
    }

    /// The point mass of every link of vehicle `i`'s cable: position and velocity,
    /// vehicle to payload. A Ch. 2–3 cable starts at its joint on the vehicle, x + Rρ_c
    /// with ρ_c the model's `cable_attachment` (zero in the thesis), and adds lₐqₐ link
    /// by link (eq. `posvec33`); a Ch. 4 cable ends at the payload's attachment point and
    /// subtracts them (eq. `xij`).
    pub fn link_points(&self, model: &System, i: usize) -> Vec<PointMotion> {
        match (self, model) {
            (SystemState::Vehicle(s), System::Vehicle(m)) => s.link_points(m),
            (SystemState::Assembly(s), System::Assembly(m)) => s.link_points(m, i),
            _ => Vec::new(),
        }
    }

    /// The points of [`Self::link_points`] handed to `visit` as (index, point), in the
    /// order they are computed (vehicle to payload for a Ch. 2–3 cable, payload up for a
    /// Ch. 4 one), without a vector.
    pub fn visit_link_points(
        &self,
        model: &System,
        i: usize,
        visit: impl FnMut(usize, PointMotion),
    ) {
        match (self, model) {
            (SystemState::Vehicle(s), System::Vehicle(m)) => s.visit_link_points(m, visit),
            (SystemState::Assembly(s), System::Assembly(m)) => s.visit_link_points(m, i, visit),
            _ => {}
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            SystemState::Vehicle(s) => s.is_finite(),
            SystemState::Assembly(s) => s.is_finite(),
        }
    }

    /// Checks that the state is of the model's kind, fits it, and lies on its
    /// configuration manifold to `tol`.
    pub fn check(&self, model: &System, tol: f64) -> Result<(), PlantError> {
        match (self, model) {
            (SystemState::Vehicle(s), System::Vehicle(m)) => s.check(m, tol),
            (SystemState::Assembly(s), System::Assembly(m)) => s.check(m, tol),
            _ => Err(PlantError::InitialState(format!(
                "a state of the other kind for the {} system {}",
                model.kind(),
                model.name()
            ))),
        }
    }
}

#[cfg(test)]
mod clone_tests {
    use slung_geometry::{Mat3, Vec3};

    use super::*;
    use crate::CarrierState;

    fn body(x: f64) -> RigidBodyState {
        RigidBodyState {
            x: Vec3::new(x, 0.0, 0.0),
            v: Vec3::zeros(),
            r: Mat3::identity(),
            omega: Vec3::zeros(),
        }
    }

    fn link(y: f64) -> LinkState {
        LinkState {
            q: Vec3::z(),
            omega: Vec3::new(0.0, y, 0.0),
        }
    }

    fn vehicle(t: f64, links: usize) -> SystemState {
        SystemState::Vehicle(State {
            t,
            body: body(t),
            links: (0..links).map(|i| link(t + i as f64)).collect(),
        })
    }

    fn assembly(t: f64) -> SystemState {
        SystemState::Assembly(AssemblyState {
            t,
            payload: body(t),
            carriers: vec![CarrierState {
                r: Mat3::identity(),
                omega: Vec3::new(t, 0.0, 0.0),
                links: vec![link(t); 3],
            }],
        })
    }

    /// `clone_from` between states of one kind copies into the vectors already there
    /// (the copy an instrumented controller keeps each step); across kinds it replaces.
    #[test]
    fn clone_from_copies_into_a_state_of_its_kind_and_replaces_another() {
        let source = vehicle(2.0, 4);
        let mut same = vehicle(1.0, 4);
        let buffer = same.as_vehicle().unwrap().links.as_ptr();
        same.clone_from(&source);
        assert_eq!(same, source);
        assert_eq!(same.as_vehicle().unwrap().links.as_ptr(), buffer);

        let source = assembly(3.0);
        let mut same = assembly(1.0);
        let buffer = same.as_assembly().unwrap().carriers[0].links.as_ptr();
        same.clone_from(&source);
        assert_eq!(same, source);
        assert_eq!(
            same.as_assembly().unwrap().carriers[0].links.as_ptr(),
            buffer
        );

        let mut other = vehicle(1.0, 2);
        other.clone_from(&source);
        assert_eq!(other, source);
        let mut other = assembly(1.0);
        other.clone_from(&vehicle(5.0, 3));
        assert_eq!(other, vehicle(5.0, 3));
    }
}
