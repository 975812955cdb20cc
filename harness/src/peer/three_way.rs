//! The three-way comparison: the analytic reference, the rapier plant and MuJoCo on the
//! same scenario, per body, and the verdict on MuJoCo.
//!
//! Quantities per body, as in the cross-validation (docs/crossval.md §1): position of the
//! centre of mass or point mass (m), attitude angle ‖log(R_aᵀR_b)‖ of a rigid body or
//! direction angle ∠(q_a, q_b) of a link (rad), velocity (m/s), body rate Ω or link
//! angular velocity ω (rad/s); each the largest difference over every control step.
//!
//! **Tolerance on MuJoCo against the reference.** Both simulate the same system (the same
//! link inertia, the same held inputs); what separates them is their integrators: RKMK4
//! on the manifold (order 4) and MuJoCo's RK4 on its joint coordinates (measured order 3
//! on these quaternion joints, docs/engine-convergence.md). The error of each is bounded
//! from a run at half its step: for order p, e(h/2) ≈ |p(h) − p(h/2)| / (2ᵖ − 1). The
//! tolerance is the sum of the two step differences |p(h) − p(h/2)| (≈ 7 × the expected
//! error of the finer MuJoCo run at order 3), never below the round-off floors of the
//! cross-validation (1e-9 m, 1e-8 rad, 1e-8 m/s, 1e-7 rad/s). A modelling difference — a
//! wrong mass, inertia, frame, joint or input — does not
//! shrink with the steps and stands far above it.

use std::fmt::Write as _;

use slung_models::System;

use crate::trace_read::Trace;
use crate::HarnessError;

/// The five traces compared (one row per control step, the same times).
pub struct Runs<'a> {
    /// The analytic plant on the engine-equivalent model at 4× the scenario's substeps.
    pub reference: &'a Trace,
    /// The same at 8×: the best estimate, compared with the other two.
    pub reference_fine: &'a Trace,
    /// The rapier plant at the ladder's finest rung.
    pub rapier: &'a Trace,
    /// MuJoCo at K RK4 steps per control step.
    pub mujoco: &'a Trace,
    /// MuJoCo at 2K: the run compared.
    pub mujoco_fine: &'a Trace,
}

/// The integrator steps of the runs compared, s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steps {
    /// RKMK4 step of the finer reference.
    pub reference: f64,
    /// rapier's step at the finest rung.
    pub rapier: f64,
    /// MuJoCo's RK4 step of the finer run.
    pub mujoco: f64,
}

/// One body and quantity of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRow {
    /// The body (trace prefix).
    pub body: String,
    /// `position`, `angle`, `velocity` or `rate`.
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// max |analytic − rapier|.
    pub analytic_rapier: f64,
    /// max |analytic − MuJoCo|: the gap judged.
    pub analytic_mujoco: f64,
    /// max |rapier − MuJoCo|.
    pub rapier_mujoco: f64,
    /// max |MuJoCo(K) − MuJoCo(2K)|.
    pub mujoco_step: f64,
    /// max |reference(4×) − reference(8×)|.
    pub reference_step: f64,
    /// The tolerance on `analytic_mujoco`.
    pub tolerance: f64,
    /// `analytic_mujoco ≤ tolerance`.
    pub pass: bool,
}

/// The comparison of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ThreeWay {
    /// Per body and quantity, in model order.
    pub rows: Vec<PeerRow>,
    /// Every row passes.
    pub pass: bool,
    /// The steps of the runs compared.
    pub steps: Steps,
    /// The span compared, s.
    pub horizon: f64,
    /// `mujoco numpy` versions.
    pub versions: String,
}

/// The quantities, with their units, columns and round-off floors.
const QUANTITIES: [(&str, &str, f64); 4] = [
    ("position", "m", 1e-9),
    ("angle", "rad", 1e-8),
    ("velocity", "m/s", 1e-8),
    ("rate", "rad/s", 1e-7),
];

/// Three significant digits, never rounded to zero (the differences judged here sit far
/// below the golden summaries' zero floor).
fn round(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:.3e}")
    }
}

const R: [&str; 9] = [
    "R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33",
];

/// The columns of one body in one trace.
struct BodyColumns {
    x: [usize; 3],
    v: [usize; 3],
    /// R11…R33 of a rigid body, or qx qy qz of a link.
    attitude: Vec<usize>,
    /// Wx Wy Wz or wx wy wz.
    rate: [usize; 3],
}

