//! One case run and its outcome: the base scenario with the case's values applied (the
//! plant gets the changed model, the controller keeps the scenario's nominal one), run
//! on each plant of the sweep, judged against the sweep's thresholds.

use std::path::Path;
use std::time::Instant;

use slung_geometry::{exp_so3, Mat3, Vec3};
use slung_models::{System, VehicleModel};
use slung_plant::{Input, SystemState};

use super::cases::Case;
use super::file::{Judge, Sweep, Target};
use crate::atomic_csv::AtomicCsv;
use crate::plants::PlantKind;
use crate::run::simulate;
use crate::scenario::{Scenario, VehicleScenario};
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
    /// ‖x − x_d‖ of the vehicle at the last sample, m.
    pub final_position_error: Option<f64>,
    /// ‖x_payload − target‖ at the last sample, m (with a cable).
    pub final_payload_error: Option<f64>,
    /// Ψ at the last sample.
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
    /// The vehicle's position at every sample (for the plant difference).
    pub positions: Vec<Vec3>,
}

/// A case's outcome on every plant of the sweep.
#[derive(Clone, Debug)]
pub struct CaseOutcome {
    /// The case.
    pub case: Case,
    /// One per plant, in the sweep's order.
    pub plants: Vec<PlantOutcome>,
    /// With two plants: the largest distance between their vehicle positions at the
    /// same sample, m, over the samples both reached.
    pub plant_difference: Option<f64>,
}

impl CaseOutcome {
    /// True when every plant converged.
    pub fn converged(&self) -> bool {
        self.plants.iter().all(|p| p.verdict == Verdict::Converged)
    }
}

/// The base scenario of a sweep, loaded once and shared by the cases.
#[derive(Clone, Debug)]
pub struct Base {
    /// The scenario (duration replaced when the sweep says so).
    pub scenario: VehicleScenario,
}

impl Base {
    /// Loads the base scenario of `sweep`.
    pub fn load(sweep: &Sweep) -> Result<Self, HarnessError> {
        let kind = crate::scenario::scenario_kind(&sweep.scenario)?;
        if kind == crate::scenario::ScenarioKind::Assembly {
            return Err(HarnessError::scenario(
                &sweep.path,
                format!(
                    "scenario = {}: an assembly scenario (Ch. 4); sweeps support vehicle \
                     scenarios (Ch. 2–3) so far",
                    sweep.scenario.display()
                ),
            ));
        }
        let mut scenario = VehicleScenario::load(&sweep.scenario)?;
        if let Some(d) = sweep.duration {
            scenario = scenario.with_duration(d).ok_or_else(|| {
                HarnessError::scenario(
                    &sweep.path,
                    format!(
                        "duration = {d} is not a whole number of control steps ({} s)",
                        scenario.control_step
                    ),
                )
            })?;
        }
        // Every key must apply to this scenario's model.
        for d in &sweep.dimensions {
            let needs_cable = matches!(
                d.target,
                Target::LinkDeflection
                    | Target::PayloadMass
                    | Target::LinkMass
                    | Target::LinkLength
            );
            if needs_cable && scenario.model.cable.is_empty() {
                return Err(HarnessError::scenario(
                    &sweep.path,
                    format!(
                        "dimension key = \"{}\": the scenario's model has no cable",
                        d.key
                    ),
                ));
            }
        }
        if sweep.judge.payload_position.is_some() && scenario.model.cable.is_empty() {
            return Err(HarnessError::scenario(
                &sweep.path,
                "judge.payload_position: the scenario's model has no cable (no payload)",
            ));
        }
        Ok(Self { scenario })
    }
}

