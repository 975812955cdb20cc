//! The commanded attitude R_c built from a desired thrust vector and a heading, with its
//! angular velocity Ω_c and acceleration Ω̇_c from analytic derivatives (thesis eqs.
//! `RdWc`, `Rd3`, `b3c`; §2.4.3 and the R_c of §3.4).
//!
//! Given the ideal thrust A (thesis convention: the thrust vector points along −b₃, so
//! b₃c = −A/‖A‖) and b₁d, with their first two time derivatives:
//!
//! * b₃c = −A/‖A‖;
//! * b₂c = (b₃c × b₁d)/‖b₃c × b₁d‖ (= b̂₃c b₁d/‖b̂₃c b₁d‖ of §3.4);
//! * b₁c = b₂c × b₃c (= −b̂₃c² b₁d/‖b̂₃c² b₁d‖, the normalised projection of b₁d);
//! * R_c = [b₁c b₂c b₃c], Ω̂_c = R_cᵀṘ_c, and Ω̇_c = (R_cᵀR̈_c)^∨, since
//!   d/dt(R_cᵀṘ_c) = R_cᵀR̈_c + Ω̂_c² and Ω̂_c² is symmetric (the vee of its skew part is 0).
//!
//! Each column's derivatives follow from the derivative of a normalisation: for
//! u = w/‖w‖, s = ‖w‖, ṡ = u·ẇ, u̇ = (ẇ − u ṡ)/s, s̈ = u̇·ẇ + u·ẅ,
//! ü = (ẅ − 2u̇ṡ − u s̈)/s; and of a cross product, (a × b)¨ = ä×b + 2ȧ×ḃ + a×b̈.

use slung_geometry::{vee, Mat3, Vec3};

/// A vector with its first and second time derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// w.
    pub v: Vec3,
    /// ẇ.
    pub d1: Vec3,
    /// ẅ.
    pub d2: Vec3,
}

impl Jet {
    /// A jet with all three parts given.
    pub fn new(v: Vec3, d1: Vec3, d2: Vec3) -> Self {
        Self { v, d1, d2 }
    }

    /// A constant vector (zero derivatives).
    pub fn constant(v: Vec3) -> Self {
        Self::new(v, Vec3::zeros(), Vec3::zeros())
    }

    /// −w.
    pub fn neg(&self) -> Self {
        Self::new(-self.v, -self.d1, -self.d2)
    }

    /// w/‖w‖ with its derivatives; `None` when ‖w‖ is below `min_norm`.
    pub fn normalized(&self, min_norm: f64) -> Option<Self> {
        let s = self.v.norm();
        if s.is_nan() || s <= min_norm {
            return None;
        }
        let u = self.v / s;
        let s_dot = u.dot(&self.d1);
        let u_dot = (self.d1 - u * s_dot) / s;
        let s_ddot = u_dot.dot(&self.d1) + u.dot(&self.d2);
        let u_ddot = (self.d2 - u_dot * (2.0 * s_dot) - u * s_ddot) / s;
        Some(Self::new(u, u_dot, u_ddot))
    }

    /// self × other with derivatives.
    pub fn cross(&self, o: &Self) -> Self {
        Self::new(
            self.v.cross(&o.v),
            self.d1.cross(&o.v) + self.v.cross(&o.d1),
            self.d2.cross(&o.v) + self.d1.cross(&o.d1) * 2.0 + self.v.cross(&o.d2),
        )
    }
}

/// R_c, Ω_c, Ω̇_c (Ω in the body frame of R_c).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeCommand {
    /// R_c ∈ SO(3).
    pub r: Mat3,
    /// Ω_c = (R_cᵀṘ_c)^∨, rad/s.
    pub omega: Vec3,
    /// Ω̇_c, rad/s².
    pub omega_dot: Vec3,
}

/// Why no attitude command exists.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CommandError {
    /// The thrust vector A is (nearly) zero: no direction for b₃c (free fall commanded).
    ZeroThrust,
    /// b₁d is (nearly) parallel to b₃c: the heading projection is undefined.
    HeadingParallel,
}

impl std::fmt::Display for CommandError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CommandError::ZeroThrust => write!(f, "the commanded thrust vector A is zero"),
            CommandError::HeadingParallel => {
                write!(f, "b1d is parallel to the commanded thrust axis b3c")
            }
        }
    }
}

