//! `slung plot DIR`: SVG plots of the run in DIR (trace.csv, and control.csv for a
//! closed loop) after the thesis' figure panels.

use std::path::PathBuf;

use clap::Args;

use crate::HarnessError;

/// Arguments of `slung plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A run directory written by `slung run`.
    pub dir: PathBuf,
    /// Where the SVG files go (default DIR/plots).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs it.
pub fn execute(a: PlotArgs) -> Result<(), HarnessError> {
    let written = crate::plot::plot_dir(&a.dir, a.out.as_deref())?;
    for p in &written {
        outln!("{}", p.display())?;
    }
    note!("wrote {} plots", written.len());
    Ok(())
}
