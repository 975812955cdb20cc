//! Trace numbers read back to the same bits (docs/trace-format.md): every f64 that
//! `AtomicCsv` writes — random ones, and the special values a simulation can produce
//! (±0, subnormals, the extremes, ±inf, NaN) and random bit patterns — parses back from
//! the file bit for bit (NaN as a NaN), every row is whole, and the file's bytes are the
//! documented text: each value in its shortest round-trip form (`zmij`; `NaN`, `inf`,
//! `-inf`), comma-separated, one line per row. The same for Parquet
//! (`slung run --format parquet`): the values to the bit, under the CSV's column names.

use proptest::prelude::*;
use std::path::Path;

use slung_harness::atomic_csv::{AtomicCsv, TableFormat};
use slung_harness::trace_read::Trace;

const SPECIAL: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.1,
    1.0 / 3.0,
    1e-7,
    123456789.125,
    f64::MIN_POSITIVE,
    5e-324,
    -2.2250738585072014e-308,
    f64::MAX,
    f64::MIN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
];

/// Writes `rows` (time first, increasing) and reads them back, checking the bytes.
fn round_trip(rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.csv");
    let width = rows[0].len();
    let columns: Vec<String> = std::iter::once("t".to_string())
        .chain((1..width).map(|j| format!("c{j}")))
        .collect();
    let mut csv = AtomicCsv::create(&path, &columns).unwrap();
    for r in rows {
        csv.write(r).unwrap();
    }
    csv.finish().unwrap();
    assert_eq!(
        String::from_utf8(std::fs::read(&path).unwrap()).unwrap(),
        expected_text(&columns, rows),
        "the file is not the documented text"
    );
    Trace::read(&path).unwrap().rows
}

/// The file the trace format documents, value by value.
fn expected_text(columns: &[String], rows: &[Vec<f64>]) -> String {
    let mut text = columns.join(",");
    text.push('\n');
    let mut number = zmij::Buffer::new();
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| number.format(*v).to_string()).collect();
        text.push_str(&line.join(","));
        text.push('\n');
    }
    text
}

/// Writes `rows` as Parquet and reads them back, checking the column names.
fn parquet_round_trip(rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.parquet");
    let width = rows[0].len();
    let columns: Vec<String> = std::iter::once("t".to_string())
        .chain((1..width).map(|j| format!("v{j}.q\"x,")))
        .collect();
    let mut w = AtomicCsv::create_as(&path, &columns, TableFormat::Parquet).unwrap();
    for r in rows {
        w.write(r).unwrap();
    }
    w.finish().unwrap();
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["trace.parquet"], "only the file, no hidden one");
    let (header, back) = read_parquet(&path);
    assert_eq!(header, columns);
    back
}

/// A Parquet table's column names and rows.
fn read_parquet(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    use parquet::column::reader::get_typed_column_reader;
    use parquet::data_type::DoubleType;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let meta = reader.metadata();
    let names: Vec<String> = meta
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for g in 0..meta.num_row_groups() {
        let group = reader.get_row_group(g).unwrap();
        let n = group.metadata().num_rows() as usize;
        for (j, column) in columns.iter_mut().enumerate() {
            let mut r = get_typed_column_reader::<DoubleType>(group.get_column_reader(j).unwrap());
            let mut values = Vec::new();
            let (records, _, _) = r.read_records(n, None, None, &mut values).unwrap();
            assert_eq!(records, n);
            column.extend(values);
        }
    }
    let rows = (0..columns.first().map_or(0, Vec::len))
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect();
    (names, rows)
}

