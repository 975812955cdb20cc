//! Reference trajectories with analytic derivatives: position x_d(t) (up to the 4th
//! derivative), heading b₁d(t) (up to the 2nd) and attitude (R_d, Ω_d, Ω̇_d).
//!
//! A reference that cannot give a higher derivative returns `None` for it; the
//! controllers then take that derivative as zero (documented fallback, see
//! docs/controllers.md §2.3). Every reference here gives all of them.

use std::fmt::Debug;
use std::sync::Arc;

use slung_geometry::{exp_so3, hat, Mat3, Vec3};

/// x_d and its derivatives at one time, thesis inertial frame (e₃ down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionSample {
    /// x_d, m.
    pub x: Vec3,
    /// ẋ_d, m/s.
    pub v: Vec3,
    /// ẍ_d, m/s².
    pub a: Vec3,
    /// x_d⁽³⁾, m/s³, when known.
    pub jerk: Option<Vec3>,
    /// x_d⁽⁴⁾, m/s⁴, when known.
    pub snap: Option<Vec3>,
}

/// A desired position trajectory.
pub trait PositionReference: Debug + Send + Sync {
    /// x_d(t) with its derivatives.
    fn sample(&self, t: f64) -> PositionSample;
}

/// A fixed point: x_d = const, every derivative zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hover {
    /// x_d, m.
    pub x: Vec3,
}

impl PositionReference for Hover {
    fn sample(&self, _t: f64) -> PositionSample {
        PositionSample {
            x: self.x,
            v: Vec3::zeros(),
            a: Vec3::zeros(),
            jerk: Some(Vec3::zeros()),
            snap: Some(Vec3::zeros()),
        }
    }
}

/// x_d,k(t) = c_k + a_k sin(ω_k t + φ_k) on each axis: circles, figure-eights and the
/// Lissajous curve of thesis Ch. 5, with exact derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lissajous {
    /// Centre c, m.
    pub center: Vec3,
    /// Amplitudes a, m.
    pub amplitude: Vec3,
    /// Angular frequencies ω, rad/s.
    pub frequency: Vec3,
    /// Phases φ, rad.
    pub phase: Vec3,
}

impl PositionReference for Lissajous {
    fn sample(&self, t: f64) -> PositionSample {
        let mut s = [Vec3::zeros(); 5];
        #[allow(clippy::needless_range_loop)] // k indexes five arrays at once
        for k in 0..3 {
            let (w, a) = (self.frequency[k], self.amplitude[k]);
            let th = w * t + self.phase[k];
            let (sn, cs) = th.sin_cos();
            s[0][k] = self.center[k] + a * sn;
            s[1][k] = a * w * cs;
            s[2][k] = -a * w * w * sn;
            s[3][k] = -a * w.powi(3) * cs;
            s[4][k] = a * w.powi(4) * sn;
        }
        PositionSample {
            x: s[0],
            v: s[1],
            a: s[2],
            jerk: Some(s[3]),
            snap: Some(s[4]),
        }
    }
}

/// A user function of time; it may leave the higher derivatives out.
#[derive(Clone)]
pub struct PositionFn(pub Arc<dyn Fn(f64) -> PositionSample + Send + Sync>);

impl Debug for PositionFn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PositionFn(..)")
    }
}

impl PositionReference for PositionFn {
    fn sample(&self, t: f64) -> PositionSample {
        (self.0)(t)
    }
}

/// b₁d and its derivatives at one time (inertial).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingSample {
    /// b₁d, a unit vector (only its direction matters).
    pub b1d: Vec3,
    /// ḃ₁d, 1/s, when known.
    pub b1d_dot: Option<Vec3>,
    /// b̈₁d, 1/s², when known.
    pub b1d_ddot: Option<Vec3>,
}

/// A desired heading: the first body axis is steered to the projection of b₁d onto the
/// plane normal to b₃c (thesis §2.4.3 "Direction of the First Body-Fixed Axis").
pub trait HeadingReference: Debug + Send + Sync {
    /// b₁d(t) with its derivatives.
    fn sample(&self, t: f64) -> HeadingSample;
}

/// A constant b₁d (the thesis examples use e₁).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedHeading(pub Vec3);

impl HeadingReference for FixedHeading {
    fn sample(&self, _t: f64) -> HeadingSample {
        HeadingSample {
            b1d: self.0,
            b1d_dot: Some(Vec3::zeros()),
            b1d_ddot: Some(Vec3::zeros()),
        }
    }
}

/// b₁d = (cos ψ, sin ψ, 0), ψ = ψ₀ + ψ̇ t: a constant yaw rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawRate {
    /// ψ₀, rad.
    pub yaw0: f64,
    /// ψ̇, rad/s.
    pub rate: f64,
}

