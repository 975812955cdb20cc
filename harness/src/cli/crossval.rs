//! `slung crossval SCENARIO… | --model FILE…`: the analytic plant against the engine at
//! a ladder of step sizes, with a verdict and a report per scenario; several scenarios
//! run in parallel, one per thread (rayon).

use crate::cli::run::RunOutput;
use crate::output_budget::{OutputLimit, DEFAULT_MAX_OUTPUT_BYTES};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_plant::PlantError;

use crate::crossval::hover_swing::hover_and_swing;
use crate::crossval::{
    study, write_report, AssemblySubject, Sample, Study, StudyOptions, VehicleSubject,
};
use crate::peer::{PeerOptions, ThreeWay};
use crate::plants::{engine_equivalent_model, PlantKind};
use crate::scenario::{scenario_kind, AssemblyScenario, ScenarioKind};
use crate::scenario::{CrossvalOptions, VehicleScenario};
use crate::summary::round;
use crate::HarnessError;
use crate::Scenario;

/// The ladder of `--long`: what the CI-sized default is checked against by hand.
pub const LONG_LADDER: [usize; 6] = [2, 4, 8, 16, 32, 64];

/// Arguments of `slung crossval`.
#[derive(Debug, Args)]
pub struct CrossvalArgs {
    /// Scenario files (TOML), or directories whose *.toml files are all cross-validated.
    pub scenarios: Vec<PathBuf>,
    /// A vehicle (URDF) to cross-validate on a generated hover-and-swing scenario; the
    /// scenario is written to SCENARIO_DIR/<model>-hover-swing.toml. May be repeated.
    #[allow(rustdoc::invalid_html_tags)] // the text is the `--help` line, shown as written
    #[arg(long)]
    pub model: Vec<PathBuf>,
    /// Where `--model` writes its scenario (default: OUT); e.g. `scenarios` to keep it
    /// with the others and give it goldens.
    #[arg(long)]
    pub scenario_dir: Option<PathBuf>,
    /// Engine substeps per control step, increasing (default: the scenario's, else
    /// 1,2,4,8,16).
    #[arg(long, value_delimiter = ',', conflicts_with = "long")]
    pub ladder: Vec<usize>,
    /// The long ladder 2,4,…,64 (minutes per closed-loop scenario; not run in CI).
    #[arg(long)]
    pub long: bool,
    /// Compare up to this time, s (default: the scenario's, else derived).
    #[arg(long)]
    pub horizon: Option<f64>,
    /// Where to write the report(s): crossval.md and SVG plots; with several scenarios
    /// one subdirectory per scenario and summary.md.
    #[arg(long, default_value = "out/crossval")]
    pub out: PathBuf,
    /// Scenarios run at once (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Also run the reference and the finest engine rung again as run directories
    /// (OUT[/scenario]/replay/reference, …/engine) and write their 3-D replay
    /// (OUT[/scenario]/replay.html; docs/replay.md).
    #[arg(long)]
    pub replay: bool,
    /// Also run a third plant nobody here wrote on the same scenario and add the
    /// three-way table (analytic, rapier, MuJoCo) to the report; needs MuJoCo in
    /// $SLUNG_PYTHON (else python3): scripts/test installs it (docs/export.md).
    #[arg(long, value_enum)]
    pub peer: Option<PeerEngine>,
    /// MuJoCo RK4 steps per control step of the coarser peer run (the finer has twice
    /// as many).
    #[arg(long, default_value_t = PeerOptions::default().substeps)]
    pub peer_substeps: usize,
}

/// The engines `--peer` can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PeerEngine {
    /// MuJoCo (PyPI wheel), through python/mujoco_peer.py.
    Mujoco,
}

/// The reference of a cross-validation: the analytic plant on the model the engine
/// actually simulates (its link inertia modelled), at four times the scenario's substeps
/// so that its own error is negligible against the engine's.
pub fn reference_samples(s: &VehicleScenario) -> Result<Vec<Sample>, PlantError> {
    let model = engine_equivalent_model(&s.model, &s.rapier);
    let mut plant = AnalyticPlant::new(
        model,
        s.initial.clone(),
        s.disturbance(),
        AnalyticOptions {
            substeps: s.analytic.substeps * 4,
            solver: s.analytic.solver,
        },
    )?;
    crate::crossval::study_samples(s, &mut plant).map_err(|e| PlantError::Input(e.to_string()))
}

