//! The Parquet side of the trace reader (`Trace::read`, what `slung diff`, `plot`,
//! `replay` and `slung.read_trace` use): files written by other tools in the shapes they
//! write (OPTIONAL columns, Snappy pages, several row groups) read; files that cannot be
//! a trace are refused with the file, the row or the column and the problem named.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::data_type::{DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use slung_harness::trace_read::{table_in, Trace};

/// One column of a test file: its name, whether OPTIONAL, and its cells (None: null).
enum Column<'a> {
    Double(&'a str, Repetition, Vec<Option<f64>>),
    Int64(&'a str, Vec<i64>),
}

/// Writes `columns` as one Parquet file of `groups` row groups (rows split evenly),
/// pages compressed with `compression`.
fn write(path: &Path, columns: &[Column<'_>], groups: usize, compression: Compression) {
    let fields = columns
        .iter()
        .map(|c| {
            let (name, ty, rep) = match c {
                Column::Double(n, r, _) => (*n, PhysicalType::DOUBLE, *r),
                Column::Int64(n, _) => (*n, PhysicalType::INT64, Repetition::REQUIRED),
            };
            Arc::new(
                Type::primitive_type_builder(name, ty)
                    .with_repetition(rep)
                    .build()
                    .unwrap(),
            )
        })
        .collect();
    let schema = Type::group_type_builder("schema")
        .with_fields(fields)
        .build()
        .unwrap();
    let props = WriterProperties::builder()
        .set_compression(compression)
        .build();
    let file = std::fs::File::create(path).unwrap();
    let mut w = SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props)).unwrap();
    let rows = match &columns[0] {
        Column::Double(_, _, v) => v.len(),
        Column::Int64(_, v) => v.len(),
    };
    let per = rows.div_ceil(groups.max(1)).max(1);
    let mut start = 0;
    while start < rows || (rows == 0 && start == 0) {
        let end = (start + per).min(rows);
        let mut g = w.next_row_group().unwrap();
        for c in columns {
            let mut col = g.next_column().unwrap().unwrap();
            match c {
                Column::Double(_, rep, cells) => {
                    let cells = &cells[start..end];
                    let values: Vec<f64> = cells.iter().flatten().copied().collect();
                    let levels: Vec<i16> = cells.iter().map(|c| i16::from(c.is_some())).collect();
                    let def = (*rep == Repetition::OPTIONAL).then_some(&levels[..]);
                    col.typed::<DoubleType>()
                        .write_batch(&values, def, None)
                        .unwrap();
                }
                Column::Int64(_, v) => {
                    col.typed::<Int64Type>()
                        .write_batch(&v[start..end], None, None)
                        .unwrap();
                }
            }
            col.close().unwrap();
        }
        g.close().unwrap();
        if rows == 0 {
            break;
        }
        start = end;
    }
    w.close().unwrap();
}

fn some(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().copied().map(Some).collect()
}

fn error(path: &Path) -> String {
    Trace::read(path).expect_err("not a trace").to_string()
}

