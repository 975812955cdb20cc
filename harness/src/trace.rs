//! The trace CSV of DESIGN.md §6 (reference: `docs/trace-format.md`), written so that a
//! failed run never leaves a half-written file under the final name.

use std::path::{Path, PathBuf};

use slung_models::VehicleModel;
use slung_plant::{Input, State};

use crate::atomic_csv::AtomicCsv;
use crate::HarnessError;

/// The column names of a trace of `model`, in order.
pub fn columns(model: &VehicleModel) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    let q = &model.quadrotor.name;
    for s in ["x", "y", "z", "vx", "vy", "vz"] {
        c.push(format!("{q}.{s}"));
    }
    for i in 1..=3 {
        for j in 1..=3 {
            c.push(format!("{q}.R{i}{j}"));
        }
    }
    for s in ["Wx", "Wy", "Wz", "f", "M1", "M2", "M3"] {
        c.push(format!("{q}.{s}"));
    }
    for l in &model.cable {
        for s in [
            "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "wx", "wy", "wz",
        ] {
            c.push(format!("{}.{s}", l.name));
        }
    }
    c
}

/// One row of values for `state` with `input` held over the step that starts there.
pub fn row(model: &VehicleModel, state: &State, input: &Input, out: &mut Vec<f64>) {
    out.clear();
    let b = &state.body;
    out.push(state.t);
    out.extend(b.x.iter());
    out.extend(b.v.iter());
    for i in 0..3 {
        for j in 0..3 {
            out.push(b.r[(i, j)]);
        }
    }
    out.extend(b.omega.iter());
    out.push(input.f);
    out.extend(input.moment.iter());
    let pos = state.link_positions(model);
    let vel = state.link_velocities(model);
    for (i, l) in state.links.iter().enumerate() {
        out.extend(pos[i].iter());
        out.extend(vel[i].iter());
        out.extend(l.q.iter());
        out.extend(l.omega.iter());
    }
}

/// Writes the trace of one run through [`AtomicCsv`]: complete under its final name or
/// not there at all (a failed run leaves `<stem>.failed.csv`).
pub struct TraceWriter {
    csv: AtomicCsv,
    buffer: Vec<f64>,
}

impl TraceWriter {
    /// Starts `path` for `model`, writing the header.
    pub fn create(path: &Path, model: &VehicleModel) -> Result<Self, HarnessError> {
        Ok(Self {
            csv: AtomicCsv::create(path, &columns(model), "trace")?,
            buffer: Vec::new(),
        })
    }

    /// Appends the row of `state` and `input`.
    pub fn write(
        &mut self,
        model: &VehicleModel,
        state: &State,
        input: &Input,
    ) -> Result<(), HarnessError> {
        row(model, state, input, &mut self.buffer);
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
