//! The one place where the thesis frame meets the URDF / engine frame (DESIGN.md §2).
//!
//! Thesis: inertial e₃ down, body b₃ down (thrust along −b₃). URDF and rapier: z up
//! (REP 103), body z up (thrust along +z). The map is the rotation T = diag(1, −1, −1)
//! (a half turn about e₁): v_up = T v_thesis, R_up = T R_thesis T, J_up = T J_thesis T.
//! T is its own inverse, so every function here works both ways.

use crate::{Mat3, Vec3};

/// T = diag(1, −1, −1).
#[inline]
pub fn t_matrix() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0))
}

/// A vector (position, velocity, force, inertial or body angular velocity, body moment)
/// between the frames: (x, y, z) ↦ (x, −y, −z).
#[inline]
pub fn convert_vector(v: &Vec3) -> Vec3 {
    Vec3::new(v.x, -v.y, -v.z)
}

/// A rotation (body → inertial) between the frames: R ↦ T R T.
#[inline]
pub fn convert_rotation(r: &Mat3) -> Mat3 {
    let t = t_matrix();
    t * r * t
}

/// A body-frame inertia tensor between the frames: J ↦ T J T (the products of inertia
/// Jxy and Jxz change sign, Jyz does not).
#[inline]
pub fn convert_inertia(j: &Mat3) -> Mat3 {
    let t = t_matrix();
    t * j * t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exp_so3;

    #[test]
    fn conversion_is_an_involution_and_keeps_rotations() {
        let r = exp_so3(&Vec3::new(0.3, -1.2, 0.7));
        let up = convert_rotation(&r);
        assert!((convert_rotation(&up) - r).norm() < 1e-15);
        assert!((up.determinant() - 1.0).abs() < 1e-14);
        // Thrust: −R e₃ in the thesis frame is +R_up e_z in the up frame.
        let thrust_thesis = -r.column(2).into_owned();
        let thrust_up = up.column(2).into_owned();
        assert!((convert_vector(&thrust_thesis) - thrust_up).norm() < 1e-15);
    }

    #[test]
    fn gravity_points_down_in_both() {
        // Thesis gravity +g e₃ is −g z in the up frame.
        assert_eq!(
            convert_vector(&Vec3::new(0.0, 0.0, 9.81)),
            Vec3::new(0.0, 0.0, -9.81)
        );
    }

    #[test]
    fn angular_velocity_maps_like_a_vector() {
        // Ṙ = RΩ̂ in one frame must give Ṙ_up = R_up (TΩ)^ in the other.
        let r = exp_so3(&Vec3::new(0.1, 0.2, -0.3));
        let w = Vec3::new(0.4, -0.5, 0.6);
        let lhs = convert_rotation(&(r * crate::hat(&w)));
        let rhs = convert_rotation(&r) * crate::hat(&convert_vector(&w));
        assert!((lhs - rhs).norm() < 1e-15);
    }
}
