//! A Runge–Kutta–Munthe-Kaas method of order 4 (RKMK4) on
//! ℝ³ × ℝ³ × SO(3) × ℝ³ × (S² × ℝ³)ⁿ.
//!
//! Each step writes the new state as a group element acting on the old one,
//! R = R₀ exp(û_R), qᵢ = exp(û_qᵢ) qᵢ₀, the vector parts as sums, and integrates the
//! algebra coordinates u from 0 with the classical RK4 tableau, using the exact
//! dexp⁻¹ of so(3): u̇_R = dexp⁻¹_{−u_R}(Ω) (body, Ṙ = RΩ̂), u̇_qᵢ = dexp⁻¹_{u_qᵢ}(ωᵢ)
//! (inertial, q̇ᵢ = ω̂ᵢqᵢ). R and qᵢ are only ever multiplied by exponentials, so they stay
//! on SO(3) and S² to round-off; no local coordinates, no renormalisation. The local
//! error is O(h⁵), the global O(h⁴) (tested in `tests/`).
//!
//! ωᵢ is integrated in ℝ³; after each step it is projected on the tangent plane of the
//! new qᵢ (an O(h⁵) change, so the order is kept) so that qᵢ·ωᵢ = 0 holds to round-off.

use slung_geometry::{dexp_inv, exp_s2, exp_so3, project_tangent, Vec3};
use slung_plant::{Input, State};

use crate::{Rates, VectorField};

/// The RKMK4 stepper with its stage buffers (allocated once per plant).
#[derive(Clone, Debug)]
pub struct LieRk4 {
    k: [Rates; 4],
    rates: Rates,
    stage: State,
}

impl LieRk4 {
    /// A stepper for states with `n` links.
    pub fn new(template: &State) -> Self {
        let n = template.links.len();
        Self {
            k: std::array::from_fn(|_| Rates::with_links(n)),
            rates: Rates::with_links(n),
            stage: template.clone(),
        }
    }

    /// Advances `state` by `h` under `input`; returns the work done by the inputs and
    /// disturbances over the step (the integral of [`Rates::power`], same order).
    pub fn step(
        &mut self,
        field: &mut VectorField,
        state: &mut State,
        input: &Input,
        h: f64,
    ) -> f64 {
        let c = [0.0, 0.5, 0.5, 1.0];
        for s in 0..4 {
            // u of this stage: c[s]·h·k[s−1] (u = 0 for the first).
            self.stage.t = state.t + c[s] * h;
            if s == 0 {
                self.stage.clone_from(state);
                field.evaluate(&self.stage, input, &mut self.rates);
                copy_u_dot(&self.rates, None, &mut self.k[0]);
            } else {
                let (prev, rest) = self.k.split_at_mut(s);
                let kp = &prev[s - 1];
                let scale = c[s] * h;
                apply(state, kp, scale, &mut self.stage);
                self.stage.t = state.t + c[s] * h;
                field.evaluate(&self.stage, input, &mut self.rates);
                copy_u_dot(&self.rates, Some((kp, scale)), &mut rest[0]);
            }
        }
        // u = h/6 (k₁ + 2k₂ + 2k₃ + k₄), combined in place into k[0].
        let (k0, rest) = self.k.split_at_mut(1);
        let k0 = &mut k0[0];
        let (k1, k2, k3) = (&rest[0], &rest[1], &rest[2]);
        let comb = |a: Vec3, b: Vec3, c: Vec3, d: Vec3| (a + (b + c) * 2.0 + d) / 6.0;
        k0.x_dot = comb(k0.x_dot, k1.x_dot, k2.x_dot, k3.x_dot);
        k0.v_dot = comb(k0.v_dot, k1.v_dot, k2.v_dot, k3.v_dot);
        k0.r_generator = comb(
            k0.r_generator,
            k1.r_generator,
            k2.r_generator,
            k3.r_generator,
        );
        k0.omega_dot = comb(k0.omega_dot, k1.omega_dot, k2.omega_dot, k3.omega_dot);
        for i in 0..k0.q_generator.len() {
            k0.q_generator[i] = comb(
                k0.q_generator[i],
                k1.q_generator[i],
                k2.q_generator[i],
                k3.q_generator[i],
            );
            k0.link_omega_dot[i] = comb(
                k0.link_omega_dot[i],
                k1.link_omega_dot[i],
                k2.link_omega_dot[i],
                k3.link_omega_dot[i],
            );
        }
        let work = h * (k0.power + 2.0 * (k1.power + k2.power) + k3.power) / 6.0;
        let t_next = state.t + h;
        apply(state, k0, h, &mut self.stage);
        std::mem::swap(state, &mut self.stage);
        state.t = t_next;
        for l in &mut state.links {
            l.omega = project_tangent(&l.q, &l.omega);
        }
        work
    }
}

/// Writes into `out` the derivative of the algebra coordinates u at a stage whose
/// coordinates are `u = scale·k` (`None` for u = 0), given the rates at that stage.
fn copy_u_dot(r: &Rates, u: Option<(&Rates, f64)>, out: &mut Rates) {
    out.x_dot = r.x_dot;
    out.v_dot = r.v_dot;
    out.omega_dot = r.omega_dot;
    out.power = r.power;
    out.link_omega_dot.copy_from_slice(&r.link_omega_dot);
    match u {
        None => {
            out.r_generator = r.r_generator;
            out.q_generator.copy_from_slice(&r.q_generator);
        }
        Some((k, s)) => {
            out.r_generator = dexp_inv(&(-k.r_generator * s), &r.r_generator);
            for i in 0..out.q_generator.len() {
                out.q_generator[i] = dexp_inv(&(k.q_generator[i] * s), &r.q_generator[i]);
            }
        }
    }
}

/// `out` = the state reached from `base` by the algebra coordinates u = scale·k.
fn apply(base: &State, k: &Rates, scale: f64, out: &mut State) {
    out.t = base.t;
    out.body.x = base.body.x + k.x_dot * scale;
    out.body.v = base.body.v + k.v_dot * scale;
    out.body.r = base.body.r * exp_so3(&(k.r_generator * scale));
    out.body.omega = base.body.omega + k.omega_dot * scale;
    debug_assert_eq!(out.links.len(), base.links.len());
    for i in 0..base.links.len() {
        out.links[i].q = exp_s2(&(k.q_generator[i] * scale), &base.links[i].q);
        out.links[i].omega = base.links[i].omega + k.link_omega_dot[i] * scale;
    }
}
