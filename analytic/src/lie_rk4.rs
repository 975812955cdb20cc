//! The RKMK4 of [`crate::rkmk4`] on the Ch. 3 state ℝ³ × ℝ³ × SO(3) × ℝ³ × (S² × ℝ³)ⁿ:
//! R = R₀ exp(û_R), qᵢ = exp(û_qᵢ) qᵢ₀, with the closed-form exponentials and dexp⁻¹ of
//! `slung_geometry` (this plant's accuracy reference; the assembly uses series instead).

use std::convert::Infallible;

use slung_geometry::{dexp_inv, exp_s2, exp_so3, Vec3};
use slung_plant::{Input, LinkState, State};

use crate::rkmk4::{LieGroupState, Rkmk4};
use crate::{Rates, VectorField};

/// The RKMK4 stepper with its stage buffers (allocated once per plant).
#[derive(Clone, Debug)]
pub struct LieRk4(Rkmk4<State>);

impl LieRk4 {
    /// A stepper for states with as many links as `template`.
    pub fn new(template: &State) -> Self {
        let rates = Rates::with_links(template.links.len());
        Self(Rkmk4::new(template, rates, ()))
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
        match self.0.step(field, state, input, h) {
            Ok(work) => work,
            Err(never) => match never {},
        }
    }
}

impl LieGroupState for State {
    type Rates = Rates;
    type Field = VectorField;
    type Scratch = ();
    type Input = Input;
    // The Ch. 3 field cannot fail; divergence is checked by the plant after the step.
    type Error = Infallible;

    fn time(&self) -> f64 {
        self.t
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    fn evaluate(
        field: &mut VectorField,
        _: &mut (),
        state: &State,
        input: &Input,
        out: &mut Rates,
    ) -> Result<(), Infallible> {
        field.evaluate(state, input, out);
        Ok(())
    }

    fn to_algebra(k: &Rates, scale: f64, out: &mut Rates) {
        out.r_generator = dexp_inv(&(-k.r_generator * scale), &out.r_generator);
        for i in 0..out.q_generator.len() {
            out.q_generator[i] = dexp_inv(&(k.q_generator[i] * scale), &out.q_generator[i]);
        }
    }

    fn apply(&self, k: &Rates, scale: f64, out: &mut State) {
        out.body.x = self.body.x + k.x_dot * scale;
        out.body.v = self.body.v + k.v_dot * scale;
        out.body.r = self.body.r * exp_so3(&(k.r_generator * scale));
        out.body.omega = self.body.omega + k.omega_dot * scale;
        debug_assert_eq!(out.links.len(), self.links.len());
        for i in 0..self.links.len() {
            out.links[i].q = exp_s2(&(k.q_generator[i] * scale), &self.links[i].q);
            out.links[i].omega = self.links[i].omega + k.link_omega_dot[i] * scale;
        }
    }

    fn components(r: &Rates) -> impl Iterator<Item = &Vec3> {
        [&r.x_dot, &r.v_dot, &r.r_generator, &r.omega_dot]
            .into_iter()
            .chain(&r.q_generator)
            .chain(&r.link_omega_dot)
    }

    fn components_mut(r: &mut Rates) -> impl Iterator<Item = &mut Vec3> {
        [
            &mut r.x_dot,
            &mut r.v_dot,
            &mut r.r_generator,
            &mut r.omega_dot,
        ]
        .into_iter()
        .chain(&mut r.q_generator)
        .chain(&mut r.link_omega_dot)
    }

    fn power(r: &Rates) -> f64 {
        r.power
    }

    fn links_mut(&mut self) -> impl Iterator<Item = &mut LinkState> {
        self.links.iter_mut()
    }
}
