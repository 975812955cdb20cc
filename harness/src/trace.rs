//! The trace CSV of DESIGN.md §6 (reference: `docs/trace-format.md`), written so that a
//! failed run never leaves a half-written file under the final name.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use slung_models::VehicleModel;
use slung_plant::{Input, State};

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

/// Writes `DIR/<name>` through a temporary file renamed into place by [`finish`].
/// Dropped without `finish`, the temporary becomes `<stem>.failed.csv`, so the previous
/// complete trace (if any) is untouched and the partial one is plainly marked.
///
/// [`finish`]: TraceWriter::finish
pub struct TraceWriter {
    writer: Option<csv::Writer<BufWriter<File>>>,
    tmp: PathBuf,
    target: PathBuf,
    failed: PathBuf,
    buffer: Vec<f64>,
    text: Vec<String>,
    rows: usize,
}

impl TraceWriter {
    /// Starts `path` for `model`, writing the header.
    pub fn create(path: &Path, model: &VehicleModel) -> Result<Self, HarnessError> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "trace".into());
        let tmp = dir.join(format!(".{stem}.partial.csv"));
        let failed = dir.join(format!("{stem}.failed.csv"));
        let file = File::create(&tmp).map_err(|source| HarnessError::Io {
            path: tmp.clone(),
            what: "cannot create the trace",
            source,
        })?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(file));
        writer
            .write_record(columns(model))
            .map_err(|e| csv_error(&tmp, e))?;
        Ok(Self {
            writer: Some(writer),
            tmp,
            target: path.to_path_buf(),
            failed,
            buffer: Vec::new(),
            text: Vec::new(),
            rows: 0,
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
        self.text.clear();
        // Shortest representation that reads back to the same f64.
        self.text.extend(self.buffer.iter().map(|v| format!("{v}")));
        if let Some(w) = self.writer.as_mut() {
            w.write_record(&self.text)
                .map_err(|e| csv_error(&self.tmp, e))?;
        }
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes and moves the trace to its final name.
    pub fn finish(mut self) -> Result<PathBuf, HarnessError> {
        if let Some(w) = self.writer.take() {
            let inner = w
                .into_inner()
                .map_err(|e| HarnessError::Other(format!("{}: {e}", self.tmp.display())))?;
            let file = inner.into_inner().map_err(|e| HarnessError::Io {
                path: self.tmp.clone(),
                what: "cannot flush the trace",
                source: e.into_error(),
            })?;
            file.sync_all().map_err(|source| HarnessError::Io {
                path: self.tmp.clone(),
                what: "cannot flush the trace",
                source,
            })?;
        }
        std::fs::rename(&self.tmp, &self.target).map_err(|source| HarnessError::Io {
            path: self.target.clone(),
            what: "cannot move the trace into place",
            source,
        })?;
        Ok(self.target.clone())
    }

    /// Where a failed run's partial trace ends up.
    pub fn failed_path(&self) -> &Path {
        &self.failed
    }
}

impl Drop for TraceWriter {
    fn drop(&mut self) {
        if let Some(w) = self.writer.take() {
            drop(w);
            let _ = std::fs::rename(&self.tmp, &self.failed);
        }
    }
}

fn csv_error(path: &Path, e: csv::Error) -> HarnessError {
    HarnessError::Other(format!("{}: cannot write the trace: {e}", path.display()))
}
