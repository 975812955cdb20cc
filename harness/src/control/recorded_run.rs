//! A run that also records the controller's diagnostics (the rows of `control.csv`).

use slung_plant::{Input, Plant, State};

use crate::plants::{self, PlantKind};
use crate::run::{instrumented_controller_for, simulate, RunOutcome};
use crate::scenario::Scenario;
use crate::{trace, HarnessError};

/// Runs `scenario` on `plant` like [`simulate`]; `sample` also receives the controller's
/// diagnostics row of each sampled state (`None` for an open-loop scenario). Returns the
/// outcome and the diagnostics' column names (closed loop only).
pub fn simulate_with_control(
    scenario: &Scenario,
    plant: &mut dyn Plant,
    progress: bool,
    mut sample: impl FnMut(&State, &Input, Option<&[f64]>) -> Result<(), HarnessError>,
) -> Result<(RunOutcome, Option<Vec<String>>), HarnessError> {
    let Some(mut c) = instrumented_controller_for(scenario) else {
        let mut open = crate::run::controller_for(scenario);
        let o = simulate(scenario, plant, open.as_mut(), progress, |s, u| {
            sample(s, u, None)
        })?;
        return Ok((o, None));
    };
    let columns = c.columns();
    let tap = c.tap();
    let mut pending: Option<(State, Input)> = None;
    let name = c.name().to_string();
    let width = |row: &[f64]| {
        if row.len() == columns.len() {
            Ok(())
        } else {
            Err(HarnessError::Other(format!(
                "controller {}: a diagnostics row of {} values for {} columns",
                name,
                row.len(),
                columns.len()
            )))
        }
    };
    let outcome = simulate(scenario, plant, c.as_mut(), progress, |s, u| {
        match tap.at(s.t) {
            Some(row) => {
                width(&row.values)?;
                sample(s, u, Some(&row.values))
            }
            None => {
                // The end row: no step starts there (see `probe`).
                pending = Some((s.clone(), *u));
                Ok(())
            }
        }
    })?;
    if let Some((s, u)) = pending {
        let row = c.probe(&s)?;
        width(&row.values)?;
        sample(&s, &u, Some(&row.values))?;
    }
    Ok((outcome, Some(columns)))
}

/// A full-rate run in memory: the trace and, for a closed loop, the diagnostics.
#[derive(Clone, Debug)]
pub struct RecordedRun {
    /// Trace columns (`trace::columns`).
    pub trace_columns: Vec<String>,
    /// Trace rows.
    pub trace: Vec<Vec<f64>>,
    /// Diagnostics columns (empty for open loop).
    pub control_columns: Vec<String>,
    /// Diagnostics rows, one per trace row (empty for open loop).
    pub control: Vec<Vec<f64>>,
    /// The outcome.
    pub outcome: RunOutcome,
}

impl RecordedRun {
    /// The trace column `name` as a series.
    pub fn trace_series(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.trace_columns.iter().position(|c| c == name)?;
        Some(self.trace.iter().map(|r| r[j]).collect())
    }

    /// The diagnostics column `name` as a series.
    pub fn control_series(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.control_columns.iter().position(|c| c == name)?;
        Some(self.control.iter().map(|r| r[j]).collect())
    }

    /// The sample times.
    pub fn times(&self) -> Vec<f64> {
        self.trace.iter().map(|r| r[0]).collect()
    }
}

/// Runs `scenario` on a fresh plant of `kind`, in memory.
pub fn run_recorded(scenario: &Scenario, kind: PlantKind) -> Result<RecordedRun, HarnessError> {
    let mut plant = plants::build(kind, scenario)?;
    let model = scenario.model.clone();
    let mut rows = Vec::new();
    let mut control = Vec::new();
    let mut buf = Vec::new();
    let (outcome, cols) = simulate_with_control(scenario, plant.as_mut(), false, |s, u, c| {
        trace::row(&model, s, u, &mut buf);
        rows.push(buf.clone());
        if let Some(c) = c {
            control.push(c.to_vec());
        }
        Ok(())
    })?;
    Ok(RecordedRun {
        trace_columns: trace::columns(&scenario.model),
        trace: rows,
        control_columns: cols.unwrap_or_default(),
        control,
        outcome,
    })
}
