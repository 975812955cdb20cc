//! Sweeps (docs/sweeps.md): a base scenario run over grids and random draws of initial
//! conditions, model errors and disturbances, on one or both plants, each case judged
//! converged, diverged or failed, into one outcome table.
//!
//! * [`file`](mod@file): the sweep file and its checks;
//! * [`cases`]: case generation, ids, seeded draws and the shard of a case;
//! * [`case_apply`]: a case applied to the base scenario (vehicle or assembly);
//! * [`rotor_scale`]: the plant of a weaker (or stronger) vehicle;
//! * [`case_run`]: one case run on each plant and its outcome;
//! * [`table`]: the outcome table (CSV, Parquet) and the rows file kept while running.

pub mod case_apply;
pub mod case_run;
pub mod cases;
pub mod file;
pub mod rotor_scale;
pub mod table;

use std::collections::{BTreeMap, BTreeSet};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::atomic_csv::TableFormat;
use rayon::prelude::*;

pub use case_apply::{apply, AppliedCase, Base, BaseScenario};
pub use case_run::{CaseOutcome, PlantOutcome, Verdict};
pub use cases::{case_count, shard_of, Case};
pub use file::Sweep;

use crate::HarnessError;

/// The record of what a sweep folder holds, for `slung sweep merge`.
pub const MANIFEST_NAME: &str = "sweep.json";

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The output folder.
    pub out: PathBuf,
    /// `(k, N)`: run only shard k of N (1-based).
    pub shard: Option<(usize, usize)>,
    /// Threads (default: rayon's, one per core).
    pub jobs: Option<usize>,
    /// Write every case's traces to `out/traces/<case>/<plant>/`, in this format.
    pub keep_traces: Option<TableFormat>,
    /// Run only the cases whose rows are missing in `out`.
    pub resume: bool,
    /// Draw a progress bar (only when stderr is a terminal).
    pub progress: bool,
}

/// What a sweep did.
#[derive(Clone, Debug)]
pub struct SweepSummary {
    /// Cases of this shard (or of the whole sweep).
    pub cases: usize,
    /// Cases run now (the rest were already in the folder).
    pub ran: usize,
    /// Cases whose every plant converged.
    pub converged: usize,
    /// Cases with a plant that diverged (and none that failed).
    pub diverged: usize,
    /// Cases with a plant that failed.
    pub failed: usize,
    /// Wall time of the cases run now, s.
    pub wall_seconds: f64,
}

impl SweepSummary {
    /// Cases run per minute of wall time.
    pub fn cases_per_minute(&self) -> f64 {
        if self.wall_seconds > 0.0 {
            self.ran as f64 * 60.0 / self.wall_seconds
        } else {
            0.0
        }
    }
}

/// Parses `k/N` (1 ≤ k ≤ N).
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard {text}: expected k/N with 1 ≤ k ≤ N, e.g. 2/8");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> HarnessError {
    let path = path.to_path_buf();
    move |source| HarnessError::Io { path, what, source }
}

fn verdict_counts(rows: &[Vec<String>], header: &[String]) -> (usize, usize, usize) {
    let verdict_cols: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.ends_with("_verdict"))
        .map(|(i, _)| i)
        .collect();
    let (mut c, mut d, mut f) = (0, 0, 0);
    for r in rows {
        let vs: Vec<&str> = verdict_cols.iter().map(|&i| r[i].as_str()).collect();
        if vs.contains(&"failed") {
            f += 1;
        } else if vs.contains(&"diverged") {
            d += 1;
        } else {
            c += 1;
        }
    }
    (c, d, f)
}

