//! Reading a trace back (for `slung diff`, `slung plot`, `slung replay`, the
//! cross-validation and the Python package), from the CSV text or the Parquet file
//! that `slung run --format` writes, with errors that name the file, the row and the
//! column.

use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use parquet::basic::Type as PhysicalType;
use parquet::data_type::DoubleType;
use parquet::file::reader::{ChunkReader, FileReader, SerializedFileReader};

use crate::HarnessError;

/// The four bytes a Parquet file starts (and ends) with.
const PARQUET_MAGIC: &[u8; 4] = b"PAR1";

/// Where the table `stem` (`trace`, `control`) of the run directory `dir` is:
/// `stem.csv` or `stem.parquet`, whichever `slung run` wrote (it removes the other
/// format's stale file), `None` when neither is there. Both at once is an error: which
/// one belongs to the run's `run.json` cannot be told.
pub fn table_in(dir: &Path, stem: &str) -> Result<Option<PathBuf>, HarnessError> {
    let csv = dir.join(format!("{stem}.csv"));
    let parquet = dir.join(format!("{stem}.parquet"));
    match (csv.is_file(), parquet.is_file()) {
        (true, true) => Err(HarnessError::Other(format!(
            "{}: both {stem}.csv and {stem}.parquet are here, from two runs; remove the \
             one that is not this run's",
            dir.display()
        ))),
        (true, false) => Ok(Some(csv)),
        (false, true) => Ok(Some(parquet)),
        (false, false) => Ok(None),
    }
}

/// A trace in memory: column names and rows of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Where it was read from.
    pub path: PathBuf,
    /// Column names, in file order; the first is `t`.
    pub columns: Vec<String>,
    /// One vector per row, as many values as columns.
    pub rows: Vec<Vec<f64>>,
}

impl Trace {
    /// Reads and checks `path`: a header starting with `t`, unique column names, every
    /// cell a number, every row complete, times strictly increasing. A file that starts
    /// with Parquet's magic bytes is read as Parquet ([`Trace::from_parquet`]), any
    /// other as CSV text ([`Trace::from_reader`]), whatever its name.
    pub fn read(path: &Path) -> Result<Self, HarnessError> {
        let cannot = |e: std::io::Error| {
            HarnessError::Other(format!("{}: cannot read the trace: {e}", path.display()))
        };
        if path.is_dir() {
            // A run directory where a trace was meant (`slung plot` and `replay` take
            // one, `slung diff` takes files): say which file it holds.
            let held = match table_in(path, "trace") {
                Ok(Some(t)) => format!("; the trace in it is {}", t.display()),
                _ => String::new(),
            };
            return Err(HarnessError::Other(format!(
                "{}: a directory, not a trace file{held}",
                path.display()
            )));
        }
        let mut file = std::fs::File::open(path).map_err(cannot)?;
        let mut magic = [0u8; 4];
        let parquet = match file.read_exact(&mut magic) {
            Ok(()) => &magic == PARQUET_MAGIC,
            // Shorter than the magic: not Parquet; the CSV reader says what is wrong.
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => false,
            Err(e) => return Err(cannot(e)),
        };
        file.seek(SeekFrom::Start(0)).map_err(cannot)?;
        if parquet {
            Self::from_parquet(file, path)
        } else {
            Self::from_reader(file, path)
        }
    }

    /// Reads and checks any bytes as [`Trace::read`] does a file: Parquet when they
    /// start with its magic bytes, CSV otherwise. Any bytes give a trace or an error,
    /// never a panic (fuzzed: docs/reliability.md).
    pub fn from_bytes(data: &[u8], path: &Path) -> Result<Self, HarnessError> {
        if data.starts_with(PARQUET_MAGIC) {
            Self::from_parquet(bytes::Bytes::copy_from_slice(data), path)
        } else {
            Self::from_reader(data, path)
        }
    }

