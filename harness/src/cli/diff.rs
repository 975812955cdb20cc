//! `slung diff A B`: column-by-column comparison of two traces.

use std::path::PathBuf;

use clap::Args;

use crate::trace_diff::{diff, DiffOptions};
use crate::trace_read::Trace;
use crate::HarnessError;

/// Arguments of `slung diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The reference trace.
    pub a: PathBuf,
    /// The trace compared with it.
    pub b: PathBuf,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 1e-9)]
    pub atol: f64,
    /// Relative tolerance (of the larger magnitude).
    #[arg(long, default_value_t = 0.0)]
    pub rtol: f64,
    /// Compare only these columns (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// When the sample times differ, interpolate B linearly onto A's times.
    #[arg(long)]
    pub interpolate: bool,
}

/// Prints the comparison; `Ok(true)` when the traces agree.
pub fn execute(a: DiffArgs) -> Result<bool, HarnessError> {
    for (name, v) in [("--atol", a.atol), ("--rtol", a.rtol)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(HarnessError::Other(format!(
                "{name} must be a finite non-negative number, got {v}"
            )));
        }
    }
    let ta = Trace::read(&a.a)?;
    let tb = Trace::read(&a.b)?;
    let d = diff(
        &ta,
        &tb,
        &DiffOptions {
            atol: a.atol,
            rtol: a.rtol,
            columns: a.columns.clone(),
            interpolate: a.interpolate,
        },
    )?;
    outln!(
        "comparing {} with {}: {} columns over {} samples{} (atol {:e}, rtol {:e})",
        a.b.display(),
        a.a.display(),
        d.columns.len(),
        d.samples,
        if d.interpolated {
            ", B interpolated onto A's times"
        } else {
            ""
        },
        a.atol,
        a.rtol
    )?;
    outln!(
        "{:<28} {:>14} {:>10} {:>16}",
        "column",
        "max |a-b|",
        "at t",
        "first exceeds"
    )?;
    for c in &d.columns {
        outln!(
            "{:<28} {:>14.6e} {:>10.4} {:>16}",
            c.name,
            c.max_abs,
            c.t_max,
            c.first_exceeds
                .map(|t| format!("{t:.4}"))
                .unwrap_or_else(|| "-".into())
        )?;
    }
    if !d.only_in_a.is_empty() {
        outln!("only in {}: {}", a.a.display(), d.only_in_a.join(", "))?;
    }
    if !d.only_in_b.is_empty() {
        outln!("only in {}: {}", a.b.display(), d.only_in_b.join(", "))?;
    }
    if let Some(m) = &d.span_mismatch {
        outln!("different spans: {m}")?;
    }
    match d.first_divergence() {
        Some((t, col)) => outln!("first divergence: t = {t} s in `{col}`")?,
        None => outln!("no column exceeds the tolerance")?,
    }
    let agrees = d.agrees(!a.columns.is_empty());
    outln!("{}", if agrees { "SAME" } else { "DIFFERENT" })?;
    Ok(agrees)
}
