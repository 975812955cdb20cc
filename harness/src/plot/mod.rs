//! SVG plots of a run directory (`slung plot DIR`, `slung run … --plots`): the panels of
//! the thesis figures drawn from `trace.csv` and, for a closed loop, `control.csv`.
//!
//! [`figures`] is the one entry from a run's traces to its figures, whichever kind of
//! system was run: [`vehicle_panels`] has the panels of Chs. 2–3 and 5 (one quadrotor with
//! its cable), [`assembly_panels`] those of §4.5 (n quadrotors carrying a payload), both
//! reading the run's columns through one `columns` module. [`figure`] says what is
//! drawn, [`render`] draws it with plotters.

pub mod assembly_panels;
mod columns;
pub mod figure;
pub mod render;
pub mod vehicle_panels;

use std::path::{Path, PathBuf};

use crate::trace_read::{table_in, Trace};
use crate::HarnessError;
use figure::Figure;

/// True when `trace` is an assembly trace (thesis Ch. 4): more than one vehicle input
/// column `*.f`, or one together with a payload body that has no input. A vehicle trace
/// has one rigid body, the quadrotor, and its input.
pub fn is_assembly_trace(trace: &Trace) -> bool {
    let inputs = columns::bodies(trace, ".f").count();
    let bodies = columns::bodies(trace, ".R11").count();
    inputs >= 1 && bodies > inputs
}

/// Every figure the columns of `trace` (and `control`, when given) allow: the §4.5
/// panels for an assembly trace, those of Chs. 2–3 and 5 for a vehicle trace.
pub fn figures(trace: &Trace, control: Option<&Trace>) -> Vec<Figure> {
    if is_assembly_trace(trace) {
        assembly_panels::figures(trace, control)
    } else {
        vehicle_panels::figures(trace, control)
    }
}

/// Reads `dir/trace.csv` or `dir/trace.parquet` (and the control trace when present)
/// and writes every figure to `out` (default `dir/plots`). Returns the files written.
pub fn plot_dir(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, HarnessError> {
    let Some(trace_path) = table_in(dir, "trace")? else {
        return Err(HarnessError::Other(format!(
            "{}: no trace.csv or trace.parquet here (write one with `slung run SCENARIO --out {}`)",
            dir.display(),
            dir.display()
        )));
    };
    let trace = Trace::read(&trace_path)?;
    let control = if let Some(control_path) = table_in(dir, "control")? {
        let c = Trace::read(&control_path)?;
        if c.rows.len() != trace.rows.len()
            || c.rows
                .iter()
                .zip(&trace.rows)
                .any(|(a, b)| (a[0] - b[0]).abs() > 1e-9)
        {
            return Err(HarnessError::Other(format!(
                "{}: its times are not those of {} (a control trace of another run?)",
                control_path.display(),
                trace_path.display()
            )));
        }
        Some(c)
    } else {
        None
    };
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| dir.join("plots"));
    std::fs::create_dir_all(&out).map_err(|source| HarnessError::Io {
        path: out.clone(),
        what: "cannot create the plot directory",
        source,
    })?;
    let mut written = Vec::new();
    for fig in figures(&trace, control.as_ref()) {
        let path = out.join(&fig.file);
        render::render(&fig, &path)
            .map_err(|e| HarnessError::Other(format!("{}: cannot draw: {e}", path.display())))?;
        written.push(path);
    }
    Ok(written)
}
