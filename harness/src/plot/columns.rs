//! A run's columns as the series of a panel, for both sets of panels: the actual values
//! come from `trace.csv` (on its times), the desired values and the errors of the
//! controller from `control.csv` (on its times, which [`super::plot_dir`] checks are the
//! same). Column names are those of docs/trace-format.md.

use super::figure::{Series, Stroke};
use crate::trace_read::Trace;

/// The two traces of a run, with the times of each.
pub(super) struct Columns<'a> {
    trace: &'a Trace,
    control: Option<&'a Trace>,
    /// The times of `trace.csv`.
    pub t: Vec<f64>,
    /// The times of `control.csv` (none for an open loop).
    pub tc: Vec<f64>,
}

/// The values of column `name` of `tr`, when it has one.
fn column(tr: &Trace, name: &str) -> Option<Vec<f64>> {
    let j = tr.column(name)?;
    Some(tr.rows.iter().map(|r| r[j]).collect())
}

/// The bodies of `trace` that have a column `{body}{suffix}`, in column order: `.R11`
/// for the rigid bodies (the quadrotor, or the payload first), `.f` for the vehicles
/// with an input, `.qx` for the links.
pub(super) fn bodies<'a>(trace: &'a Trace, suffix: &'a str) -> impl Iterator<Item = String> + 'a {
    trace
        .columns
        .iter()
        .filter_map(move |c| c.strip_suffix(suffix).map(str::to_string))
}

/// The first rigid body of `trace` (its first `.R11` column): the quadrotor of a vehicle
/// trace, the payload of an assembly trace; `otherwise` when it has none.
pub(super) fn first_rigid_body(trace: &Trace, otherwise: &str) -> String {
    bodies(trace, ".R11")
        .next()
        .unwrap_or_else(|| otherwise.into())
}

impl<'a> Columns<'a> {
    pub fn new(trace: &'a Trace, control: Option<&'a Trace>) -> Self {
        Self {
            trace,
            control,
            t: trace.times(),
            tc: control.map(|c| c.times()).unwrap_or_default(),
        }
    }

    /// Column `name` of the trace.
    pub fn trace(&self, name: &str) -> Option<Vec<f64>> {
        column(self.trace, name)
    }

    /// Column `name` of the control trace.
    pub fn control(&self, name: &str) -> Option<Vec<f64>> {
        self.control.and_then(|c| column(c, name))
    }

    /// An actual value (solid), column `name` of the trace.
    pub fn actual(&self, label: impl Into<String>, name: &str, color: usize) -> Option<Series> {
        let y = self.trace(name)?;
        Some(Series::new(label, &self.t, &y, Stroke::Solid, color))
    }

    /// Column `name` of the control trace: a desired value (dashed, as the thesis draws
    /// them dotted) or an error (solid).
    pub fn controller(
        &self,
        label: impl Into<String>,
        name: &str,
        stroke: Stroke,
        color: usize,
    ) -> Option<Series> {
        let y = self.control(name)?;
        Some(Series::new(label, &self.tc, &y, stroke, color))
    }
}