impl HeadingReference for YawRate {
    fn sample(&self, t: f64) -> HeadingSample {
        let psi = self.yaw0 + self.rate * t;
        let (s, c) = psi.sin_cos();
        let w = self.rate;
        HeadingSample {
            b1d: Vec3::new(c, s, 0.0),
            b1d_dot: Some(Vec3::new(-s, c, 0.0) * w),
            b1d_ddot: Some(Vec3::new(-c, -s, 0.0) * (w * w)),
        }
    }
}

/// R_d, Ω_d (body frame of R_d) and Ω̇_d at one time, with Ṙ_d = R_d Ω̂_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeSample {
    /// R_d ∈ SO(3).
    pub r: Mat3,
    /// Ω_d, rad/s.
    pub omega: Vec3,
    /// Ω̇_d, rad/s².
    pub omega_dot: Vec3,
}

/// A desired attitude trajectory for the attitude flight mode.
pub trait AttitudeReference: Debug + Send + Sync {
    /// R_d(t), Ω_d(t), Ω̇_d(t).
    fn sample(&self, t: f64) -> AttitudeSample;
}

/// A constant attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedAttitude(pub Mat3);

impl AttitudeReference for FixedAttitude {
    fn sample(&self, _t: f64) -> AttitudeSample {
        AttitudeSample {
            r: self.0,
            omega: Vec3::zeros(),
            omega_dot: Vec3::zeros(),
        }
    }
}

/// R_d(t) = R₀ exp(ω (t − t₀) ê) with ‖e‖ = 1: a rotation at constant rate ω about a
/// fixed axis e (the same in body and inertial frame), Ω_d = ω e, Ω̇_d = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantRateRotation {
    /// R₀ = R_d(t₀).
    pub start: Mat3,
    /// t₀, s.
    pub t0: f64,
    /// e, unit.
    pub axis: Vec3,
    /// ω, rad/s.
    pub rate: f64,
}

impl ConstantRateRotation {
    /// The flip of thesis §2.5: R_d(t) = I + sin(4πt) ê_r + (1 − cos 4πt)(e_r e_rᵀ − I),
    /// Ω_d = 4π e_r, e_r = [√2/2, √2/2, 0].
    pub fn thesis_flip() -> Self {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        Self {
            start: Mat3::identity(),
            t0: 0.0,
            axis: Vec3::new(h, h, 0.0),
            rate: 4.0 * std::f64::consts::PI,
        }
    }

    /// The thesis' closed form I + sin θ ê + (1 − cos θ)(e eᵀ − I), θ = ω (t − t₀), for
    /// checking (equal to exp(θ ê) for a unit e).
    pub fn printed_form(&self, t: f64) -> Mat3 {
        let th = self.rate * (t - self.t0);
        let e = self.axis;
        self.start
            * (Mat3::identity()
                + hat(&e) * th.sin()
                + (e * e.transpose() - Mat3::identity()) * (1.0 - th.cos()))
    }
}

impl AttitudeReference for ConstantRateRotation {
    fn sample(&self, t: f64) -> AttitudeSample {
        let e = self.axis.normalize();
        AttitudeSample {
            r: self.start * exp_so3(&(e * (self.rate * (t - self.t0)))),
            omega: e * self.rate,
            omega_dot: Vec3::zeros(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flip_closed_form_is_the_exponential() {
        let f = ConstantRateRotation::thesis_flip();
        for k in 0..20 {
            let t = 0.05 * k as f64;
            assert!((f.sample(t).r - f.printed_form(t)).norm() < 1e-14);
        }
    }

    #[test]
    fn lissajous_derivatives_match_finite_differences() {
        let l = Lissajous {
            center: Vec3::new(0.1, 0.2, -1.0),
            amplitude: Vec3::new(1.0, 0.5, 0.2),
            frequency: Vec3::new(1.0, 2.0, 3.0),
            phase: Vec3::new(0.0, 0.3, 1.0),
        };
        let h = 1e-5;
        let t = 0.7;
        let (p, m, c) = (l.sample(t + h), l.sample(t - h), l.sample(t));
        assert!(((p.x - m.x) / (2.0 * h) - c.v).norm() < 1e-8);
        assert!(((p.v - m.v) / (2.0 * h) - c.a).norm() < 1e-8);
        assert!(((p.a - m.a) / (2.0 * h) - c.jerk.unwrap()).norm() < 1e-7);
        assert!(((p.jerk.unwrap() - m.jerk.unwrap()) / (2.0 * h) - c.snap.unwrap()).norm() < 1e-6);
    }

    #[test]
    fn yaw_rate_derivatives_match_finite_differences() {
        let y = YawRate {
            yaw0: 0.3,
            rate: 1.7,
        };
        let h = 1e-5;
        let (p, m, c) = (y.sample(1.0 + h), y.sample(1.0 - h), y.sample(1.0));
        assert!(((p.b1d - m.b1d) / (2.0 * h) - c.b1d_dot.unwrap()).norm() < 1e-8);
        assert!(
            ((p.b1d_dot.unwrap() - m.b1d_dot.unwrap()) / (2.0 * h) - c.b1d_ddot.unwrap()).norm()
                < 1e-8
        );
    }
}
