//! How far the state read back after writing the initial state is from it, element by
//! element, so that a plant never starts from a state the engine does not hold.
//!
//! The round trip (matrix → quaternion → matrix, direction → shortest arc → axis) costs a
//! few ulps; anything larger means the engine is not in the state it was given.

use slung_geometry::{Mat3, Vec3};
use slung_plant::{LinkState, PlantError, RigidBodyState};

/// The gap of every element read back, named, in the order they are checked.
#[derive(Clone, Debug, Default)]
pub struct Gaps(Vec<(String, f64)>);

impl Gaps {
    /// x, v, R and Ω of rigid body `name`.
    pub(crate) fn rigid_body(
        &mut self,
        name: &str,
        read: &RigidBodyState,
        written: &RigidBodyState,
    ) {
        self.0
            .push((format!("x of {name}"), relative(&read.x, &written.x)));
        self.0
            .push((format!("v of {name}"), relative(&read.v, &written.v)));
        self.attitude(name, (&read.r, &read.omega), (&written.r, &written.omega));
    }

    /// R and Ω of rigid body `name`, each given as (R, Ω).
    pub(crate) fn attitude(&mut self, name: &str, read: (&Mat3, &Vec3), written: (&Mat3, &Vec3)) {
        self.0
            .push((format!("R of {name}"), (read.0 - written.0).norm()));
        self.0
            .push((format!("Omega of {name}"), relative(read.1, written.1)));
    }

    /// q and ω of cable link `name`; the written ω is compared without its component
    /// along q, which the thesis' ω does not have and the engine does not keep.
    pub(crate) fn link(&mut self, name: &str, read: &LinkState, written: &LinkState) {
        let omega = written.omega - written.q * written.q.dot(&written.omega);
        self.0
            .push((format!("q of {name}"), (read.q - written.q).norm()));
        self.0
            .push((format!("omega of {name}"), relative(&read.omega, &omega)));
    }

    /// The first gap that is NaN or above `tolerance`, as the error.
    pub(crate) fn check(self, tolerance: f64) -> Result<(), PlantError> {
        match self
            .0
            .into_iter()
            .find(|(_, e)| e.is_nan() || *e > tolerance)
        {
            None => Ok(()),
            Some((what, e)) => Err(PlantError::InitialState(format!(
                "the engine does not hold the initial {what}: read back {e:.3e} away"
            ))),
        }
    }
}

/// |a − b| / (1 + |b|).
fn relative(a: &Vec3, b: &Vec3) -> f64 {
    (a - b).norm() / (1.0 + b.norm())
}
