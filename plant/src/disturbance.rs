use std::fmt;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use slung_geometry::Vec3;

use crate::State;

/// A state-dependent regressor function W(state) ∈ ℝ^{3×P}.
pub type RegressorFn = Arc<dyn Fn(&State) -> DMatrix<f64> + Send + Sync>;

/// A known regressor W(x, v, R, Ω) ∈ ℝ^{3×P} of the thesis' structured uncertainty
/// W θ (Ch. 2 eqs. EL2, EL4). The controllers know W and estimate θ.
#[derive(Clone)]
pub enum Regressor {
    /// W = I₃ (P = 3): a fixed disturbance equal to θ. This is what the thesis' numerical
    /// examples use, and what Ch. 3's Δ_x, Δ_R are.
    Identity,
    /// Any state-dependent W; the closure must return a 3×P matrix.
    Custom(RegressorFn),
}

impl fmt::Debug for Regressor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Regressor::Identity => write!(f, "Identity"),
            Regressor::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Regressor {
    /// W evaluated at `state`.
    pub fn evaluate(&self, state: &State) -> DMatrix<f64> {
        match self {
            Regressor::Identity => DMatrix::identity(3, 3),
            Regressor::Custom(w) => w(state),
        }
    }
}

/// The disturbance terms W_x θ_x (inertial force, N) and W_R θ_R (body moment, N m) that
/// the plant adds to the vehicle's equations (thesis EL2, EL4; Δ_x, Δ_R of Prop. 3.1).
#[derive(Clone, Debug)]
pub struct Disturbance {
    /// W_x.
    pub regressor_x: Regressor,
    /// θ_x.
    pub theta_x: DVector<f64>,
    /// W_R.
    pub regressor_r: Regressor,
    /// θ_R.
    pub theta_r: DVector<f64>,
}

impl Default for Disturbance {
    fn default() -> Self {
        Self::none()
    }
}

impl Disturbance {
    /// No disturbance.
    pub fn none() -> Self {
        Self::fixed(Vec3::zeros(), Vec3::zeros())
    }

    /// Fixed Δ_x (inertial, N) and Δ_R (body, N m): W = I, θ = Δ.
    pub fn fixed(delta_x: Vec3, delta_r: Vec3) -> Self {
        Self {
            regressor_x: Regressor::Identity,
            theta_x: DVector::from_column_slice(delta_x.as_slice()),
            regressor_r: Regressor::Identity,
            theta_r: DVector::from_column_slice(delta_r.as_slice()),
        }
    }

    /// Δ_x = θ_x and Δ_R = θ_R when both regressors are the identity (the disturbance
    /// does not depend on the state), None otherwise: what [`Self::force`] and
    /// [`Self::moment`] return at every state, for a caller that evaluates them often.
    pub fn fixed_parts(&self) -> Option<(Vec3, Vec3)> {
        match (&self.regressor_x, &self.regressor_r) {
            (Regressor::Identity, Regressor::Identity)
                if self.theta_x.len() == 3 && self.theta_r.len() == 3 =>
            {
                Some((
                    Vec3::new(self.theta_x[0], self.theta_x[1], self.theta_x[2]),
                    Vec3::new(self.theta_r[0], self.theta_r[1], self.theta_r[2]),
                ))
            }
            _ => None,
        }
    }

    /// True when this is the identity regressor with θ = 0 for both terms.
    pub fn is_zero(&self) -> bool {
        matches!(self.regressor_x, Regressor::Identity)
            && matches!(self.regressor_r, Regressor::Identity)
            && self.theta_x.iter().all(|v| *v == 0.0)
            && self.theta_r.iter().all(|v| *v == 0.0)
    }

    /// W_x θ_x at `state`, N, inertial frame.
    pub fn force(&self, state: &State) -> Vec3 {
        apply(&self.regressor_x, &self.theta_x, state)
    }

    /// W_R θ_R at `state`, N m, body frame.
    pub fn moment(&self, state: &State) -> Vec3 {
        apply(&self.regressor_r, &self.theta_r, state)
    }
}

fn apply(w: &Regressor, theta: &DVector<f64>, state: &State) -> Vec3 {
    match w {
        Regressor::Identity => Vec3::new(theta[0], theta[1], theta[2]),
        Regressor::Custom(_) => {
            let wm = w.evaluate(state);
            let r = wm * theta;
            Vec3::new(r[0], r[1], r[2])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use slung_models::VehicleModel;

    #[test]
    fn fixed_parts_are_what_force_and_moment_return_and_only_without_a_regressor() {
        let model = VehicleModel::quadrotor("q", 1.0, Matrix3::identity() * 1e-2);
        let state = State::hanging(&model, Vec3::new(0.1, 0.2, 0.3));
        let d = Disturbance::fixed(Vec3::new(0.25, -0.125, 0.2), Vec3::new(0.03, -0.06, 0.09));
        assert_eq!(d.fixed_parts(), Some((d.force(&state), d.moment(&state))));
        assert_eq!(
            Disturbance::none().fixed_parts(),
            Some((Vec3::zeros(), Vec3::zeros()))
        );
        let mut adaptive = d.clone();
        adaptive.regressor_r = Regressor::Custom(Arc::new(|s: &State| {
            DMatrix::from_diagonal_element(3, 3, s.body.x.norm())
        }));
        assert_eq!(adaptive.fixed_parts(), None);
        let mut short = d;
        short.theta_x = DVector::zeros(2);
        assert_eq!(
            short.fixed_parts(),
            None,
            "a θ that check_disturbance refuses"
        );
    }
}
