//! One case run and its outcome: the case applied to the base scenario
//! ([`case_apply`](super::case_apply): the plant gets the changed model, the controller
//! keeps the scenario's nominal one), run on each plant of the sweep, judged against the
//! sweep's thresholds. The same for one quadrotor (judged by the vehicle and the last
//! link's point mass) and for an assembly (judged by the rigid payload).

use std::path::Path;
use std::time::Instant;

use slung_geometry::Vec3;
use slung_models::System;
use slung_plant::{Input, SystemState};

use super::case_apply::{apply, AppliedCase, Base};
use super::cases::Case;
use super::file::{Judge, Sweep};
use super::rotor_scale::RotorScaledPlant;
use crate::atomic_csv::{AtomicCsv, TableFormat};
use crate::plants::PlantKind;
use crate::run::simulate;
use crate::trace::TraceWriter;
use crate::HarnessError;

/// How a case came out on one plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every judged error stayed below its threshold from the settling time on.
    Converged,
    /// The run loop declared divergence, or a threshold was exceeded after settling.
    Diverged,
    /// Any other error (the plant could not be built, the controller failed, …).
    Failed,
}

impl Verdict {
    /// Its name in the outcome table.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Converged => "converged",
            Verdict::Diverged => "diverged",
            Verdict::Failed => "failed",
        }
    }
}

/// The outcome of a case on one plant.
#[derive(Clone, Debug)]
pub struct PlantOutcome {
    /// The verdict.
    pub verdict: Verdict,
    /// The error message of a failed or diverged-by-error run, else empty.
    pub error: String,
    /// ‖x − x_d‖ of the vehicle at the last sample, m (one quadrotor).
    pub final_position_error: Option<f64>,
    /// ‖x_payload − target‖ at the last sample, m (with a cable, or the rigid payload).
    pub final_payload_error: Option<f64>,
    /// Ψ at the last sample (of the vehicle, or of the rigid payload).
    pub final_psi: Option<f64>,
    /// The time after which every judged error stayed below its threshold, s (the end
    /// of the run when the last sample exceeds one).
    pub settling_time: Option<f64>,
    /// The largest thrust over the run, N (summed over vehicles).
    pub peak_thrust: Option<f64>,
    /// Time with the controller's `saturated` (or any `sat{i}`) diagnostic set, s.
    pub saturation_time: Option<f64>,
    /// Wall time of the run, s.
    pub wall_seconds: f64,
    /// The vehicle's (the rigid payload's) position at every sample (for the plant
    /// difference).
    pub positions: Vec<Vec3>,
}

/// A case's outcome on every plant of the sweep.
#[derive(Clone, Debug)]
pub struct CaseOutcome {
    /// The case.
    pub case: Case,
    /// One per plant, in the sweep's order.
    pub plants: Vec<PlantOutcome>,
    /// With two plants: the largest distance between their vehicle (rigid payload)
    /// positions at the same sample, m, over the samples both reached.
    pub plant_difference: Option<f64>,
}

impl CaseOutcome {
    /// True when every plant converged.
    pub fn converged(&self) -> bool {
        self.plants.iter().all(|p| p.verdict == Verdict::Converged)
    }
}

/// What the judge sees at one sample.
struct Errors {
    t: f64,
    position: Option<f64>,
    payload: Option<f64>,
    psi: f64,
}

impl Errors {
    fn over(&self, j: &Judge) -> bool {
        j.position
            .is_some_and(|p| self.position.is_some_and(|e| e >= p))
            || j.payload_position
                .is_some_and(|p| self.payload.is_some_and(|e| e >= p))
            || j.psi.is_some_and(|p| self.psi >= p)
    }
}

