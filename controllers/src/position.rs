//! The translational part of the Ch. 2 position tracking controller: the ideal thrust A
//! of eq. `Rd3`, the thrust magnitude of eq. `f`, the adaptive law with projection of
//! eq. `adaptivelawx`, and the first two time derivatives of A that the commanded
//! angular velocity needs.
//!
//! With e_x = x − x_d, e_v = v − ẋ_d and the estimate W_xθ̄_x,
//!
//! * A = −k_x e_x − k_v e_v − W_xθ̄_x − m g e₃ + m ẍ_d, b₃c = −A/‖A‖, f = −A · Re₃;
//! * θ̄̇_x = γ_x Proj(W_xᵀ(e_v + c₁e_x)).
//!
//! **Derivatives.** Ȧ and Ä need ė_v and ë_v, i.e. ẍ and x⃛ of the vehicle. As in the
//! thesis' source (Lee et al.), they are the *model-predicted* values, not measured ones:
//! ẍ = g e₃ − (f/m) Re₃ + W_xθ̄_x/m (the equation of motion EL2 with the estimate in place
//! of the unknown θ_x and the commanded f), and x⃛ = −(ḟ Re₃ + f RΩ̂e₃)/m + W_xθ̄̇_x/m with
//! ḟ = −Ȧ·Re₃ − A·RΩ̂e₃. The estimate's derivatives are the adaptive law itself:
//! θ̄̇_x as above and θ̄̈_x = γ_x P Wᵀ(ė_v + c₁e_v) (P the projection in force; the rate of
//! change of P and, for a state-dependent regressor, of W are neglected). Then
//!
//! * Ȧ = −k_x e_v − k_v ė_v − W_xθ̄̇_x + m x_d⁽³⁾,
//! * Ä = −k_x ė_v − k_v ë_v − W_xθ̄̈_x + m x_d⁽⁴⁾,
//!
//! with x_d⁽³⁾, x_d⁽⁴⁾ from the reference, or zero when it does not supply them (the
//! documented fallback).

use nalgebra::{DMatrix, DVector};
use slung_geometry::Vec3;
use slung_models::GRAVITY;
use slung_plant::RigidBodyState;

use crate::attitude_command::Jet;
use crate::mat_vec::{mat_vec3, tr_mat_vec3};
use crate::reference::PositionSample;
use crate::Gain;

/// k_x, k_v of eqs. `Rd3`, `f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionGains {
    /// k_x, N/m.
    pub k_x: Gain,
    /// k_v, N s/m.
    pub k_v: Gain,
}

/// The adaptive law for θ_x (eq. `adaptivelawx`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveLawX {
    /// γ_x > 0.
    pub gamma: f64,
    /// c₁ > 0.
    pub c1: f64,
    /// B_θ: the estimate is kept in the ball ‖θ̄_x‖ ≤ B_θ.
    pub bound: f64,
}

/// 1 − the relative distance from the ball's surface within which an estimate counts as
/// on it ([`projected_rate`]).
const ON_THE_BOUNDARY: f64 = 1.0 - 1e-12;

/// The projected rate of eq. `adaptivelawx`: γy inside the ball or when pointing inward,
/// γ(I − θ̄θ̄ᵀ/θ̄ᵀθ̄)y on the boundary when pointing outward. `y` is Wᵀ(e_v + c₁e_x).
/// Returns the rate and whether the projection was active. In discrete time "on the
/// boundary" is ‖θ̄‖ ≥ B_θ(1 − 10⁻¹²): [`project_onto_ball`] puts the estimate back at
/// ‖θ̄‖ = B_θ only to a few ulps, and with the bare ‖θ̄‖ ≥ B_θ the last bit decided, step
/// by step, whether the rate was projected — a jump of γ(θ̄·y)/‖θ̄‖ in θ̄̇, and through it
/// in Ȧ, Ä and Ω_d, from round-off (docs/crossval.md §2, measured in session 12).
pub fn projected_rate(
    theta: &DVector<f64>,
    mut y: DVector<f64>,
    gamma: f64,
    bound: f64,
) -> (DVector<f64>, bool) {
    let nt = theta.norm();
    if nt < bound * ON_THE_BOUNDARY || theta.dot(&y) <= 0.0 || nt == 0.0 {
        y.apply(|v| *v *= gamma);
        (y, false)
    } else {
        let u = theta / nt;
        let along = u.dot(&y);
        for (v, uk) in y.iter_mut().zip(u.iter()) {
            *v = (*v - uk * along) * gamma;
        }
        (y, true)
    }
}

/// θ̄ scaled back onto the ball ‖θ̄‖ ≤ B_θ after an explicit Euler step.
pub fn project_onto_ball(mut theta: DVector<f64>, bound: f64) -> DVector<f64> {
    project_onto_ball_in_place(&mut theta, bound);
    theta
}

/// [`project_onto_ball`] in place.
pub fn project_onto_ball_in_place(theta: &mut DVector<f64>, bound: f64) {
    let n = theta.norm();
    if n > bound && n > 0.0 {
        let s = bound / n;
        theta.apply(|v| *v *= s);
    }
}

/// The translational command of one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct TranslationalCommand {
    /// A, Ȧ, Ä (thesis sign: b₃c = −A/‖A‖).
    pub a: Jet,
    /// f = −A · Re₃, N.
    pub f: f64,
    /// e_x, m.
    pub e_x: Vec3,
    /// e_v, m/s.
    pub e_v: Vec3,
    /// θ̄̇_x (zero when not adaptive).
    pub theta_rate: DVector<f64>,
}

