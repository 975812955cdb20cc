//! The Runge–Kutta–Munthe-Kaas method of order 4 (RKMK4) of both analytic plants, once
//! for every state space (docs/derivation-ch3.md §6; its use for the assembly,
//! docs/derivation-ch4.md §6).
//!
//! A step writes the new state as group elements acting on the old one — a rotation
//! R = R⁰ exp(û) (body generator, Ṙ = RΩ̂), a link direction q = exp(û) q⁰ (inertial
//! generator, q̇ = ω̂q) — and the vector parts as sums, and integrates the algebra
//! coordinates u from 0 with the classical RK4 tableau c = (0, ½, ½, 1):
//!
//!   u̇ = dexp⁻¹_{−u}(Ω) for a rotation, u̇ = dexp⁻¹_u(ω) for a link,
//!
//! with the exact dexp⁻¹ of so(3), and u = h/6 (k₁ + 2k₂ + 2k₃ + k₄). Rotations and link
//! directions are only ever multiplied by exponentials, so they stay on SO(3) and S² to
//! round-off with no local coordinates and no renormalisation; the local error is O(h⁵),
//! the global O(h⁴). The link rates ω are integrated in ℝ³ and, after the step, projected
//! on the tangent plane of the new q (an O(h⁵) change, so the order is kept) so that
//! q·ω = 0 holds to round-off. The work of the inputs and disturbances is integrated with
//! the same stages, so E − W is conserved to the method's order.
//!
//! [`LieGroupState`] is what a state space supplies: its rates, how they move a state
//! (its own exponential maps), the dexp⁻¹ correction and the rate evaluation; [`Rkmk4`]
//! is the rest, for all of them. [`So3Maps`] is the choice of exponentials (both plants use
//! the series of `small_angle`, exact to round-off at a stage's small angles); the moves of one
//! rotation and one link direction are written once on it.

use std::fmt::Debug;

use slung_geometry::{project_tangent, Mat3, Vec3};
use slung_plant::LinkState;

/// The maps of so(3) a state space is integrated with, and the RKMK4 moves built on them
/// (the same for every rotation and every link direction, whichever maps they use).
pub(crate) trait So3Maps {
    /// exp: so(3) → SO(3), u ↦ exp(û).
    fn exp_so3(u: &Vec3) -> Mat3;
    /// The action of exp(û) on a direction q ∈ S².
    fn exp_s2(u: &Vec3, q: &Vec3) -> Vec3;
    /// dexp⁻¹_u(w).
    fn dexp_inv(u: &Vec3, w: &Vec3) -> Vec3;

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

    /// u̇ = dexp⁻¹_{−u}(Ω) of a body-trivialised rotation at u = scale·k, Ω its stage rate.
    #[inline]
    fn rotation_rate(k: &Vec3, scale: f64, omega: &Vec3) -> Vec3 {
        Self::dexp_inv(&(-k * scale), omega)
    }

    /// u̇ = dexp⁻¹_u(ω) of a link direction at u = scale·k, ω its stage rate.
    #[inline]
    fn direction_rate(k: &Vec3, scale: f64, omega: &Vec3) -> Vec3 {
        Self::dexp_inv(&(k * scale), omega)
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

    /// Turns `out`, the rates at the stage with algebra coordinates u = scale·k, into u̇
    /// in place: dexp⁻¹_{−u} for the rotations, dexp⁻¹_u for the links, the vector parts
    /// unchanged.
    fn to_algebra(k: &Self::Rates, scale: f64, out: &mut Self::Rates);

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
    scratch: S::Scratch,
    stage: S,
}

impl<S: LieGroupState> Rkmk4<S> {
    /// A stepper for states shaped like `template`, with `rates` sized for them.
    pub fn new(template: &S, rates: S::Rates, scratch: S::Scratch) -> Self {
        Self {
            k: std::array::from_fn(|_| rates.clone()),
            scratch,
            stage: template.clone(),
        }
    }

    /// Advances `state` by `h` under `input`; returns the work of the inputs and
    /// disturbances over the step (their power integrated with the same stages).
    pub fn step(
        &mut self,
        field: &mut S::Field,
        state: &mut S,
        input: &S::Input,
        h: f64,
    ) -> Result<f64, S::Error> {
        let c = [0.0, 0.5, 0.5, 1.0];
        for s in 0..4 {
            let (prev, rest) = self.k.split_at_mut(s);
            let out = &mut rest[0];
            if s == 0 {
                // u = 0: the stage is the state itself and dexp⁻¹₀ is the identity.
                S::evaluate(field, &mut self.scratch, state, input, out)?;
            } else {
                // u of this stage: c[s]·h·k[s−1].
                let kp = &prev[s - 1];
                let scale = c[s] * h;
                state.apply(kp, scale, &mut self.stage);
                self.stage.set_time(state.time() + scale);
                S::evaluate(field, &mut self.scratch, &self.stage, input, out)?;
                S::to_algebra(kp, scale, out);
            }
        }
        // u = h/6 (k₁ + 2k₂ + 2k₃ + k₄), combined in place into k[0].
        let (k0, rest) = self.k.split_at_mut(1);
        let k0 = &mut k0[0];
        let (k1, k2, k3) = (&rest[0], &rest[1], &rest[2]);
        for (((a, b), c), d) in S::parts_mut(k0)
            .zip(S::parts(k1))
            .zip(S::parts(k2))
            .zip(S::parts(k3))
        {
            for (((a, b), c), d) in a.iter_mut().zip(b).zip(c).zip(d) {
                *a = (*a + (*b + *c) * 2.0 + *d) / 6.0;
            }
        }
        let (p0, p1, p2, p3) = (S::power(k0), S::power(k1), S::power(k2), S::power(k3));
        let work = h * (p0 + 2.0 * (p1 + p2) + p3) / 6.0;
        let t_next = state.time() + h;
        state.apply(k0, h, &mut self.stage);
        std::mem::swap(state, &mut self.stage);
        state.set_time(t_next);
        for l in state.links_mut() {
            l.omega = project_tangent(&l.q, &l.omega);
        }
        Ok(work)
    }
}
