//! Reference trajectories that scenarios need beyond those of `slung_controllers`, with
//! exact derivatives (so Ω_c, Ω̇_c use no fallback):
//!
//! * [`Line`]: x_d moving at constant speed from one point to another (the take-off leg
//!   of the Ch. 5 Lissajous flight), at rest before and after;
//! * [`EulerSinusoid`]: R_d(t) = R_z(ψ) R_y(θ) R_x(φ) (3-2-1 Euler angles, thesis frame)
//!   with each angle a sin(ωt + φ₀) + c (the Ch. 5 attitude test).

use slung_controllers::reference::{
    AttitudeReference, AttitudeSample, PositionReference, PositionSample,
};
use slung_geometry::{Mat3, Vec3};

/// x_d = from + (to − from) s(t), s = clamp((t − start)/duration, 0, 1): constant velocity
/// (to − from)/duration on [start, start + duration), zero outside; higher derivatives
/// zero (the velocity jumps at both ends, as in the thesis' flight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Start point, m.
    pub from: Vec3,
    /// End point, m.
    pub to: Vec3,
    /// When it leaves `from`, s.
    pub start: f64,
    /// How long it takes, s (> 0).
    pub duration: f64,
}

impl PositionReference for Line {
    fn sample(&self, t: f64) -> PositionSample {
        let s = ((t - self.start) / self.duration).clamp(0.0, 1.0);
        let moving = t >= self.start && t < self.start + self.duration;
        let v = if moving {
            (self.to - self.from) / self.duration
        } else {
            Vec3::zeros()
        };
        PositionSample {
            x: self.from + (self.to - self.from) * s,
            v,
            a: Vec3::zeros(),
            jerk: Some(Vec3::zeros()),
            snap: Some(Vec3::zeros()),
        }
    }
}

/// a sin(ω t + φ) + c, rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid {
    /// a, rad.
    pub amplitude: f64,
    /// ω, rad/s.
    pub frequency: f64,
    /// φ, rad.
    pub phase: f64,
    /// c, rad.
    pub offset: f64,
}

impl Sinusoid {
    /// A constant angle.
    pub fn constant(c: f64) -> Self {
        Self {
            amplitude: 0.0,
            frequency: 0.0,
            phase: 0.0,
            offset: c,
        }
    }

    /// The angle and its first two derivatives at `t`.
    pub fn jet(&self, t: f64) -> [f64; 3] {
        let (s, c) = (self.frequency * t + self.phase).sin_cos();
        let (a, w) = (self.amplitude, self.frequency);
        [a * s + self.offset, a * w * c, -a * w * w * s]
    }
}

/// R_d = R_z(ψ) R_y(θ) R_x(φ) with sinusoidal roll φ, pitch θ and yaw ψ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerSinusoid {
    /// φ(t).
    pub roll: Sinusoid,
    /// θ(t).
    pub pitch: Sinusoid,
    /// ψ(t).
    pub yaw: Sinusoid,
}

/// R_z(ψ) R_y(θ) R_x(φ).
pub fn euler_321(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    let (sf, cf) = roll.sin_cos();
    let (st, ct) = pitch.sin_cos();
    let (sp, cp) = yaw.sin_cos();
    let rz = Mat3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let ry = Mat3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    let rx = Mat3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
    rz * ry * rx
}

impl AttitudeReference for EulerSinusoid {
    fn sample(&self, t: f64) -> AttitudeSample {
        let [f, fd, fdd] = self.roll.jet(t);
        let [th, td, tdd] = self.pitch.jet(t);
        let [p, pd, pdd] = self.yaw.jet(t);
        let (sf, cf) = f.sin_cos();
        let (st, ct) = th.sin_cos();
        // Ω = R_xᵀ R_yᵀ ψ̇ e₃ + R_xᵀ θ̇ e₂ + φ̇ e₁ (body frame), and its time derivative.
        let omega = Vec3::new(
            fd - pd * st,
            td * cf + pd * sf * ct,
            -td * sf + pd * cf * ct,
        );
        let omega_dot = Vec3::new(
            fdd - pdd * st - pd * td * ct,
            tdd * cf - td * fd * sf + pdd * sf * ct + pd * fd * cf * ct - pd * td * sf * st,
            -tdd * sf - td * fd * cf + pdd * cf * ct - pd * fd * sf * ct - pd * td * cf * st,
        );
        AttitudeSample {
            r: euler_321(f, th, p),
            omega,
            omega_dot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::vee;

    #[test]
    fn euler_sinusoid_rates_match_finite_differences_of_r_d() {
        let r = EulerSinusoid {
            roll: Sinusoid {
                amplitude: 0.35,
                frequency: 3.1,
                phase: 0.2,
                offset: 0.1,
            },
            pitch: Sinusoid {
                amplitude: 0.3,
                frequency: 2.0,
                phase: 1.0,
                offset: -0.2,
            },
            yaw: Sinusoid {
                amplitude: 0.5,
                frequency: 1.3,
                phase: -0.4,
                offset: 0.3,
            },
        };
        let h = 1e-6;
        for t in [0.0, 0.37, 1.4] {
            let (p, m, c) = (r.sample(t + h), r.sample(t - h), r.sample(t));
            // Ṙ = R Ω̂.
            let rdot = (p.r - m.r) / (2.0 * h);
            let w = vee(&(c.r.transpose() * rdot));
            assert!((w - c.omega).norm() < 1e-8, "Ω at t = {t}");
            let wdot = (p.omega - m.omega) / (2.0 * h);
            assert!((wdot - c.omega_dot).norm() < 1e-7, "Ω̇ at t = {t}");
            assert!((c.r.transpose() * c.r - Mat3::identity()).norm() < 1e-14);
        }
    }

    #[test]
    fn line_moves_at_constant_speed_between_rest_points() {
        let l = Line {
            from: Vec3::new(0.2, -2.8, -1.2),
            to: Vec3::new(1.0, 0.0, -1.5),
            start: 0.0,
            duration: 8.0,
        };
        assert_eq!(l.sample(-1.0).x, l.from);
        assert_eq!(l.sample(9.0).x, l.to);
        assert_eq!(l.sample(9.0).v, Vec3::zeros());
        let mid = l.sample(4.0);
        assert!((mid.x - (l.from + l.to) * 0.5).norm() < 1e-15);
        assert!((mid.v - (l.to - l.from) / 8.0).norm() < 1e-15);
    }
}
