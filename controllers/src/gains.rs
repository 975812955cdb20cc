//! Diagonal (scalar or per-axis) feedback gains.

use slung_geometry::{Mat3, Vec3};

/// A gain acting axis by axis: k · v = (k₁v₁, k₂v₂, k₃v₃). The thesis uses scalars; the
/// per-axis form is the usual generalisation (e.g. a softer yaw gain).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gain(pub Vec3);

impl Gain {
    /// The same gain on every axis.
    pub fn scalar(k: f64) -> Self {
        Self(Vec3::new(k, k, k))
    }

    /// One gain per axis.
    pub fn per_axis(k: Vec3) -> Self {
        Self(k)
    }

    /// k ∘ v (component-wise product).
    pub fn apply(&self, v: &Vec3) -> Vec3 {
        self.0.component_mul(v)
    }

    /// diag(k).
    pub fn matrix(&self) -> Mat3 {
        Mat3::from_diagonal(&self.0)
    }

    /// The smallest component.
    pub fn min(&self) -> f64 {
        self.0.min()
    }

    /// The largest component.
    pub fn max(&self) -> f64 {
        self.0.max()
    }

    /// True when every component is finite and ≥ 0.
    pub fn is_nonnegative(&self) -> bool {
        self.0.iter().all(|k| k.is_finite() && *k >= 0.0)
    }

    /// The scalar value when all three components are equal.
    pub fn as_scalar(&self) -> Option<f64> {
        (self.0.x == self.0.y && self.0.y == self.0.z).then_some(self.0.x)
    }
}

impl From<f64> for Gain {
    fn from(k: f64) -> Self {
        Self::scalar(k)
    }
}

impl From<Vec3> for Gain {
    fn from(k: Vec3) -> Self {
        Self(k)
    }
}
