//! Flight modes (thesis §2.2–2.4): a complex manoeuvre is a sequence of attitude- and
//! position-controlled phases, each left when its switching condition holds.
//!
//! Semantics: the condition of the active phase is checked at the start of every control
//! step on the measured state and on the diagnostics that phase computes there; when it
//! holds, the next phase takes over for that same step (several phases can be passed in
//! one step). A time condition `AtTime(t_s)` holds for t ≥ t_s (to 1e-9 s), so with the
//! flip's t_s = 0.375 s the step starting at 0.375 s is already in position mode, matching
//! the thesis' "attitude for t ≤ 0.375, position for 0.375 < t ≤ 2".

use std::fmt;
use std::sync::Arc;

use slung_geometry::Vec3;
use slung_plant::State;

use crate::reference::{
    AttitudeReference, ConstantRateRotation, FixedHeading, HeadingReference, Hover,
    PositionReference,
};
use crate::Diagnostics;

/// How the thrust magnitude is chosen in attitude mode, which the attitude controller
/// itself leaves free (§2.2: "asymptotic tracking of the quadrotor attitude does not
/// require specification of the thrust magnitude").
#[derive(Clone, Debug)]
pub enum ThrustPolicy {
    /// A constant f, N.
    Constant(f64),
    /// The position-mode thrust of eq. `f`, f = −A·Re₃, toward this reference: the vehicle
    /// keeps pushing toward x_d with whatever component of thrust its attitude allows
    /// (negative when inverted: rotor saturation then cuts it). The adaptive estimate
    /// θ̄_x keeps adapting in this mode.
    Track(Arc<dyn PositionReference>),
}

/// One flight mode.
#[derive(Clone, Debug)]
pub enum FlightMode {
    /// Attitude tracking of (R_d, Ω_d) with eqs. `aM`, `eI`.
    Attitude {
        /// R_d(t).
        reference: Arc<dyn AttitudeReference>,
        /// The thrust magnitude.
        thrust: ThrustPolicy,
    },
    /// Position tracking with eqs. `Rd3`, `f`, `M`, `adaptivelawx`.
    Position {
        /// x_d(t).
        reference: Arc<dyn PositionReference>,
        /// b₁d(t).
        heading: Arc<dyn HeadingReference>,
    },
}

/// A user condition on (measured state, diagnostics of the active phase).
pub type ConditionFn = Arc<dyn Fn(&State, &Diagnostics) -> bool + Send + Sync>;

/// When a phase ends.
#[derive(Clone)]
pub enum SwitchCondition {
    /// At time t ≥ t_s, s.
    AtTime(f64),
    /// When Ψ < the value.
    AttitudeErrorBelow(f64),
    /// When ‖e_x‖ < the value, m (needs a position reference in the phase).
    PositionErrorBelow(f64),
    /// Any other condition.
    Custom(ConditionFn),
}

impl fmt::Debug for SwitchCondition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::AtTime(t) => write!(f, "AtTime({t})"),
            Self::AttitudeErrorBelow(p) => write!(f, "AttitudeErrorBelow({p})"),
            Self::PositionErrorBelow(e) => write!(f, "PositionErrorBelow({e})"),
            Self::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl SwitchCondition {
    /// True when the condition holds.
    pub fn holds(&self, state: &State, diag: &Diagnostics) -> bool {
        match self {
            Self::AtTime(ts) => state.t >= ts - 1e-9,
            Self::AttitudeErrorBelow(p) => diag.attitude.psi < *p,
            Self::PositionErrorBelow(e) => diag.e_x.is_some_and(|ex| ex.norm() < *e),
            Self::Custom(f) => f(state, diag),
        }
    }
}

/// A mode and the condition that ends it (`None`: it never ends).
#[derive(Clone, Debug)]
pub struct Phase {
    /// The mode.
    pub mode: FlightMode,
    /// When it ends.
    pub until: Option<SwitchCondition>,
}

/// The sequence of phases of a manoeuvre.
#[derive(Clone, Debug)]
pub struct FlightPlan {
    phases: Vec<Phase>,
}

impl FlightPlan {
    /// A plan from phases (at least one; only the last may have no end condition).
    pub fn new(phases: Vec<Phase>) -> Result<Self, String> {
        if phases.is_empty() {
            return Err("a flight plan needs at least one phase".into());
        }
        if let Some(i) = phases[..phases.len() - 1]
            .iter()
            .position(|p| p.until.is_none())
        {
            return Err(format!(
                "phase {} never ends, so the phases after it are unreachable",
                i + 1
            ));
        }
        Ok(Self { phases })
    }

    /// One mode for all time.
    pub fn single(mode: FlightMode) -> Self {
        Self {
            phases: vec![Phase { mode, until: None }],
        }
    }

    /// Hover at `x_d` with heading b₁d = `b1d` for all time.
    pub fn hover(x_d: Vec3, b1d: Vec3) -> Self {
        Self::single(FlightMode::Position {
            reference: Arc::new(Hover { x: x_d }),
            heading: Arc::new(FixedHeading(b1d)),
        })
    }

    /// The flip of thesis §2.5: attitude mode on R_d(t) = exp(4πt ê_r) until 0.375 s,
    /// then position mode with x_d = 0, b₁d = e₁. In attitude mode the thrust follows
    /// eq. `f` toward x_d = 0 ([`ThrustPolicy::Track`]); the thesis does not say which
    /// thrust it used (docs/controllers.md §3.1).
    pub fn thesis_flip() -> Self {
        let hover: Arc<dyn PositionReference> = Arc::new(Hover { x: Vec3::zeros() });
        Self {
            phases: vec![
                Phase {
                    mode: FlightMode::Attitude {
                        reference: Arc::new(ConstantRateRotation::thesis_flip()),
                        thrust: ThrustPolicy::Track(hover.clone()),
                    },
                    until: Some(SwitchCondition::AtTime(0.375)),
                },
                Phase {
                    mode: FlightMode::Position {
                        reference: hover,
                        heading: Arc::new(FixedHeading(Vec3::x())),
                    },
                    until: None,
                },
            ],
        }
    }

    /// The phases.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }
}