/// Runs `case` on every plant of `sweep`; with `traces` (a folder and a format), writes
/// each plant's trace and diagnostics to `<folder>/<plant>/`.
pub fn run_case(
    sweep: &Sweep,
    base: &Base,
    case: &Case,
    traces: Option<(&Path, TableFormat)>,
) -> CaseOutcome {
    let applied = apply(sweep, base, case);
    let plants: Vec<PlantOutcome> = sweep
        .plants
        .iter()
        .map(|&kind| match &applied {
            Err(e) => failed(e.clone(), 0.0),
            Ok(case) => {
                let dir = traces.map(|(t, format)| (t.join(kind.name()), format));
                run_plant(
                    sweep,
                    case,
                    kind,
                    dir.as_ref().map(|(d, format)| (d.as_path(), *format)),
                )
            }
        })
        .collect();
    let plant_difference = if plants.len() == 2 {
        let (a, b) = (&plants[0].positions, &plants[1].positions);
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).norm())
            .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))))
    } else {
        None
    };
    CaseOutcome {
        case: case.clone(),
        plants,
        plant_difference,
    }
}

fn failed(error: String, wall: f64) -> PlantOutcome {
    PlantOutcome {
        verdict: Verdict::Failed,
        error,
        final_position_error: None,
        final_payload_error: None,
        final_psi: None,
        settling_time: None,
        peak_thrust: None,
        saturation_time: None,
        wall_seconds: wall,
        positions: Vec::new(),
    }
}

