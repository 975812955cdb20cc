//! Thrust, moment and disturbance, applied to the quadrotor at every engine step.
//!
//! The thesis input (f, M) is held constant over a control step *in the body frame*:
//! thrust −f R e₃ turns with the vehicle, M is a body moment (thesis §2.1), and the
//! analytic plant integrates exactly that. rapier's user forces are world-frame and
//! persist from step to step (DESIGN.md §4), so before every engine step the plant
//! clears them and applies the input along the body axes of that instant. The error of
//! this piecewise-constant world-frame force is O(h), like the integrator's, and vanishes
//! as the engine step shrinks.
//!
//! The disturbance (thesis EL2, EL4; Δ_x, Δ_R of Prop. 3.1) is W_xθ_x, an inertial force,
//! and W_Rθ_R, a body moment, both evaluated by the caller at the current state.

use rapier3d_f64::dynamics::RigidBodyHandle;
use rapier3d_f64::pipeline::PhysicsWorld;
use slung_geometry::Vec3;
use slung_plant::Input;

use crate::boundary::vector_to_engine;

/// Replaces every user force and torque on `root` by the thrust −f R e₃ plus
/// `disturbance_force` (inertial, thesis frame, N) at the centre of mass, and the moment
/// M + `disturbance_moment` (body frame, thesis, N m). Returns false if the body is gone.
pub(crate) fn apply(
    world: &mut PhysicsWorld,
    root: RigidBodyHandle,
    input: &Input,
    disturbance_force: &Vec3,
    disturbance_moment: &Vec3,
) -> bool {
    let Some(rb) = world.bodies.get_mut(root) else {
        return false;
    };
    let rot = *rb.rotation();
    // Both body-frame vectors cross the boundary like any other vector, then turn with
    // the body: −f e₃ is the thrust along −b₃.
    let thrust = rot * vector_to_engine(&Vec3::new(0.0, 0.0, -input.f));
    let moment = rot * vector_to_engine(&(input.moment + disturbance_moment));
    rb.reset_forces(false);
    rb.reset_torques(false);
    rb.add_force(thrust + vector_to_engine(disturbance_force), false);
    rb.add_torque(moment, false);
    true
}
