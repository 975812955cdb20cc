//! A full-rate run kept in memory — the trace rows and, for a closed loop, the
//! controller's diagnostics rows — for any scenario: for tests, golden summaries,
//! cross-validation and `slung check-gains`.

use slung_plant::Plant;

use crate::plants::PlantKind;
use crate::run::{simulate, RunOutcome};
use crate::{trace, HarnessError, Scenario};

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

    /// A trace column (`payload.x`) or, failing that, a diagnostics column (`Psi0`).
    pub fn series(&self, name: &str) -> Option<Vec<f64>> {
        self.trace_series(name)
            .or_else(|| self.control_series(name))
    }

    /// The sample times.
    pub fn times(&self) -> Vec<f64> {
        self.trace.iter().map(|r| r[0]).collect()
    }
}

/// Runs `scenario` on a fresh plant of `kind`, in memory.
pub fn run_recorded(scenario: &dyn Scenario, kind: PlantKind) -> Result<RecordedRun, HarnessError> {
    let mut plant = scenario.build_plant(kind)?;
    record_run(scenario, plant.as_mut())
}

/// Runs `scenario` on `plant` (at its initial state) under the scenario's controller,
/// in memory.
pub fn record_run(
    scenario: &dyn Scenario,
    plant: &mut dyn Plant,
) -> Result<RecordedRun, HarnessError> {
    let model = plant.model().clone();
    let mut controller = scenario.controller();
    let mut rows = Vec::new();
    let mut control = Vec::new();
    let mut buf = Vec::new();
    let outcome = simulate(
        &scenario.grid(),
        plant,
        controller.as_mut(),
        false,
        |s, u, c| {
            trace::row(&model, s, u, &mut buf);
            rows.push(buf.clone());
            if let Some(c) = c {
                control.push(c.to_vec());
            }
            Ok(())
        },
    )?;
    Ok(RecordedRun {
        trace_columns: trace::columns(&model),
        trace: rows,
        control_columns: controller.diagnostic_columns(),
        control,
        outcome,
    })
}