fn same_bits(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

/// Exactly the same bits, NaN payloads included (what Parquet keeps).
fn identical_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// The first place where `back` differs from `rows` under `same`, as a message; None
/// when every row came back whole.
fn first_difference(
    rows: &[Vec<f64>],
    back: &[Vec<f64>],
    same: fn(f64, f64) -> bool,
) -> Option<String> {
    if back.len() != rows.len() {
        return Some(format!("{} rows came back as {}", rows.len(), back.len()));
    }
    for (k, (a, b)) in rows.iter().zip(back).enumerate() {
        if a.len() != b.len() {
            return Some(format!(
                "row {k}: {} values came back as {}",
                a.len(),
                b.len()
            ));
        }
        if let Some((x, y)) = a.iter().zip(b).find(|(x, y)| !same(**x, **y)) {
            return Some(format!("row {k}: {x:e} came back as {y:e}"));
        }
    }
    None
}

/// 600 rows (more than one block of the writer thread, so that blocks join correctly)
/// of the special values, with alternating signs.
fn special_rows() -> Vec<Vec<f64>> {
    (0..600)
        .map(|k| {
            let mut r = vec![k as f64 * 1e-3];
            r.extend(
                SPECIAL
                    .iter()
                    .map(|v| v * if k % 2 == 0 { 1.0 } else { -1.0 }),
            );
            r
        })
        .collect()
}

#[test]
fn special_values_read_back_exactly() {
    let rows = special_rows();
    let back = round_trip(&rows);
    assert_eq!(first_difference(&rows, &back, same_bits), None);
}

#[test]
fn special_values_read_back_exactly_from_parquet() {
    let rows = special_rows();
    let back = parquet_round_trip(&rows);
    assert_eq!(first_difference(&rows, &back, identical_bits), None);
}

#[test]
fn parquet_row_groups_join_in_order() {
    // 30,000 rows of 9: 270,000 values, three row groups of at most 2^17 values.
    let rows: Vec<Vec<f64>> = (0..30_000)
        .map(|k| {
            let mut r = vec![k as f64 * 1e-3];
            r.extend((1..9).map(|j| f64::from_bits((k as u64) << 20 | j)));
            r
        })
        .collect();
    let back = parquet_round_trip(&rows);
    assert_eq!(first_difference(&rows, &back, identical_bits), None);
}

/// Rows of a time column k and the doubles of the given bit patterns.
fn bit_rows(bits: &[Vec<u64>]) -> Vec<Vec<f64>> {
    bits.iter()
        .enumerate()
        .map(|(k, b)| {
            let mut r = vec![k as f64];
            r.extend(b.iter().map(|b| f64::from_bits(*b)));
            r
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_values_read_back_exactly(
        values in prop::collection::vec(prop::collection::vec(any::<f64>(), 7), 1..40)
    ) {
        let rows: Vec<Vec<f64>> = values
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let mut r = vec![k as f64];
                r.extend(v);
                r
            })
            .collect();
        let back = round_trip(&rows);
        prop_assert_eq!(first_difference(&rows, &back, same_bits), None);
    }

    #[test]
    fn random_bit_patterns_read_back_exactly(
        bits in prop::collection::vec(prop::collection::vec(any::<u64>(), 9), 1..300)
    ) {
        // Every f64 there is: subnormals, NaNs with any payload and sign, ±inf.
        let rows = bit_rows(&bits);
        let back = round_trip(&rows);
        prop_assert_eq!(first_difference(&rows, &back, same_bits), None);
    }

    #[test]
    fn random_bit_patterns_read_back_exactly_from_parquet(
        bits in prop::collection::vec(prop::collection::vec(any::<u64>(), 9), 1..700)
    ) {
        // Parquet keeps the bits themselves, NaN payloads included.
        let rows = bit_rows(&bits);
        let back = parquet_round_trip(&rows);
        prop_assert_eq!(first_difference(&rows, &back, identical_bits), None);
    }
}

/// `slung run --format parquet`: trace.parquet and control.parquet hold what trace.csv
/// and control.csv hold, under the same names, to the bit; switching formats in one
/// directory leaves only the new run's files; a diverging run keeps its rows in a
/// readable trace.failed.parquet.
#[test]
fn slung_run_writes_the_csv_trace_as_parquet() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let run = |scenario: &Path, format: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
            .args(["run", "--quiet", "--format", format, "--out"])
            .arg(&out)
            .arg(scenario)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    // Closed loop: control.csv too.
    let scenario = root.join("scenarios/ch3-five-link.toml");
    run(&scenario, "csv");
    let csv = Trace::read(&out.join("trace.csv")).unwrap();
    let control = Trace::read(&out.join("control.csv")).unwrap();
    run(&scenario, "parquet");
    assert!(
        !out.join("trace.csv").exists(),
        "the csv of the earlier run is stale"
    );
    assert!(!out.join("control.csv").exists());
    for (t, path) in [(&csv, "trace.parquet"), (&control, "control.parquet")] {
        let (names, rows) = read_parquet(&out.join(path));
        assert_eq!(names, t.columns, "{path}");
        assert_eq!(rows.len(), t.rows.len(), "{path}");
        for (a, b) in t.rows.iter().zip(&rows) {
            for (x, y) in a.iter().zip(b) {
                assert!(same_bits(*x, *y), "{path}: {x:e} came back as {y:e}");
            }
        }
    }
    let hidden: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    // A diverging run: exit 2, the earlier trace.parquet untouched, the partial rows
    // readable.
    let before = std::fs::read(out.join("trace.parquet")).unwrap();
    let text = std::fs::read_to_string(root.join("scenarios/ch3-open-loop-swing.toml"))
        .unwrap()
        .replace("M = [1e-3, -2e-3, 5e-4]", "M = [1e7, -2e7, 5e6]")
        .replace("../models/", &format!("{}/models/", root.display()));
    let bad = dir.path().join("diverge.toml");
    std::fs::write(&bad, text).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(["run", "--quiet", "--format", "parquet", "--out"])
        .arg(&out)
        .arg(&bad)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("diverge"), "{err}");
    assert!(err.contains("trace.parquet was not touched"), "{err}");
    assert_eq!(std::fs::read(out.join("trace.parquet")).unwrap(), before);
    let (names, rows) = read_parquet(&out.join("trace.failed.parquet"));
    assert_eq!(names.first().map(String::as_str), Some("t"));
    assert!(!rows.is_empty());
}

