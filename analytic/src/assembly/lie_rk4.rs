//! RKMK4 on SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ} (with the velocities in ℝ³): the scheme of
//! the Ch. 3 plant (`crate::LieRk4`, docs/derivation-ch3.md §6) for the assembly state.
//!
//! A step writes R₀ = R₀⁰ exp(û₀), Rᵢ = Rᵢ⁰ exp(ûᵢ) (body generators, Ṙ = RΩ̂) and
//! q_ij = exp(û_ij) q_ij⁰ (inertial generators, q̇ = ω̂q), the vector parts as sums, and
//! integrates the algebra coordinates u from 0 with the classical RK4 tableau and the
//! exact dexp⁻¹ of so(3). Rotations and link directions are only ever multiplied by
//! exponentials, so they stay on SO(3) and S² to round-off. After the step each ω_ij is
//! projected on the tangent plane of the new q_ij (an O(h⁵) change), so q·ω = 0 holds to
//! round-off too.

use slung_geometry::{project_tangent, Vec3};
use slung_plant::{AssemblyState, Input, PlantError};

use super::accelerations::AssemblyField;
use super::prepared::Flat;
use super::small_angle::{
    dexp_inv_small as dexp_inv, exp_s2_small as exp_s2, exp_so3_small as exp_so3,
};

/// The rates of every state component, as the Lie-algebra generators that move it.
#[derive(Clone, Debug, Default)]
pub(crate) struct AssemblyRates {
    pub x_dot: Vec3,
    pub v_dot: Vec3,
    /// Ω₀ (body): the generator of Ṙ₀ = R₀Ω̂₀.
    pub r_generator: Vec3,
    pub omega_dot: Vec3,
    /// Ωᵢ (body) per vehicle.
    pub vehicle_r_generator: Vec<Vec3>,
    pub vehicle_omega_dot: Vec<Vec3>,
    /// Tangential part of ω_ij (inertial), flat over links.
    pub q_generator: Vec<Vec3>,
    pub link_omega_dot: Vec<Vec3>,
    /// Power of the inputs and disturbances, W.
    pub power: f64,
}

impl AssemblyRates {
    fn sized(vehicles: usize, links: usize) -> Self {
        Self {
            vehicle_r_generator: vec![Vec3::zeros(); vehicles],
            vehicle_omega_dot: vec![Vec3::zeros(); vehicles],
            q_generator: vec![Vec3::zeros(); links],
            link_omega_dot: vec![Vec3::zeros(); links],
            ..Default::default()
        }
    }
}

/// The stepper with its stage buffers (allocated once per plant).
#[derive(Clone, Debug)]
pub(crate) struct AssemblyLieRk4 {
    k: [AssemblyRates; 4],
    flat: Flat,
    stage: AssemblyState,
}

impl AssemblyLieRk4 {
    pub fn new(field: &AssemblyField, template: &AssemblyState) -> Self {
        let n = field.prepared.model.carriers.len();
        let links = field.prepared.link_count();
        Self {
            k: std::array::from_fn(|_| AssemblyRates::sized(n, links)),
            flat: Flat::sized(&field.prepared),
            stage: template.clone(),
        }
    }

    /// The rates at `state` into `out`.
    fn evaluate(
        field: &mut AssemblyField,
        flat: &mut Flat,
        state: &AssemblyState,
        inputs: &[Input],
        out: &mut AssemblyRates,
    ) -> Result<(), PlantError> {
        field.solve(state, inputs, flat)?;
        let p = &state.payload;
        out.x_dot = p.v;
        out.v_dot = flat.payload_acceleration;
        out.r_generator = p.omega;
        out.omega_dot = flat.payload_angular_acceleration;
        let model = &field.prepared.model;
        let d = &field.disturbance;
        let mut power = 0.0;
        let mut g = 0;
        for (i, c) in state.carriers.iter().enumerate() {
            out.vehicle_r_generator[i] = c.omega;
            out.vehicle_omega_dot[i] = flat.vehicle_angular_acceleration[i];
            // ẋᵢ = v₀ + R₀(Ω₀ × ρᵢ) − Σⱼ l_ij q̇_ij (eq. `xi`), for the power of Fᵢ.
            let mut v = p.v + p.r * p.omega.cross(&model.carriers[i].attachment);
            for l in &c.links {
                let tangent = l.omega - l.q * l.q.dot(&l.omega);
                out.q_generator[g] = tangent;
                out.link_omega_dot[g] = flat.link_omega_dot[g];
                v -= tangent.cross(&l.q) * field.prepared.length[g];
                g += 1;
            }
            let force = -c.r.column(2) * inputs[i].f + d.force(i);
            power += force.dot(&v) + (inputs[i].moment + d.moment(i)).dot(&c.omega);
        }
        out.power = power;
        Ok(())
    }

