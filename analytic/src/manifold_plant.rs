//! What both analytic plants are around their vector field — the Ch. 2–3
//! [`AnalyticPlant`](crate::AnalyticPlant) and the Ch. 4
//! [`AssemblyAnalyticPlant`](crate::assembly::AssemblyAnalyticPlant): the state on its
//! configuration manifold, advanced by RKMK4 with the inputs held over `substeps` steps
//! of each control step (zero-order hold, DESIGN.md §4), the work of the inputs and
//! disturbances summed over the steps (so that E − W is conserved to the method's
//! order), and the checks that a step stayed finite and on the manifold.
//!
//! What differs between the two is the state space ([`PlantState`]: its rates, its
//! maps, how far it is from its manifold) and what the plant checks and keeps around
//! this core (its model and disturbance, and the assembly's restore of the state when a
//! step fails).

use slung_geometry::{Mat3, Vec3};
use slung_models::System;
use slung_plant::{check_step, Input, LinkState, PlantError, RigidBodyState};

use crate::rkmk4::{LieGroupState, Rkmk4};

/// Tolerance on the initial state's distance from the manifold.
pub(crate) const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// Largest distance from the manifold accepted after a step before the run is declared
/// diverged (the integrator keeps it at round-off, ~1e-15).
pub(crate) const MANIFOLD_DRIFT_LIMIT: f64 = 1e-6;

/// A state space an analytic plant simulates: RKMK4-integrable, with the measures its
/// checks need.
pub(crate) trait PlantState: LieGroupState {
    /// True when every number is finite.
    fn all_finite(&self) -> bool;

    /// The largest distance from the manifold: ‖RᵀR − I‖ of every rotation and
    /// |‖q‖ − 1| of every link direction.
    fn manifold_drift(&self) -> f64;

    /// Every component taken into `screen` (vectors, rotations, directions).
    fn screen(&self, screen: &mut Screen);

    /// An evaluation's failure as the plant reports it.
    fn plant_error(e: Self::Error) -> PlantError;
}

/// The substep count of a plant's options, checked (≥ 1).
pub(crate) fn check_substeps(substeps: usize) -> Result<(), PlantError> {
    if substeps == 0 {
        return Err(PlantError::Input("substeps must be at least 1".into()));
    }
    Ok(())
}

/// The core of an analytic plant of state space `S`.
#[derive(Clone, Debug)]
pub(crate) struct ManifoldPlant<S: PlantState> {
    /// The model as the plant interface reports it (the field keeps its own copy).
    pub system: System,
    /// The vector field the state is integrated along.
    pub field: S::Field,
    integrator: Rkmk4<S>,
    /// The state now.
    pub state: S,
    /// RKMK4 steps per control step, ≥ 1 ([`check_substeps`]).
    substeps: usize,
    /// Work done by the inputs and disturbances since the start, J.
    pub work: f64,
}

impl<S: PlantState> ManifoldPlant<S> {
    /// A plant at `initial` (already checked against the model), at zero work.
    pub fn new(
        system: System,
        field: S::Field,
        integrator: Rkmk4<S>,
        initial: S,
        substeps: usize,
    ) -> Self {
        Self {
            system,
            field,
            integrator,
            state: initial,
            substeps,
            work: 0.0,
        }
    }

    /// The arguments of [`Plant::step`](slung_plant::Plant::step) checked as every plant
    /// checks them.
    pub fn check_step(&self, inputs: &[Input], dt: f64) -> Result<(), PlantError> {
        check_step(&self.system, self.state.time(), inputs, dt)
    }

    /// Advances by `dt` with `input` held: `substeps` RKMK4 steps of dt/substeps, the
    /// time then set to exactly t₀ + dt; fails when the state or the work became
    /// non-finite or the state left the manifold by more than [`MANIFOLD_DRIFT_LIMIT`].
    /// On failure the state and the work are those the failing step reached.
    pub fn advance(&mut self, input: &S::Input, dt: f64) -> Result<(), PlantError> {
        let t0 = self.state.time();
        let h = dt / self.substeps as f64;
        for _ in 0..self.substeps {
            self.work += self
                .integrator
                .step(&mut self.field, &mut self.state, input, h)
                .map_err(S::plant_error)?;
        }
        // Land exactly on t₀ + dt whatever the substep round-off.
        self.state.set_time(t0 + dt);
        self.check_reached()
    }