    /// Reads and checks a Parquet trace under the rules of [`Trace::read`]: a flat
    /// schema of DOUBLE columns (REQUIRED, as `slung run --format parquet` writes them,
    /// or OPTIONAL without a null, as pandas and pyarrow write them), the first named
    /// `t`, unique names, at least one row, times strictly increasing. Row numbers in
    /// errors count the data rows from 1. `path` names the file in errors.
    pub fn from_parquet<R: ChunkReader + 'static>(
        reader: R,
        path: &Path,
    ) -> Result<Self, HarnessError> {
        // The parquet crate still panics on some malformed files (a data page that says
        // it is dictionary-encoded in a chunk without a dictionary, among others:
        // apache/arrow-rs#7102, #9434, #10722); such a file is an error like any other.
        without_panics(|| Self::decode_parquet(reader, path)).unwrap_or_else(|why| {
            Err(HarnessError::Other(format!(
                "{}: not a readable Parquet file: the decoder failed ({why})",
                path.display()
            )))
        })
    }

    /// The body of [`Trace::from_parquet`].
    fn decode_parquet<R: ChunkReader + 'static>(
        reader: R,
        path: &Path,
    ) -> Result<Self, HarnessError> {
        let bad = |m: String| HarnessError::Other(format!("{}: {m}", path.display()));
        let perr =
            |e: parquet::errors::ParquetError| bad(format!("not a readable Parquet file: {e}"));
        let file = SerializedFileReader::new(reader).map_err(perr)?;
        let schema = file.metadata().file_metadata().schema_descr_ptr();
        let mut columns = Vec::with_capacity(schema.num_columns());
        for c in schema.columns() {
            let name = c.path().string();
            if c.path().parts().len() != 1 || c.max_rep_level() != 0 {
                return Err(bad(format!(
                    "column `{name}` is nested or repeated; a trace is a flat table of numbers"
                )));
            }
            if c.physical_type() != PhysicalType::DOUBLE {
                return Err(bad(format!(
                    "column `{name}` holds {}, not DOUBLE (f64)",
                    c.physical_type()
                )));
            }
            columns.push(name);
        }
        check_header(&columns).map_err(bad)?;
        let width = columns.len();
        let mut data: Vec<Vec<f64>> = vec![Vec::new(); width];
        let mut levels = Vec::new();
        for g in 0..file.num_row_groups() {
            let group = file.get_row_group(g).map_err(perr)?;
            let group_rows = usize::try_from(group.metadata().num_rows())
                .map_err(|_| bad(format!("row group {g} has a negative row count")))?;
            let first_row = data[0].len();
            for (j, values) in data.iter_mut().enumerate() {
                let column = group.get_column_reader(j).map_err(perr)?;
                let mut column =
                    parquet::column::reader::get_typed_column_reader::<DoubleType>(column);
                let optional = schema.column(j).max_def_level() > 0;
                levels.clear();
                let (rows, read, _) = column
                    .read_records(group_rows, optional.then_some(&mut levels), None, values)
                    .map_err(perr)?;
                if rows != group_rows || values.len() != first_row + rows {
                    let null = levels.iter().position(|&l| l == 0);
                    return Err(bad(match null {
                        Some(k) => format!(
                            "row {}, column `{}`: null, not a number",
                            first_row + k + 1,
                            columns[j]
                        ),
                        None => format!(
                            "row group {g}, column `{}`: {read} values for {group_rows} rows",
                            columns[j]
                        ),
                    }));
                }
            }
        }
        let rows: Vec<Vec<f64>> = (0..data[0].len())
            .map(|k| data.iter().map(|c| c[k]).collect())
            .collect();
        for (k, pair) in rows.windows(2).enumerate() {
            if let Some(why) = out_of_order(pair[0][0], pair[1][0]) {
                return Err(bad(format!("row {}: {why}", k + 2)));
            }
        }
        Self::whole(path, columns, rows)
    }

    /// The trace of `columns` and `rows` read from `path`, refused when it has no row.
    fn whole(path: &Path, columns: Vec<String>, rows: Vec<Vec<f64>>) -> Result<Self, HarnessError> {
        if rows.is_empty() {
            return Err(HarnessError::Other(format!(
                "{}: the trace has a header but no rows",
                path.display()
            )));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            rows,
        })
    }

    /// Reads and checks a trace from `reader` under the same rules as [`Trace::read`];
    /// `path` names it in errors. Any bytes give a trace or an error, never a panic
    /// (fuzzed: docs/reliability.md).
    pub fn from_reader(reader: impl std::io::Read, path: &Path) -> Result<Self, HarnessError> {
        let bad = |m: String| HarnessError::Other(format!("{}: {m}", path.display()));
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(reader);
        let columns: Vec<String> = rdr
            .headers()
            .map_err(|e| bad(format!("cannot read the header: {e}")))?
            .iter()
            .map(|s| s.trim().to_string())
            .collect();
        check_header(&columns).map_err(bad)?;
        let mut rows = Vec::new();
        for (k, rec) in rdr.records().enumerate() {
            let line = k + 2;
            let rec = rec.map_err(|e| bad(format!("line {line}: {e}")))?;
            if rec.len() != columns.len() {
                return Err(bad(format!(
                    "line {line}: {} cells for {} columns",
                    rec.len(),
                    columns.len()
                )));
            }
            let mut row = Vec::with_capacity(rec.len());
            for (j, cell) in rec.iter().enumerate() {
                let v: f64 = cell.trim().parse().map_err(|_| {
                    bad(format!(
                        "line {line}, column `{}`: `{cell}` is not a number",
                        columns[j]
                    ))
                })?;
                row.push(v);
            }
            if let Some(why) = rows
                .last()
                .and_then(|r: &Vec<f64>| out_of_order(r[0], row[0]))
            {
                return Err(bad(format!("line {line}: {why}")));
            }
            rows.push(row);
        }
        Self::whole(path, columns, rows)
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The sample times.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// Column `j` linearly interpolated at time `t` (inside the trace's span).
    pub fn interpolate(&self, j: usize, t: f64) -> f64 {
        let k = self.rows.partition_point(|r| r[0] < t);
        if k == 0 {
            return self.rows[0][j];
        }
        if k >= self.rows.len() {
            return self.rows[self.rows.len() - 1][j];
        }
        let (a, b) = (&self.rows[k - 1], &self.rows[k]);
        let s = (t - a[0]) / (b[0] - a[0]);
        a[j] + s * (b[j] - a[j])
    }
}

