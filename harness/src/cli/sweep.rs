//! `slung sweep SWEEP.toml --out DIR [--shard k/N] [--jobs N] [--keep-traces] [--resume]`
//! and `slung sweep merge DIR… --out DIR` (docs/sweeps.md).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::atomic_csv::TableFormat;
use crate::sweep::{self, Sweep, SweepOptions};
use crate::HarnessError;

/// Arguments of `slung sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge`: join shard folders.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep file (TOML).
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output folder: outcomes.csv, outcomes.parquet, sweep.json (created if missing).
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
    /// Run only shard k of N (1-based; a case's shard is a stable hash of its id).
    #[arg(long, value_parser = sweep::parse_shard, value_name = "k/N")]
    pub shard: Option<(usize, usize)>,
    /// Threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub keep: KeepTraces,
    /// Run only the cases whose rows are missing in DIR.
    #[arg(long)]
    pub resume: bool,
    /// Never draw a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `--keep-traces[=FORMAT]`, as `slung sweep` and `slung roa` take it.
#[derive(Debug, Args)]
pub struct KeepTraces {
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
}

/// The subcommands of `slung sweep`.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Join the outcome tables of shard folders; every case must appear exactly once.
    Merge(MergeArgs),
}

/// Arguments of `slung sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The merged folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs it.
pub fn execute(a: SweepArgs) -> Result<(), HarnessError> {
    if let Some(SweepCommand::Merge(m)) = a.command {
        let n = sweep::merge(&m.dirs, &m.out)?;
        note!(
            "merged {} folders: {n} cases into {}",
            m.dirs.len(),
            m.out.join(sweep::table::CSV_NAME).display()
        );
        return Ok(());
    }
    let path = a
        .sweep
        .ok_or_else(|| HarnessError::Other("give a sweep file".into()))?;
    let file = Sweep::load(&path)?;
    let options = SweepOptions {
        out: a.out,
        shard: a.shard,
        jobs: a.jobs,
        keep_traces: a.keep.keep_traces,
        resume: a.resume,
        progress: !a.quiet,
    };
    let s = sweep::run(&file, &options)?;
    note!(
        "{} cases ({} run now): {} converged, {} diverged, {} failed; {:.1} s, {:.0} cases/min; \
         {}",
        s.cases,
        s.ran,
        s.converged,
        s.diverged,
        s.failed,
        s.wall_seconds,
        s.cases_per_minute(),
        options.out.join(sweep::table::CSV_NAME).display()
    );
    Ok(())
}
