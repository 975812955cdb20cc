//! The convergence study: the reference, the engine ladder, errors, orders, the
//! Richardson-extrapolated gap and the verdict.

use slung_plant::{Plant, PlantError};

use super::quantities::{compare, component_distance, components, quantity_names, Kind, Sample};
use super::sensitivity::{reference_sensitivity, Sensitivity};
use crate::run::{controller_for, simulate};
use crate::scenario::Scenario;
use crate::HarnessError;

/// Default engine ladder.
pub const DEFAULT_LADDER: [usize; 5] = [1, 2, 4, 8, 16];
/// Observed orders accepted: the expected order ± this.
pub const ORDER_SLACK: f64 = 0.4;
/// rapier's integrator is first order (symplectic Euler, DESIGN.md §4).
pub const ENGINE_ORDER: f64 = 1.0;
/// Sensitivity budget for the derived horizon, as a fraction of the position tolerance.
pub const HORIZON_BUDGET: f64 = 0.1;

/// Default position tolerance when the scenario gives none, m (for the horizon rule).
pub const DEFAULT_POSITION_TOLERANCE: f64 = 1e-5;

/// Tolerance floor of each kind: below it a difference is round-off, not behaviour.
pub fn floor(kind: Kind) -> f64 {
    match kind {
        Kind::Position => 1e-9,
        Kind::Angle => 1e-8,
        Kind::Velocity => 1e-8,
        Kind::Rate => 1e-7,
        Kind::Input => 1e-9,
    }
}

/// What to study.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// Engine substeps per control step, increasing.
    pub ladder: Vec<usize>,
    /// Compare up to this time (None: derived from the sensitivity).
    pub horizon: Option<f64>,
    /// Tolerances per kind given by the user (None: derived).
    pub position: Option<f64>,
    /// Angle tolerance, rad.
    pub angle: Option<f64>,
    /// Velocity tolerance, m/s.
    pub velocity: Option<f64>,
    /// Rate tolerance, rad/s.
    pub rate: Option<f64>,
    /// The convergence order the engine's integrator should show.
    pub expected_order: f64,
}

impl StudyOptions {
    /// The scenario's `[crossval]` options.
    pub fn from_scenario(s: &Scenario) -> Self {
        let c = &s.crossval;
        Self {
            ladder: c.ladder.clone().unwrap_or_else(|| DEFAULT_LADDER.to_vec()),
            horizon: c.horizon,
            position: c.position,
            angle: c.angle,
            velocity: c.velocity,
            rate: c.rate,
            expected_order: ENGINE_ORDER,
        }
    }

    fn given(&self, kind: Kind) -> Option<f64> {
        match kind {
            Kind::Position => self.position,
            Kind::Angle => self.angle,
            Kind::Velocity => self.velocity,
            Kind::Rate => self.rate,
            Kind::Input => None,
        }
    }
}

/// The result for one quantity at the horizon.
#[derive(Clone, Debug)]
pub struct QuantityResult {
    /// Name, e.g. "payload position".
    pub name: String,
    /// Kind (unit).
    pub kind: Kind,
    /// Error at the horizon, per rung.
    pub at_horizon: Vec<f64>,
    /// Max error over [0, horizon], per rung.
    pub max: Vec<f64>,
    /// RMS error over [0, horizon], per rung.
    pub rms: Vec<f64>,
    /// Observed order of each successive pair of rungs (at the horizon).
    pub orders: Vec<Option<f64>>,
    /// |Richardson extrapolation from the two finest rungs − reference| at the horizon.
    pub gap: f64,
    /// |extrapolation from the two finest − from the next two|: what the data can resolve.
    pub uncertainty: f64,
    /// The reference's own sensitivity at the horizon.
    pub sensitivity: f64,
    /// The tolerance applied to the gap.
    pub tolerance: f64,
    /// "scenario" or "derived".
    pub tolerance_source: &'static str,
    /// Passed both checks.
    pub pass: bool,
    /// Why not (or a note).
    pub note: String,
}

