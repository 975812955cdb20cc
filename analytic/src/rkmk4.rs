//! The Runge–Kutta–Munthe-Kaas method of order 4 (RKMK4) of both analytic plants, once
//! for every state space (docs/derivation-ch3.md §6; its use for the assembly,
//! docs/derivation-ch4.md §6).
//!
//! A step writes the new state as group elements acting on the old one — a rotation
//! R = R⁰ exp(û) (body generator, Ṙ = RΩ̂), a link direction q = exp(û) q⁰ (inertial
//! generator, q̇ = ω̂q) — and the vector parts as sums. The algebra coordinates u obey
//! u̇ = dexp⁻¹_u(ξ(exp(u)·y⁰)) from u = 0, and the classical RK4 tableau c = (0, ½, ½, 1)
//! is applied to that equation in the form of Munthe-Kaas with only the commutators its
//! order conditions need (Iserles, Munthe-Kaas, Nørsett & Zanna, *Lie-group methods*,
//! Acta Numerica 9, 2000; docs/derivation-ch3.md §6), with kᵢ = h ξᵢ the raw stage rates:
//!
//!   u₂ = ½k₁,  u₃ = ½k₂ − ⅛[k₁, k₂],  u₄ = k₃,
//!   u  = ⅙(k₁ + 2k₂ + 2k₃ + k₄) − 1⁄12 [k₁, k₄],
//!
//! where [a, b] = a × b for a link (left action) and −a × b for a body-trivialised
//! rotation. It is RKMK4 with dexp⁻¹ replaced by the terms that reach O(h⁴): two cross
//! products per component and step where the full dexp⁻¹ of each stage took six and a
//! series. Rotations and link directions are only ever multiplied by exponentials, so they
//! stay on SO(3) and S² to round-off with no local coordinates and no renormalisation; the
//! local error is O(h⁵), the global O(h⁴). The link rates ω are integrated in ℝ³ and,
//! after the step, projected on the tangent plane of the new q (an O(h⁵) change, so the
//! order is kept) so that q·ω = 0 holds to round-off. The work of the inputs and
//! disturbances is integrated with the same stages, so E − W is conserved to the method's
//! order.
//!
//! [`LieGroupState`] is what a state space supplies: its rates, how they move a state
//! (its own exponential maps), the brackets of its algebras and the rate evaluation;
//! [`Rkmk4`] is the rest, for all of them. [`So3Maps`] is the choice of exponentials (both
//! plants use the series of `small_angle`, exact to round-off at a stage's small angles);
//! the moves of one rotation and one link direction are written once on it.

use std::fmt::Debug;

use slung_geometry::{project_tangent, Mat3, Vec3};
use slung_plant::LinkState;

use crate::lanes::{Lanes, Mat3Lanes, Vec3Lanes};

/// 1/6, the weight of RK4's combination, multiplied: a division per component was a
/// visible share of the step (the divider is slow; 1/6 rounded costs at most an ulp).
const SIXTH: f64 = 1.0 / 6.0;

/// The maps of so(3) a state space is integrated with, and the RKMK4 moves built on them
/// (the same for every rotation and every link direction, whichever maps they use).
pub(crate) trait So3Maps {
    /// exp: so(3) → SO(3), u ↦ exp(û).
    fn exp_so3(u: &Vec3) -> Mat3;
    /// The action of exp(û) on a direction q ∈ S².
    fn exp_s2(u: &Vec3, q: &Vec3) -> Vec3;
    /// [`exp_s2`](Self::exp_s2) of two problems, one per lane, each lane the bits of its
    /// problem alone.
    fn exp_s2_lanes(u: &Vec3Lanes, q: &Vec3Lanes) -> Vec3Lanes;
    /// [`exp_so3`](Self::exp_so3) of two problems, one per lane.
    fn exp_so3_lanes(u: &Vec3Lanes) -> Mat3Lanes;

    /// A body-trivialised rotation moved by u = scale·k: R = R⁰ exp(û) (Ṙ = RΩ̂).
    #[inline]
    fn move_rotation(r: &Mat3, k: &Vec3, scale: f64) -> Mat3 {
        r * Self::exp_so3(&(k * scale))
    }

    /// A link direction moved by u = scale·k: q = exp(û) q⁰ (q̇ = ω̂q, inertial generator).
    #[inline]
    fn move_direction(q: &Vec3, k: &Vec3, scale: f64) -> Vec3 {
        Self::exp_s2(&(k * scale), q)
    }

    /// [`move_rotation`](Self::move_rotation) of two rotations, one per lane.
    #[inline]
    fn move_rotations(r: &Mat3Lanes, k: &Vec3Lanes, scale: f64) -> Mat3Lanes {
        r.mul(&Self::exp_so3_lanes(&k.scale(Lanes::splat(scale))))
    }

    /// [`move_direction`](Self::move_direction) of two links, one per lane.
    #[inline]
    fn move_directions(q: &Vec3Lanes, k: &Vec3Lanes, scale: f64) -> Vec3Lanes {
        Self::exp_s2_lanes(&k.scale(Lanes::splat(scale)), q)
    }
}

/// A state space the RKMK4 step can integrate.
pub(crate) trait LieGroupState: Clone {
    /// u̇ of every component (a rotation's or link's generator, a vector's derivative)
    /// and the power of the inputs and disturbances.
    type Rates: Clone + Debug;
    /// What the rates are evaluated with (the caller's vector field).
    type Field;
    /// Buffers the evaluation needs besides the rates, owned by the stepper.
    type Scratch: Clone + Debug;
    /// The inputs, held over the step.
    type Input: ?Sized;
    /// Why an evaluation can fail.
    type Error;