    /// [`advance`](Self::advance), but on failure the state and the work are those before
    /// the call. With one substep the state before it is kept by the stepper
    /// ([`Rkmk4::undo_step`]), so a step copies no state; with more, `backup` holds it.
    pub fn advance_or_restore(
        &mut self,
        input: &S::Input,
        dt: f64,
        backup: &mut S,
    ) -> Result<(), PlantError> {
        let work = self.work;
        if self.substeps > 1 {
            backup.clone_from(&self.state);
            let result = self.advance(input, dt);
            if result.is_err() {
                std::mem::swap(&mut self.state, backup);
                self.work = work;
            }
            return result;
        }
        let t0 = self.state.time();
        // A failed evaluation leaves the state untouched (`Rkmk4::step`).
        self.work += self
            .integrator
            .step(&mut self.field, &mut self.state, input, dt)
            .map_err(S::plant_error)?;
        self.state.set_time(t0 + dt);
        let result = self.check_reached();
        if result.is_err() {
            self.integrator.undo_step(&mut self.state);
            self.work = work;
        }
        result
    }

    /// The checks of a state a step reached: the screen, then the exact checks only when
    /// the screen did not pass.
    fn check_reached(&self) -> Result<(), PlantError> {
        let t = self.state.time();
        let mut screen = Screen::default();
        self.state.screen(&mut screen);
        if screen.passed(t + self.work) {
            return Ok(());
        }
        if !self.state.all_finite() || !self.work.is_finite() {
            return Err(PlantError::Diverged {
                t,
                what: "a state component became NaN or infinite".into(),
            });
        }
        let drift = self.state.manifold_drift();
        if drift.is_nan() || drift > MANIFOLD_DRIFT_LIMIT {
            return Err(PlantError::Diverged {
                t,
                what: format!("the state left the manifold by {drift:.3e}"),
            });
        }
        Ok(())
    }
}

/// A cheap one-pass test of a state after a step that passes only when the exact checks
/// of [`ManifoldPlant::advance`] (every number finite, [`PlantState::manifold_drift`] ≤
/// [`MANIFOLD_DRIFT_LIMIT`]) would pass too; when it does not pass, the exact checks
/// decide, so the plants' behaviour is theirs. Why: the exact checks, a branch per number
/// and the full product RᵀR per rotation, were ≈ 1.8k of a Ch. 4 box step's 44.3k
/// instructions (callgrind); this is ≈ 0.8k.
///
/// * The vectors are summed: a sum is finite when every term is (a finite sum of huge
///   terms can overflow to infinity, which only sends the state to the exact checks);
///   the harness's check of every state it reads, `slung_plant`'s `finite.rs`, is that
///   sum alone.
/// * A rotation's ‖RᵀR − I‖² from the six distinct entries of the symmetric RᵀR (the
///   columns' dot products), and a direction's ‖q‖², are compared with bounds a little
///   inside the limit (1 − 1e-2 of it), far wider than the rounding that separates these
///   sums from `ManifoldDrift`'s; a NaN fails every comparison, so a rotation or a
///   direction with a non-finite entry does not pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Screen {
    sum: Vec3,
    within: bool,
}

impl Default for Screen {
    fn default() -> Self {
        Self {
            sum: Vec3::zeros(),
            within: true,
        }
    }
}

/// The screen's limit on ‖RᵀR − I‖ and |‖q‖ − 1|, inside [`MANIFOLD_DRIFT_LIMIT`].
const SCREEN_LIMIT: f64 = 0.99 * MANIFOLD_DRIFT_LIMIT;

impl Screen {
    /// A vector (or any three numbers) taken in.
    #[inline]
    pub fn vector(&mut self, v: &Vec3) {
        self.sum += v;
    }

    /// A rotation taken in: ‖RᵀR − I‖² = Σᵢ (cᵢ·cᵢ − 1)² + 2 Σ_{i<j} (cᵢ·cⱼ)² over its
    /// columns cᵢ.
    #[inline]
    pub fn rotation(&mut self, r: &Mat3) {
        let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
        let diagonal = (c0.norm_squared() - 1.0).powi(2)
            + (c1.norm_squared() - 1.0).powi(2)
            + (c2.norm_squared() - 1.0).powi(2);
        let off = c0.dot(&c1).powi(2) + c0.dot(&c2).powi(2) + c1.dot(&c2).powi(2);
        self.within &= diagonal + 2.0 * off <= SCREEN_LIMIT * SCREEN_LIMIT;
    }

    /// A rigid body taken in: x, v and Ω as vectors, R as a rotation.
    #[inline]
    pub fn body(&mut self, b: &RigidBodyState) {
        self.vector(&b.x);
        self.vector(&b.v);
        self.vector(&b.omega);
        self.rotation(&b.r);
    }

    /// Links taken in: each ω as a vector, each q as a direction.
    #[inline]
    pub fn links(&mut self, links: &[LinkState]) {
        for l in links {
            self.vector(&l.omega);
            self.direction(&l.q);
        }
    }

