//! The trace CSV of an assembly (DESIGN.md §6, docs/trace-format.md "Assemblies"):
//! `t`, the payload, then per vehicle the quadrotor and its cable links (vehicle to
//! payload), all in the thesis frame. Written atomically like the vehicle trace.

use std::path::{Path, PathBuf};

use slung_models::PayloadAssembly;
use slung_plant::{AssemblyState, Input, RigidBodyState};

use crate::atomic_csv::AtomicCsv;
use crate::HarnessError;

const RIGID: [&str; 18] = [
    "x", "y", "z", "vx", "vy", "vz", "R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33",
    "Wx", "Wy", "Wz",
];
const INPUT: [&str; 4] = ["f", "M1", "M2", "M3"];
const LINK: [&str; 12] = [
    "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "wx", "wy", "wz",
];

/// The column names of a trace of `model`, in order.
pub fn columns(model: &PayloadAssembly) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    let p = &model.payload.name;
    c.extend(RIGID.iter().map(|k| format!("{p}.{k}")));
    for carrier in &model.carriers {
        let q = &carrier.quadrotor.name;
        c.extend(RIGID.iter().chain(INPUT.iter()).map(|k| format!("{q}.{k}")));
        for l in &carrier.cable {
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
pub fn row(model: &PayloadAssembly, state: &AssemblyState, inputs: &[Input], out: &mut Vec<f64>) {
    out.clear();
    out.push(state.t);
    rigid(&state.payload, out);
    for (i, c) in state.carriers.iter().enumerate() {
        rigid(&state.vehicle(model, i), out);
        let u = inputs.get(i).copied().unwrap_or_else(Input::zero);
        out.push(u.f);
        out.extend(u.moment.iter());
        for (l, p) in c.links.iter().zip(state.link_points(model, i)) {
            out.extend(p.x.iter());
            out.extend(p.v.iter());
            out.extend(l.q.iter());
            out.extend(l.omega.iter());
        }
    }
}

/// Writes an assembly trace through [`AtomicCsv`].
pub struct AssemblyTraceWriter {
    csv: AtomicCsv,
    model: PayloadAssembly,
    buffer: Vec<f64>,
}

impl AssemblyTraceWriter {
    /// Starts `path` for `model`, writing the header.
    pub fn create(path: &Path, model: &PayloadAssembly) -> Result<Self, HarnessError> {
        Ok(Self {
            csv: AtomicCsv::create(path, &columns(model), "trace")?,
            model: model.clone(),
            buffer: Vec::new(),
        })
    }

    /// Appends the row of `state` and `inputs`.
    pub fn write(&mut self, state: &AssemblyState, inputs: &[Input]) -> Result<(), HarnessError> {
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
