//! The convergence study: the reference, the engine ladder, errors, orders, the
//! Richardson-extrapolated gap and the verdict.

use slung_plant::PlantError;

use super::outcomes::{compare_outcomes, outcomes, OutcomeResult};
use super::quantities::{
    compare, component_distance, components, quantities as quantity_list, Kind, Layout, Sample,
};
use super::sensitivity::{sensitivity, Sensitivity};
use super::vehicle_subject::{EngineBuilder, VehicleSubject};
use crate::scenario::VehicleScenario;
use crate::HarnessError;

/// What a study compares: one system (a vehicle scenario, an assembly scenario), its
/// reference runs and its engine runs, all as [`Sample`]s in the order of its layout.
pub trait Subject {
    /// Scenario name.
    fn name(&self) -> String;
    /// The bodies and vehicles of its samples.
    fn layout(&self) -> Layout;
    /// The control step, s.
    fn control_step(&self) -> f64;
    /// The output step, s.
    fn output_step(&self) -> f64;
    /// The reference run.
    fn reference(&self) -> Result<Vec<Sample>, HarnessError>;
    /// The reference on copies perturbed far below what a comparison resolves, each with
    /// a label (DESIGN.md §5).
    fn perturbed_references(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError>;
    /// The engine at `substeps` per control step.
    fn engine(&self, substeps: usize) -> Result<Vec<Sample>, HarnessError>;
    /// The controller's diagnostics columns, for a closed loop.
    fn control_columns(&self) -> Option<Vec<String>>;
    /// True when the runs stop at the comparison horizon, before the scenario's end: the
    /// outcomes are then not the scenario's and are reported, not judged.
    fn truncated(&self) -> bool {
        false
    }
}

/// Default engine ladder.
pub const DEFAULT_LADDER: [usize; 5] = [1, 2, 4, 8, 16];
/// Observed orders accepted: the expected order ± this.
pub const ORDER_SLACK: f64 = 0.4;
/// rapier's integrator is first order (symplectic Euler, DESIGN.md §4).
pub const ENGINE_ORDER: f64 = 1.0;
/// Sensitivity budget for the derived horizon, as a fraction of the position tolerance.
pub const HORIZON_BUDGET: f64 = 0.1;

/// The final fraction of the horizon over which gaps, uncertainties and orders are
/// measured (maxima over [(1 − w) T, T]).
pub const HORIZON_WINDOW: f64 = 0.1;

/// The tolerance of each kind that the horizon rule budgets against when the scenario
/// gives none: 1e-5 m and m/s; 1e-4 rad (a direction error δ moves the end of a 0.1 m
/// link, the scale of the thesis cables, by 0.1 δ: 1e-4 rad is the 1e-5 m of the
/// positions); 1e-4 rad/s and for the input (only positions and angles set the horizon).
pub fn horizon_tolerance(kind: Kind) -> f64 {
    match kind {
        Kind::Position | Kind::Velocity => 1e-5,
        Kind::Angle | Kind::Rate | Kind::Input => 1e-4,
    }
}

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
    pub fn from_scenario(s: &VehicleScenario) -> Self {
        Self::from_crossval(&s.crossval)
    }

