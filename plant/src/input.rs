use slung_geometry::Vec3;

/// The control input of one quadrotor (thesis §2.1): total thrust f along −b₃ and moment
/// M in the body frame. Held constant over a control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input {
    /// f, N; positive when the thrust acts along −b₃ (up for a level vehicle).
    pub f: f64,
    /// M, N m, body frame.
    pub moment: Vec3,
}

impl Input {
    /// Zero thrust and moment.
    pub fn zero() -> Self {
        Self {
            f: 0.0,
            moment: Vec3::zeros(),
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.f.is_finite() && self.moment.iter().all(|v| v.is_finite())
    }
}