fn axis(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

fn run_plant(
    sweep: &Sweep,
    case: &AppliedCase,
    kind: PlantKind,
    traces: Option<(&Path, TableFormat)>,
) -> PlantOutcome {
    let start = Instant::now();
    let s = case.scenario.as_ref();
    let plant_system = &case.plant_system;
    let mut plant = match s.build_plant_with(kind, plant_system, s.substeps(kind)) {
        Ok(p) if case.thrust_scale.iter().all(|&k| k == 1.0) => p,
        Ok(p) => Box::new(RotorScaledPlant::new(p, case.thrust_scale.clone())),
        Err(e) => return failed(e.to_string(), start.elapsed().as_secs_f64()),
    };
    // The controller of the scenario: designed from its nominal model.
    let mut controller = s.controller();
    let columns = controller.diagnostic_columns();
    let find = |name: &str| columns.iter().position(|c| c == name);
    let find3 = |p: &str| match (
        find(&format!("{p}1")),
        find(&format!("{p}2")),
        find(&format!("{p}3")),
    ) {
        (Some(a), Some(b), Some(c)) => Some([a, b, c]),
        _ => None,
    };
    // One quadrotor: its Ψ(R, R_c) and x_d; an assembly: the payload's Ψ₀ and x₀d.
    let assembly = matches!(plant_system, System::Assembly(_));
    let (psi_col, xd_cols) = if assembly {
        (find("Psi0"), find3("x0d"))
    } else {
        (find("Psi"), find3("xd"))
    };
    let sat_cols: Vec<usize> = columns
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            *c == "saturated"
                || c.strip_prefix("sat")
                    .is_some_and(|r| !r.is_empty() && r.chars().all(|ch| ch.is_ascii_digit()))
        })
        .map(|(i, _)| i)
        .collect();
    let judge = &sweep.judge;
    let cable_length = match plant_system {
        System::Vehicle(m) => m.cable.iter().map(|l| l.length).sum(),
        System::Assembly(_) => 0.0,
    };
    let has_payload = plant_system.link_count() > 0 || assembly;
    let grid = s.grid();
    let output_step = grid.control_step * grid.output_every as f64;
    let mut errors: Vec<Errors> = Vec::new();
    let mut positions = Vec::new();
    let mut peak = 0.0f64;
    let mut saturated_samples = 0usize;

    let mut writers = match traces {
        Some((dir, format)) => match open_traces(dir, format, plant_system, &columns) {
            Ok(w) => Some(w),
            Err(e) => return failed(e.to_string(), start.elapsed().as_secs_f64()),
        },
        None => None,
    };
    let target = axis(&judge.target);
    let result = simulate(
        &grid,
        plant.as_mut(),
        controller.as_mut(),
        false,
        |state: &SystemState, inputs: &[Input], diag: Option<&[f64]>| {
            if let Some((trace, control)) = writers.as_mut() {
                trace.write(state, inputs)?;
                if let (Some(c), Some(d)) = (control.as_mut(), diag) {
                    c.write(d)?;
                }
            }
            let xd = match (xd_cols, diag) {
                (Some([a, b, c]), Some(d)) => Vec3::new(d[a], d[b], d[c]),
                _ => target,
            };
            let sample = match state.rigid_payload() {
                // The rigid payload is what the Ch. 4 controller steers.
                Some(p) => {
                    let goal = judge.payload_target.map(|t| axis(&t)).unwrap_or(xd);
                    let psi = match (psi_col, diag) {
                        (Some(i), Some(d)) => d[i],
                        _ => 0.5 * (3.0 - p.r.trace()),
                    };
                    positions.push(p.x);
                    Errors {
                        t: state.t(),
                        position: None,
                        payload: Some((p.x - goal).norm()),
                        psi,
                    }
                }
                None => {
                    let body = state.vehicle(plant_system, 0);
                    let psi = match (psi_col, diag) {
                        (Some(i), Some(d)) => d[i],
                        _ => 0.5 * (3.0 - body.r.trace()),
                    };
                    let payload = if has_payload {
                        let points = state.link_points(plant_system, 0);
                        points.last().map(|p| {
                            let goal = judge
                                .payload_target
                                .map(|t| axis(&t))
                                .unwrap_or(xd + cable_length * Vec3::z());
                            (p.x - goal).norm()
                        })
                    } else {
                        None
                    };
                    positions.push(body.x);
                    Errors {
                        t: state.t(),
                        // No x_d (attitude mode without a position): no position error.
                        position: xd
                            .iter()
                            .all(|c| c.is_finite())
                            .then(|| (body.x - xd).norm()),
                        payload,
                        psi,
                    }
                }
            };
            errors.push(sample);
            peak = peak.max(inputs.iter().map(|u| u.f).sum());
            if let Some(d) = diag {
                if sat_cols.iter().any(|&i| d[i] != 0.0) {
                    saturated_samples += 1;
                }
            }
            Ok(())
        },
    );
    let wall = start.elapsed().as_secs_f64();
    if let Some((trace, control)) = writers {
        let finished = trace
            .finish()
            .and_then(|_| control.map(|c| c.finish()).transpose());
        if let Err(e) = finished {
            return failed(e.to_string(), wall);
        }
    }
    let last = errors.last();
    let mut out = PlantOutcome {
        verdict: Verdict::Converged,
        error: String::new(),
        final_position_error: last.and_then(|e| e.position),
        final_payload_error: last.and_then(|e| e.payload),
        final_psi: last.map(|e| e.psi),
        settling_time: None,
        peak_thrust: (!errors.is_empty()).then_some(peak),
        saturation_time: (!sat_cols.is_empty()).then_some(saturated_samples as f64 * output_step),
        wall_seconds: wall,
        positions,
    };
    match result {
        Ok(_) => {
            // Settling: just after the last sample over a threshold.
            let settling = errors.iter().rposition(|e| e.over(judge)).map_or(0.0, |i| {
                errors.get(i + 1).map_or(errors[i].t, |next| next.t)
            });
            let ended_over = errors.last().is_some_and(|e| e.over(judge));
            out.settling_time = Some(settling);
            if ended_over || settling > judge.settle {
                out.verdict = Verdict::Diverged;
            }
        }
        Err(e) => {
            let message = e.to_string();
            out.verdict = if message.contains("diverged") {
                Verdict::Diverged
            } else {
                Verdict::Failed
            };
            out.error = message;
        }
    }
    out
}

type Writers = (TraceWriter, Option<AtomicCsv>);

fn open_traces(
    dir: &Path,
    format: TableFormat,
    system: &System,
    columns: &[String],
) -> Result<Writers, HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "creating the case's trace folder",
        source,
    })?;
    let ext = format.extension();
    let trace = TraceWriter::create_as(&dir.join(format!("trace.{ext}")), system, format)?;
    let control = if columns.is_empty() {
        None
    } else {
        Some(AtomicCsv::create_as(
            &dir.join(format!("control.{ext}")),
            columns,
            format,
        )?)
    };
    Ok((trace, control))
}