    /// A unit direction taken in: (1 − L)² ≤ ‖q‖² ≤ (1 + L)².
    #[inline]
    pub fn direction(&mut self, q: &Vec3) {
        const SQUARED_NORMS: std::ops::RangeInclusive<f64> = (1.0 - SCREEN_LIMIT)
            * (1.0 - SCREEN_LIMIT)
            ..=(1.0 + SCREEN_LIMIT) * (1.0 + SCREEN_LIMIT);
        self.within &= SQUARED_NORMS.contains(&q.norm_squared());
    }

    /// True when everything taken in, and `also` (the time and the work, summed), passed.
    pub fn passed(&self, also: f64) -> bool {
        self.within && (self.sum.x + self.sum.y + self.sum.z + also).is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use slung_geometry::{exp_so3, orthogonality_error, unit_norm_error, ManifoldDrift};

    /// A rotation pushed off SO(3) by `e` (a symmetric stretch), and a direction of norm
    /// 1 + `d`.
    fn off_manifold(
        axis: [f64; 3],
        stretch: [f64; 3],
        e: f64,
        dir: [f64; 3],
        d: f64,
    ) -> (Mat3, Vec3) {
        let r = exp_so3(&Vec3::from(axis));
        let s = Vec3::from(stretch);
        let r = r * (Mat3::identity() + (s * s.transpose()) * e);
        let q = Vec3::from(dir);
        let q = if q.norm() > 1e-3 {
            q.normalize()
        } else {
            Vec3::z()
        };
        (r, q * (1.0 + d))
    }

    proptest! {
        /// The screen's defining property: whenever it passes, the exact checks pass.
        #[test]
        fn a_passing_screen_means_the_exact_checks_pass(
            axis in prop::array::uniform3(-3.0f64..3.0),
            stretch in prop::array::uniform3(-1.0f64..1.0),
            e_exp in -16.0f64..-4.0,
            dir in prop::array::uniform3(-1.0f64..1.0),
            d_exp in -16.0f64..-4.0,
            signs in (any::<bool>(), any::<bool>()),
        ) {
            let e = 10f64.powf(e_exp) * if signs.0 { 1.0 } else { -1.0 };
            let d = 10f64.powf(d_exp) * if signs.1 { 1.0 } else { -1.0 };
            let (r, q) = off_manifold(axis, stretch, e, dir, d);
            let mut screen = Screen::default();
            screen.rotation(&r);
            screen.direction(&q);
            let mut drift = ManifoldDrift::default();
            drift.rotation(&r);
            drift.direction(&q);
            let exact = orthogonality_error(&r).max(unit_norm_error(&q));
            prop_assert_eq!(drift.value(), exact);
            if screen.passed(0.0) {
                prop_assert!(exact <= MANIFOLD_DRIFT_LIMIT, "screen passed at {exact:e}");
            }
            // And it is not a screen that never passes: well inside the limit, it passes.
            if exact < 0.5 * MANIFOLD_DRIFT_LIMIT {
                prop_assert!(screen.passed(0.0), "screen failed at {exact:e}");
            }
        }
    }

    #[test]
    fn a_non_finite_number_anywhere_fails_the_screen() {
        let (r, q) = off_manifold([0.3, -0.2, 0.1], [0.0; 3], 0.0, [0.0, 0.6, -0.8], 0.0);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..9 {
                let mut rb = r;
                rb[k] = bad;
                let mut s = Screen::default();
                s.rotation(&rb);
                assert!(!s.passed(0.0), "rotation entry {k} = {bad}");
            }
            for k in 0..3 {
                let mut qb = q;
                qb[k] = bad;
                let mut s = Screen::default();
                s.direction(&qb);
                assert!(!s.passed(0.0), "direction entry {k} = {bad}");
                let mut v = Vec3::new(1.0, -2.0, 3.0);
                v[k] = bad;
                let mut s = Screen::default();
                s.vector(&v);
                assert!(!s.passed(0.0), "vector entry {k} = {bad}");
            }
            let mut s = Screen::default();
            s.rotation(&r);
            assert!(!s.passed(bad), "time or work = {bad}");
        }
        let mut s = Screen::default();
        s.rotation(&r);
        s.direction(&q);
        s.vector(&Vec3::new(1e308, 1e308, 1e308));
        s.vector(&Vec3::new(1e308, 1e308, 1e308));
        // Finite numbers whose sum overflows: the screen does not pass (the exact checks
        // then find them finite).
        assert!(!s.passed(0.0));
        let mut s = Screen::default();
        s.rotation(&r);
        s.direction(&q);
        assert!(s.passed(12.5));
    }
}
