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

use crate::atomic_csv::{AtomicCsv, TableFormat};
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

/// A rigid body's columns. Rows are built from fixed-size pieces, each appended with one
/// copy, rather than value by value.
fn rigid(b: &RigidBodyState) -> [f64; 18] {
    let (x, v, r, w) = (&b.x, &b.v, &b.r, &b.omega);
    [
        x[0],
        x[1],
        x[2],
        v[0],
        v[1],
        v[2],
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
        w[0],
        w[1],
        w[2],
    ]
}

/// One row for `state` with `inputs` (one per vehicle) held over the step that starts
/// there.
pub fn row(model: &System, state: &SystemState, inputs: &[Input], out: &mut Vec<f64>) {
    out.clear();
    append_row(model, state, inputs, out);
}

/// [`row`] pushed onto the end of `out`, which keeps what it holds.
pub fn append_row(model: &System, state: &SystemState, inputs: &[Input], out: &mut Vec<f64>) {
    out.push(state.t());
    if let Some(p) = state.rigid_payload() {
        out.extend_from_slice(&rigid(p));
    }
    for i in 0..model.vehicle_count() {
        out.extend_from_slice(&rigid(&state.vehicle(model, i)));
        let u = inputs.get(i).copied().unwrap_or_else(Input::zero);
        out.extend_from_slice(&[u.f, u.moment[0], u.moment[1], u.moment[2]]);
        // Twelve values a link, written in place as its point comes (a Ch. 4 cable's
        // from the payload up): no vector of points per row.
        let links = state.links(i);
        let start = out.len();
        out.resize(start + 12 * links.len(), 0.0);
        let cells = &mut out[start..];
        state.visit_link_points(model, i, |j, p| {
            let Some(l) = links.get(j) else { return };
            let (x, v, q, w) = (&p.x, &p.v, &l.q, &l.omega);
            cells[12 * j..12 * j + 12].copy_from_slice(&[
                x[0], x[1], x[2], v[0], v[1], v[2], q[0], q[1], q[2], w[0], w[1], w[2],
            ]);
        });
    }
}

/// Writes the trace of one run through [`AtomicCsv`]: complete under its final name or
/// not there at all (a failed run leaves `<stem>.failed.csv`).
pub struct TraceWriter {
    csv: AtomicCsv,
    model: System,
}

impl TraceWriter {
    /// Starts `path` for `model`, writing the header.
    pub fn create(path: &Path, model: &System) -> Result<Self, HarnessError> {
        Self::create_as(path, model, TableFormat::Csv)
    }

    /// Starts `path` for `model` as `format` (Parquet: the same columns, under the same
    /// names).
    pub fn create_as(
        path: &Path,
        model: &System,
        format: TableFormat,
    ) -> Result<Self, HarnessError> {
        Ok(Self {
            csv: AtomicCsv::create_as(path, &columns(model), format)?,
            model: model.clone(),
        })
    }

    /// Appends the row of `state` and `inputs`.
    pub fn write(&mut self, state: &SystemState, inputs: &[Input]) -> Result<(), HarnessError> {
        let model = &self.model;
        self.csv
            .write_with(|block| append_row(model, state, inputs, block))
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.csv.rows()
    }

    /// Flushes and moves the trace to its final name.
    pub fn finish(self) -> Result<PathBuf, HarnessError> {
        self.csv.finish()
    }

    /// Ends an unfinished trace as [`AtomicCsv::keep_failed`] does; true when it holds
    /// every row written to it.
    pub fn keep_failed(self) -> bool {
        self.csv.keep_failed()
    }

    /// Where a failed run's partial trace ends up.
    pub fn failed_path(&self) -> &Path {
        self.csv.failed_path()
    }
}