/// The engine of `s` at `k` substeps per control step.
pub fn engine_plant(
    s: &VehicleScenario,
    k: usize,
) -> Result<Box<dyn slung_plant::Plant>, PlantError> {
    s.build_plant_with(PlantKind::Rapier, &s.system, k)
        .map_err(|e| PlantError::Input(e.to_string()))
}

/// The study options of a scenario's `[crossval]` table with the command line's
/// overrides.
pub fn options_for(
    crossval: &CrossvalOptions,
    ladder: &[usize],
    long: bool,
    horizon: Option<f64>,
) -> Result<StudyOptions, HarnessError> {
    let mut opts = StudyOptions::from_crossval(crossval);
    if long {
        opts.ladder = LONG_LADDER.to_vec();
    }
    if !ladder.is_empty() {
        if ladder.len() < 2 || ladder.contains(&0) || ladder.windows(2).any(|w| w[1] <= w[0]) {
            return Err(HarnessError::Other(format!(
                "--ladder must list at least two increasing substep counts ≥ 1, got {ladder:?}"
            )));
        }
        opts.ladder = ladder.to_vec();
    }
    if let Some(h) = horizon {
        if !(h.is_finite() && h > 0.0) {
            return Err(HarnessError::Other(format!(
                "--horizon must be positive, got {h}"
            )));
        }
        opts.horizon = Some(h);
    }
    Ok(opts)
}

/// Where to stop the runs of a study with a given `horizon`: the first output sample at
/// or after it, when that is before the scenario's end. Nothing beyond the horizon is
/// compared, and the Ch. 4 engine costs milliseconds per step; the outcomes of a cut
/// run are then reported, not judged.
fn cut_at(duration: f64, output_step: f64, horizon: Option<f64>) -> Option<f64> {
    let h = horizon.filter(|h| *h < duration)?;
    Some(((h / output_step).ceil() * output_step).min(duration))
}

/// Cross-validates one scenario file (a vehicle or an assembly), writing its report to
/// `out`.
pub fn crossval_file(
    path: &Path,
    ladder: &[usize],
    long: bool,
    horizon: Option<f64>,
    out: &Path,
) -> Result<(Study, PathBuf), HarnessError> {
    let in_file = |e: HarnessError| match e {
        // An interruption stays one, so that the process exits 130 / 143.
        e @ HarnessError::Interrupted { .. } => e,
        e => HarnessError::Other(format!("{}: {e}", path.display())),
    };
    let study = match scenario_kind(path)? {
        ScenarioKind::Vehicle => {
            let full = VehicleScenario::load(path)?;
            let opts = options_for(&full.crossval, ladder, long, horizon)?;
            let output_step = full.control_step * full.output_every as f64;
            let cut = cut_at(full.duration, output_step, opts.horizon)
                .and_then(|d| full.with_duration(d));
            let truncated = cut.is_some();
            let scenario = cut.unwrap_or(full);
            study(
                &VehicleSubject {
                    scenario: &scenario,
                    reference: &reference_samples,
                    engine: &engine_plant,
                    truncated,
                },
                &opts,
            )
            .map_err(in_file)?
        }
        ScenarioKind::Assembly => {
            let full = AssemblyScenario::load(path)?;
            let opts = options_for(&full.crossval, ladder, long, horizon)?;
            let cut = cut_at(full.duration, full.output_step(), opts.horizon)
                .and_then(|d| full.with_duration(d));
            let truncated = cut.is_some();
            let scenario = cut.unwrap_or(full);
            study(
                &AssemblySubject {
                    scenario: &scenario,
                    truncated,
                },
                &opts,
            )
            .map_err(in_file)?
        }
    };
    let report = write_report(&study, out)?;
    Ok((study, report))
}