/// The whole study.
#[derive(Clone, Debug)]
pub struct Study {
    /// Scenario name.
    pub scenario: String,
    /// Engine substeps per rung.
    pub ladder: Vec<usize>,
    /// Engine step per rung, s.
    pub steps: Vec<f64>,
    /// Horizon, s, and how it was chosen.
    pub horizon: f64,
    /// Why this horizon.
    pub horizon_reason: String,
    /// Sample times up to the horizon.
    pub times: Vec<f64>,
    /// \[rung\]\[quantity\]\[sample\] errors against the reference.
    pub errors: Vec<Vec<Vec<f64>>>,
    /// Per quantity.
    pub quantities: Vec<QuantityResult>,
    /// The perturbations used for the sensitivity.
    pub perturbations: Vec<String>,
    /// Every quantity passed.
    pub pass: bool,
}

/// Samples of `scenario` on `plant`.
pub fn samples(scenario: &Scenario, plant: &mut dyn Plant) -> Result<Vec<Sample>, HarnessError> {
    let mut controller = controller_for(scenario);
    let mut out = Vec::new();
    simulate(scenario, plant, controller.as_mut(), false, |s, u| {
        out.push(Sample {
            state: s.clone(),
            input: *u,
        });
        Ok(())
    })?;
    Ok(out)
}

fn observed_order(coarse: f64, fine: f64, ratio: f64, floor: f64) -> Option<f64> {
    if coarse > floor && fine > floor {
        Some((coarse / fine).ln() / ratio.ln())
    } else {
        None
    }
}

/// Builds the engine plant of a scenario at a given substep count.
pub type EngineBuilder<'a> = &'a dyn Fn(&Scenario, usize) -> Result<Box<dyn Plant>, PlantError>;

