//! The RKMK4 of [`crate::rkmk4`] on the assembly state SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}
//! (with the velocities in ℝ³): R₀ = R₀⁰ exp(û₀) and Rᵢ = Rᵢ⁰ exp(ûᵢ) are both
//! body-trivialised, q_ij = exp(û_ij) q_ij⁰. The exponentials and dexp⁻¹ are the series of
//! `small_angle` (why: libm's sin, cos and tan were a fifth of an assembly step), and an
//! evaluation can fail (a singular payload system).

use slung_geometry::Vec3;
use slung_plant::{AssemblyState, Input, LinkState, PlantError};

use super::accelerations::AssemblyField;
use super::prepared::Flat;
use super::small_angle::{
    dexp_inv_small as dexp_inv, exp_s2_small as exp_s2, exp_so3_small as exp_so3,
};
use crate::rkmk4::{LieGroupState, Rkmk4};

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
pub(crate) struct AssemblyLieRk4(Rkmk4<AssemblyState>);

impl AssemblyLieRk4 {
    pub fn new(field: &AssemblyField, template: &AssemblyState) -> Self {
        let n = field.prepared.model.carriers.len();
        let links = field.prepared.link_count();
        Self(Rkmk4::new(
            template,
            AssemblyRates::sized(n, links),
            Flat::sized(&field.prepared),
        ))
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
        self.0.step(field, state, inputs, h)
    }
}

impl LieGroupState for AssemblyState {
    type Rates = AssemblyRates;
    type Field = AssemblyField;
    /// The accelerations of one solve.
    type Scratch = Flat;
    type Input = [Input];
    type Error = PlantError;

    fn time(&self) -> f64 {
        self.t
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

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

    fn apply(&self, k: &AssemblyRates, scale: f64, out: &mut AssemblyState) {
        let (b, o) = (&self.payload, &mut out.payload);
        o.x = b.x + k.x_dot * scale;
        o.v = b.v + k.v_dot * scale;
        o.r = b.r * exp_so3(&(k.r_generator * scale));
        o.omega = b.omega + k.omega_dot * scale;
        let mut g = 0;
        for (i, (bc, oc)) in self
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

    fn components(r: &AssemblyRates) -> impl Iterator<Item = &Vec3> {
        [&r.x_dot, &r.v_dot, &r.r_generator, &r.omega_dot]
            .into_iter()
            .chain(&r.vehicle_r_generator)
            .chain(&r.vehicle_omega_dot)
            .chain(&r.q_generator)
            .chain(&r.link_omega_dot)
    }

    fn components_mut(r: &mut AssemblyRates) -> impl Iterator<Item = &mut Vec3> {
        [
            &mut r.x_dot,
            &mut r.v_dot,
            &mut r.r_generator,
            &mut r.omega_dot,
        ]
        .into_iter()
        .chain(&mut r.vehicle_r_generator)
        .chain(&mut r.vehicle_omega_dot)
        .chain(&mut r.q_generator)
        .chain(&mut r.link_omega_dot)
    }

    fn power(r: &AssemblyRates) -> f64 {
        r.power
    }

    fn links_mut(&mut self) -> impl Iterator<Item = &mut LinkState> {
        self.carriers.iter_mut().flat_map(|c| c.links.iter_mut())
    }
}