    /// Advances `state` by `h` under `inputs`; returns the work of the inputs and
    /// disturbances over the step (their power integrated with the same stages).
    pub fn step(
        &mut self,
        field: &mut AssemblyField,
        state: &mut AssemblyState,
        inputs: &[Input],
        h: f64,
    ) -> Result<f64, PlantError> {
        let c = [0.0, 0.5, 0.5, 1.0];
        for s in 0..4 {
            let (prev, rest) = self.k.split_at_mut(s);
            let out = &mut rest[0];
            if s == 0 {
                Self::evaluate(field, &mut self.flat, state, inputs, out)?;
            } else {
                let kp = &prev[s - 1];
                let scale = c[s] * h;
                apply(state, kp, scale, &mut self.stage);
                self.stage.t = state.t + scale;
                Self::evaluate(field, &mut self.flat, &self.stage, inputs, out)?;
                to_algebra(kp, scale, out);
            }
        }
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
        for i in 0..k0.vehicle_r_generator.len() {
            k0.vehicle_r_generator[i] = comb(
                k0.vehicle_r_generator[i],
                k1.vehicle_r_generator[i],
                k2.vehicle_r_generator[i],
                k3.vehicle_r_generator[i],
            );
            k0.vehicle_omega_dot[i] = comb(
                k0.vehicle_omega_dot[i],
                k1.vehicle_omega_dot[i],
                k2.vehicle_omega_dot[i],
                k3.vehicle_omega_dot[i],
            );
        }
        for g in 0..k0.q_generator.len() {
            k0.q_generator[g] = comb(
                k0.q_generator[g],
                k1.q_generator[g],
                k2.q_generator[g],
                k3.q_generator[g],
            );
            k0.link_omega_dot[g] = comb(
                k0.link_omega_dot[g],
                k1.link_omega_dot[g],
                k2.link_omega_dot[g],
                k3.link_omega_dot[g],
            );
        }
        let work = h * (k0.power + 2.0 * (k1.power + k2.power) + k3.power) / 6.0;
        let t_next = state.t + h;
        apply(state, k0, h, &mut self.stage);
        std::mem::swap(state, &mut self.stage);
        state.t = t_next;
        for c in &mut state.carriers {
            for l in &mut c.links {
                l.omega = project_tangent(&l.q, &l.omega);
            }
        }
        Ok(work)
    }
}

/// Turns the rates at a stage with algebra coordinates u = scale·k into u̇ in place:
/// u̇ = dexp⁻¹_{−u}(Ω) for the body-trivialised rotations, dexp⁻¹_u(ω) for the links.
fn to_algebra(k: &AssemblyRates, scale: f64, out: &mut AssemblyRates) {
    out.r_generator = dexp_inv(&(-k.r_generator * scale), &out.r_generator);
    for i in 0..out.vehicle_r_generator.len() {
        out.vehicle_r_generator[i] = dexp_inv(
            &(-k.vehicle_r_generator[i] * scale),
            &out.vehicle_r_generator[i],
        );
    }
    for g in 0..out.q_generator.len() {
        out.q_generator[g] = dexp_inv(&(k.q_generator[g] * scale), &out.q_generator[g]);
    }
}

/// `out` = the state reached from `base` by the algebra coordinates u = scale·k.
fn apply(base: &AssemblyState, k: &AssemblyRates, scale: f64, out: &mut AssemblyState) {
    out.t = base.t;
    let (b, o) = (&base.payload, &mut out.payload);
    o.x = b.x + k.x_dot * scale;
    o.v = b.v + k.v_dot * scale;
    o.r = b.r * exp_so3(&(k.r_generator * scale));
    o.omega = b.omega + k.omega_dot * scale;
    let mut g = 0;
    for (i, (bc, oc)) in base
        .carriers
        .iter()
        .zip(out.carriers.iter_mut())
        .enumerate()
    {
        oc.r = bc.r * exp_so3(&(k.vehicle_r_generator[i] * scale));
        oc.omega = bc.omega + k.vehicle_omega_dot[i] * scale;
        for (bl, ol) in bc.links.iter().zip(oc.links.iter_mut()) {
            ol.q = exp_s2(&(k.q_generator[g] * scale), &bl.q);
            ol.omega = bl.omega + k.link_omega_dot[g] * scale;
            g += 1;
        }
    }
}