/// Why time `t` cannot follow `prev` (times strictly increase), when it cannot.
fn out_of_order(prev: f64, t: f64) -> Option<String> {
    (t.partial_cmp(&prev) != Some(std::cmp::Ordering::Greater))
        .then(|| format!("time {t} does not increase (previous {prev})"))
}

/// The header rules both formats share: the first column is `t`, no name twice.
fn check_header(columns: &[String]) -> Result<(), String> {
    if columns.first().map(String::as_str) != Some("t") {
        return Err(format!(
            "the first column must be `t`, found `{}`",
            columns.first().cloned().unwrap_or_default()
        ));
    }
    for (i, c) in columns.iter().enumerate() {
        if columns[..i].contains(c) {
            return Err(format!("column `{c}` appears twice"));
        }
    }
    Ok(())
}

thread_local! {
    /// How many [`without_panics`] calls this thread is inside.
    static GUARDED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Runs `f`; a panic inside it is caught and returned as its message, and not printed
/// (panics elsewhere, on any thread, go to the hook that was there before).
fn without_panics<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static QUIET_HOOK: std::sync::Once = std::sync::Once::new();
    QUIET_HOOK.call_once(|| {
        let earlier = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARDED.with(|g| g.get()) == 0 {
                earlier(info);
            }
        }));
    });
    GUARDED.with(|g| g.set(g.get() + 1));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    GUARDED.with(|g| g.set(g.get() - 1));
    r.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into())
    })
}
