//! Reading a trace CSV back (for `slung diff` and the cross-validation), with errors
//! that name the file, the row and the column.

use std::path::{Path, PathBuf};

use crate::HarnessError;

/// A trace in memory: column names and rows of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Where it was read from.
    pub path: PathBuf,
    /// Column names, in file order; the first is `t`.
    pub columns: Vec<String>,
    /// One vector per row, as many values as columns.
    pub rows: Vec<Vec<f64>>,
}

impl Trace {
    /// Reads and checks `path`: a header starting with `t`, unique column names, every
    /// cell a number, every row complete, times strictly increasing.
    pub fn read(path: &Path) -> Result<Self, HarnessError> {
        let file = std::fs::File::open(path).map_err(|e| {
            HarnessError::Other(format!("{}: cannot read the trace: {e}", path.display()))
        })?;
        Self::from_reader(file, path)
    }

    /// Reads and checks a trace from `reader` under the same rules as [`Trace::read`];
    /// `path` names it in errors. Any bytes give a trace or an error, never a panic
    /// (fuzzed: docs/reliability.md).
    pub fn from_reader(reader: impl std::io::Read, path: &Path) -> Result<Self, HarnessError> {
        let bad = |m: String| HarnessError::Other(format!("{}: {m}", path.display()));
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(reader);
        let columns: Vec<String> = rdr
            .headers()
            .map_err(|e| bad(format!("cannot read the header: {e}")))?
            .iter()
            .map(|s| s.trim().to_string())
            .collect();
        if columns.first().map(String::as_str) != Some("t") {
            return Err(bad(format!(
                "the first column must be `t`, found `{}`",
                columns.first().cloned().unwrap_or_default()
            )));
        }
        for (i, c) in columns.iter().enumerate() {
            if columns[..i].contains(c) {
                return Err(bad(format!("column `{c}` appears twice")));
            }
        }
        let mut rows = Vec::new();
        for (k, rec) in rdr.records().enumerate() {
            let line = k + 2;
            let rec = rec.map_err(|e| bad(format!("line {line}: {e}")))?;
            if rec.len() != columns.len() {
                return Err(bad(format!(
                    "line {line}: {} cells for {} columns",
                    rec.len(),
                    columns.len()
                )));
            }
            let mut row = Vec::with_capacity(rec.len());
            for (j, cell) in rec.iter().enumerate() {
                let v: f64 = cell.trim().parse().map_err(|_| {
                    bad(format!(
                        "line {line}, column `{}`: `{cell}` is not a number",
                        columns[j]
                    ))
                })?;
                row.push(v);
            }
            if let Some(prev) = rows.last().map(|r: &Vec<f64>| r[0]) {
                if row[0].partial_cmp(&prev) != Some(std::cmp::Ordering::Greater) {
                    return Err(bad(format!(
                        "line {line}: time {} does not increase (previous {prev})",
                        row[0]
                    )));
                }
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(bad("the trace has a header but no rows".into()));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            rows,
        })
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The sample times.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// Column `j` linearly interpolated at time `t` (inside the trace's span).
    pub fn interpolate(&self, j: usize, t: f64) -> f64 {
        let k = self.rows.partition_point(|r| r[0] < t);
        if k == 0 {
            return self.rows[0][j];
        }
        if k >= self.rows.len() {
            return self.rows[self.rows.len() - 1][j];
        }
        let (a, b) = (&self.rows[k - 1], &self.rows[k]);
        let s = (t - a[0]) / (b[0] - a[0]);
        a[j] + s * (b[j] - a[j])
    }
}
