//! Mechanical energy of the Ch. 4 Lagrangian and the power of the inputs, evaluated from
//! the point positions of eqs. `xi`, `xij` directly (not from the mass coefficients the
//! solves use), so that the E − W test is an independent check of the equations.

use slung_geometry::Vec3;
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input};

/// E = T + V, J, with (thesis §4.1, plus the link inertia of DESIGN.md §4)
/// T = ½m₀‖ẋ₀‖² + ½Ω₀·J₀Ω₀ + Σᵢ [½mᵢ‖ẋᵢ‖² + ½Ωᵢ·JᵢΩᵢ + Σⱼ (½m_ij‖ẋ_ij‖² + ½j_ij‖q̇_ij‖²)],
/// V = −g e₃·(m₀x₀ + Σᵢ mᵢxᵢ + Σᵢⱼ m_ij x_ij).
pub fn assembly_mechanical_energy(model: &PayloadAssembly, state: &AssemblyState) -> f64 {
    let p = &state.payload;
    let pay = &model.payload;
    let mut t = 0.5 * pay.mass * p.v.norm_squared() + 0.5 * p.omega.dot(&(pay.inertia * p.omega));
    let mut v = -pay.mass * GRAVITY * p.x.z;
    for (i, c) in model.carriers.iter().enumerate() {
        let cs = &state.carriers[i];
        let vehicle = state.vehicle_point(model, i);
        let q = &c.quadrotor;
        t += 0.5 * q.mass * vehicle.v.norm_squared() + 0.5 * cs.omega.dot(&(q.inertia * cs.omega));
        v -= q.mass * GRAVITY * vehicle.x.z;
        for ((pt, link), ls) in state
            .link_points(model, i)
            .iter()
            .zip(&c.cable)
            .zip(&cs.links)
        {
            t += 0.5 * link.mass * pt.v.norm_squared()
                + 0.5 * link.inertia * ls.q_dot().norm_squared();
            v -= link.mass * GRAVITY * pt.x.z;
        }
    }
    t + v
}

/// Power of thrust, moments and disturbances, W:
/// Σᵢ (−fᵢRᵢe₃ + Δ_xi)·ẋᵢ + (Mᵢ + Δ_Ri)·Ωᵢ. `inputs` are one per vehicle in model order
/// (missing ones count as zero).
pub fn assembly_input_power(
    model: &PayloadAssembly,
    state: &AssemblyState,
    inputs: &[Input],
    disturbance: &AssemblyDisturbance,
) -> f64 {
    let mut power = 0.0;
    for (i, (cs, u)) in state.carriers.iter().zip(inputs).enumerate() {
        let force: Vec3 = -cs.r.column(2) * u.f + disturbance.force(i);
        let v = state.vehicle_point(model, i).v;
        power += force.dot(&v) + (u.moment + disturbance.moment(i)).dot(&cs.omega);
    }
    power
}