    fn time(&self) -> f64;
    fn set_time(&mut self, t: f64);

    /// The rates at `state` into `out` (every field written).
    fn evaluate(
        field: &mut Self::Field,
        scratch: &mut Self::Scratch,
        state: &Self,
        input: &Self::Input,
        out: &mut Self::Rates,
    ) -> Result<(), Self::Error>;

    /// `out` += coef·[a, out] for every rotation and link generator (the bracket of its
    /// algebra: [a, b] = a × b for a link, −a × b for a body-trivialised rotation), the
    /// vector parts and the power unchanged.
    fn add_bracket(a: &Self::Rates, coef: f64, out: &mut Self::Rates);

    /// `out` = the state reached from `self` by the algebra coordinates u = scale·k
    /// (every component but the time).
    fn apply(&self, k: &Self::Rates, scale: f64, out: &mut Self);

    /// Every vector component of the rates but the power, as a few slices in one fixed
    /// order (slices, so that the RK4 combination is a plain loop per slice); the two
    /// lists must agree.
    fn parts(r: &Self::Rates) -> impl Iterator<Item = &[Vec3]>;
    fn parts_mut(r: &mut Self::Rates) -> impl Iterator<Item = &mut [Vec3]>;

    /// The power of the inputs and disturbances, W.
    fn power(r: &Self::Rates) -> f64;

    /// Every link, for the tangent projection after the step.
    fn links_mut(&mut self) -> impl Iterator<Item = &mut LinkState>;
}

/// The RKMK4 stepper of one state space with its stage buffers (allocated once per
/// plant, so a step does not allocate).
#[derive(Clone, Debug)]
pub(crate) struct Rkmk4<S: LieGroupState> {
    k: [S::Rates; 4],
    /// u₃/(½h) = k₂ − (h/4)[k₁, k₂], the third stage's coordinates.
    u3: S::Rates,
    scratch: S::Scratch,
    stage: S,
}

impl<S: LieGroupState> Rkmk4<S> {
    /// A stepper for states shaped like `template`, with `rates` sized for them.
    pub fn new(template: &S, rates: S::Rates, scratch: S::Scratch) -> Self {
        Self {
            k: std::array::from_fn(|_| rates.clone()),
            u3: rates.clone(),
            scratch,
            stage: template.clone(),
        }
    }

    /// Puts back the state the last step started from (`state` must be the state that
    /// step returned, and no other step may have run since): a step builds the new state
    /// in its stage buffer and swaps it with the old one, so the old one is still there.
    pub fn undo_step(&mut self, state: &mut S) {
        std::mem::swap(state, &mut self.stage);
    }

    /// Advances `state` by `h` under `input`; returns the work of the inputs and
    /// disturbances over the step (their power integrated with the same stages). On an
    /// error `state` is untouched (only the stage buffer is written before the end).
    pub fn step(
        &mut self,
        field: &mut S::Field,
        state: &mut S,
        input: &S::Input,
        h: f64,
    ) -> Result<f64, S::Error> {
        let [k1, k2, k3, k4] = &mut self.k;
        let (t0, half) = (state.time(), 0.5 * h);
        // k₁ at u₁ = 0: the stage is the state itself.
        S::evaluate(field, &mut self.scratch, state, input, k1)?;
        // k₂ at u₂ = ½h k₁.
        state.apply(k1, half, &mut self.stage);
        self.stage.set_time(t0 + half);
        S::evaluate(field, &mut self.scratch, &self.stage, input, k2)?;
        // k₃ at u₃ = ½h (k₂ − (h/4)[k₁, k₂]).
        self.u3.clone_from(k2);
        S::add_bracket(k1, -0.25 * h, &mut self.u3);
        state.apply(&self.u3, half, &mut self.stage);
        self.stage.set_time(t0 + half);
        S::evaluate(field, &mut self.scratch, &self.stage, input, k3)?;
        // k₄ at u₄ = h k₃.
        state.apply(k3, h, &mut self.stage);
        self.stage.set_time(t0 + h);
        S::evaluate(field, &mut self.scratch, &self.stage, input, k4)?;
        // u = h/6 (k₁ + 2k₂ + 2k₃ + k₄ − (h/2)[k₁, k₄]): the bracket folded into k₄, then
        // the sum combined in place into k₁.
        S::add_bracket(k1, -0.5 * h, k4);
        // Component by component over each part's numbers (the vectors' own operations,
        // in their order), so that the loop runs two numbers per SSE2 instruction.
        for (((a, b), c), d) in S::parts_mut(k1)
            .zip(S::parts(k2))
            .zip(S::parts(k3))
            .zip(S::parts(k4))
        {
            let (a, b, c, d): (&mut [f64], &[f64], &[f64], &[f64]) = (
                bytemuck::cast_slice_mut(a),
                bytemuck::cast_slice(b),
                bytemuck::cast_slice(c),
                bytemuck::cast_slice(d),
            );
            for (((a, b), c), d) in a.iter_mut().zip(b).zip(c).zip(d) {
                *a = (*a + (*b + *c) * 2.0 + *d) * SIXTH;
            }
        }
        let (p1, p2, p3, p4) = (S::power(k1), S::power(k2), S::power(k3), S::power(k4));
        let work = h * (p1 + 2.0 * (p2 + p3) + p4) * SIXTH;
        let t_next = t0 + h;
        state.apply(k1, h, &mut self.stage);
        std::mem::swap(state, &mut self.stage);
        state.set_time(t_next);
        for l in state.links_mut() {
            l.omega = project_tangent(&l.q, &l.omega);
        }
        Ok(work)
    }
}
