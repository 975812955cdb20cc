//! Atomically written tables of numbers, CSV or Parquet: the trace and the control
//! trace.
//!
//! Numbers are written in the shortest form that reads back to the same bits (the
//! Żmij algorithm, crate `zmij`, the formatter `serde_json` uses): no allocation per
//! value, where `format!` cost more than the plant's step. `NaN`, `inf` and `-inf` are
//! written as such, and every CSV reader that parses Rust's or C's floats reads them
//! back. The text is made on a writer thread: the run's loop only copies each row into
//! a block, so that on a machine with a second core writing costs the run almost
//! nothing (docs/performance.md, "End to end").
//!
//! Parquet (`slung run --format parquet`) writes the same columns, under the same names,
//! as required doubles in PLAIN encoding, no dictionary, no statistics and no
//! compression: the bits of every value as they are, 3.4–4× fewer instructions than
//! the text and 2.2–2.3× fewer bytes (docs/performance.md).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;

use parquet::basic::{Encoding, Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::writeback::{ParquetSink, WrittenFile};
use crate::HarnessError;

/// The most bytes one value takes in a row, its separator included: the longest
/// shortest round-trip form of an f64 (`-2.2250738585072014e-308`, 24 characters) and a
/// comma or newline. Output estimates use it as a bound.
pub const MAX_VALUE_BYTES: u64 = 25;

/// Values per block handed to the writer thread (whole rows, at least one): small
/// enough that the writer starts early, even when rows are few (the README's run has
/// 201), so that little is left to write when the loop ends; large enough that handing
/// over costs nothing beside formatting the block.
const BLOCK_VALUES: usize = 4096;
/// Blocks in flight: beyond this the run waits for the writer (memory stays bounded).
const BLOCKS_IN_FLIGHT: usize = 16;
/// The values a Parquet row group holds at most (8 bytes each, 1 MiB): the writer
/// thread keeps one group's columns in memory, and writes each group as soon as it is
/// full, during the run rather than after it.
const GROUP_VALUES: usize = 1 << 17;

/// How a table is written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum TableFormat {
    /// Text: a header line and one line per row, each value in its shortest round-trip
    /// form (docs/trace-format.md).
    #[default]
    Csv,
    /// Apache Parquet: one required double column per CSV column, under its name.
    Parquet,
}

impl TableFormat {
    /// The file name extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            TableFormat::Csv => "csv",
            TableFormat::Parquet => "parquet",
        }
    }
}

/// A CSV (or Parquet) file of named numeric columns, written through a hidden temporary
/// file that is renamed into place only by [`AtomicCsv::finish`]. Dropped unfinished (a
/// failed or interrupted run), every row written so far is kept as `<stem>.failed.csv`
/// (`.failed.parquet`, a complete Parquet file of those rows), so an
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
    /// A write failed (a full disk): the file holds only the rows that fit.
    cut_short: bool,
}

impl AtomicCsv {
    /// Starts the CSV file `path` with the header `columns`.
    pub fn create(path: &Path, columns: &[String]) -> Result<Self, HarnessError> {
        Self::create_as(path, columns, TableFormat::Csv)
    }