/// What reads a trace reads the Parquet file as the CSV: `Trace::read` gives the same
/// columns and bits, `slung diff` finds no difference at zero tolerance, `slung plot`
/// draws the same figures byte for byte, and `slung run --format parquet --plots
/// --replay` writes the plots and the page from trace.parquet.
#[test]
fn diff_plot_and_replay_read_parquet_as_csv() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = tempfile::tempdir().unwrap();
    let slung = |args: &[&std::ffi::OsStr]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    // Closed loop, so that control.csv / control.parquet take part.
    let scenario = root.join("scenarios/ch3-five-link.toml");
    let (csv, parquet) = (dir.path().join("csv"), dir.path().join("parquet"));
    for (out, format) in [(&csv, "csv"), (&parquet, "parquet")] {
        slung(&[
            "run".as_ref(),
            "--quiet".as_ref(),
            "--plots".as_ref(),
            "--replay".as_ref(),
            "--format".as_ref(),
            format.as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
            scenario.as_os_str(),
        ]);
    }
    for stem in ["trace", "control"] {
        let a = Trace::read(&csv.join(format!("{stem}.csv"))).unwrap();
        let b = Trace::read(&parquet.join(format!("{stem}.parquet"))).unwrap();
        assert_eq!(a.columns, b.columns, "{stem}");
        assert_eq!(
            first_difference(&a.rows, &b.rows, identical_bits),
            None,
            "{stem}"
        );
        // By content, not by name.
        let renamed = dir.path().join(format!("{stem}-parquet.csv"));
        std::fs::copy(parquet.join(format!("{stem}.parquet")), &renamed).unwrap();
        let c = Trace::read(&renamed).unwrap();
        assert_eq!(
            first_difference(&c.rows, &b.rows, identical_bits),
            None,
            "{stem}"
        );
    }
    let report = slung(&[
        "diff".as_ref(),
        "--atol".as_ref(),
        "0".as_ref(),
        csv.join("trace.csv").as_os_str(),
        parquet.join("trace.parquet").as_os_str(),
    ]);
    assert!(report.trim_end().ends_with("SAME"), "{report}");
    let plots = |d: &Path| {
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(d.join("plots"))
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        files.sort();
        files
    };
    let (a, b) = (plots(&csv), plots(&parquet));
    assert!(!a.is_empty());
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for (x, y) in a.iter().zip(&b) {
        assert!(
            x.1 == y.1,
            "{} differs between the csv and the parquet run",
            x.0
        );
    }
    // The same page but for the run directory it names.
    let page = |d: &Path| {
        std::fs::read_to_string(d.join("replay.html"))
            .unwrap()
            .replace(&format!("\"dir\":\"{}\"", d.display()), "\"dir\":DIR")
    };
    let (a, b) = (page(&csv), page(&parquet));
    assert!(a.contains("\"dir\":DIR"));
    assert!(a == b, "the replay pages differ");
    // One run of each format overlaid in one page: the same run, so no difference.
    let both = dir.path().join("both.html");
    let said = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
        .arg("replay")
        .args([&csv, &parquet])
        .arg("--out")
        .arg(&both)
        .output()
        .unwrap();
    assert!(
        said.status.success(),
        "{}",
        String::from_utf8_lossy(&said.stderr)
    );
    assert!(both.is_file());
}
