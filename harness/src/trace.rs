//! The trace CSV of DESIGN.md §6 (reference: `docs/trace-format.md`), for every kind of
//! system, written so that a failed run never leaves a half-written file under the final
//! name.
//!
//! Columns: `t`; the rigid payload (Ch. 4) as a rigid body; then per vehicle, in model
//! order, the quadrotor as a rigid body with its input, and the point mass, direction
//! and angular velocity of every link of its cable, vehicle to payload.

use std::path::{Path, PathBuf};

use slung_models::System;
use slung_plant::{Input, RigidBodyState, SystemState};

use crate::atomic_csv::AtomicCsv;
use crate::HarnessError;

/// The columns of a rigid body: position, velocity, R row-major, Ω.
pub const RIGID: [&str; 18] = [
    "x", "y", "z", "vx", "vy", "vz", "R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33",
    "Wx", "Wy", "Wz",
];
/// The columns of a vehicle's input.
pub const INPUT: [&str; 4] = ["f", "M1", "M2", "M3"];
/// The columns of a cable link: its point mass's position and velocity, q, ω.
pub const LINK: [&str; 12] = [
    "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "wx", "wy", "wz",
];

/// The column names of a trace of `model`, in order.
pub fn columns(model: &System) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    if let Some(p) = model.rigid_payload() {
        c.extend(RIGID.iter().map(|k| format!("{}.{k}", p.name)));
    }
    for (i, q) in model.quadrotors().enumerate() {
        c.extend(
            RIGID
                .iter()
                .chain(INPUT.iter())
                .map(|k| format!("{}.{k}", q.name)),
        );
        for l in model.cable(i) {
            c.extend(LINK.iter().map(|k| format!("{}.{k}", l.name)));
        }
    }
    c
}

fn rigid(b: &RigidBodyState, out: &mut Vec<f64>) {
    out.extend(b.x.iter());
    out.extend(b.v.iter());
    for i in 0..3 {
        for j in 0..3 {
            out.push(b.r[(i, j)]);
        }
    }
    out.extend(b.omega.iter());
}

/// One row for `state` with `inputs` (one per vehicle) held over the step that starts
/// there.
pub fn row(model: &System, state: &SystemState, inputs: &[Input], out: &mut Vec<f64>) {
    out.clear();
    out.push(state.t());
    if let Some(p) = state.rigid_payload() {
        rigid(p, out);
    }
    for i in 0..model.vehicle_count() {
        rigid(&state.vehicle(model, i), out);
        let u = inputs.get(i).copied().unwrap_or_else(Input::zero);
        out.push(u.f);
        out.extend(u.moment.iter());
        for (l, p) in state.links(i).iter().zip(state.link_points(model, i)) {
            out.extend(p.x.iter());
            out.extend(p.v.iter());
            out.extend(l.q.iter());
            out.extend(l.omega.iter());
        }
    }
}

/// Writes the trace of one run through [`AtomicCsv`]: complete under its final name or
/// not there at all (a failed run leaves `<stem>.failed.csv`).
pub struct TraceWriter {
    csv: AtomicCsv,
    model: System,
    buffer: Vec<f64>,
}

impl TraceWriter {
    /// Starts `path` for `model`, writing the header.
    pub fn create(path: &Path, model: &System) -> Result<Self, HarnessError> {
        Ok(Self {
            csv: AtomicCsv::create(path, &columns(model))?,
            model: model.clone(),
            buffer: Vec::new(),
        })
    }

    /// Appends the row of `state` and `inputs`.
    pub fn write(&mut self, state: &SystemState, inputs: &[Input]) -> Result<(), HarnessError> {
        row(&self.model, state, inputs, &mut self.buffer);
        self.csv.write(&self.buffer)
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.csv.rows()
    }

    /// Flushes and moves the trace to its final name.
    pub fn finish(self) -> Result<PathBuf, HarnessError> {
        self.csv.finish()
    }

    /// Where a failed run's partial trace ends up.
    pub fn failed_path(&self) -> &Path {
        self.csv.failed_path()
    }
}
