//! SVG plots of a run directory (`slung plot DIR`, `slung run … --plots`): the panels of
//! the thesis figures drawn from `trace.csv` and, for a closed loop, `control.csv`.
//!
//! [`figure`] says what is drawn, [`panels`] which figures a run has, [`render`] draws
//! them with plotters.

pub mod figure;
pub mod panels;
pub mod render;

use std::path::{Path, PathBuf};

use crate::trace_read::Trace;
use crate::HarnessError;

/// Reads `dir/trace.csv` (and `dir/control.csv` when present) and writes every figure to
/// `out` (default `dir/plots`). Returns the files written.
pub fn plot_dir(dir: &Path, out: Option<&Path>) -> Result<Vec<PathBuf>, HarnessError> {
    let trace_path = dir.join("trace.csv");
    if !trace_path.exists() {
        return Err(HarnessError::Other(format!(
            "{}: no trace.csv here (write one with `slung run SCENARIO --out {}`)",
            dir.display(),
            dir.display()
        )));
    }
    let trace = Trace::read(&trace_path)?;
    let control_path = dir.join("control.csv");
    let control = if control_path.exists() {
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
    // An assembly trace (thesis Ch. 4) gets the §4.5 panels.
    let figures = if crate::assembly::plot::is_assembly_trace(&trace) {
        crate::assembly::plot::figures(&trace, control.as_ref())
    } else {
        panels::figures(&trace, control.as_ref())
    };
    for fig in figures {
        let path = out.join(&fig.file);
        render::render(&fig, &path)
            .map_err(|e| HarnessError::Other(format!("{}: cannot draw: {e}", path.display())))?;
        written.push(path);
    }
    Ok(written)
}
