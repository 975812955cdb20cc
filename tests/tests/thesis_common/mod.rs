//! Shared set-up of the thesis-example tests (thesis_ch2.rs, thesis_ch3.rs,
//! thesis_ch5.rs): load a shipped scenario, run it with its controller diagnostics, read
//! metrics, and run its first second on the engine plant.
#![allow(dead_code)]

use std::path::PathBuf;

use slung_harness::plants::PlantKind;
use slung_harness::recorded_run::{run_recorded, RecordedRun};
use slung_harness::scenario::VehicleScenario;
use slung_harness::HarnessError;
use slung_plant::PlantError;

/// scenarios/`name`.toml.
pub fn load(name: &str) -> VehicleScenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("scenarios")
        .join(format!("{name}.toml"));
    VehicleScenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `s` run for `duration` s instead (same grid, same output step).
pub fn with_duration(s: &VehicleScenario, duration: f64) -> VehicleScenario {
    let mut s = s.clone();
    s.duration = duration;
    s.steps = (duration / s.control_step).round() as usize;
    s
}

/// `s` with a trace row at every control step.
pub fn full_rate(s: &VehicleScenario) -> VehicleScenario {
    let mut s = s.clone();
    s.output_every = 1;
    s
}

/// The run on the analytic plant.
pub fn analytic(s: &VehicleScenario) -> RecordedRun {
    run_recorded(s, PlantKind::Analytic).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

/// A series of the run: a trace column (`quadrotor.x`) or a diagnostics column (`Psi`).
pub fn series(r: &RecordedRun, name: &str) -> Vec<f64> {
    r.trace_series(name)
        .or_else(|| r.control_series(name))
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// ‖(a, b, c)‖ row by row.
pub fn norm3(r: &RecordedRun, names: [&str; 3]) -> Vec<f64> {
    let (a, b, c) = (
        series(r, names[0]),
        series(r, names[1]),
        series(r, names[2]),
    );
    (0..a.len())
        .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
        .collect()
}

/// ‖x − x_d‖ of the quadrotor.
pub fn position_error(r: &RecordedRun) -> Vec<f64> {
    norm3(r, ["ex1", "ex2", "ex3"])
}

/// The value of `v` at the row nearest time `t`.
pub fn at(r: &RecordedRun, v: &[f64], t: f64) -> f64 {
    let times = r.times();
    let k = times
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
        .map(|(k, _)| k)
        .unwrap();
    v[k]
}

/// max of `v` over rows with t in [t0, t1].
pub fn max_over(r: &RecordedRun, v: &[f64], t0: f64, t1: f64) -> f64 {
    r.times()
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= t0 - 1e-12 && **t <= t1 + 1e-12)
        .map(|(_, v)| *v)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// min of `v` over rows with t in [t0, t1].
pub fn min_over(r: &RecordedRun, v: &[f64], t0: f64, t1: f64) -> f64 {
    -max_over(r, &v.iter().map(|x| -x).collect::<Vec<_>>(), t0, t1)
}

/// Runs the first second of each scenario on the engine plant and on the analytic plant:
/// the engine run must stay finite and within `bound` m of the analytic quadrotor
/// position (a divergence check, not the cross-validation of docs/crossval.md). Skips,
/// saying so, when the engine plant is not available in this build.
pub fn first_second_on_the_engine(names: &[&str], bound: f64) {
    for name in names {
        let s = with_duration(&load(name), 1.0);
        let engine = match run_recorded(&s, PlantKind::Rapier) {
            Ok(r) => r,
            Err(HarnessError::Plant(PlantError::Unsupported(m))) => {
                println!("SKIPPED {name} on the engine plant: {m}");
                continue;
            }
            Err(e) => panic!("{name} on the engine plant: {e}"),
        };
        let reference = analytic(&s);
        assert!(
            engine.trace.iter().flatten().all(|v| v.is_finite()),
            "{name}: the engine run has non-finite values"
        );
        let gap = ["quadrotor.x", "quadrotor.y", "quadrotor.z"]
            .map(|c| {
                let (a, b) = (series(&engine, c), series(&reference, c));
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            })
            .into_iter()
            .fold(0.0, f64::max);
        println!("{name}: engine vs analytic over 1 s, max |Δx| per axis = {gap:.3e} m");
        assert!(gap < bound, "{name}: the engine run departs by {gap} m");
    }
}