    /// Options from a `[crossval]` table.
    pub fn from_crossval(c: &crate::scenario::CrossvalOptions) -> Self {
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
    /// Max error over the final window, per rung.
    pub at_horizon: Vec<f64>,
    /// Max error over [0, horizon], per rung.
    pub max: Vec<f64>,
    /// RMS error over [0, horizon], per rung.
    pub rms: Vec<f64>,
    /// Observed order of each successive pair of rungs (of the max error over [0, horizon]).
    pub orders: Vec<Option<f64>>,
    /// The order the verdict uses: the least-squares slope over the three finest rungs
    /// (the finest pair's with fewer rungs).
    pub order: Option<f64>,
    /// max over the final window of |Richardson extrapolation from the two finest rungs −
    /// reference|.
    pub gap: f64,
    /// max over the final window of |extrapolation from the two finest − from the next two|:
    /// what the data can resolve.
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
    /// Start of the final window over which gaps and orders are measured, s.
    pub window_start: f64,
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
    /// The closed loop's outcomes on both plants (empty for an open loop).
    pub outcomes: Vec<OutcomeResult>,
    /// Every quantity and outcome passed.
    pub pass: bool,
}

fn observed_order(coarse: f64, fine: f64, ratio: f64, floor: f64) -> Option<f64> {
    if coarse > floor && fine > floor {
        Some((coarse / fine).ln() / ratio.ln())
    } else {
        None
    }
}

/// Runs the study of a vehicle scenario (see [`VehicleSubject`]).
pub fn run_study(
    scenario: &VehicleScenario,
    options: &StudyOptions,
    reference: &dyn Fn(&VehicleScenario) -> Result<Vec<Sample>, PlantError>,
    engine: EngineBuilder<'_>,
) -> Result<Study, HarnessError> {
    study(
        &VehicleSubject {
            scenario,
            reference,
            engine,
            truncated: false,
        },
        options,
    )
}

/// Runs the study of any subject.
pub fn study(subject: &dyn Subject, options: &StudyOptions) -> Result<Study, HarnessError> {
    let qs = quantity_list(&subject.layout());
    let names: Vec<(String, Kind)> = qs.iter().map(|q| (q.name.clone(), q.kind)).collect();
    let nominal = subject.reference()?;
    let perturbed = subject.perturbed_references()?;
    let sens: Sensitivity = sensitivity(&nominal, &perturbed, names.len());
    let times: Vec<f64> = nominal.iter().map(|s| s.t).collect();
    if times.len() < 2 {
        return Err(HarnessError::Other(format!(
            "{}: a cross-validation needs at least two output samples",
            subject.name()
        )));
    }

    // The horizon.
    let (horizon_idx, horizon_reason) = match options.horizon {
        Some(h) => {
            let k = times
                .partition_point(|t| *t <= h + 1e-12)
                .saturating_sub(1)
                .max(1.min(times.len() - 1));
            (k, format!("given ({h} s)"))
        }
        None => {
            // The first sample at which the reference's own sensitivity of any position or
            // angle exceeds its budget; the horizon is the sample before it. Rates are
            // left out: the stiff modes of a chain with tiny link inertia ring at high
            // frequency in ω while the configuration is still reproducible, and the gap
            // tolerance already allows 10 × the sensitivity of every quantity.
            let budget = |kind: Kind| {
                HORIZON_BUDGET
                    * options
                        .given(kind)
                        .unwrap_or_else(|| horizon_tolerance(kind))
            };
            let first = sens.distance.iter().enumerate().find_map(|(k, d)| {
                d.iter()
                    .zip(&names)
                    .position(|(x, (_, kind))| {
                        matches!(kind, Kind::Position | Kind::Angle) && *x > budget(*kind)
                    })
                    .map(|q| (k, q))
            });
            let k = first
                .map(|(k, _)| k.saturating_sub(1))
                .unwrap_or(times.len() - 1)
                .max(1.min(times.len() - 1));
            let reason = match first {
                Some((_, q)) => format!(
                    "derived: the last sample before the reference's own sensitivity of `{}` \
                     exceeds {:.1e} {} ({} of its tolerance)",
                    names[q].0,
                    budget(names[q].1),
                    names[q].1.unit(),
                    HORIZON_BUDGET
                ),
                None => format!(
                    "derived: the whole run (the reference's own sensitivity of every position and angle \
                     stays within {} of its tolerance)",
                    HORIZON_BUDGET
                ),
            };
            (k, reason)
        }
    };
    let horizon = times[horizon_idx];

    // The engine ladder.
    let mut runs: Vec<Vec<Sample>> = Vec::new();
    for &k in &options.ladder {
        let run = subject.engine(k)?;
        if run.len() != nominal.len() {
            return Err(HarnessError::Other(format!(
                "{}: the engine at {k} substeps gave {} samples, the reference {}",
                subject.name(),
                run.len(),
                nominal.len()
            )));
        }
        runs.push(run);
    }
    let steps: Vec<f64> = options
        .ladder
        .iter()
        .map(|&k| subject.control_step() / k as f64)
        .collect();

    let nq = names.len();
    let mut errors = vec![vec![vec![0.0; horizon_idx + 1]; nq]; runs.len()];

    let mut buf = Vec::new();
    for (r, run) in runs.iter().enumerate() {
        for k in 0..=horizon_idx {
            compare(&nominal[k], &run[k], &mut buf);
            for q in 0..nq {
                errors[r][q][k] = buf[q];
            }
        }
    }

    // Richardson extrapolation from the finest pairs over the final window
    // [(1 − HORIZON_WINDOW) T, T]: the gap and its uncertainty are maxima over it, like
    // the errors whose order is observed. At one instant an oscillating error can be near
    // a zero crossing and its Richardson estimate accidentally small or large; over all of
    // [0, T] a closed loop's saturation switching (a kink in the command, e.g. sat_σ of an
    // integral) puts O(1), non-converging spikes into rates and inputs at the switching
    // times, which say nothing about the plants.
    let window_start = times
        .partition_point(|t| *t < (1.0 - HORIZON_WINDOW) * times[horizon_idx] - 1e-12)
        .min(horizon_idx);
    let nr = runs.len();
    let nq_all = names.len();
    let ratio_pow = |fine: usize, coarse: usize| -> f64 {
        let ratio = options.ladder[fine] as f64 / options.ladder[coarse] as f64;
        ratio.powf(options.expected_order) - 1.0
    };
    // X* ≈ X_fine + (X_fine − X_coarse) / (ratio^p − 1).
    let extrapolate = |f: &[f64], c: &[f64], denom: f64| -> Vec<f64> {
        f.iter().zip(c).map(|(f, c)| f + (f - c) / denom).collect()
    };
    let mut gaps = vec![0.0_f64; nq_all];
    let mut uncertainties = vec![if nr >= 3 { 0.0 } else { f64::NAN }; nq_all];
    for k in window_start..=horizon_idx {
        let comps_ref = components(&nominal[k]);
        let c: Vec<Vec<Vec<f64>>> = (nr.saturating_sub(3)..nr)
            .map(|r| components(&runs[r][k]))
            .collect();
        let m = c.len();
        for (q, quantity) in qs.iter().enumerate() {
            let shape = quantity.shape;
            let ext = extrapolate(&c[m - 1][q], &c[m - 2][q], ratio_pow(nr - 1, nr - 2));
            gaps[q] = gaps[q].max(component_distance(shape, &ext, &comps_ref[q]));
            if m >= 3 {
                let ext2 = extrapolate(&c[m - 2][q], &c[m - 3][q], ratio_pow(nr - 2, nr - 3));
                uncertainties[q] = uncertainties[q].max(component_distance(shape, &ext, &ext2));
            }
        }
    }

    let mut quantities = Vec::new();
    for (q, (name, kind)) in names.iter().enumerate() {
        let max: Vec<f64> = (0..nr)
            .map(|r| errors[r][q].iter().copied().fold(0.0, f64::max))
            .collect();
        let rms: Vec<f64> = (0..nr)
            .map(|r| {
                (errors[r][q].iter().map(|e| e * e).sum::<f64>() / errors[r][q].len() as f64).sqrt()
            })
            .collect();
        let fl = floor(*kind);
        // Orders of the max error over the final window.
        let at_window: Vec<f64> = (0..nr)
            .map(|r| {
                errors[r][q][window_start..]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max)
            })
            .collect();
        let orders: Vec<Option<f64>> = (1..nr)
            .map(|r| {
                let ratio = options.ladder[r] as f64 / options.ladder[r - 1] as f64;
                observed_order(at_window[r - 1], at_window[r], ratio, 10.0 * fl)
            })
            .collect();
        let gap = gaps[q];
        let uncertainty = uncertainties[q];
        let sensitivity = sens.distance[window_start..=horizon_idx]
            .iter()
            .map(|d| d[q])
            .fold(0.0, f64::max);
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
        // The observed order on the finest rungs: the least-squares slope of ln e against
        // ln h over the three finest (one pair's ratio is noisy in a closed loop).
        let last_order = if nr >= 3 && at_window[nr - 3..].iter().all(|e| *e > 10.0 * fl) {
            let pts: Vec<(f64, f64)> = (nr - 3..nr)
                .map(|r| (steps[r].ln(), at_window[r].ln()))
                .collect();
            let mx = pts.iter().map(|p| p.0).sum::<f64>() / 3.0;
            let my = pts.iter().map(|p| p.1).sum::<f64>() / 3.0;
            let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
            let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
            Some(sxy / sxx)
        } else {
            orders.last().copied().flatten()
        };
        let mut notes = Vec::new();
        let order_ok = match last_order {
            // The input is the controller's output, a function of the state that may be
            // discontinuous (rotor saturation in the mixer, projections, mode switches):
            // it need not converge at the engine's order even when the state does. Its
            // order is reported, its gap checked.
            Some(_) if *kind == Kind::Input => true,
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
                if at_window[nr - 1] <= 10.0 * fl {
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
            at_horizon: at_window,
            max,
            rms,
            orders,
            order: last_order,
            gap,
            uncertainty,
            sensitivity,
            tolerance,
            tolerance_source,
            pass: order_ok && gap_ok,
            note: notes.join("; "),
        });
    }
    // The thesis' outcomes, for a closed loop.
    let outcomes = match subject.control_columns() {
        Some(cols) => {
            let reference = outcomes(&nominal, &cols);
            let rungs: Vec<_> = runs.iter().map(|r| outcomes(r, &cols)).collect();
            compare_outcomes(
                &reference,
                &rungs,
                &options.ladder,
                options.expected_order,
                subject.output_step(),
                horizon_idx + 1 == times.len() && !subject.truncated(),
            )
        }
        None => Vec::new(),
    };
    let pass = quantities.iter().all(|q| q.pass) && outcomes.iter().all(|o| o.pass);
    Ok(Study {
        scenario: subject.name(),
        ladder: options.ladder.clone(),
        steps,
        horizon,
        horizon_reason,
        window_start: times[window_start],
        times: times[..=horizon_idx].to_vec(),
        errors,
        quantities,
        perturbations: sens.perturbations,
        outcomes,
        pass,
    })
}
