//! Comparing two traces column by column (`slung diff`).

use crate::trace_read::Trace;
use crate::HarnessError;

/// Tolerances and selection of a diff.
#[derive(Clone, Debug)]
pub struct DiffOptions {
    /// Absolute tolerance.
    pub atol: f64,
    /// Relative tolerance (of the larger magnitude of the two values).
    pub rtol: f64,
    /// Only these columns (all common ones when empty).
    pub columns: Vec<String>,
    /// Interpolate B onto A's sample times when they differ (otherwise refuse).
    pub interpolate: bool,
}

/// The comparison of one column.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnDiff {
    /// Column name.
    pub name: String,
    /// Largest |a − b|.
    pub max_abs: f64,
    /// When it happens, s.
    pub t_max: f64,
    /// First time |a − b| > atol + rtol·max(|a|, |b|), if ever.
    pub first_exceeds: Option<f64>,
}

/// The comparison of two traces.
#[derive(Clone, Debug)]
pub struct TraceDiff {
    /// Per compared column, in A's order.
    pub columns: Vec<ColumnDiff>,
    /// Columns of A not in B.
    pub only_in_a: Vec<String>,
    /// Columns of B not in A.
    pub only_in_b: Vec<String>,
    /// Number of sample times compared.
    pub samples: usize,
    /// Set when the traces cover different time spans (a difference by itself).
    pub span_mismatch: Option<String>,
    /// Whether B was interpolated.
    pub interpolated: bool,
}

