//! Mechanical energy of the Ch. 3 Lagrangian, and the power of the inputs.

use slung_geometry::Vec3;
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, State};

/// E = T + V with T = ½m‖ẋ‖² + ½ΩᵀJΩ + Σ ½mᵢ‖ẋᵢ‖² + Σ ½jᵢ‖q̇ᵢ‖² and
/// V = −m g e₃·x − Σ mᵢ g e₃·xᵢ (thesis eqs. `TQ`, `TL`, `PE`, with the link inertia
/// jᵢ of DESIGN.md §4), J.
pub fn mechanical_energy(model: &VehicleModel, state: &State) -> f64 {
    let b = &state.body;
    let q = &model.quadrotor;
    let mut t = 0.5 * q.mass * b.v.norm_squared() + 0.5 * b.omega.dot(&(q.inertia * b.omega));
    let mut v = -q.mass * GRAVITY * b.x.z;
    let pos = state.link_positions(model);
    let vel = state.link_velocities(model);
    for (i, link) in model.cable.iter().enumerate() {
        t += 0.5 * link.mass * vel[i].norm_squared()
            + 0.5 * link.inertia * state.links[i].q_dot().norm_squared();
        v -= link.mass * GRAVITY * pos[i].z;
    }
    t + v
}

/// Power of the thrust, moment and disturbance at `state`, W:
/// (−fRe₃ + W_xθ_x)·v + (M + W_Rθ_R)·Ω.
pub fn input_power(state: &State, input: &Input, disturbance: &Disturbance) -> f64 {
    let force: Vec3 = -state.body.r.column(2) * input.f + disturbance.force(state);
    force.dot(&state.body.v) + (input.moment + disturbance.moment(state)).dot(&state.body.omega)
}
