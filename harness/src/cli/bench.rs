//! `slung bench SCENARIO… [--plant analytic|rapier] [--repeat N]`: what a run costs,
//! measured in one invocation so that the figures are ratios on one machine at one
//! moment (docs/performance.md, "End to end"):
//!
//! * the plant and controller alone: the run loop with no output;
//! * end to end: `slung run` as a user calls it (reading the scenario and model,
//!   building the plant, the loop, writing every row until the files are in place),
//!   into a temporary directory;
//!
//! and the share of the end-to-end time that is not the loop (reading, building,
//! output). The minimum over `--repeat` runs is reported, as benchmarks do, so that
//! other load on the machine shows as little as it can.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use crate::atomic_csv::TableFormat;
use crate::output_budget::OutputLimit;
use crate::plants::PlantKind;
use crate::run::simulate;
use crate::HarnessError;

/// Arguments of `slung bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scenario files (TOML).
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Which plant.
    #[arg(long, value_enum, default_value = "analytic")]
    pub plant: PlantKind,
    /// Runs of each measurement; the fastest is reported.
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
    /// The format `slung run` writes its trace in (as `slung run --format`).
    #[arg(long, value_enum, default_value = "csv")]
    pub format: TableFormat,
}

/// One scenario's figures, seconds.
#[derive(Clone, Debug)]
pub struct BenchFigures {
    /// The scenario.
    pub name: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Control steps.
    pub steps: usize,
    /// Trace rows written.
    pub rows: usize,
    /// The loop with no output.
    pub loop_seconds: f64,
    /// `slung run` end to end.
    pub run_seconds: f64,
}

/// Measures `path` on `plant`, `repeat` times each.
pub fn bench(
    path: &std::path::Path,
    plant: PlantKind,
    repeat: usize,
    format: TableFormat,
) -> Result<BenchFigures, HarnessError> {
    let scenario = crate::load_scenario(path)?;
    let grid = scenario.grid();
    let mut loop_seconds = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let mut p = scenario.build_plant(plant)?;
        let mut c = scenario.controller();
        let start = Instant::now();
        simulate(&grid, p.as_mut(), c.as_mut(), false, |_, _, _| Ok(()))?;
        loop_seconds = loop_seconds.min(start.elapsed().as_secs_f64());
    }
    let dir = tempfile_dir()?;
    let mut run_seconds = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        // As `slung run` does it: read the scenario and its model, build the plant, run
        // and write.
        let start = Instant::now();
        let s = crate::load_scenario(path)?;
        let mut p = s.build_plant(plant)?;
        let mut c = s.controller();
        super::run::write_run_as(
            s.as_ref(),
            p.as_mut(),
            c.as_mut(),
            &super::run::RunOutput {
                source: path,
                plant_name: plant.name(),
                out: &dir,
                progress: false,
                max_output: OutputLimit::None,
                extra: None,
            },
            format,
        )?;
        run_seconds = run_seconds.min(start.elapsed().as_secs_f64());
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(BenchFigures {
        name: scenario.name().to_string(),
        duration: scenario.duration(),
        steps: grid.steps,
        rows: grid.steps / grid.output_every + 1,
        loop_seconds,
        run_seconds,
    })
}

fn tempfile_dir() -> Result<PathBuf, HarnessError> {
    let dir = std::env::temp_dir().join(format!("slung-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|source| HarnessError::Io {
        path: dir.clone(),
        what: "cannot create the benchmark directory",
        source,
    })?;
    Ok(dir)
}

/// Runs it: one table row per scenario.
pub fn execute(a: BenchArgs) -> Result<(), HarnessError> {
    outln!(
        "| scenario | plant | steps | rows | loop µs/step | loop × real time | slung run s | \
         slung run × real time | not the loop |"
    )?;
    outln!("|---|---|---|---|---|---|---|---|---|")?;
    for path in &a.scenarios {
        let f = bench(path, a.plant, a.repeat, a.format)?;
        outln!(
            "| {} | {} | {} | {} | {:.3} | {:.0} | {:.4} | {:.0} | {:.0} % |",
            f.name,
            a.plant.name(),
            f.steps,
            f.rows,
            f.loop_seconds / f.steps as f64 * 1e6,
            f.duration / f.loop_seconds,
            f.run_seconds,
            f.duration / f.run_seconds,
            100.0 * (1.0 - f.loop_seconds / f.run_seconds).max(0.0)
        )?;
    }
    Ok(())
}