/// Runs the study. `reference` simulates a scenario on the reference plant (the
/// analytic plant with the engine's link inertia modelled); `engine` builds the engine
/// plant of a scenario at a given substep count.
pub fn run_study(
    scenario: &Scenario,
    options: &StudyOptions,
    reference: &dyn Fn(&Scenario) -> Result<Vec<Sample>, PlantError>,
    engine: EngineBuilder<'_>,
) -> Result<Study, HarnessError> {
    let model = &scenario.model;
    let names = quantity_names(model);
    let nominal = reference(scenario)?;
    let sens: Sensitivity = reference_sensitivity(scenario, &nominal, reference)?;
    let times: Vec<f64> = nominal.iter().map(|s| s.state.t).collect();

    // The horizon.
    let payload_pos = names
        .iter()
        .rposition(|(_, k)| *k == Kind::Position)
        .unwrap_or(0);
    let (horizon_idx, horizon_reason) = match options.horizon {
        Some(h) => {
            let k = times
                .partition_point(|t| *t <= h + 1e-12)
                .saturating_sub(1)
                .max(1.min(times.len() - 1));
            (k, format!("given in the scenario ({h} s)"))
        }
        None => {
            let budget = HORIZON_BUDGET * options.position.unwrap_or(DEFAULT_POSITION_TOLERANCE);
            let k = sens
                .distance
                .iter()
                .position(|d| d[payload_pos] > budget)
                .map(|k| k.saturating_sub(1))
                .unwrap_or(times.len() - 1)
                .max(1.min(times.len() - 1));
            (
                k,
                format!(
                    "derived: the last sample where the reference's own sensitivity of `{}` \
                     stays ≤ {budget:.1e} m ({} of the position tolerance)",
                    names[payload_pos].0, HORIZON_BUDGET
                ),
            )
        }
    };
    let horizon = times[horizon_idx];

    // The engine ladder.
    let mut runs: Vec<Vec<Sample>> = Vec::new();
    for &k in &options.ladder {
        let mut plant = engine(scenario, k)?;
        runs.push(samples(scenario, plant.as_mut())?);
    }
    let steps: Vec<f64> = options
        .ladder
        .iter()
        .map(|&k| scenario.control_step / k as f64)
        .collect();

    let nq = names.len();
    let mut errors = vec![vec![vec![0.0; horizon_idx + 1]; nq]; runs.len()];
    let mut buf = Vec::new();
    for (r, run) in runs.iter().enumerate() {
        for k in 0..=horizon_idx {
            compare(model, &nominal[k], &run[k], &mut buf);
            for q in 0..nq {
                errors[r][q][k] = buf[q];
            }
        }
    }

    // Richardson extrapolation at the horizon from the finest pairs.
    let comps_ref = components(model, &nominal[horizon_idx]);
    let comps: Vec<Vec<Vec<f64>>> = runs
        .iter()
        .map(|r| components(model, &r[horizon_idx]))
        .collect();
    let nr = runs.len();
    let extrapolate = |fine: usize, coarse: usize, q: usize| -> Vec<f64> {
        // Order p: X* ≈ X_fine + (X_fine − X_coarse) / (ratio^p − 1).
        let ratio = options.ladder[fine] as f64 / options.ladder[coarse] as f64;
        let denom = ratio.powf(options.expected_order) - 1.0;
        comps[fine][q]
            .iter()
            .zip(&comps[coarse][q])
            .map(|(f, c)| f + (f - c) / denom)
            .collect()
    };

    let mut quantities = Vec::new();
    for (q, (name, kind)) in names.iter().enumerate() {
        let is_attitude = q == 1;
        let at_horizon: Vec<f64> = (0..nr).map(|r| errors[r][q][horizon_idx]).collect();
        let max: Vec<f64> = (0..nr)
            .map(|r| errors[r][q].iter().copied().fold(0.0, f64::max))
            .collect();
        let rms: Vec<f64> = (0..nr)
            .map(|r| {
                (errors[r][q].iter().map(|e| e * e).sum::<f64>() / errors[r][q].len() as f64).sqrt()
            })
            .collect();
        let fl = floor(*kind);
        let orders: Vec<Option<f64>> = (1..nr)
            .map(|r| {
                let ratio = options.ladder[r] as f64 / options.ladder[r - 1] as f64;
                observed_order(at_horizon[r - 1], at_horizon[r], ratio, 10.0 * fl)
            })
            .collect();
        let ext = extrapolate(nr - 1, nr - 2, q);
        let gap = component_distance(is_attitude, *kind, &ext, &comps_ref[q]);
        let uncertainty = if nr >= 3 {
            let ext2 = extrapolate(nr - 2, nr - 3, q);
            component_distance(is_attitude, *kind, &ext, &ext2)
        } else {
            f64::NAN
        };
        let sensitivity = sens.distance[horizon_idx][q];
        let (tolerance, tolerance_source) = match options.given(*kind) {
            Some(t) => (t, "scenario"),
            None => (
                (10.0 * sensitivity)
                    .max(if uncertainty.is_finite() {
                        3.0 * uncertainty
                    } else {
                        0.0
                    })
                    .max(fl),
                "derived",
            ),
        };
        let last_order = orders.last().copied().flatten();
        let mut notes = Vec::new();
        let order_ok = match last_order {
            Some(p) => {
                let (lo, hi) = (
                    options.expected_order - ORDER_SLACK,
                    options.expected_order + ORDER_SLACK,
                );
                let ok = p >= lo && p <= hi;
                if !ok {
                    notes.push(format!("observed order {p:.2} outside [{lo}, {hi}]"));
                }
                ok
            }
            None => {
                if at_horizon[nr - 1] <= 10.0 * fl {
                    notes.push("errors at round-off level".into());
                }
                true
            }
        };
        let gap_ok = gap <= tolerance;
        if !gap_ok {
            notes.push(format!("gap {gap:.3e} > tolerance {tolerance:.3e}"));
        }
        quantities.push(QuantityResult {
            name: name.clone(),
            kind: *kind,
            at_horizon,
            max,
            rms,
            orders,
            gap,
            uncertainty,
            sensitivity,
            tolerance,
            tolerance_source,
            pass: order_ok && gap_ok,
            note: notes.join("; "),
        });
    }
    let pass = quantities.iter().all(|q| q.pass);
    Ok(Study {
        scenario: scenario.name.clone(),
        ladder: options.ladder.clone(),
        steps,
        horizon,
        horizon_reason,
        times: times[..=horizon_idx].to_vec(),
        errors,
        quantities,
        perturbations: sens.perturbations,
        pass,
    })
}