    /// Starts `path` with the columns `columns`, written as `format` (the caller names
    /// the file, its extension included).
    pub fn create_as(
        path: &Path,
        columns: &[String],
        format: TableFormat,
    ) -> Result<Self, HarnessError> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "data".into());
        let ext = format.extension();
        let tmp = dir.join(format!(".{stem}.partial.{ext}"));
        let failed = dir.join(format!("{stem}.failed.{ext}"));
        if format == TableFormat::Parquet {
            return Self::start_parquet(path, columns, tmp, failed);
        }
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
        let width = columns.len();
        let file = WrittenFile::new(file, header.len() as u64);
        Self::start(path, width, tmp, failed, move |incoming, recycle| {
            write_blocks(file, width, incoming, recycle)
        })
    }

    /// Starts the Parquet file `path`.
    fn start_parquet(
        path: &Path,
        columns: &[String],
        tmp: PathBuf,
        failed: PathBuf,
    ) -> Result<Self, HarnessError> {
        let perr = |e: parquet::errors::ParquetError| {
            HarnessError::Other(format!("{}: writing Parquet: {e}", tmp.display()))
        };
        let fields = columns
            .iter()
            .map(|name| {
                Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(perr)?;
        let schema = Type::group_type_builder("trace")
            .with_fields(fields)
            .build()
            .map_err(perr)?;
        // The bits as they are: no dictionary (hashing every value costs more than the
        // text), no statistics, no compression.
        let props = WriterProperties::builder()
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::PLAIN)
            .set_statistics_enabled(EnabledStatistics::None)
            .build();
        let file = File::create(&tmp).map_err(|source| HarnessError::Io {
            path: tmp.clone(),
            what: "cannot create the file",
            source,
        })?;
        // Gathered into pieces of 64 kB: the crate writes each page and each page header
        // by itself and flushes after every column chunk.
        let file = ParquetSink::new(file);
        let writer = match SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props)) {
            Ok(w) => w,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                return Err(perr(e));
            }
        };
        let width = columns.len();
        Self::start(path, width, tmp, failed, move |incoming, recycle| {
            write_parquet_blocks(writer, width, incoming, recycle)
        })
    }

    /// Starts the writer thread `write` on the temporary file.
    fn start(
        path: &Path,
        width: usize,
        tmp: PathBuf,
        failed: PathBuf,
        write: impl FnOnce(Receiver<Vec<f64>>, SyncSender<Vec<f64>>) -> std::io::Result<()>
            + Send
            + 'static,
    ) -> Result<Self, HarnessError> {
        let (blocks, incoming) = sync_channel::<Vec<f64>>(BLOCKS_IN_FLIGHT);
        let (recycle, spare) = sync_channel::<Vec<f64>>(BLOCKS_IN_FLIGHT + 1);
        let writer = match std::thread::Builder::new()
            .name("slung-csv".into())
            .spawn(move || write(incoming, recycle))
        {
            Ok(w) => w,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                return Err(HarnessError::Other(format!(
                    "cannot start the writer thread: {e}"
                )));
            }
        };
        Ok(Self {
            tmp,
            target: path.to_path_buf(),
            failed,
            width,
            rows: 0,
            block: Vec::with_capacity(block_values(width)),
            blocks: Some(blocks),
            spare,
            writer: Some(writer),
            settled: false,
            cut_short: false,
        })
    }

    /// Appends one row (as many values as columns).
    pub fn write(&mut self, values: &[f64]) -> Result<(), HarnessError> {
        self.write_with(|block| block.extend_from_slice(values))
    }

    /// Appends one row that `fill` pushes straight onto the end of the current block
    /// (it must push as many values as columns, and leave what is there before alone),
    /// saving the copy from a row buffer of its own.
    pub fn write_with(&mut self, fill: impl FnOnce(&mut Vec<f64>)) -> Result<(), HarnessError> {
        let before = self.block.len();
        fill(&mut self.block);
        let pushed = self.block.len().wrapping_sub(before);
        if pushed != self.width {
            self.block.truncate(before);
            return Err(HarnessError::Other(format!(
                "{}: a row of {} values for {} columns",
                self.tmp.display(),
                pushed,
                self.width
            )));
        }
        self.rows += 1;
        if self.block.len() >= block_values(self.width) {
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
            .unwrap_or_else(|_| Vec::with_capacity(block_values(self.width)));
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
        let joined = writer.join();
        self.cut_short |= !matches!(joined, Ok(Ok(())));
        match joined {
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

    /// Ends an unfinished file as dropping it does (every row so far handed over, the
    /// file kept as `<stem>.failed.<ext>`) and says whether it holds every row written
    /// to it: false when a write failed (a full disk), and then it holds the rows that
    /// fit — a CSV whose last line may be cut, a Parquet file without its footer, which
    /// Parquet readers cannot open.
    pub fn keep_failed(mut self) -> bool {
        let _ = self.hand_over();
        let _ = self.join_writer();
        self.keep_as_failed();
        !self.cut_short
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

/// The values of a block of rows `width` wide: whole rows, at least one.
fn block_values(width: usize) -> usize {
    let width = width.max(1);
    (BLOCK_VALUES / width).max(1) * width
}

/// The writer thread: formats each block's rows into one text buffer, reused from block
/// to block, and writes it with one `write_all`; syncs the file when the run closes the
/// channel. Stops at the first error, which the run sees at its next hand-over or at the
/// end.
fn write_blocks(
    mut file: WrittenFile,
    width: usize,
    incoming: Receiver<Vec<f64>>,
    recycle: SyncSender<Vec<f64>>,
) -> std::io::Result<()> {
    let mut number = zmij::Buffer::new();
    let mut text: Vec<u8> = Vec::new();
    for mut block in incoming {
        text.clear();
        // Room for the whole block up front: no growth while formatting.
        text.reserve(block.len() * MAX_VALUE_BYTES as usize);
        for row in block.chunks(width.max(1)) {
            for v in row {
                // `format` writes NaN, inf and -inf as such, like std.
                text.extend_from_slice(number.format(*v).as_bytes());
                text.push(b',');
            }
            // The row's last separator is its newline.
            if let Some(last) = text.last_mut() {
                *last = b'\n';
            }
        }
        file.write_all(&text)?;
        block.clear();
        let _ = recycle.try_send(block);
    }
    file.sync()
}

/// The Parquet writer thread: gathers the blocks' rows into columns, writes a row group
/// each [`GROUP_VALUES`] values and at the end, then the footer, and syncs the file. A
/// run dropped unfinished closes the channel too, so its rows so far make a complete
/// file.
///
/// The columns are one buffer, column after column, allocated once for a whole group
/// and reused: a page of memory touched for the first time costs this virtual machine
/// ≈ 3.8 µs (four Ch. 3 steps), and growing one vector per column, each doubling a
/// copy into new pages, made the thread's heap grow in 154 steps in the Ch. 3 run with
/// a row every step, each a `mprotect` that holds the process's memory map against the
/// run loop (docs/performance.md, "The writer's memory").
fn write_parquet_blocks(
    mut writer: SerializedFileWriter<ParquetSink>,
    width: usize,
    incoming: Receiver<Vec<f64>>,
    recycle: SyncSender<Vec<f64>>,
) -> std::io::Result<()> {
    let width = width.max(1);
    let group_rows = (GROUP_VALUES / width).max(1);
    let mut columns: Vec<f64> = Vec::new();
    let mut rows = 0;
    for mut block in incoming {
        if columns.is_empty() {
            // The kernel hands out zeroed pages as they are first written: a short trace
            // touches a page or two of each column, not the whole group.
            columns = vec![0.0; width * group_rows];
        }
        for row in block.chunks(width) {
            for (c, v) in row.iter().enumerate() {
                columns[c * group_rows + rows] = *v;
            }
            rows += 1;
            if rows == group_rows {
                write_group(&mut writer, &columns, group_rows, rows).map_err(io_error)?;
                rows = 0;
            }
        }
        block.clear();
        let _ = recycle.try_send(block);
    }
    if rows > 0 {
        write_group(&mut writer, &columns, group_rows, rows).map_err(io_error)?;
    }
    writer.into_inner().map_err(io_error)?.finish()
}

/// The I/O error under a Parquet error when there is one (a full disk: "No space left on
/// device", not the crate's "External: No space left on device"), the Parquet error
/// itself otherwise.
fn io_error(e: parquet::errors::ParquetError) -> std::io::Error {
    match e {
        parquet::errors::ParquetError::External(inner) => {
            match inner.downcast::<std::io::Error>() {
                Ok(io) => *io,
                Err(other) => std::io::Error::other(other),
            }
        }
        other => std::io::Error::other(other),
    }
}

/// Writes the first `rows` values of each column of `columns` (column after column,
/// `stride` values apart) as one row group.
fn write_group(
    writer: &mut SerializedFileWriter<ParquetSink>,
    columns: &[f64],
    stride: usize,
    rows: usize,
) -> Result<(), parquet::errors::ParquetError> {
    let mut group = writer.next_row_group()?;
    let mut k = 0;
    while let Some(mut col) = group.next_column()? {
        let start = k * stride;
        col.typed::<DoubleType>()
            .write_batch(&columns[start..start + rows], None, None)?;
        col.close()?;
        k += 1;
    }
    group.close()?;
    Ok(())
}