/// Runs `sweep` as `options` say and writes its tables; the table holds the rows of
/// every case of the shard, those found in the folder (with `resume`) and those run.
pub fn run(sweep: &Sweep, options: &SweepOptions) -> Result<SweepSummary, HarnessError> {
    // `--jobs N` bounds every thread of the sweep, the gain design's too (its PBH test
    // runs on rayon's pool: docs/controllers.md §4.4), so the base is loaded in the pool.
    let pool = match options.jobs {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| HarnessError::Other(format!("--jobs {n}: {e}")))?,
        ),
        None => None,
    };
    let base = match &pool {
        Some(p) => p.install(|| Base::load(sweep))?,
        None => Base::load(sweep)?,
    };
    let all =
        cases::cases(sweep, options.shard).map_err(|m| HarnessError::scenario(&sweep.path, m))?;
    let out = &options.out;
    std::fs::create_dir_all(out).map_err(io(out, "creating the output folder"))?;
    let columns = table::columns(sweep);
    let header: Vec<String> = columns.iter().map(|(n, _)| n.clone()).collect();

    // Rows already there: the rows file of an interrupted run, or a finished table.
    let rows_path = out.join(table::ROWS_NAME);
    let mut done: BTreeMap<String, Vec<String>> = BTreeMap::new();
    if options.resume {
        for path in [out.join(table::CSV_NAME), rows_path.clone()] {
            if !path.exists() {
                continue;
            }
            let (h, rows) = table::read_csv(&path)?;
            if h != header {
                return Err(HarnessError::Other(format!(
                    "--resume: {} has other columns than this sweep's: not the same sweep",
                    path.display()
                )));
            }
            for r in rows {
                done.insert(r[0].clone(), r);
            }
        }
    } else if rows_path.exists() {
        std::fs::remove_file(&rows_path).map_err(io(&rows_path, "removing an old rows file"))?;
    }
    let wanted: BTreeSet<&str> = all.iter().map(|c| c.id.as_str()).collect();
    done.retain(|id, _| wanted.contains(id.as_str()));
    let todo: Vec<&Case> = all.iter().filter(|c| !done.contains_key(&c.id)).collect();

    write_manifest(sweep, options, out)?;
    let rows_file = Mutex::new(table::RowsFile::open(out, &header)?);
    let bar = if options.progress && std::io::stderr().is_terminal() {
        let b = ProgressBar::new(all.len() as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} cases {pos}/{len} [{bar:40}] {msg} eta {eta}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_position(done.len() as u64);
        b
    } else {
        ProgressBar::hidden()
    };
    let converged = std::sync::atomic::AtomicUsize::new(
        verdict_counts(&done.values().cloned().collect::<Vec<_>>(), &header).0,
    );
    bar.set_message(format!(
        "{} converged",
        converged.load(std::sync::atomic::Ordering::Relaxed)
    ));
    let first_error: Mutex<Option<HarnessError>> = Mutex::new(None);
    let start = Instant::now();
    let work = || {
        todo.par_iter().for_each(|case| {
            if crate::interrupt::pending().is_some()
                || first_error.lock().map_or(true, |e| e.is_some())
            {
                return;
            }
            let traces = options
                .keep_traces
                .map(|format| (out.join("traces").join(&case.id), format));
            let outcome = case_run::run_case(
                sweep,
                &base,
                case,
                traces
                    .as_ref()
                    .map(|(dir, format)| (dir.as_path(), *format)),
            );
            // An interrupted case is not an outcome: leave it for --resume.
            if crate::interrupt::pending().is_some() {
                return;
            }
            if outcome.converged() {
                let n = converged.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                bar.set_message(format!("{n} converged"));
            }
            let row = table::row(&outcome);
            let appended = rows_file
                .lock()
                .map_err(|_| HarnessError::Other("rows file lock poisoned".into()))
                .and_then(|mut f| f.append(&row));
            if let Err(e) = appended {
                if let Ok(mut slot) = first_error.lock() {
                    slot.get_or_insert(e);
                }
            }
            bar.inc(1);
        });
    };
    match &pool {
        Some(p) => p.install(work),
        None => work(),
    }
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    if let Some(signal) = crate::interrupt::pending() {
        return Err(HarnessError::Interrupted { signal, t: None });
    }
    drop(rows_file);
    // Every row of the shard: those found and those just appended.
    let (_, appended) = table::read_csv(&rows_path)?;
    for r in appended {
        done.insert(r[0].clone(), r);
    }
    let rows: Vec<Vec<String>> = done.into_values().collect();
    if rows.len() != all.len() {
        return Err(HarnessError::Other(format!(
            "{} of {} cases have rows; run again with --resume",
            rows.len(),
            all.len()
        )));
    }
    let (c, d, f) = verdict_counts(&rows, &header);
    table::write_tables(out, &columns, rows)?;
    std::fs::remove_file(&rows_path).map_err(io(&rows_path, "removing the rows file"))?;
    Ok(SweepSummary {
        cases: all.len(),
        ran: todo.len(),
        converged: c,
        diverged: d,
        failed: f,
        wall_seconds: wall,
    })
}

