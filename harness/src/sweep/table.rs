//! The outcome table: one row per case, its columns, and its writers (CSV and
//! Parquet, each atomically: a temporary file renamed into place), its reader (for
//! `--resume` and `slung sweep merge`), and the rows file kept while a sweep runs.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::case_run::CaseOutcome;
use super::file::Sweep;
use crate::HarnessError;

/// The outcome table's CSV, in the output folder.
pub const CSV_NAME: &str = "outcomes.csv";
/// The outcome table's Parquet file.
pub const PARQUET_NAME: &str = "outcomes.parquet";
/// The rows of the cases done so far, appended as each case completes.
pub const ROWS_NAME: &str = "rows.partial.csv";

/// A column's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// UTF-8 text (empty in CSV = empty string).
    Text,
    /// A double (empty in CSV = null).
    Number,
}

/// The columns of `sweep`'s outcome table, with their types.
pub fn columns(sweep: &Sweep) -> Vec<(String, Kind)> {
    let mut c = vec![("case".to_string(), Kind::Text)];
    for d in &sweep.dimensions {
        c.push((d.key.clone(), Kind::Number));
    }
    for p in &sweep.plants {
        let p = p.name();
        c.push((format!("{p}_verdict"), Kind::Text));
        c.push((format!("{p}_error"), Kind::Text));
        for q in [
            "final_position_error",
            "final_payload_error",
            "final_psi",
            "settling_time",
            "peak_thrust",
            "saturation_time",
        ] {
            c.push((format!("{p}_{q}"), Kind::Number));
        }
    }
    if sweep.plants.len() == 2 {
        c.push(("plant_position_difference".into(), Kind::Number));
    }
    for p in &sweep.plants {
        c.push((format!("{}_wall_seconds", p.name()), Kind::Number));
    }
    c
}

/// True for a wall-time column (the only ones that differ between runs).
pub fn is_wall_column(name: &str) -> bool {
    name.ends_with("_wall_seconds")
}

/// The outcome table in `dir` as CSV text without its wall-time columns: what two runs
/// of the same sweep (any shards, threads, resumptions) must agree on byte for byte.
pub fn without_wall_times(dir: &Path) -> Result<String, HarnessError> {
    let (header, rows) = read_csv(&dir.join(CSV_NAME))?;
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !is_wall_column(&header[i]))
        .collect();
    let line = |r: &[String]| {
        keep.iter()
            .map(|&i| r[i].as_str())
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut s = line(&header) + "\n";
    for r in &rows {
        s += &(line(r) + "\n");
    }
    Ok(s)
}

/// A number as the table writes it: the shortest text that reads back to the same
/// double; empty for none.
fn number(v: Option<f64>) -> String {
    v.map(|x| format!("{x:?}")).unwrap_or_default()
}

/// The row of `o`, in the order of [`columns`].
pub fn row(o: &CaseOutcome) -> Vec<String> {
    let mut r = vec![o.case.id.clone()];
    r.extend(o.case.values.iter().map(|v| number(Some(*v))));
    for p in &o.plants {
        r.push(p.verdict.name().into());
        r.push(p.error.clone());
        for v in [
            p.final_position_error,
            p.final_payload_error,
            p.final_psi,
            p.settling_time,
            p.peak_thrust,
            p.saturation_time,
        ] {
            r.push(number(v));
        }
    }
    if o.plants.len() == 2 {
        r.push(number(o.plant_difference));
    }
    for p in &o.plants {
        r.push(number(Some(p.wall_seconds)));
    }
    r
}

fn io(path: &Path, what: &'static str) -> impl FnOnce(std::io::Error) -> HarnessError {
    let path = path.to_path_buf();
    move |source| HarnessError::Io { path, what, source }
}

fn csv_err(path: &Path) -> impl Fn(csv::Error) -> HarnessError + '_ {
    move |e| HarnessError::Other(format!("{}: {e}", path.display()))
}

/// The temporary name `path` is written under before it is renamed into place.
fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// Writes `rows` under `header` to `path` as CSV, atomically.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<(), HarnessError> {
    let tmp = temporary(path);
    {
        let mut w = csv::Writer::from_path(&tmp).map_err(csv_err(&tmp))?;
        w.write_record(header).map_err(csv_err(&tmp))?;
        for r in rows {
            w.write_record(r).map_err(csv_err(&tmp))?;
        }
        let file = w
            .into_inner()
            .map_err(|e| HarnessError::Other(format!("{}: {e}", tmp.display())))?;
        file.sync_all().map_err(io(&tmp, "flushing the table"))?;
    }
    std::fs::rename(&tmp, path).map_err(io(path, "moving the table into place"))
}

/// Reads a table written by [`write_csv`] (or a rows file): its header and rows. Rows
/// of the wrong length (a row cut short by a crash) are left out.
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), HarnessError> {
    let mut r = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(path)
        .map_err(csv_err(path))?;
    let header: Vec<String> = r
        .headers()
        .map_err(csv_err(path))?
        .iter()
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        let Ok(rec) = rec else { continue };
        if rec.len() == header.len() {
            rows.push(rec.iter().map(String::from).collect());
        }
    }
    Ok((header, rows))
}

