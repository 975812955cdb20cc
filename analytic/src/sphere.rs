//! S² helpers shared by the Ch. 3 recursion and the Ch. 4 dense solve.

use slung_geometry::Vec3;

/// An orthonormal basis (s₁, s₂ = q × s₁) of the plane perpendicular to the unit `q`.
pub(crate) fn tangent_basis(q: &Vec3) -> (Vec3, Vec3) {
    // Cross with the coordinate axis least aligned with q: well conditioned for every q.
    let a = q.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        Vec3::x()
    } else if a.y <= a.z {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let s1 = q.cross(&axis).normalize();
    (s1, q.cross(&s1))
}