impl TraceDiff {
    /// The earliest tolerance violation: (time, column).
    pub fn first_divergence(&self) -> Option<(f64, &str)> {
        self.columns
            .iter()
            .filter_map(|c| c.first_exceeds.map(|t| (t, c.name.as_str())))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// True when the traces agree within tolerance on everything compared, cover the
    /// same span and have the same columns (or only the selected ones were compared).
    pub fn agrees(&self, selected: bool) -> bool {
        self.first_divergence().is_none()
            && self.span_mismatch.is_none()
            && (selected || (self.only_in_a.is_empty() && self.only_in_b.is_empty()))
    }
}

/// Relative tolerance under which two sample times are the same time.
pub const TIME_MATCH: f64 = 1e-9;

/// |a − b| as `slung diff` counts it: NaN on one side only is an infinite difference,
/// NaN on both sides agrees (0).
pub fn difference(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    if d.is_nan() {
        if a.is_nan() && b.is_nan() {
            0.0
        } else {
            f64::INFINITY
        }
    } else {
        d
    }
}

/// Compares `b` against `a`.
pub fn diff(a: &Trace, b: &Trace, o: &DiffOptions) -> Result<TraceDiff, HarnessError> {
    let err = |m: String| HarnessError::Other(m);
    let common: Vec<String> = a.columns[1..]
        .iter()
        .filter(|c| b.column(c).is_some())
        .cloned()
        .collect();
    let selected: Vec<String> = if o.columns.is_empty() {
        common.clone()
    } else {
        for c in &o.columns {
            let (ia, ib) = (a.column(c).is_some(), b.column(c).is_some());
            if !ia || !ib {
                let which = match (ia, ib) {
                    (false, false) => "either trace".to_string(),
                    (false, true) => a.path.display().to_string(),
                    _ => b.path.display().to_string(),
                };
                return Err(err(format!("--columns: `{c}` is not a column of {which}")));
            }
        }
        o.columns.clone()
    };
    let only_in_a = a.columns[1..]
        .iter()
        .filter(|c| b.column(c).is_none())
        .cloned()
        .collect();
    let only_in_b = b.columns[1..]
        .iter()
        .filter(|c| a.column(c).is_none())
        .cloned()
        .collect();

    let (ta, tb) = (a.times(), b.times());
    let same_grid_prefix = ta
        .iter()
        .zip(&tb)
        .all(|(x, y)| (x - y).abs() <= TIME_MATCH * (1.0 + x.abs()));
    let mut span_mismatch = None;
    let (times, interpolated): (Vec<f64>, bool) = if same_grid_prefix {
        if ta.len() != tb.len() {
            span_mismatch = Some(format!(
                "{} has {} rows (to t = {}), {} has {} rows (to t = {})",
                a.path.display(),
                ta.len(),
                ta[ta.len() - 1],
                b.path.display(),
                tb.len(),
                tb[tb.len() - 1]
            ));
        }
        (ta[..ta.len().min(tb.len())].to_vec(), false)
    } else if o.interpolate {
        let (lo, hi) = (tb[0], tb[tb.len() - 1]);
        let inside: Vec<f64> = ta
            .iter()
            .copied()
            .filter(|t| *t >= lo - TIME_MATCH && *t <= hi + TIME_MATCH)
            .collect();
        if inside.is_empty() {
            return Err(err(format!(
                "the traces share no time span: {} covers [{}, {}], {} covers [{lo}, {hi}]",
                a.path.display(),
                ta[0],
                ta[ta.len() - 1],
                b.path.display()
            )));
        }
        if (ta[0] - lo).abs() > TIME_MATCH || (ta[ta.len() - 1] - hi).abs() > TIME_MATCH {
            span_mismatch = Some(format!(
                "{} covers [{}, {}], {} covers [{lo}, {hi}]",
                a.path.display(),
                ta[0],
                ta[ta.len() - 1],
                b.path.display()
            ));
        }
        (inside, true)
    } else {
        let k = ta
            .iter()
            .zip(&tb)
            .position(|(x, y)| (x - y).abs() > TIME_MATCH * (1.0 + x.abs()))
            .unwrap_or(0);
        return Err(err(format!(
            "the traces are sampled at different times (row {}: t = {} in {}, t = {} in {}); \
             pass --interpolate to compare B linearly interpolated onto A's times",
            k + 1,
            ta[k],
            a.path.display(),
            tb[k],
            b.path.display()
        )));
    };

    let mut columns = Vec::new();
    for name in &selected {
        let (ja, jb) = (a.column(name).unwrap_or(0), b.column(name).unwrap_or(0));
        let mut cd = ColumnDiff {
            name: name.clone(),
            max_abs: 0.0,
            t_max: times[0],
            first_exceeds: None,
        };
        for (k, &t) in times.iter().enumerate() {
            let va = if interpolated {
                a.rows[a.rows.partition_point(|r| r[0] < t - TIME_MATCH)][ja]
            } else {
                a.rows[k][ja]
            };
            let vb = if interpolated {
                b.interpolate(jb, t)
            } else {
                b.rows[k][jb]
            };
            let d = difference(va, vb);
            if d > cd.max_abs {
                cd.max_abs = d;
                cd.t_max = t;
            }
            let tol = o.atol + o.rtol * va.abs().max(vb.abs());
            if cd.first_exceeds.is_none() && d > tol {
                cd.first_exceeds = Some(t);
            }
        }
        columns.push(cd);
    }
    Ok(TraceDiff {
        columns,
        only_in_a,
        only_in_b,
        samples: times.len(),
        span_mismatch,
        interpolated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn trace(cols: &[&str], rows: Vec<Vec<f64>>) -> Trace {
        Trace {
            path: PathBuf::from("mem.csv"),
            columns: cols.iter().map(|s| s.to_string()).collect(),
            rows,
        }
    }

    fn opts() -> DiffOptions {
        DiffOptions {
            atol: 1e-6,
            rtol: 0.0,
            columns: vec![],
            interpolate: false,
        }
    }

    #[test]
    fn finds_the_first_divergence() {
        let a = trace(
            &["t", "x", "y"],
            vec![
                vec![0.0, 1.0, 2.0],
                vec![1.0, 1.0, 2.0],
                vec![2.0, 1.0, 2.0],
            ],
        );
        let b = trace(
            &["t", "x", "y"],
            vec![
                vec![0.0, 1.0, 2.0],
                vec![1.0, 1.0, 2.1],
                vec![2.0, 1.5, 2.0],
            ],
        );
        let d = diff(&a, &b, &opts()).unwrap();
        assert_eq!(d.first_divergence(), Some((1.0, "y")));
        assert_eq!(d.columns[0].max_abs, 0.5);
        assert_eq!(d.columns[0].t_max, 2.0);
        assert!(!d.agrees(false));
    }

    #[test]
    fn interpolates_only_when_asked() {
        let a = trace(
            &["t", "x"],
            vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 2.0]],
        );
        let b = trace(&["t", "x"], vec![vec![0.0, 0.0], vec![2.0, 2.0]]);
        assert!(diff(&a, &b, &opts()).is_err());
        let d = diff(
            &a,
            &b,
            &DiffOptions {
                interpolate: true,
                ..opts()
            },
        )
        .unwrap();
        assert!(d.agrees(false), "{d:?}");
        assert_eq!(d.samples, 3);
    }

    #[test]
    fn reports_missing_columns_and_short_traces() {
        let a = trace(
            &["t", "x", "y"],
            vec![vec![0.0, 0.0, 0.0], vec![1.0, 1.0, 1.0]],
        );
        let b = trace(&["t", "x", "z"], vec![vec![0.0, 0.0, 0.0]]);
        let d = diff(&a, &b, &opts()).unwrap();
        assert_eq!(d.only_in_a, vec!["y"]);
        assert_eq!(d.only_in_b, vec!["z"]);
        assert!(d.span_mismatch.is_some());
        assert!(!d.agrees(false));
        let e = diff(
            &a,
            &b,
            &DiffOptions {
                columns: vec!["y".into()],
                ..opts()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("`y`"));
    }
}
