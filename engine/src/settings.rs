//! Every rapier default that would make the engine simulate something other than the
//! thesis' conservative mechanics, changed in one place (DESIGN.md §4).
//!
//! rapier is tuned for games: it damps, clamps, sleeps and sub-steps by default. Each of
//! those is harmless to a game and fatal to a convergence study, because it either
//! removes energy or changes the discretisation behind the plant's back. The list below
//! is what 0.36 does by default (read from its source) and what the engine plant sets.

use rapier3d_f64::dynamics::{IntegrationParameters, Multibody, RigidBodyBuilder};
use rapier3d_f64::math::Real;
use rapier3d_f64::prelude::MassProperties;

/// The integration parameters of one engine step of length `h`.
///
/// - `num_solver_iterations` 4 → 1: rapier splits every step into that many internal
///   substeps while holding user forces fixed *in the world frame*; the plant substeps
///   itself instead, so that thrust and moment follow the body at every engine step
///   (the zero-order hold is in the body frame, as in the analytic plant).
/// - `max_ccd_substeps` 1 → 0: continuous collision detection off (there are no
///   colliders; this also skips its per-body bookkeeping).
/// - `normalized_max_linear_velocity` 400 m/s → unbounded: no speed clamp.
pub(crate) fn integration_parameters(h: Real) -> IntegrationParameters {
    IntegrationParameters {
        dt: h,
        num_solver_iterations: 1,
        max_ccd_substeps: 0,
        normalized_max_linear_velocity: Real::MAX,
        length_unit: 1.0,
        ..IntegrationParameters::default()
    }
}

/// A dynamic body with the given mass properties and nothing else.
///
/// - `can_sleep` true → false: a hovering vehicle is "at rest" to rapier and would be
///   frozen (its position and velocity no longer integrated).
/// - linear and angular damping: 0 by default, set explicitly so that a future default
///   cannot slip in.
/// - `allow_fast_rotation` false → true: otherwise a body's angular velocity is clamped
///   to π/4 per step (a plain body only; multibody links are not clamped).
/// - gyroscopic forces stay on (default): they are part of Euler's equations.
/// - no collider: mass properties come from `additional_mass_properties` alone, so no
///   density can add mass or inertia.
pub(crate) fn body(mass: MassProperties) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .additional_mass_properties(mass)
        .can_sleep(false)
        .linear_damping(0.0)
        .angular_damping(0.0)
        .gravity_scale(1.0)
        .ccd_enabled(false)
        .allow_fast_rotation(true)
        .gyroscopic_forces_enabled(true)
}

/// Removes the joint damping, armature and dry friction of every degree of freedom.
///
/// rapier gives every free angular DoF of a multibody joint a damping of 0.1 N m s/rad
/// when the joint is added; a swinging cable loses energy to it. Armature and friction
/// are 0 by default; they are zeroed here too so that the multibody is exactly the
/// mechanical system of the model. Call after the joints exist and after forward
/// kinematics (DESIGN.md §4).
pub(crate) fn remove_joint_dissipation(multibody: &mut Multibody) {
    multibody.damping_mut().fill(0.0);
    multibody.armature_mut().fill(0.0);
    multibody.frictions_mut().fill(0.0);
    multibody.set_self_contacts_enabled(false);
}
