//! Trace numbers read back to the same bits (docs/trace-format.md): every f64 that
//! `AtomicCsv` writes — random ones, and the special values a simulation can produce
//! (±0, subnormals, the extremes, ±inf, NaN) — parses back from the file bit for bit
//! (NaN as a NaN), and every row is whole.

use proptest::prelude::*;
use slung_harness::atomic_csv::AtomicCsv;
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

/// Writes `rows` (time first, increasing) and reads them back.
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
    Trace::read(&path).unwrap().rows
}

fn same_bits(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

#[test]
fn special_values_read_back_exactly() {
    // More rows than one block of the writer thread, so that blocks join correctly.
    let rows: Vec<Vec<f64>> = (0..600)
        .map(|k| {
            let mut r = vec![k as f64 * 1e-3];
            r.extend(
                SPECIAL
                    .iter()
                    .map(|v| v * if k % 2 == 0 { 1.0 } else { -1.0 }),
            );
            r
        })
        .collect();
    let back = round_trip(&rows);
    assert_eq!(back.len(), rows.len());
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(same_bits(*x, *y), "{x:e} came back as {y:e}");
        }
    }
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
        prop_assert_eq!(back.len(), rows.len());
        for (a, b) in rows.iter().zip(&back) {
            for (x, y) in a.iter().zip(b) {
                prop_assert!(same_bits(*x, *y), "{:e} came back as {:e}", x, y);
            }
        }
    }
}