/// A, f, θ̄̇_x and the derivatives of A for a vehicle of `mass` at `body` tracking
/// `reference`, with regressor value `w` (3×P) and estimate `theta` (P).
pub fn translational_command(
    mass: f64,
    gains: &PositionGains,
    adaptive: Option<&AdaptiveLawX>,
    w: &DMatrix<f64>,
    theta: &DVector<f64>,
    reference: &PositionSample,
    body: &RigidBodyState,
) -> TranslationalCommand {
    let e3 = Vec3::z();
    let e_x = body.x - reference.x;
    let e_v = body.v - reference.v;
    let w_theta = mat_vec3(w, theta.as_slice());
    let a0 = -gains.k_x.apply(&e_x) - gains.k_v.apply(&e_v) - w_theta - e3 * (mass * GRAVITY)
        + reference.a * mass;
    let b3: Vec3 = body.r.column(2).into();
    let b3_dot: Vec3 = body.r * body.omega.cross(&e3);
    let f = -a0.dot(&b3);
    let x_ddot = e3 * GRAVITY - b3 * (f / mass) + w_theta / mass;
    let e_v_dot = x_ddot - reference.a;
    let p = theta.len();
    // Wᵀ v as a new P-vector (no transposed copy of W).
    let w_tr = |v: Vec3| {
        let mut y = DVector::<f64>::zeros(p);
        tr_mat_vec3(w, &v, y.as_mut_slice());
        y
    };
    let (theta_rate, projecting) = match adaptive {
        Some(law) => projected_rate(theta, w_tr(e_v + e_x * law.c1), law.gamma, law.bound),
        None => (DVector::zeros(p), false),
    };
    let w_theta_dot = mat_vec3(w, theta_rate.as_slice());
    let jerk = reference.jerk.unwrap_or_else(Vec3::zeros);
    let snap = reference.snap.unwrap_or_else(Vec3::zeros);
    let a1 = -gains.k_x.apply(&e_v) - gains.k_v.apply(&e_v_dot) - w_theta_dot + jerk * mass;
    let f_dot = -a1.dot(&b3) - a0.dot(&b3_dot);
    let x_dddot = -(b3 * f_dot + b3_dot * f) / mass + w_theta_dot / mass;
    let e_v_ddot = x_dddot - jerk;
    let w_theta_ddot = match adaptive {
        Some(law) => {
            let mut td = w_tr(e_v_dot + e_v * law.c1);
            td.apply(|v| *v *= law.gamma);
            if projecting {
                let u = theta / theta.norm();
                let along = u.dot(&td);
                for (v, uk) in td.iter_mut().zip(u.iter()) {
                    *v -= uk * along;
                }
            }
            mat_vec3(w, td.as_slice())
        }
        None => Vec3::zeros(),
    };
    let a2 = -gains.k_x.apply(&e_v_dot) - gains.k_v.apply(&e_v_ddot) - w_theta_ddot + snap * mass;
    TranslationalCommand {
        a: Jet::new(a0, a1, a2),
        f,
        e_x,
        e_v,
        theta_rate,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_keeps_the_estimate_on_the_ball() {
        let theta = DVector::from_vec(vec![3.0, 4.0, 0.0]);
        let y = DVector::from_vec(vec![1.0, 1.0, 1.0]);
        let (r, active) = projected_rate(&theta, y.clone(), 2.0, 5.0);
        assert!(active);
        assert!(r.dot(&theta).abs() < 1e-12);
        // Pointing inward: unprojected.
        let (r2, a2) = projected_rate(&theta, -&y, 2.0, 5.0);
        assert!(!a2);
        assert!((r2 + &y * 2.0).norm() < 1e-15);
        assert!((project_onto_ball(theta * 2.0, 5.0).norm() - 5.0).abs() < 1e-12);
    }

    /// An estimate put back on the ball is on its boundary whichever way the last bit of
    /// its norm fell: the projection is active for every outward rate.
    #[test]
    fn an_estimate_put_back_on_the_ball_is_on_its_boundary() {
        let y = DVector::from_vec(vec![0.3, -0.2, 0.5]);
        let (mut inside, mut outside) = (0, 0);
        for k in 0..2000 {
            let s = |j: usize| ((k * 3 + j) as f64 * 0.917).sin();
            let raw = DVector::from_vec(vec![s(0), s(1), s(2)]) * 3.0;
            let theta = project_onto_ball(raw, 0.5);
            if theta.norm() < 0.5 {
                inside += 1;
            } else {
                outside += 1;
            }
            let (rate, active) = projected_rate(&theta, y.clone(), 1.0, 0.5);
            if theta.dot(&y) > 0.0 {
                assert!(active, "{theta}");
                assert!(rate.dot(&theta).abs() < 1e-15, "{theta}");
            }
        }
        // Both sides of the last bit occur, so the test covers the case that decided.
        assert!(inside > 100 && outside > 100, "{inside} {outside}");
        // Inside by more than the tolerance: not on the boundary.
        let theta = DVector::from_vec(vec![0.0, 0.0, 0.5 * (1.0 - 1e-9)]);
        assert!(!projected_rate(&theta, y, 1.0, 0.5).1);
    }

    #[test]
    fn hover_needs_the_weight() {
        let gains = PositionGains {
            k_x: Gain::scalar(6.0),
            k_v: Gain::scalar(3.0),
        };
        let body = RigidBodyState::at_rest(Vec3::zeros());
        let reference = PositionSample {
            x: Vec3::zeros(),
            v: Vec3::zeros(),
            a: Vec3::zeros(),
            jerk: None,
            snap: None,
        };
        let c = translational_command(
            0.755,
            &gains,
            None,
            &DMatrix::identity(3, 3),
            &DVector::zeros(3),
            &reference,
            &body,
        );
        assert!((c.f - 0.755 * GRAVITY).abs() < 1e-12);
        assert!(c.a.d1.norm() < 1e-12 && c.a.d2.norm() < 1e-12);
    }
}
