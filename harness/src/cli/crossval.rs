//! `slung crossval SCENARIO`: the analytic plant against the engine at a ladder of step
//! sizes, with a verdict and a report.

use std::path::PathBuf;

use clap::Args;
use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_plant::PlantError;

use crate::crossval::{run_study, write_report, Sample, StudyOptions};
use crate::plants::{self, engine_equivalent_model, PlantKind};
use crate::scenario::Scenario;
use crate::summary::round;
use crate::HarnessError;

/// Arguments of `slung crossval`.
#[derive(Debug, Args)]
pub struct CrossvalArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Engine substeps per control step, increasing (default: the scenario's, else
    /// 1,2,4,8,16).
    #[arg(long, value_delimiter = ',')]
    pub ladder: Vec<usize>,
    /// Compare up to this time, s (default: the scenario's, else derived).
    #[arg(long)]
    pub horizon: Option<f64>,
    /// Where to write the report (crossval.md and SVG plots).
    #[arg(long, default_value = "out/crossval")]
    pub out: PathBuf,
}

/// The reference of a cross-validation: the analytic plant on the model the engine
/// actually simulates (its link inertia modelled), at four times the scenario's substeps
/// so that its own error is negligible against the engine's.
pub fn reference_samples(s: &Scenario) -> Result<Vec<Sample>, PlantError> {
    let model = engine_equivalent_model(&s.model, &s.rapier);
    let mut plant = AnalyticPlant::new(
        model,
        s.initial.clone(),
        s.disturbance(),
        AnalyticOptions {
            substeps: s.analytic.substeps * 4,
            solver: s.analytic.solver,
        },
    )?;
    crate::crossval::study_samples(s, &mut plant).map_err(|e| PlantError::Input(e.to_string()))
}

/// The engine of `s` at `k` substeps per control step.
pub fn engine_plant(s: &Scenario, k: usize) -> Result<Box<dyn slung_plant::Plant>, PlantError> {
    let mut s = s.clone();
    s.rapier.substeps = k;
    plants::build(PlantKind::Rapier, &s)
}

/// Runs it; `Ok(true)` when every quantity passes.
pub fn execute(a: CrossvalArgs) -> Result<bool, HarnessError> {
    let scenario = Scenario::load(&a.scenario)?;
    let mut opts = StudyOptions::from_scenario(&scenario);
    if !a.ladder.is_empty() {
        if a.ladder.len() < 2 || a.ladder.contains(&0) || a.ladder.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(HarnessError::Other(format!(
                "--ladder must list at least two increasing substep counts ≥ 1, got {:?}",
                a.ladder
            )));
        }
        opts.ladder = a.ladder.clone();
    }
    if let Some(h) = a.horizon {
        if !(h.is_finite() && h > 0.0) {
            return Err(HarnessError::Other(format!(
                "--horizon must be positive, got {h}"
            )));
        }
        opts.horizon = Some(h);
    }
    let study = run_study(&scenario, &opts, &reference_samples, &engine_plant)
        .map_err(|e| HarnessError::Other(format!("{}: {e}", a.scenario.display())))?;
    let report = write_report(&study, &a.out)?;
    println!(
        "{}: engine ladder {:?} against the analytic plant up to t = {} s",
        study.scenario,
        study.ladder,
        round(study.horizon)
    );
    for q in &study.quantities {
        println!(
            "  {:<28} gap {:>12} ≤ {:>12} ({}), order {:>6}  {}",
            q.name,
            round(q.gap),
            round(q.tolerance),
            q.tolerance_source,
            q.orders
                .last()
                .copied()
                .flatten()
                .map(|p| format!("{p:.2}"))
                .unwrap_or_else(|| "–".into()),
            if q.pass { "pass" } else { "FAIL" }
        );
    }
    println!(
        "{}; report: {}",
        if study.pass { "PASS" } else { "FAIL" },
        report.display()
    );
    Ok(study.pass)
}
