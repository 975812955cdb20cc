//! `slung roa SWEEP.toml --out DIR [--jobs N] [--resume] [--quiet]` (docs/sweeps.md,
//! "Region of attraction"): a 2-D slice, its heat maps with the proved domain, and the
//! report; exit 1 when a case inside the proved domain did not converge.

use std::path::PathBuf;

use clap::Args;

use super::sweep::KeepTraces;
use super::Verdict;
use crate::roa;
use crate::sweep::{Sweep, SweepOptions};
use crate::HarnessError;

/// Arguments of `slung roa`.
#[derive(Debug, Args)]
pub struct RoaArgs {
    /// The sweep file (TOML) of exactly two grid dimensions.
    pub sweep: PathBuf,
    /// Output folder: the sweep's tables, roa-<plant>.svg, roa.md.
    #[arg(long, default_value = "out/roa")]
    pub out: PathBuf,
    /// Threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only the cases whose rows are missing in DIR (none after a merge: it draws).
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub keep: KeepTraces,
    /// Never draw a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs it.
pub fn execute(a: RoaArgs) -> Result<Verdict, HarnessError> {
    let file = Sweep::load(&a.sweep)?;
    let options = SweepOptions {
        out: a.out,
        shard: None,
        jobs: a.jobs,
        keep_traces: a.keep.keep_traces,
        resume: a.resume,
        progress: !a.quiet,
    };
    let s = roa::run(&file, &options)?;
    for m in &s.maps {
        note!("wrote {}", m.display());
    }
    note!(
        "{} cases ({} run now): {} converged, {} diverged, {} failed; {}",
        s.sweep.cases,
        s.sweep.ran,
        s.sweep.converged,
        s.sweep.diverged,
        s.sweep.failed,
        s.report.display()
    );
    if s.domain_drawn {
        note!(
            "{} cases inside the proved domain; {} (case, plant) did not converge{}",
            s.inside,
            s.violations.len(),
            if s.violations.is_empty() {
                ""
            } else {
                ": see the report (a bug or a counter-example to the thesis)"
            }
        );
    } else {
        note!("no proved domain on these axes (the report says why)");
    }
    Ok(Verdict::from(s.violations.is_empty()))
}