fn file(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

#[test]
fn what_pandas_and_pyarrow_write_reads() {
    // OPTIONAL columns without a null, Snappy-compressed pages, three row groups.
    let d = tempfile::tempdir().unwrap();
    let p = file(&d, "pandas.parquet");
    let t: Vec<f64> = (0..10).map(|k| f64::from(k) * 0.01).collect();
    let x: Vec<f64> = (0..10).map(|k| (f64::from(k) * 0.3).sin()).collect();
    write(
        &p,
        &[
            Column::Double("t", Repetition::OPTIONAL, some(&t)),
            Column::Double("quadrotor.x", Repetition::OPTIONAL, some(&x)),
        ],
        3,
        Compression::SNAPPY,
    );
    let trace = Trace::read(&p).unwrap();
    assert_eq!(trace.columns, ["t", "quadrotor.x"]);
    assert_eq!(trace.rows.len(), 10);
    for (k, row) in trace.rows.iter().enumerate() {
        assert_eq!(row[0].to_bits(), t[k].to_bits());
        assert_eq!(row[1].to_bits(), x[k].to_bits());
    }
}

#[test]
fn what_cannot_be_a_trace_is_refused_naming_the_problem() {
    let d = tempfile::tempdir().unwrap();
    let t = [0.0, 0.1, 0.2, 0.3];
    let none = Compression::UNCOMPRESSED;
    let req = Repetition::REQUIRED;

    // `t` and an OPTIONAL `q.x` holding `values` in `groups` row groups: the error.
    let with_nulls = |name: &str, values: Vec<Option<f64>>, groups: usize| {
        let p = file(&d, name);
        write(
            &p,
            &[
                Column::Double("t", req, some(&t)),
                Column::Double("q.x", Repetition::OPTIONAL, values),
            ],
            groups,
            none,
        );
        error(&p)
    };
    let e = with_nulls(
        "null.parquet",
        vec![Some(1.0), Some(2.0), None, Some(4.0)],
        1,
    );
    assert!(
        e.contains("null.parquet")
            && e.contains("row 3")
            && e.contains("`q.x`")
            && e.contains("null"),
        "{e}"
    );

    // A null in the second of two row groups: the row counts from the file's start.
    let e = with_nulls(
        "null-later.parquet",
        vec![Some(1.0), Some(2.0), Some(3.0), None],
        2,
    );
    assert!(e.contains("row 4") && e.contains("`q.x`"), "{e}");

    let p = file(&d, "int.parquet");
    write(
        &p,
        &[
            Column::Double("t", req, some(&t)),
            Column::Int64("steps", vec![0, 1, 2, 3]),
        ],
        1,
        none,
    );
    let e = error(&p);
    assert!(
        e.contains("`steps`") && e.contains("INT64") && e.contains("DOUBLE"),
        "{e}"
    );

    let p = file(&d, "no-t.parquet");
    write(&p, &[Column::Double("time", req, some(&t))], 1, none);
    let e = error(&p);
    assert!(
        e.contains("first column must be `t`") && e.contains("`time`"),
        "{e}"
    );

    let p = file(&d, "twice.parquet");
    write(
        &p,
        &[
            Column::Double("t", req, some(&t)),
            Column::Double("q.x", req, some(&t)),
            Column::Double("q.x", req, some(&t)),
        ],
        1,
        none,
    );
    assert!(error(&p).contains("column `q.x` appears twice"));

    let p = file(&d, "backwards.parquet");
    write(
        &p,
        &[Column::Double("t", req, some(&[0.0, 0.1, 0.1, 0.3]))],
        2,
        none,
    );
    let e = error(&p);
    assert!(
        e.contains("row 3") && e.contains("does not increase"),
        "{e}"
    );

    let p = file(&d, "empty.parquet");
    write(&p, &[Column::Double("t", req, Vec::new())], 1, none);
    assert!(error(&p).contains("no rows"), "{}", error(&p));

    // Cut short: the footer is gone.
    let good = file(&d, "good.parquet");
    write(&good, &[Column::Double("t", req, some(&t))], 1, none);
    let bytes = std::fs::read(&good).unwrap();
    let p = file(&d, "cut.parquet");
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let e = error(&p);
    assert!(
        e.contains("cut.parquet") && e.contains("not a readable Parquet file"),
        "{e}"
    );
}

#[test]
fn a_run_directory_has_one_trace_format() {
    let d = tempfile::tempdir().unwrap();
    assert_eq!(table_in(d.path(), "trace").unwrap(), None);
    std::fs::write(d.path().join("trace.csv"), "t\n0\n").unwrap();
    assert_eq!(
        table_in(d.path(), "trace").unwrap(),
        Some(d.path().join("trace.csv"))
    );
    write(
        &d.path().join("trace.parquet"),
        &[Column::Double("t", Repetition::REQUIRED, some(&[0.0]))],
        1,
        Compression::UNCOMPRESSED,
    );
    let e = table_in(d.path(), "trace").unwrap_err().to_string();
    assert!(e.contains("both trace.csv and trace.parquet"), "{e}");
    // What `slung plot` says of it.
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
        .arg("plot")
        .arg(d.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("both trace.csv and trace.parquet"), "{err}");
    std::fs::remove_file(d.path().join("trace.csv")).unwrap();
    assert_eq!(
        table_in(d.path(), "trace").unwrap(),
        Some(d.path().join("trace.parquet"))
    );
}
