//! The run directories a replay reads (`slung run … --out DIR`): `trace.csv` (through
//! [`crate::trace_read`]), `run.json` for the model, and `control.csv` for a closed
//! loop's x_d; each checked, with errors that name the file. Several runs are
//! overlaid only when they are runs of one model sampled on one grid.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::trace_diff::TIME_MATCH;
use crate::trace_read::{table_in, Trace};
use crate::HarnessError;

/// One run directory, read and checked.
#[derive(Clone, Debug)]
pub struct RunDir {
    /// The directory.
    pub dir: PathBuf,
    /// `trace.csv`.
    pub trace: Trace,
    /// `control.csv`, for a closed loop.
    pub control: Option<Trace>,
    /// `run.json`, parsed.
    pub record: Value,
    /// Where `run.json` is.
    pub record_path: PathBuf,
}

fn other(path: &Path, m: impl std::fmt::Display) -> HarnessError {
    HarnessError::Other(format!("{}: {m}", path.display()))
}

impl RunDir {
    /// Reads `dir`: its trace (every cell finite), its run record, its control trace if
    /// there is one (row for row with the trace).
    pub fn read(dir: &Path) -> Result<Self, HarnessError> {
        if !dir.is_dir() {
            return Err(other(
                dir,
                "not a run directory (give the DIR of `slung run … --out DIR`)",
            ));
        }
        let Some(trace_path) = table_in(dir, "trace")? else {
            let failed = ["csv", "parquet"]
                .map(|ext| dir.join(format!("trace.failed.{ext}")))
                .into_iter()
                .find(|p| p.is_file());
            return Err(other(
                &dir.join("trace.csv"),
                match failed {
                    Some(failed) => format!(
                        "no trace in this directory, only {} from a run that failed; a replay needs a complete trace",
                        failed.display()
                    ),
                    None => "no trace in this directory, neither trace.csv nor trace.parquet \
                             (write one with `slung run SCENARIO --out DIR`)"
                        .to_string(),
                },
            ));
        };
        let trace = Trace::read(&trace_path)?;
        let record_path = dir.join("run.json");
        let record_text =
            std::fs::read_to_string(&record_path).map_err(|source| HarnessError::Io {
                path: record_path.clone(),
                what: "cannot read the run record the replay takes the model from",
                source,
            })?;
        let control = match table_in(dir, "control")? {
            Some(control_path) => Some(Trace::read(&control_path)?),
            None => None,
        };
        Self::from_parts(dir, trace, &record_path, &record_text, control)
    }

    /// The checks of [`RunDir::read`] on what it read: every trace cell finite, the
    /// record JSON, the control trace row for row with the trace. Any input gives a run
    /// or an error, never a panic (fuzzed: docs/reliability.md).
    pub fn from_parts(
        dir: &Path,
        trace: Trace,
        record_path: &Path,
        record_text: &str,
        control: Option<Trace>,
    ) -> Result<Self, HarnessError> {
        let trace_path = &trace.path;
        for (k, row) in trace.rows.iter().enumerate() {
            if let Some(j) = row.iter().position(|v| !v.is_finite()) {
                return Err(other(
                    trace_path,
                    format_args!(
                        "line {}, column `{}`: {} — a replay needs a finite value in every cell of the trace",
                        k + 2,
                        trace.columns[j],
                        row[j]
                    ),
                ));
            }
        }
        let record: Value = serde_json::from_str(record_text)
            .map_err(|e| other(record_path, format_args!("not JSON: {e}")))?;
        if let Some(c) = &control {
            let same = c.rows.len() == trace.rows.len()
                && c.rows
                    .iter()
                    .zip(&trace.rows)
                    .all(|(a, b)| (a[0] - b[0]).abs() <= TIME_MATCH * (1.0 + b[0].abs()));
            if !same {
                return Err(other(
                    &c.path,
                    format_args!(
                        "{} rows that are not those of {} ({} rows): the two files are not of one run",
                        c.rows.len(),
                        trace_path.display(),
                        trace.rows.len()
                    ),
                ));
            }
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            trace,
            control,
            record,
            record_path: record_path.to_path_buf(),
        })
    }

    /// The plant that wrote it (`run.json`'s `plant`), or "run".
    pub fn plant(&self) -> &str {
        self.record
            .get("plant")
            .and_then(Value::as_str)
            .unwrap_or("run")
    }

    /// The model as recorded (`scenario.model`).
    pub fn model(&self) -> Option<&Value> {
        self.record.get("scenario").and_then(|s| s.get("model"))
    }

    /// The scenario's name, if recorded.
    pub fn scenario_name(&self) -> Option<&str> {
        self.record
            .get("scenario")
            .and_then(|s| s.get("name"))
            .and_then(Value::as_str)
    }
}

/// The first place where two JSON values differ, as a key path; keys present on one
/// side only are skipped (a record written by an older slung lacks newer keys).
pub fn first_difference(a: &Value, b: &Value, path: &str) -> Option<String> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => x.iter().find_map(|(k, va)| {
            y.get(k)
                .and_then(|vb| first_difference(va, vb, &format!("{path}.{k}")))
        }),
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                return Some(format!("{path} ({} vs {} entries)", x.len(), y.len()));
            }
            x.iter()
                .zip(y)
                .enumerate()
                .find_map(|(i, (va, vb))| first_difference(va, vb, &format!("{path}[{i}]")))
        }
        _ if a == b => None,
        _ => Some(format!("{path} ({a} vs {b})")),
    }
}

/// Checks that `other` can be overlaid on `first`: the same model (run.json's
/// `scenario.model`) and the same trace columns.
pub fn check_same_model(first: &RunDir, other_run: &RunDir) -> Result<(), HarnessError> {
    let (Some(a), Some(b)) = (first.model(), other_run.model()) else {
        let which = if first.model().is_none() {
            first
        } else {
            other_run
        };
        return Err(other(
            &which.record_path,
            "no `scenario.model`: not a run record of `slung run`",
        ));
    };
    if let Some(d) = first_difference(a, b, "scenario.model") {
        return Err(other(
            &other_run.record_path,
            format_args!(
                "a run of another model than {}: {d}; a replay overlays runs of one model only",
                first.record_path.display()
            ),
        ));
    }
    if first.trace.columns != other_run.trace.columns {
        let missing = first
            .trace
            .columns
            .iter()
            .find(|c| !other_run.trace.columns.contains(c))
            .or_else(|| {
                other_run
                    .trace
                    .columns
                    .iter()
                    .find(|c| !first.trace.columns.contains(c))
            });
        return Err(other(
            &other_run.trace.path,
            format_args!(
                "its columns are not those of {}{}; a replay overlays runs of one model only",
                first.trace.path.display(),
                missing
                    .map(|c| format!(" (`{c}` is in one only)"))
                    .unwrap_or_else(|| " (they are in another order)".into())
            ),
        ));
    }
    Ok(())
}