/// R_c, Ω_c, Ω̇_c from the ideal thrust `a` (b₃c = −A/‖A‖) and the heading `b1d`.
pub fn attitude_from_thrust(a: &Jet, b1d: &Jet) -> Result<AttitudeCommand, CommandError> {
    let b3 = a
        .neg()
        .normalized(1e-9 * (1.0 + a.d1.norm()))
        .ok_or(CommandError::ZeroThrust)?;
    let c = b3.cross(b1d);
    let b2 = c
        .normalized(1e-6 * b1d.v.norm().max(f64::MIN_POSITIVE))
        .ok_or(CommandError::HeadingParallel)?;
    let b1 = b2.cross(&b3);
    let r = Mat3::from_columns(&[b1.v, b2.v, b3.v]);
    let r_dot = Mat3::from_columns(&[b1.d1, b2.d1, b3.d1]);
    let r_ddot = Mat3::from_columns(&[b1.d2, b2.d2, b3.d2]);
    Ok(AttitudeCommand {
        r,
        omega: vee(&(r.transpose() * r_dot)),
        omega_dot: vee(&(r.transpose() * r_ddot)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::{hat, orthogonality_error};

    fn jet_of(f: impl Fn(f64) -> Vec3, t: f64) -> Jet {
        let h = 1e-4;
        let (p, c, m) = (f(t + h), f(t), f(t - h));
        Jet::new(c, (p - m) / (2.0 * h), (p - c * 2.0 + m) / (h * h))
    }

    #[test]
    fn hover_gives_the_identity() {
        let a = Jet::constant(Vec3::new(0.0, 0.0, -9.81));
        let cmd = attitude_from_thrust(&a, &Jet::constant(Vec3::x())).unwrap();
        assert!((cmd.r - Mat3::identity()).norm() < 1e-15);
        assert!(cmd.omega.norm() < 1e-15 && cmd.omega_dot.norm() < 1e-15);
    }

    #[test]
    fn rates_match_finite_differences_of_the_command() {
        // A smooth, non-trivial thrust and heading history.
        let af = |t: f64| Vec3::new(2.0 * (1.3 * t).sin(), -1.5 * (0.7 * t).cos(), -9.0 + t * t);
        let bf = |t: f64| Vec3::new((0.4 * t).cos(), (0.4 * t).sin(), 0.1 * t);
        let rc = |t: f64| {
            attitude_from_thrust(&Jet::constant(af(t)), &Jet::constant(bf(t)))
                .unwrap()
                .r
        };
        let t = 0.8;
        let cmd = attitude_from_thrust(&jet_of(af, t), &jet_of(bf, t)).unwrap();
        assert!(orthogonality_error(&cmd.r) < 1e-14);
        assert!((cmd.r.determinant() - 1.0).abs() < 1e-14);
        // The heading constraint: b₁c in the plane of b₁d and b₃c, on b₁d's side.
        let b1d = bf(t);
        assert!(cmd.r.column(1).dot(&b1d).abs() < 1e-14);
        assert!(cmd.r.column(0).dot(&b1d) > 0.0);
        let h = 1e-4;
        let r_dot = (rc(t + h) - rc(t - h)) / (2.0 * h);
        let omega_fd = vee(&(cmd.r.transpose() * r_dot));
        assert!(
            (omega_fd - cmd.omega).norm() < 1e-6,
            "{omega_fd} vs {}",
            cmd.omega
        );
        let om = |s: f64| {
            attitude_from_thrust(&jet_of(af, s), &jet_of(bf, s))
                .unwrap()
                .omega
        };
        let omega_dot_fd = (om(t + h) - om(t - h)) / (2.0 * h);
        assert!(
            (omega_dot_fd - cmd.omega_dot).norm() < 1e-4,
            "{omega_dot_fd} vs {}",
            cmd.omega_dot
        );
        let _ = hat(&Vec3::x());
    }

    #[test]
    fn degenerate_commands_are_reported() {
        let z = Jet::constant(Vec3::zeros());
        assert_eq!(
            attitude_from_thrust(&z, &Jet::constant(Vec3::x())),
            Err(CommandError::ZeroThrust)
        );
        let down = Jet::constant(Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(
            attitude_from_thrust(&down, &Jet::constant(Vec3::z())),
            Err(CommandError::HeadingParallel)
        );
    }
}
