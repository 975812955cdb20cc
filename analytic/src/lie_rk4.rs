//! The RKMK4 of [`crate::rkmk4`] on the Ch. 3 state ℝ³ × ℝ³ × SO(3) × ℝ³ × (S² × ℝ³)ⁿ:
//! R = R₀ exp(û_R), qᵢ = exp(û_qᵢ) qᵢ₀, with the exponentials of
//! `small_angle`: their Taylor series at the small arguments of an RK stage, equal to the
//! closed forms of `slung_geometry` to an ulp (why: libm's sin, cos and tan were 15 % of a
//! Ch. 3 step by callgrind, and a fifth of an assembly step).

use std::convert::Infallible;

use slung_geometry::Vec3;
use slung_plant::{Input, LinkState, State};

use crate::rkmk4::{LieGroupState, Rkmk4};
use crate::small_angle::Series;
use crate::{Rates, VectorField};

/// The RKMK4 stepper with its stage buffers (allocated once per plant).
#[derive(Clone, Debug)]
pub struct LieRk4(Rkmk4<State>);

impl LieRk4 {
    /// A stepper for states with as many links as `template`.
    pub fn new(template: &State) -> Self {
        Self(stepper(template))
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

/// The RKMK4 stepper of states with as many links as `template`.
pub(crate) fn stepper(template: &State) -> Rkmk4<State> {
    Rkmk4::new(template, Rates::with_links(template.links.len()), ())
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

    fn add_bracket(a: &Rates, coef: f64, out: &mut Rates) {
        out.add_bracket(a, coef);
    }

    fn apply(&self, k: &Rates, scale: f64, out: &mut State) {
        k.move_body::<Series>(&self.body, scale, &mut out.body);
        k.move_links::<Series>(0, &self.links, scale, &mut out.links);
    }

    fn parts(r: &Rates) -> impl Iterator<Item = &[Vec3]> {
        r.parts()
    }

    fn parts_mut(r: &mut Rates) -> impl Iterator<Item = &mut [Vec3]> {
        r.parts_mut()
    }

    fn power(r: &Rates) -> f64 {
        r.power
    }

    fn links_mut(&mut self) -> impl Iterator<Item = &mut LinkState> {
        self.links.iter_mut()
    }
}
