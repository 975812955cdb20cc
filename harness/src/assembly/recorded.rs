//! An assembly run kept in memory: trace and diagnostics rows, for tests, summaries and
//! `slung check-gains`.

use super::plant::build_plant;
use super::run::{control_columns, simulate, AssemblyRunOutcome};
use super::scenario::AssemblyScenario;
use super::trace;
use crate::plants::PlantKind;
use crate::HarnessError;

/// A full run in memory.
#[derive(Clone, Debug)]
pub struct RecordedAssemblyRun {
    /// Trace columns ([`trace::columns`]).
    pub trace_columns: Vec<String>,
    /// Trace rows.
    pub trace: Vec<Vec<f64>>,
    /// Diagnostics columns (empty for open loop).
    pub control_columns: Vec<String>,
    /// Diagnostics rows, one per trace row (empty for open loop).
    pub control: Vec<Vec<f64>>,
    /// The outcome.
    pub outcome: AssemblyRunOutcome,
}

impl RecordedAssemblyRun {
    /// A trace column (`payload.x`) or, failing that, a diagnostics column (`Psi0`).
    pub fn series(&self, name: &str) -> Option<Vec<f64>> {
        if let Some(j) = self.trace_columns.iter().position(|c| c == name) {
            return Some(self.trace.iter().map(|r| r[j]).collect());
        }
        let j = self.control_columns.iter().position(|c| c == name)?;
        Some(self.control.iter().map(|r| r[j]).collect())
    }

    /// The sample times.
    pub fn times(&self) -> Vec<f64> {
        self.trace.iter().map(|r| r[0]).collect()
    }
}

/// Runs `s` on a fresh plant of `kind`, in memory.
pub fn run_recorded(
    s: &AssemblyScenario,
    kind: PlantKind,
) -> Result<RecordedAssemblyRun, HarnessError> {
    let mut plant = build_plant(kind, s)?;
    let mut rows = Vec::new();
    let mut control = Vec::new();
    let mut buf = Vec::new();
    let outcome = simulate(s, plant.as_mut(), false, |st, u, c| {
        trace::row(&s.model, st, u, &mut buf);
        rows.push(buf.clone());
        if let Some(c) = c {
            control.push(c.to_vec());
        }
        Ok(())
    })?;
    Ok(RecordedAssemblyRun {
        trace_columns: trace::columns(&s.model),
        trace: rows,
        control_columns: control_columns(s).unwrap_or_default(),
        control,
        outcome,
    })
}