impl BodyColumns {
    fn find(t: &Trace, body: &str) -> Result<Self, HarnessError> {
        let c = |q: &str| {
            t.column(&format!("{body}.{q}")).ok_or_else(|| {
                HarnessError::Other(format!("{}: no column {body}.{q}", t.path.display()))
            })
        };
        let three = |a: [&str; 3]| -> Result<[usize; 3], HarnessError> {
            Ok([c(a[0])?, c(a[1])?, c(a[2])?])
        };
        let rigid = t.column(&format!("{body}.R11")).is_some();
        Ok(Self {
            x: three(["x", "y", "z"])?,
            v: three(["vx", "vy", "vz"])?,
            attitude: if rigid {
                R.iter().map(|q| c(q)).collect::<Result<_, _>>()?
            } else {
                three(["qx", "qy", "qz"])?.to_vec()
            },
            rate: if rigid {
                three(["Wx", "Wy", "Wz"])?
            } else {
                three(["wx", "wy", "wz"])?
            },
        })
    }
}

fn vec3(row: &[f64], c: &[usize; 3]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(row[c[0]], row[c[1]], row[c[2]])
}

/// The difference of one quantity between two rows.
fn difference(q: &str, a: (&[f64], &BodyColumns), b: (&[f64], &BodyColumns)) -> f64 {
    match q {
        "position" => (vec3(a.0, &a.1.x) - vec3(b.0, &b.1.x)).norm(),
        "velocity" => (vec3(a.0, &a.1.v) - vec3(b.0, &b.1.v)).norm(),
        "rate" => (vec3(a.0, &a.1.rate) - vec3(b.0, &b.1.rate)).norm(),
        _ if a.1.attitude.len() == 9 => {
            let m = |r: &[f64], c: &[usize]| nalgebra::Matrix3::from_fn(|i, j| r[c[3 * i + j]]);
            let d = m(a.0, &a.1.attitude).transpose() * m(b.0, &b.1.attitude);
            let w = nalgebra::Vector3::new(
                d[(2, 1)] - d[(1, 2)],
                d[(0, 2)] - d[(2, 0)],
                d[(1, 0)] - d[(0, 1)],
            );
            (0.5 * w.norm()).atan2(0.5 * (d.trace() - 1.0))
        }
        _ => {
            let c = |r: &[f64], c: &[usize]| nalgebra::Vector3::new(r[c[0]], r[c[1]], r[c[2]]);
            let (p, q) = (c(a.0, &a.1.attitude), c(b.0, &b.1.attitude));
            p.cross(&q).norm().atan2(p.dot(&q))
        }
    }
}

/// max over rows of the difference of `q` of `body` between traces `a` and `b`.
fn max_difference(a: &Trace, b: &Trace, body: &str, q: &str) -> Result<f64, HarnessError> {
    let (ca, cb) = (BodyColumns::find(a, body)?, BodyColumns::find(b, body)?);
    let mut worst = 0.0_f64;
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        let d = difference(q, (ra, &ca), (rb, &cb));
        if d.is_nan() || d > worst {
            worst = d;
        }
    }
    Ok(worst)
}

impl ThreeWay {
    /// Compares the runs of `system`.
    pub fn compare(
        system: &System,
        runs: &Runs,
        steps: Steps,
        versions: String,
    ) -> Result<Self, HarnessError> {
        let all = [
            runs.reference,
            runs.reference_fine,
            runs.rapier,
            runs.mujoco,
            runs.mujoco_fine,
        ];
        let times = runs.reference.times();
        for t in &all[1..] {
            let other = t.times();
            if other.len() != times.len()
                || other.iter().zip(&times).any(|(a, b)| (a - b).abs() > 1e-9)
            {
                return Err(HarnessError::Other(format!(
                    "{}: its rows are not at the times of {} ({} rows against {})",
                    t.path.display(),
                    runs.reference.path.display(),
                    other.len(),
                    times.len()
                )));
            }
        }
        let mut rows = Vec::new();
        for body in system.body_names() {
            for (quantity, unit, floor) in QUANTITIES {
                let d = |a: &Trace, b: &Trace| max_difference(a, b, body, quantity);
                let mujoco_step = d(runs.mujoco, runs.mujoco_fine)?;
                let reference_step = d(runs.reference, runs.reference_fine)?;
                let analytic_mujoco = d(runs.reference_fine, runs.mujoco_fine)?;
                let tolerance = (mujoco_step + reference_step).max(floor);
                rows.push(PeerRow {
                    body: body.to_string(),
                    quantity,
                    unit,
                    analytic_rapier: d(runs.reference_fine, runs.rapier)?,
                    analytic_mujoco,
                    rapier_mujoco: d(runs.rapier, runs.mujoco_fine)?,
                    mujoco_step,
                    reference_step,
                    tolerance,
                    pass: analytic_mujoco <= tolerance,
                });
            }
        }
        Ok(Self {
            pass: rows.iter().all(|r| r.pass),
            rows,
            steps,
            horizon: times.last().copied().unwrap_or(0.0),
            versions,
        })
    }

