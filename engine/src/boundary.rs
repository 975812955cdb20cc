//! The one boundary between slung's thesis-frame quantities (nalgebra, e₃ down) and
//! rapier's (glam `DVec3` / `DQuat` / `DMat3`, z up).
//!
//! The frame change itself is `slung_geometry::frames` (T = diag(1, −1, −1), DESIGN.md
//! §2); this module only adds the change of numeric type, so that no other file of the
//! engine plant touches a frame convention. T is a proper rotation, so vectors of every
//! kind (positions, velocities, forces, inertial or body angular velocities, body
//! moments) map alike.

use rapier3d_f64::math::{Matrix, Rotation, Vector};
use slung_geometry::{frames, Mat3, Vec3};

/// A thesis-frame vector as a rapier (z-up) vector.
#[inline]
pub(crate) fn vector_to_engine(v: &Vec3) -> Vector {
    let u = frames::convert_vector(v);
    Vector::new(u.x, u.y, u.z)
}

/// A rapier (z-up) vector as a thesis-frame vector.
#[inline]
pub(crate) fn vector_from_engine(v: Vector) -> Vec3 {
    frames::convert_vector(&Vec3::new(v.x, v.y, v.z))
}

/// A thesis rotation (body → inertial) as a rapier unit quaternion.
///
/// `r` may be off SO(3) by the plants' initial-state tolerance; the quaternion is
/// normalised, i.e. the nearest rotation is taken.
pub(crate) fn rotation_to_engine(r: &Mat3) -> Rotation {
    let m = matrix_to_engine(&frames::convert_rotation(r));
    Rotation::from_mat3(&m).normalize()
}

/// A rapier rotation as a thesis rotation matrix (body → inertial).
pub(crate) fn rotation_from_engine(q: Rotation) -> Mat3 {
    frames::convert_rotation(&matrix_from_engine(&Matrix::from_quat(q)))
}

/// A thesis body-frame inertia tensor as a rapier body-frame (z-up) tensor.
pub(crate) fn inertia_to_engine(j: &Mat3) -> Matrix {
    matrix_to_engine(&frames::convert_inertia(j))
}

/// The same matrix as a glam matrix (no frame change).
fn matrix_to_engine(m: &Mat3) -> Matrix {
    // glam is column-major: from_cols takes the columns.
    let col = |c: usize| Vector::new(m[(0, c)], m[(1, c)], m[(2, c)]);
    Matrix::from_cols(col(0), col(1), col(2))
}

/// The same matrix as a nalgebra matrix (no frame change).
fn matrix_from_engine(m: &Matrix) -> Mat3 {
    let c = [m.x_axis, m.y_axis, m.z_axis];
    Mat3::from_fn(|r, k| c[k][r])
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::exp_so3;

    #[test]
    fn rotations_survive_the_round_trip() {
        let r = exp_so3(&Vec3::new(0.4, -1.1, 2.3));
        let back = rotation_from_engine(rotation_to_engine(&r));
        assert!((back - r).norm() < 1e-15, "{}", (back - r).norm());
    }

    #[test]
    fn thrust_axis_is_up_for_a_level_vehicle() {
        // Thesis thrust −f R e₃ with R = I points along −e₃ (up); in rapier it is +z.
        let q = rotation_to_engine(&Mat3::identity());
        let thrust_up = q * Vector::Z;
        assert_eq!(vector_from_engine(thrust_up), Vec3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn a_rotated_vector_agrees_in_both_frames() {
        let r = exp_so3(&Vec3::new(-0.3, 0.8, 0.5));
        let v = Vec3::new(0.2, -0.7, 1.9);
        let in_engine = rotation_to_engine(&r) * vector_to_engine(&v);
        assert!((vector_from_engine(in_engine) - r * v).norm() < 1e-15);
    }

    #[test]
    fn inertia_products_change_sign_like_the_frames_module_says() {
        let j = Mat3::new(3.0, 0.1, -0.2, 0.1, 4.0, 0.3, -0.2, 0.3, 5.0);
        let up = inertia_to_engine(&j);
        // J_up = T J T: Jxy and Jxz flip, Jyz stays.
        assert_eq!(up.y_axis.x, -0.1);
        assert_eq!(up.z_axis.x, 0.2);
        assert_eq!(up.z_axis.y, 0.3);
    }
}
