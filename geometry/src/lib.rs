//! Geometry on SO(3) and S², and the error functions of the thesis.
//!
//! Everything here is coordinate-free: rotations are 3×3 matrices, directions are unit
//! vectors, and no Euler angle appears anywhere. Frames follow DESIGN.md §2 (thesis frame,
//! e₃ down); nothing here depends on the frame.

pub mod attitude_error;
pub mod frames;
pub mod hat;
pub mod link_error;
pub mod manifold_drift;
pub mod so3;
pub mod sphere;

pub use attitude_error::{AttitudeError, ErrorWeight};
pub use hat::{hat, vee};
pub use link_error::{link_errors, LinkErrors};
pub use manifold_drift::ManifoldDrift;
pub use so3::{dexp_inv, exp_so3, log_so3, orthogonality_error, rodrigues_coefficients};
pub use sphere::{exp_s2, project_tangent, unit_norm_error};

/// Vectors and matrices used throughout slung.
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 matrix; rotations are stored as plain matrices so that drift from SO(3) stays
/// measurable.
pub type Mat3 = nalgebra::Matrix3<f64>;
