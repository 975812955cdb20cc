//! Link direction and rate errors of the flexible-cable controller (thesis §3.5).

use crate::Vec3;

/// e_q = Σᵢ ‖qᵢ − q_d‖ and e_ω = Σᵢ ‖ωᵢ − ω_d‖, the scalar link errors plotted in the
/// thesis (§3.5 uses q_d = e₃, ω_d = 0: every link hanging straight down, at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkErrors {
    /// Σ ‖qᵢ − q_d‖, dimensionless.
    pub e_q: f64,
    /// Σ ‖ωᵢ − ω_d‖, rad/s.
    pub e_omega: f64,
}

/// The link errors of directions `q` and inertial angular velocities `omega` against
/// the common command (`q_d`, `omega_d`).
pub fn link_errors(q: &[Vec3], omega: &[Vec3], q_d: &Vec3, omega_d: &Vec3) -> LinkErrors {
    LinkErrors {
        e_q: q.iter().map(|qi| (qi - q_d).norm()).sum(),
        e_omega: omega.iter().map(|wi| (wi - omega_d).norm()).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hanging_chain_at_rest_has_no_error() {
        let e3 = Vec3::z();
        let e = link_errors(&[e3; 5], &[Vec3::zeros(); 5], &e3, &Vec3::zeros());
        assert_eq!(e.e_q, 0.0);
        assert_eq!(e.e_omega, 0.0);
    }

    #[test]
    fn errors_add_over_links() {
        let e3 = Vec3::z();
        let q = [Vec3::x(), -Vec3::z()];
        let w = [Vec3::new(0.0, 3.0, 4.0), Vec3::zeros()];
        let e = link_errors(&q, &w, &e3, &Vec3::zeros());
        assert!((e.e_q - (2f64.sqrt() + 2.0)).abs() < 1e-15);
        assert!((e.e_omega - 5.0).abs() < 1e-15);
    }
}
