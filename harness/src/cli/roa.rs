//! `slung roa SWEEP.toml --out DIR [--jobs N] [--resume] [--quiet]` (docs/sweeps.md,
//! "Region of attraction"): a 2-D slice, its heat maps with the proved domain, and the
//! report; exit 1 when a case inside the proved domain did not converge.

use std::path::PathBuf;

use clap::Args;

use super::Verdict;
use crate::atomic_csv::TableFormat;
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
    /// Write every case's trace.csv (and control.csv) to DIR/traces/<case>/<plant>/;
    /// `--keep-traces=parquet` writes trace.parquet (and control.parquet) instead.
    #[arg(
        long,
        value_enum,
        value_name = "FORMAT",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = "csv"
    )]
    pub keep_traces: Option<TableFormat>,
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
        keep_traces: a.keep_traces,
        resume: a.resume,
        progress: !a.quiet,
    };
    let s = roa::run(&file, &options)?;
    for m in &s.maps {
        eprintln!("wrote {}", m.display());
    }
    eprintln!(
        "{} cases ({} run now): {} converged, {} diverged, {} failed; {}",
        s.sweep.cases,
        s.sweep.ran,
        s.sweep.converged,
        s.sweep.diverged,
        s.sweep.failed,
        s.report.display()
    );
    if s.domain_drawn {
        eprintln!(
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
        eprintln!("no proved domain on these axes (the report says why)");
    }
    Ok(Verdict::from(s.violations.is_empty()))
}