    /// The comparison as JSON (`peer/three-way.json`).
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "pass": self.pass,
            "horizon": self.horizon,
            "mujoco_numpy_versions": self.versions,
            "steps": {
                "reference": self.steps.reference,
                "rapier": self.steps.rapier,
                "mujoco": self.steps.mujoco,
            },
            "rows": self.rows.iter().map(|r| serde_json::json!({
                "body": r.body,
                "quantity": r.quantity,
                "unit": r.unit,
                "analytic_rapier": r.analytic_rapier,
                "analytic_mujoco": r.analytic_mujoco,
                "rapier_mujoco": r.rapier_mujoco,
                "mujoco_step": r.mujoco_step,
                "reference_step": r.reference_step,
                "tolerance": r.tolerance,
                "pass": r.pass,
            })).collect::<Vec<_>>(),
        })
    }

    /// The section of `crossval.md`.
    pub fn markdown(&self) -> String {
        let mut md = String::new();
        let _ = writeln!(
            md,
            "\n## Three-way comparison: analytic, rapier, MuJoCo\n\nVerdict on MuJoCo: **{}**. \
             Over [0, {} s], every control step. Analytic: the reference (RKMK4, step {} s, on the \
             model the engine simulates); rapier: step {} s (the finest rung); MuJoCo {}: RK4, \
             step {} s, from the reference's first row with its inputs replayed. MuJoCo is judged \
             against the reference: tolerance = |MuJoCo(2h) − MuJoCo(h)| + |reference(2h) − \
             reference(h)|, at least the round-off floor (docs/crossval.md §7).\n",
            if self.pass { "PASS" } else { "FAIL" },
            round(self.horizon),
            round(self.steps.reference),
            round(self.steps.rapier),
            self.versions.split(' ').next().unwrap_or(""),
            round(self.steps.mujoco),
        );
        let _ = writeln!(
            md,
            "| body | quantity | unit | analytic − rapier | analytic − MuJoCo | rapier − MuJoCo | MuJoCo step | reference step | tolerance | verdict |\n|---|---|---|---|---|---|---|---|---|---|"
        );
        for r in &self.rows {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.body,
                r.quantity,
                r.unit,
                round(r.analytic_rapier),
                round(r.analytic_mujoco),
                round(r.rapier_mujoco),
                round(r.mujoco_step),
                round(r.reference_step),
                round(r.tolerance),
                if r.pass { "pass" } else { "FAIL" }
            );
        }
        md
    }

    /// The lines `slung crossval` prints: per body, its position and angle.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "  MuJoCo peer (RK4, h = {} s) against the reference, per body (position, angle):\n",
            round(self.steps.mujoco)
        );
        for r in self
            .rows
            .iter()
            .filter(|r| r.quantity == "position" || r.quantity == "angle")
        {
            let _ = writeln!(
                s,
                "    {:<16} {:<8} analytic−MuJoCo {:>10} ≤ {:>10}  (analytic−rapier {:>10}, rapier−MuJoCo {:>10})  {}",
                r.body,
                r.quantity,
                round(r.analytic_mujoco),
                round(r.tolerance),
                round(r.analytic_rapier),
                round(r.rapier_mujoco),
                if r.pass { "pass" } else { "FAIL" }
            );
        }
        let _ = writeln!(
            s,
            "  MuJoCo peer: {}",
            if self.pass { "PASS" } else { "FAIL" }
        );
        s
    }
}