/// The scenario at `path` as a study of it sees it, with the study's options: cut at
/// the study's horizon (on the output grid) when that is shorter than the scenario.
fn studied_scenario(
    path: &Path,
    ladder: &[usize],
    long: bool,
    horizon: Option<f64>,
) -> Result<(Box<dyn crate::Scenario>, StudyOptions), HarnessError> {
    let full = crate::load_scenario(path)?;
    let opts = options_for(full.crossval(), ladder, long, horizon)?;
    let grid = full.grid();
    let output_step = grid.control_step * grid.output_every as f64;
    let scenario = cut_at(full.duration(), output_step, opts.horizon)
        .and_then(|d| full.with_duration(d))
        .unwrap_or(full);
    Ok((scenario, opts))
}

/// The replay of a study of `path` (with the same options as [`crossval_file`]): the
/// reference (the analytic plant on the model the engine simulates, at four times the
/// scenario's substeps) and the engine at the finest rung of the ladder, over the span
/// the study compares, run again (the study keeps no traces) into `out`/replay/reference
/// and `out`/replay/engine, and their replay `out`/replay.html.
pub fn replay_file(
    path: &Path,
    ladder: &[usize],
    long: bool,
    horizon: Option<f64>,
    out: &Path,
) -> Result<crate::replay::ReplaySummary, HarnessError> {
    let (scenario, opts) = studied_scenario(path, ladder, long, horizon)?;
    let s = scenario.as_ref();
    let substeps = s.substeps(PlantKind::Analytic) * 4;
    let finest = opts.ladder.last().copied().unwrap_or(1);
    let dirs = [out.join("replay/reference"), out.join("replay/engine")];
    let mut reference =
        s.build_plant_with(PlantKind::Analytic, &s.engine_equivalent(), substeps)?;
    crate::cli::run::write_run(
        s,
        reference.as_mut(),
        &RunOutput {
            source: path,
            plant_name: PlantKind::Analytic.name(),
            out: &dirs[0],
            progress: false,
            max_output: OutputLimit::Bytes(DEFAULT_MAX_OUTPUT_BYTES),
            extra: Some(serde_json::json!({"crossval_replay": {
                "role": "reference: the analytic plant on the model the engine simulates (its link inertia)",
                "analytic_substeps": substeps,
            }})),
        },
    )?;
    let mut engine = s.build_plant_with(PlantKind::Rapier, s.system(), finest)?;
    crate::cli::run::write_run(
        s,
        engine.as_mut(),
        &RunOutput {
            source: path,
            plant_name: PlantKind::Rapier.name(),
            out: &dirs[1],
            progress: false,
            max_output: OutputLimit::Bytes(DEFAULT_MAX_OUTPUT_BYTES),
            extra: Some(serde_json::json!({"crossval_replay": {
                "role": "the engine at the finest rung of the ladder",
                "rapier_substeps": finest,
            }})),
        },
    )?;
    crate::replay::write(
        &dirs,
        &out.join("replay.html"),
        &crate::replay::ReplayOptions::default(),
    )
}

/// The MuJoCo peer of a study of `path` (with the same options as [`crossval_file`]):
/// the reference, the finest rung and MuJoCo over the span the study compares
/// (`crate::peer`), into `out`/peer, and its table appended to `out`/crossval.md.
pub fn peer_file(
    path: &Path,
    ladder: &[usize],
    long: bool,
    horizon: Option<f64>,
    out: &Path,
    peer: &PeerOptions,
) -> Result<ThreeWay, HarnessError> {
    let (scenario, opts) = studied_scenario(path, ladder, long, horizon)?;
    let finest = opts.ladder.last().copied().unwrap_or(1);
    let result = crate::peer::three_way(scenario.as_ref(), finest, peer, &out.join("peer"))
        .map_err(|e| match e {
            HarnessError::Other(m) => {
                HarnessError::Other(format!("{}: --peer mujoco: {m}", path.display()))
            }
            e => e,
        })?;
    let report = out.join("crossval.md");
    let mut md = std::fs::read_to_string(&report).map_err(|source| HarnessError::Io {
        path: report.clone(),
        what: "cannot read the report",
        source,
    })?;
    md.push_str(&result.markdown());
    crate::export::write_new(&report, &md, true)?;
    Ok(result)
}