fn parquet_err(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> HarnessError + '_ {
    move |e| HarnessError::Other(format!("{}: writing Parquet: {e}", path.display()))
}

/// Writes `rows` to `path` as Parquet, one row group, text columns as UTF-8 strings and
/// number columns as optional doubles (an empty cell is a null), atomically.
pub fn write_parquet(
    path: &Path,
    columns: &[(String, Kind)],
    rows: &[Vec<String>],
) -> Result<(), HarnessError> {
    let tmp = temporary(path);
    let perr = parquet_err(&tmp);
    let fields = columns
        .iter()
        .map(|(name, kind)| {
            let t = match kind {
                Kind::Text => Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
                    .with_repetition(Repetition::REQUIRED)
                    .with_logical_type(Some(LogicalType::String))
                    .build(),
                Kind::Number => Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::OPTIONAL)
                    .build(),
            };
            t.map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(&perr)?;
    let schema = Arc::new(
        Type::group_type_builder("outcomes")
            .with_fields(fields)
            .build()
            .map_err(&perr)?,
    );
    let file = File::create(&tmp).map_err(io(&tmp, "creating the Parquet table"))?;
    let props = Arc::new(WriterProperties::builder().build());
    let mut writer = SerializedFileWriter::new(file, schema, props).map_err(&perr)?;
    let mut group = writer.next_row_group().map_err(&perr)?;
    let mut k = 0;
    while let Some(mut col) = group.next_column().map_err(&perr)? {
        let (name, kind) = &columns[k];
        match kind {
            Kind::Text => {
                let values: Vec<ByteArray> = rows
                    .iter()
                    .map(|r| ByteArray::from(r[k].as_bytes().to_vec()))
                    .collect();
                col.typed::<ByteArrayType>()
                    .write_batch(&values, None, None)
                    .map_err(&perr)?;
            }
            Kind::Number => {
                let mut values = Vec::with_capacity(rows.len());
                let mut defined = Vec::with_capacity(rows.len());
                for r in rows {
                    if r[k].is_empty() {
                        defined.push(0);
                    } else {
                        let v: f64 = r[k].parse().map_err(|_| {
                            HarnessError::Other(format!(
                                "{}: column {name}: {:?} is not a number",
                                tmp.display(),
                                r[k]
                            ))
                        })?;
                        values.push(v);
                        defined.push(1);
                    }
                }
                col.typed::<DoubleType>()
                    .write_batch(&values, Some(&defined), None)
                    .map_err(&perr)?;
            }
        }
        col.close().map_err(&perr)?;
        k += 1;
    }
    group.close().map_err(&perr)?;
    let file = writer.into_inner().map_err(&perr)?;
    file.sync_all()
        .map_err(io(&tmp, "flushing the Parquet table"))?;
    std::fs::rename(&tmp, path).map_err(io(path, "moving the Parquet table into place"))
}

/// Writes the finished table of `sweep` in `dir` (CSV and Parquet), rows sorted by case.
pub fn write_tables(
    dir: &Path,
    columns: &[(String, Kind)],
    mut rows: Vec<Vec<String>>,
) -> Result<(), HarnessError> {
    // c000999 < c001000 < c1000000: by length, then by text.
    rows.sort_by(|a, b| (a[0].len(), &a[0]).cmp(&(b[0].len(), &b[0])));
    let header: Vec<String> = columns.iter().map(|(n, _)| n.clone()).collect();
    write_csv(&dir.join(CSV_NAME), &header, &rows)?;
    write_parquet(&dir.join(PARQUET_NAME), columns, &rows)
}

/// The rows file of a running sweep: each case's row appended and flushed as it
/// completes, so an interrupted sweep keeps what it finished.
pub struct RowsFile {
    writer: csv::Writer<File>,
    path: PathBuf,
}

impl RowsFile {
    /// Opens `dir`'s rows file for appending, writing `header` when it is new.
    pub fn open(dir: &Path, header: &[String]) -> Result<Self, HarnessError> {
        let path = dir.join(ROWS_NAME);
        let fresh = !path.exists();
        if !fresh {
            // A row cut short by a crash: drop it, so the next row starts on its own line.
            let text = std::fs::read(&path).map_err(io(&path, "reading the rows file"))?;
            let keep = text.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
            if keep < text.len() {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .map_err(io(&path, "opening the rows file"))?;
                f.set_len(keep as u64)
                    .map_err(io(&path, "truncating the rows file"))?;
            }
        }
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io(&path, "opening the rows file"))?;
        let mut writer = csv::Writer::from_writer(file);
        if fresh {
            writer.write_record(header).map_err(csv_err(&path))?;
            writer.flush().map_err(io(&path, "writing the rows file"))?;
        }
        Ok(Self { writer, path })
    }

    /// Appends one row and flushes it.
    pub fn append(&mut self, row: &[String]) -> Result<(), HarnessError> {
        self.writer.write_record(row).map_err(csv_err(&self.path))?;
        self.writer
            .flush()
            .map_err(io(&self.path, "writing the rows file"))
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