fn write_manifest(sweep: &Sweep, options: &SweepOptions, out: &Path) -> Result<(), HarnessError> {
    let (k, n) = options.shard.unwrap_or((1, 1));
    let manifest = serde_json::json!({
        "sweep": sweep.path.display().to_string(),
        "scenario": sweep.scenario.display().to_string(),
        "cases": case_count(sweep),
        "shard": k,
        "shards": n,
        "columns": table::columns(sweep).iter().map(|(c, _)| c.clone()).collect::<Vec<_>>(),
        "slung_version": env!("CARGO_PKG_VERSION"),
    });
    let path = out.join(MANIFEST_NAME);
    let text =
        serde_json::to_string_pretty(&manifest).map_err(|e| HarnessError::Other(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(io(&path, "writing the sweep manifest"))
}

/// Joins the tables of shard folders `dirs` into `out`: every case of the sweep must
/// appear exactly once. Returns the number of cases.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<usize, HarnessError> {
    if dirs.is_empty() {
        return Err(HarnessError::Other(
            "sweep merge: give the shard folders".into(),
        ));
    }
    let mut header: Option<Vec<String>> = None;
    let mut total: Option<u64> = None;
    let mut rows: BTreeMap<String, (Vec<String>, PathBuf)> = BTreeMap::new();
    for dir in dirs {
        let manifest_path = dir.join(MANIFEST_NAME);
        let text = std::fs::read_to_string(&manifest_path)
            .map_err(io(&manifest_path, "reading the sweep manifest"))?;
        let m: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| HarnessError::Other(format!("{}: {e}", manifest_path.display())))?;
        let cases = m["cases"].as_u64().ok_or_else(|| {
            HarnessError::Other(format!("{}: no case count", manifest_path.display()))
        })?;
        if *total.get_or_insert(cases) != cases {
            return Err(HarnessError::Other(format!(
                "{}: a sweep of {cases} cases, the others have {}: not the same sweep",
                dir.display(),
                total.unwrap_or(0)
            )));
        }
        let (h, r) = table::read_csv(&dir.join(table::CSV_NAME))?;
        if header.get_or_insert_with(|| h.clone()) != &h {
            return Err(HarnessError::Other(format!(
                "{}: other columns than the first folder's: not the same sweep",
                dir.display()
            )));
        }
        for row in r {
            if let Some((_, other)) = rows.get(&row[0]) {
                return Err(HarnessError::Other(format!(
                    "case {} appears in {} and in {}",
                    row[0],
                    other.display(),
                    dir.display()
                )));
            }
            rows.insert(row[0].clone(), (row, dir.clone()));
        }
    }
    let total = total.unwrap_or(0) as usize;
    let missing: Vec<String> = (0..total)
        .map(cases::case_id)
        .filter(|id| !rows.contains_key(id))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(10).map(String::as_str).collect();
        return Err(HarnessError::Other(format!(
            "{} of {total} cases are missing from the shards: {}{}",
            missing.len(),
            shown.join(", "),
            if missing.len() > 10 { ", …" } else { "" }
        )));
    }
    if rows.len() != total {
        return Err(HarnessError::Other(format!(
            "the shards hold {} cases, the sweep has {total}",
            rows.len()
        )));
    }
    let header = header.unwrap_or_default();
    let columns: Vec<(String, table::Kind)> = header
        .iter()
        .map(|h| {
            let text = h == "case"
                || h.ends_with("_verdict")
                || h.ends_with("_error")
                    && !h.ends_with("_position_error")
                    && !h.ends_with("_payload_error");
            (
                h.clone(),
                if text {
                    table::Kind::Text
                } else {
                    table::Kind::Number
                },
            )
        })
        .collect();
    std::fs::create_dir_all(out).map_err(io(out, "creating the output folder"))?;
    // The merged manifest: the first shard's, as one shard of one.
    let first = std::fs::read_to_string(dirs[0].join(MANIFEST_NAME))
        .map_err(io(&dirs[0], "reading the sweep manifest"))?;
    let mut m: serde_json::Value =
        serde_json::from_str(&first).map_err(|e| HarnessError::Other(e.to_string()))?;
    m["shard"] = 1.into();
    m["shards"] = 1.into();
    let mpath = out.join(MANIFEST_NAME);
    std::fs::write(
        &mpath,
        serde_json::to_string_pretty(&m).map_err(|e| HarnessError::Other(e.to_string()))? + "\n",
    )
    .map_err(io(&mpath, "writing the sweep manifest"))?;
    table::write_tables(out, &columns, rows.into_values().map(|(r, _)| r).collect())?;
    Ok(total)
}