/// The lines `slung crossval` prints for one study.
pub fn describe(study: &Study, report: &Path) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: engine ladder {:?} against the analytic plant up to t = {} s",
        study.scenario,
        study.ladder,
        round(study.horizon)
    );
    for q in &study.quantities {
        let _ = writeln!(
            s,
            "  {:<28} gap {:>12} ≤ {:>12} ({}), order {:>6}  {}",
            q.name,
            round(q.gap),
            round(q.tolerance),
            q.tolerance_source,
            q.order
                .map(|p| format!("{p:.2}"))
                .unwrap_or_else(|| "–".into()),
            if q.pass { "pass" } else { "FAIL" }
        );
    }
    for o in &study.outcomes {
        let _ = writeln!(
            s,
            "  {:<40} {:>12} {} on the analytic plant, {:>12} on the engine (h → 0)  {}",
            o.name,
            round(o.reference),
            o.kind.unit(),
            round(o.extrapolated),
            match (o.judged, o.pass) {
                (false, _) => "reported",
                (true, true) => "pass",
                (true, false) => "FAIL",
            }
        );
    }
    let _ = writeln!(
        s,
        "{}; report: {}",
        if study.pass { "PASS" } else { "FAIL" },
        report.display()
    );
    s
}

/// The scenario files named by `paths`: files as given, directories expanded to their
/// *.toml files in name order.
pub fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, HarnessError> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let rd = std::fs::read_dir(p).map_err(|source| HarnessError::Io {
                path: p.clone(),
                what: "cannot list the directory",
                source,
            })?;
            let mut files: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(HarnessError::Other(format!(
                    "{}: no scenario (*.toml) in this directory",
                    p.display()
                )));
            }
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Writes `text` to `path` through a temporary file and a rename, so that an existing
/// file is never left half-written.
fn write_text_atomic(path: &Path, text: &str) -> Result<(), HarnessError> {
    let tmp = path.with_extension("toml.tmp");
    let io = |what: &'static str| {
        move |source| HarnessError::Io {
            path: path.to_path_buf(),
            what,
            source,
        }
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io("cannot create the directory"))?;
    }
    std::fs::write(&tmp, text).map_err(io("cannot write the scenario"))?;
    std::fs::rename(&tmp, path).map_err(io("cannot move the scenario into place"))
}

/// One scenario of a parallel run: its file, its study and report (or why not), and its
/// wall time in seconds.
type SuiteEntry = (PathBuf, Result<(Study, PathBuf), HarnessError>, f64);