fn axis(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// The scenario of `case` (initial state and disturbance changed) and the model its
/// plants simulate.
pub fn apply(
    sweep: &Sweep,
    base: &Base,
    case: &Case,
) -> Result<(VehicleScenario, VehicleModel), String> {
    let mut s = base.scenario.clone();
    let mut model = s.model.clone();
    for (d, &value) in sweep.dimensions.iter().zip(&case.values) {
        let a = axis(&d.axis);
        match d.target {
            Target::RotationAngle => s.initial.body.r = exp_so3(&(value * a)),
            Target::RandomRotation => {
                let r = case.rotation.ok_or("random rotation missing")?;
                s.initial.body.r = Mat3::from_row_slice(&r);
            }
            Target::LinkDeflection => {
                let q = exp_so3(&(value * a)) * Vec3::z();
                for l in &mut s.initial.links {
                    l.q = q;
                    l.omega = Vec3::zeros();
                }
            }
            Target::Omega => s.initial.body.omega = value * a,
            Target::Velocity => s.initial.body.v = value * a,
            Target::PositionOffset => s.initial.body.x += value * a,
            Target::QuadrotorMass => model.quadrotor.mass *= value,
            Target::QuadrotorInertia => model.quadrotor.inertia *= value,
            Target::PayloadMass => {
                if let Some(last) = model.cable.last_mut() {
                    last.mass *= value;
                }
            }
            Target::LinkMass => model.cable.iter_mut().for_each(|l| l.mass *= value),
            Target::LinkLength => model.cable.iter_mut().for_each(|l| {
                // The link's centre of mass stays at the same fraction of its length.
                l.length *= value;
                l.center_of_mass *= value;
            }),
            Target::DisturbanceX => s.delta_x = value * a,
            Target::DisturbanceR => s.delta_r = value * a,
        }
    }
    model
        .validate()
        .map_err(|e| format!("the case's model: {e}"))?;
    Ok((s, model))
}

/// What the judge sees at one sample.
struct Errors {
    t: f64,
    position: f64,
    payload: Option<f64>,
    psi: f64,
}

impl Errors {
    fn over(&self, j: &Judge) -> bool {
        j.position.is_some_and(|p| self.position >= p)
            || j.payload_position
                .is_some_and(|p| self.payload.is_some_and(|e| e >= p))
            || j.psi.is_some_and(|p| self.psi >= p)
    }
}

/// Runs `case` on every plant of `sweep`; with `traces`, writes each plant's trace and
/// diagnostics to `traces/<plant>/`.
pub fn run_case(sweep: &Sweep, base: &Base, case: &Case, traces: Option<&Path>) -> CaseOutcome {
    let applied = apply(sweep, base, case);
    let plants: Vec<PlantOutcome> = sweep
        .plants
        .iter()
        .map(|&kind| match &applied {
            Err(e) => failed(e.clone(), 0.0),
            Ok((s, model)) => {
                let dir = traces.map(|t| t.join(kind.name()));
                run_plant(sweep, s, model, kind, dir.as_deref())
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

fn run_plant(
    sweep: &Sweep,
    s: &VehicleScenario,
    model: &VehicleModel,
    kind: PlantKind,
    traces: Option<&Path>,
) -> PlantOutcome {
    let start = Instant::now();
    let plant_system = System::Vehicle(model.clone());
    let mut plant = match s.build_plant_with(kind, &plant_system, s.substeps(kind)) {
        Ok(p) => p,
        Err(e) => return failed(e.to_string(), start.elapsed().as_secs_f64()),
    };
    // The controller of the scenario: designed from its nominal model.
    let mut controller = s.controller();
    let columns = controller.diagnostic_columns();
    let find = |name: &str| columns.iter().position(|c| c == name);
    let (psi_col, xd_cols) = (
        find("Psi"),
        match (find("xd1"), find("xd2"), find("xd3")) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        },
    );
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
    let cable_length: f64 = model.cable.iter().map(|l| l.length).sum();
    let has_cable = !model.cable.is_empty();
    let output_step = s.output_step();
    let mut errors: Vec<Errors> = Vec::new();
    let mut positions = Vec::new();
    let mut peak = 0.0f64;
    let mut saturated_samples = 0usize;

    let mut writers = match traces {
        Some(dir) => match open_traces(dir, &plant_system, &columns) {
            Ok(w) => Some(w),
            Err(e) => return failed(e.to_string(), start.elapsed().as_secs_f64()),
        },
        None => None,
    };
    let target = axis(&judge.target);
    let result = simulate(
        &s.grid(),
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
            let body = state.vehicle(&plant_system, 0);
            let xd = match (xd_cols, diag) {
                (Some([a, b, c]), Some(d)) => Vec3::new(d[a], d[b], d[c]),
                _ => target,
            };
            let psi = match (psi_col, diag) {
                (Some(i), Some(d)) => d[i],
                _ => 0.5 * (3.0 - body.r.trace()),
            };
            let payload = if has_cable {
                let points = state.link_points(&plant_system, 0);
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
            errors.push(Errors {
                t: state.t(),
                position: (body.x - xd).norm(),
                payload,
                psi,
            });
            positions.push(body.x);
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
        final_position_error: last.map(|e| e.position),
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

fn open_traces(dir: &Path, system: &System, columns: &[String]) -> Result<Writers, HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "creating the case's trace folder",
        source,
    })?;
    let trace = TraceWriter::create(&dir.join("trace.csv"), system)?;
    let control = if columns.is_empty() {
        None
    } else {
        Some(AtomicCsv::create(&dir.join("control.csv"), columns)?)
    };
    Ok((trace, control))
}
