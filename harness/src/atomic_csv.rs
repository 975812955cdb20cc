//! Atomically written CSV files of numbers: the trace and the control trace.
//!
//! Numbers are written in the shortest form that reads back to the same bits (the
//! Żmij algorithm, crate `zmij`, the formatter `serde_json` uses): no allocation per
//! value, where `format!` cost more than the plant's step. `NaN`, `inf` and `-inf` are
//! written as such, and every CSV reader that parses Rust's or C's floats reads them
//! back. The text is made on a writer thread: the run's loop only copies each row into
//! a block, so that on a machine with a second core writing costs the run almost
//! nothing (docs/performance.md, "End to end").

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

use crate::HarnessError;

/// The most bytes one value takes in a row, its separator included: the longest
/// shortest round-trip form of an f64 (`-2.2250738585072014e-308`, 24 characters) and a
/// comma or newline. Output estimates use it as a bound.
pub const MAX_VALUE_BYTES: u64 = 25;

/// Rows per block handed to the writer thread.
const BLOCK_ROWS: usize = 256;
/// Blocks in flight: beyond this the run waits for the writer (memory stays bounded).
const BLOCKS_IN_FLIGHT: usize = 4;

/// A CSV file of named numeric columns, written through a hidden temporary file that is
/// renamed into place only by [`AtomicCsv::finish`]. Dropped unfinished (a failed or
/// interrupted run), every row written so far is kept as `<stem>.failed.csv`, so an
/// earlier complete file under the final name is never lost or half-overwritten, no
/// hidden partial file is left, and the partial rows are plainly marked.
pub struct AtomicCsv {
    tmp: PathBuf,
    target: PathBuf,
    failed: PathBuf,
    width: usize,
    rows: usize,
    /// Rows not yet handed to the writer, row-major.
    block: Vec<f64>,
    blocks: Option<SyncSender<Vec<f64>>>,
    spare: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<std::io::Result<()>>>,
    /// The file is in place (or kept as failed): nothing left to do on drop.
    settled: bool,
}

impl AtomicCsv {
    /// Starts `path` with the header `columns`.
    pub fn create(path: &Path, columns: &[String]) -> Result<Self, HarnessError> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "data".into());
        let tmp = dir.join(format!(".{stem}.partial.csv"));
        let failed = dir.join(format!("{stem}.failed.csv"));
        // The header through the csv crate, which quotes a name that needs it.
        let mut header = csv::Writer::from_writer(Vec::new());
        header
            .write_record(columns)
            .map_err(|e| HarnessError::Other(format!("{}: {e}", tmp.display())))?;
        let header = header
            .into_inner()
            .map_err(|e| HarnessError::Other(format!("{}: {e}", tmp.display())))?;
        let mut file = File::create(&tmp).map_err(|source| HarnessError::Io {
            path: tmp.clone(),
            what: "cannot create the file",
            source,
        })?;
        if let Err(source) = file.write_all(&header) {
            drop(file);
            let _ = std::fs::remove_file(&tmp);
            return Err(HarnessError::Io {
                path: tmp,
                what: "cannot write the file",
                source,
            });
        }
        let (blocks, incoming) = sync_channel::<Vec<f64>>(BLOCKS_IN_FLIGHT);
        let (recycle, spare) = sync_channel::<Vec<f64>>(BLOCKS_IN_FLIGHT + 1);
        let width = columns.len();
        let writer = std::thread::Builder::new()
            .name("slung-csv".into())
            .spawn(move || write_blocks(file, width, incoming, recycle))
            .map_err(|e| HarnessError::Other(format!("cannot start the writer thread: {e}")))?;
        Ok(Self {
            tmp,
            target: path.to_path_buf(),
            failed,
            width,
            rows: 0,
            block: Vec::with_capacity(BLOCK_ROWS * width),
            blocks: Some(blocks),
            spare,
            writer: Some(writer),
            settled: false,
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
        self.block.extend_from_slice(values);
        self.rows += 1;
        if self.block.len() >= BLOCK_ROWS * self.width.max(1) {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Sends the rows collected so far to the writer.
    fn hand_over(&mut self) -> Result<(), HarnessError> {
        if self.block.is_empty() {
            return Ok(());
        }
        let next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BLOCK_ROWS * self.width));
        let full = std::mem::replace(&mut self.block, next);
        let sent = self.blocks.as_ref().map(|b| b.send(full));
        match sent {
            Some(Ok(())) | None => Ok(()),
            // The writer stopped: it failed, and says why when joined.
            Some(Err(_)) => Err(self.join_writer().err().unwrap_or_else(|| {
                HarnessError::Other(format!("{}: the writer thread stopped", self.tmp.display()))
            })),
        }
    }

    /// Closes the channel and waits for the writer: every row handed over is then in the
    /// file (flushed and synced), or the error says why not.
    fn join_writer(&mut self) -> Result<(), HarnessError> {
        self.blocks = None;
        let Some(writer) = self.writer.take() else {
            return Ok(());
        };
        match writer.join() {
            Ok(Ok(())) => Ok(()),
            Ok(Err(source)) => Err(HarnessError::Io {
                path: self.tmp.clone(),
                what: "cannot write the file",
                source,
            }),
            Err(_) => Err(HarnessError::Other(format!(
                "{}: the writer thread panicked",
                self.tmp.display()
            ))),
        }
    }

    /// Where a failed run's partial rows end up.
    pub fn failed_path(&self) -> &Path {
        &self.failed
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Writes every row, syncs and moves the file to its final name.
    pub fn finish(mut self) -> Result<PathBuf, HarnessError> {
        let done = self.hand_over().and_then(|_| self.join_writer());
        if let Err(e) = done {
            self.keep_as_failed();
            return Err(e);
        }
        let moved = std::fs::rename(&self.tmp, &self.target).map_err(|source| HarnessError::Io {
            path: self.target.clone(),
            what: "cannot move the file into place",
            source,
        });
        if let Err(e) = moved {
            self.keep_as_failed();
            return Err(e);
        }
        self.settled = true;
        Ok(self.target.clone())
    }

    /// The rows written so far under `<stem>.failed.csv`, the hidden temporary gone
    /// (removed when it cannot be renamed).
    fn keep_as_failed(&mut self) {
        if std::fs::rename(&self.tmp, &self.failed).is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        self.settled = true;
    }
}

impl Drop for AtomicCsv {
    fn drop(&mut self) {
        if !self.settled {
            // Unfinished: whatever still fits is kept (on a full disk, the rows that
            // reached it).
            let _ = self.hand_over();
            let _ = self.join_writer();
            self.keep_as_failed();
        }
    }
}

/// The writer thread: formats each block's rows and writes them; flushes and syncs the
/// file when the run closes the channel. Stops at the first error, which the run sees
/// at its next hand-over or at the end.
fn write_blocks(
    file: File,
    width: usize,
    incoming: Receiver<Vec<f64>>,
    recycle: SyncSender<Vec<f64>>,
) -> std::io::Result<()> {
    let mut out = BufWriter::with_capacity(1 << 16, file);
    let mut number = zmij::Buffer::new();
    let mut line: Vec<u8> = Vec::with_capacity(width * MAX_VALUE_BYTES as usize);
    for mut block in incoming {
        for row in block.chunks(width.max(1)) {
            line.clear();
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(b',');
                }
                line.extend_from_slice(number.format(*v).as_bytes());
            }
            line.push(b'\n');
            out.write_all(&line)?;
        }
        block.clear();
        let _ = recycle.try_send(block);
    }
    let file = out.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()
}