/// Runs it; `Ok(true)` when every scenario passes.
pub fn execute(a: CrossvalArgs) -> Result<bool, HarnessError> {
    if a.peer.is_some() {
        // Before any study runs: a missing engine is said at once, with how to install it.
        crate::peer::mujoco_available(&crate::peer::python()).map_err(HarnessError::Other)?;
    }
    let mut files = expand(&a.scenarios)?;
    let scenario_dir = a.scenario_dir.clone().unwrap_or_else(|| a.out.clone());
    for m in &a.model {
        let (name, text) = hover_and_swing(m, &scenario_dir)?;
        let path = scenario_dir.join(format!("{name}.toml"));
        write_text_atomic(&path, &text)?;
        outln!(
            "{}: wrote the hover-and-swing scenario {}",
            m.display(),
            path.display()
        )?;
        files.push(path);
    }
    if files.is_empty() {
        return Err(HarnessError::Other(
            "give a scenario file or directory, or --model FILE".into(),
        ));
    }
    if a.peer.is_some() {
        // Before any study: a scenario MuJoCo cannot replay is said at once.
        for f in &files {
            crate::peer::check_replayable(crate::load_scenario(f)?.as_ref())?;
        }
    }
    if files.len() == 1 {
        let (study, report) = crossval_file(&files[0], &a.ladder, a.long, a.horizon, &a.out)
            .map_err(crate::interrupt::or_interrupted)?;
        out!("{}", describe(&study, &report))?;
        let mut pass = study.pass;
        if a.peer.is_some() {
            let peer = PeerOptions {
                substeps: a.peer_substeps,
            };
            let tw = peer_file(&files[0], &a.ladder, a.long, a.horizon, &a.out, &peer)?;
            out!("{}", tw.describe())?;
            pass &= tw.pass;
        }
        if a.replay {
            let r = replay_file(&files[0], &a.ladder, a.long, a.horizon, &a.out)?;
            outln!("{}", crate::cli::replay::describe(&r))?;
        }
        return Ok(pass);
    }

    // Several: one scenario per thread, each report in its own directory.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs.unwrap_or(0))
        .build()
        .map_err(|e| HarnessError::Other(format!("cannot start the worker threads: {e}")))?;
    let start = Instant::now();
    let results: Vec<SuiteEntry> = pool.install(|| {
        files
            .par_iter()
            .map(|f| {
                let t0 = Instant::now();
                let stem = f.file_stem().map(|s| s.to_string_lossy().to_string());
                let dir = a.out.join(stem.unwrap_or_else(|| "scenario".into()));
                let r = crossval_file(f, &a.ladder, a.long, a.horizon, &dir);
                let r = match r {
                    Ok((mut study, report)) if a.peer.is_some() => {
                        let peer = PeerOptions {
                            substeps: a.peer_substeps,
                        };
                        peer_file(f, &a.ladder, a.long, a.horizon, &dir, &peer).and_then(|tw| {
                            out!("{}: {}", study.scenario, tw.describe())?;
                            study.pass &= tw.pass;
                            Ok((study, report))
                        })
                    }
                    r => r,
                };
                let r = match r {
                    Ok(done) if a.replay => replay_file(f, &a.ladder, a.long, a.horizon, &dir)
                        .and_then(|s| {
                            outln!("{}", crate::cli::replay::describe(&s))?;
                            Ok(done)
                        }),
                    r => r,
                };
                (f.clone(), r, t0.elapsed().as_secs_f64())
            })
            .collect()
    });
    let wall = start.elapsed().as_secs_f64();
    if let Some(signal) = crate::interrupt::pending() {
        let done = results.iter().filter(|(_, r, _)| r.is_ok()).count();
        note!(
            "interrupted: {done} of {} scenarios finished, their reports are kept under {}",
            results.len(),
            a.out.display()
        );
        return Err(HarnessError::Interrupted { signal, t: None });
    }
    let mut summary = String::from(
        "# Cross-validation summary\n\n| scenario | verdict | horizon (s) | wall time (s) | report |\n|---|---|---|---|---|\n",
    );
    let (mut passed, mut failed, mut errors) = (0, 0, Vec::new());
    for (f, r, secs) in &results {
        match r {
            Ok((study, report)) => {
                out!("{}", describe(study, report))?;
                if study.pass {
                    passed += 1;
                } else {
                    failed += 1;
                }
                let rel = report.strip_prefix(&a.out).unwrap_or(report);
                let _ = writeln!(
                    summary,
                    "| {} | {} | {} | {secs:.1} | [{}]({}) |",
                    study.scenario,
                    if study.pass { "PASS" } else { "FAIL" },
                    round(study.horizon),
                    rel.display(),
                    rel.display()
                );
            }
            Err(e) => {
                note!("error: {e}");
                errors.push(format!("{}: {e}", f.display()));
                let _ = writeln!(summary, "| {} | ERROR | – | {secs:.1} | – |", f.display());
            }
        }
    }
    let threads = pool.current_num_threads();
    let _ = writeln!(
        summary,
        "\n{passed} passed, {failed} failed, {} errors; wall time {wall:.1} s on {threads} threads.",
        errors.len()
    );
    let sp = a.out.join("summary.md");
    std::fs::create_dir_all(&a.out).map_err(|source| HarnessError::Io {
        path: a.out.clone(),
        what: "cannot create the directory",
        source,
    })?;
    std::fs::write(&sp, &summary).map_err(|source| HarnessError::Io {
        path: sp.clone(),
        what: "cannot write the summary",
        source,
    })?;
    outln!(
        "{} scenarios: {passed} passed, {failed} failed, {} errors in {wall:.1} s on {threads} threads; summary: {}",
        results.len(),
        errors.len(),
        sp.display()
    )?;
    if !errors.is_empty() {
        return Err(HarnessError::Other(format!(
            "{} scenario(s) could not be cross-validated:\n  {}",
            errors.len(),
            errors.join("\n  ")
        )));
    }
    Ok(failed == 0)
}
