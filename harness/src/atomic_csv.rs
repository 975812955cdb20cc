//! Atomically written CSV files of numbers: the trace and the control trace.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::HarnessError;

/// A CSV file of named numeric columns, written through a hidden temporary file that is
/// renamed into place only by [`AtomicCsv::finish`]. Dropped unfinished (a failed run),
/// the temporary becomes `<stem>.failed.csv`, so an earlier complete file under the final
/// name is never lost or half-overwritten, and the partial rows are plainly marked.
pub struct AtomicCsv {
    writer: Option<csv::Writer<BufWriter<File>>>,
    tmp: PathBuf,
    target: PathBuf,
    failed: PathBuf,
    width: usize,
    text: Vec<String>,
    rows: usize,
    what: &'static str,
}

impl AtomicCsv {
    /// Starts `path` with the header `columns`; `what` names the file in errors
    /// ("trace", "control trace").
    pub fn create(
        path: &Path,
        columns: &[String],
        what: &'static str,
    ) -> Result<Self, HarnessError> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "data".into());
        let tmp = dir.join(format!(".{stem}.partial.csv"));
        let failed = dir.join(format!("{stem}.failed.csv"));
        let file = File::create(&tmp).map_err(|source| HarnessError::Io {
            path: tmp.clone(),
            what: "cannot create the file",
            source,
        })?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(file));
        writer
            .write_record(columns)
            .map_err(|e| csv_error(&tmp, what, e))?;
        Ok(Self {
            writer: Some(writer),
            tmp,
            target: path.to_path_buf(),
            failed,
            width: columns.len(),
            text: Vec::new(),
            rows: 0,
            what,
        })
    }

    /// Appends one row (as many values as columns).
    pub fn write(&mut self, values: &[f64]) -> Result<(), HarnessError> {
        if values.len() != self.width {
            return Err(HarnessError::Other(format!(
                "{}: a row of {} values for {} columns",
                self.tmp.display(),
                values.len(),
                self.width
            )));
        }
        self.text.clear();
        self.text.extend(values.iter().map(|v| format!("{v}")));
        if let Some(w) = self.writer.as_mut() {
            w.write_record(&self.text)
                .map_err(|e| csv_error(&self.tmp, self.what, e))?;
        }
        self.rows += 1;
        Ok(())
    }

    /// Where a failed run's partial rows end up.
    pub fn failed_path(&self) -> &Path {
        &self.failed
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes and moves the file to its final name.
    pub fn finish(mut self) -> Result<PathBuf, HarnessError> {
        if let Some(w) = self.writer.take() {
            let inner = w
                .into_inner()
                .map_err(|e| HarnessError::Other(format!("{}: {e}", self.tmp.display())))?;
            let file = inner.into_inner().map_err(|e| HarnessError::Io {
                path: self.tmp.clone(),
                what: "cannot flush the file",
                source: e.into_error(),
            })?;
            file.sync_all().map_err(|source| HarnessError::Io {
                path: self.tmp.clone(),
                what: "cannot flush the file",
                source,
            })?;
        }
        std::fs::rename(&self.tmp, &self.target).map_err(|source| HarnessError::Io {
            path: self.target.clone(),
            what: "cannot move the file into place",
            source,
        })?;
        Ok(self.target.clone())
    }
}

impl Drop for AtomicCsv {
    fn drop(&mut self) {
        if let Some(w) = self.writer.take() {
            drop(w);
            let _ = std::fs::rename(&self.tmp, &self.failed);
        }
    }
}

fn csv_error(path: &Path, what: &str, e: csv::Error) -> HarnessError {
    HarnessError::Other(format!("{}: cannot write the {what}: {e}", path.display()))
}
