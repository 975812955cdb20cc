//! No input makes the scenario loaders or the trace reader panic (docs/reliability.md):
//! arbitrary text, text made of scenario fragments, and byte-mutated copies of every
//! shipped scenario go through both scenario loaders (`VehicleScenario::parse`,
//! `AssemblyScenario::parse`, at the shipped file's path so that its model is found);
//! arbitrary bytes and byte-mutated small traces (CSV and Parquet) go through the
//! trace reader of `slung diff` and `slung plot`; arbitrary text and byte-mutated copies of every
//! shipped sweep go through the sweep loader (`Sweep::parse`), and byte-mutated run
//! records and traces through the replay's checks and page (`RunDir::from_parts`,
//! `replay::build_from_runs`). Each must return, with an error for what cannot be a
//! scenario, a trace, a sweep or a run. The fuzzers (`fuzz/`) run the same entry points
//! for longer; what they measured is in docs/reliability.md.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use slung_harness::replay::{build_from_runs, ReplayOptions, RunDir};
use slung_harness::scenario::{AssemblyScenario, VehicleScenario};
use slung_harness::sweep::Sweep;
use slung_harness::trace_read::Trace;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The `.toml` files of `dir` under the repository root: (path, text), sorted.
fn toml_files(dir: &str) -> Vec<(PathBuf, String)> {
    let mut v: Vec<(PathBuf, String)> = std::fs::read_dir(Path::new(ROOT).join(dir))
        .expect("a folder of the repository")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("a shipped file");
            (p, text)
        })
        .collect();
    v.sort();
    v
}

/// Every shipped scenario: (its path, its text).
fn shipped() -> &'static [(PathBuf, String)] {
    static S: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
    S.get_or_init(|| {
        let v = toml_files("scenarios");
        assert_eq!(v.len(), 18, "the shipped scenarios");
        v
    })
}

/// Small traces as `slung run` writes them (the first rows of the Ch. 3 swing and of
/// the Ch. 2 flip's control.csv).
const TRACES: [&str; 2] = [
    include_str!("data/small-trace.csv"),
    include_str!("data/small-control.csv"),
];

/// Every shipped sweep: (its path, its text).
fn shipped_sweeps() -> &'static [(PathBuf, String)] {
    static S: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
    S.get_or_init(|| {
        let v = toml_files("sweeps");
        assert!(v.len() >= 2, "the shipped sweeps");
        v
    })
}

/// The run record `slung run scenarios/ch3-open-loop-swing.toml` writes (beside the
/// first rows of its trace in `small-trace.csv`).
const RUN_RECORD: &str = include_str!("data/small-run.json");

/// The replay's checks and page on a run of `record` and `trace`; true when it builds.
fn replays(record: &[u8], trace: &[u8]) -> bool {
    let dir = Path::new("mutated-run");
    let Ok(trace) = Trace::from_reader(trace, &dir.join("trace.csv")) else {
        return false;
    };
    let record = String::from_utf8_lossy(record);
    let Ok(run) = RunDir::from_parts(dir, trace, &dir.join("run.json"), &record, None) else {
        return false;
    };
    build_from_runs(&[run.clone(), run], &ReplayOptions::default()).is_ok()
}

/// Pieces of scenario files, for text that gets past the TOML parser.
const FRAGMENTS: &[&str] = &[
    "duration = 0.002\n",
    "duration = 1e300\n",
    "control_step = 0.001\n",
    "control_step = 0.0\n",
    "output_step = 0.002\n",
    "[model]\n",
    "file = \"../models/ch3-five-link.urdf\"\n",
    "file = \"../models/ch4-rod.urdf\"\n",
    "file = \"../models/ch4-box.urdf\"\n",
    "[model.quadrotor]\n",
    "mass = 0.5\n",
    "mass = -1\n",
    "inertia_diagonal = [0.01, 0.01, 0.02]\n",
    "[model.uniform_cable]\n",
    "links = 3\n",
    "length = 0.1\n",
    "[initial]\n",
    "x = [0.0, 0.0, 0.0]\n",
    "R = [1, 0, 0, 0, 1, 0, 0, 0, 1]\n",
    "rotation = { axis = \"x\", degrees = 30.0 }\n",
    "[[initial.links]]\n",
    "q = [0.0, 0.6, 0.8]\n",
    "[[initial.vehicles]]\n",
    "links = [[0.0, 0.0, 1.0]]\n",
    "[[input.segments]]\n",
    "[input]\n",
    "[[input.vehicles]]\n",
    "f = \"hover\"\n",
    "M = [0.0, 0.0, 1e300]\n",
    "[controller]\n",
    "kind = \"geometric\"\n",
    "kind = \"flexible-cable\"\n",
    "kind = \"payload-assembly\"\n",
    "x0_d = [0.0, 0.0, -0.5]\n",
    "integral = true\n",
    "[plant.analytic]\n",
    "substeps = 2\n",
    "[plant.rapier]\n",
    "[crossval]\n",
    "ladder = [1, 2]\n",
    "nan",
    "inf",
    "\"",
    "[",
    "]",
    "=",
    ",",
    "\n",
];

#[path = "../../models/tests/support/byte_edits.rs"]
mod byte_edits;
use byte_edits::{edit, mutate};

/// Both loaders on `text` as if it were the file at `path`; true when either accepts it.
fn loads(text: &str, path: &Path) -> bool {
    let vehicle = VehicleScenario::parse(text, path).is_ok();
    let assembly = AssemblyScenario::parse(text, path).is_ok();
    vehicle || assembly
}

fn reads(bytes: &[u8]) -> bool {
    Trace::from_bytes(bytes, Path::new("mutated.csv")).is_ok()
}

/// The small trace (`TRACES[0]`) as `slung run --format parquet` writes it.
fn small_parquet() -> &'static [u8] {
    static P: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    P.get_or_init(|| {
        use slung_harness::atomic_csv::{AtomicCsv, TableFormat};
        let t = Trace::from_reader(TRACES[0].as_bytes(), Path::new("small-trace.csv")).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.parquet");
        let mut w = AtomicCsv::create_as(&path, &t.columns, TableFormat::Parquet).unwrap();
        for r in &t.rows {
            w.write(r).unwrap();
        }
        w.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(reads(&bytes), "the unmutated file reads");
        bytes
    })
}

/// Every one-byte change of the small Parquet trace (each byte set to 0, 8 — the code of
/// RLE_DICTIONARY —, 0xFF and its low bit flipped) reads or is an error naming the file;
/// some reach the parquet crate's own panics, which come back as errors.
#[test]
fn every_one_byte_change_of_a_parquet_trace_reads_or_is_an_error() {
    let good = small_parquet();
    let mut decoder_failed = 0;
    for k in 0..good.len() {
        for v in [0, 8, 0xFF, good[k] ^ 1] {
            let mut bytes = good.to_vec();
            bytes[k] = v;
            if let Err(e) = Trace::from_bytes(&bytes, Path::new("changed.parquet")) {
                let e = e.to_string();
                assert!(e.starts_with("changed.parquet: "), "{e}");
                decoder_failed += usize::from(e.contains("the decoder failed"));
            }
        }
    }
    assert!(
        decoder_failed > 0,
        "no change reached a panic of the decoder"
    );
}

fn in_scenarios() -> PathBuf {
    Path::new(ROOT).join("scenarios/mutated.toml")
}

proptest! {
    #[test]
    fn arbitrary_text_is_not_a_scenario(text in any::<String>()) {
        prop_assert!(!loads(&text, &in_scenarios()));
    }

    #[test]
    fn scenario_fragments_load_or_are_an_error(
        parts in prop::collection::vec(prop::sample::select(FRAGMENTS), 0..40)
    ) {
        let _ = loads(&parts.concat(), &in_scenarios());
    }
}

proptest! {
    // Fewer cases than the default 256: a mutated box scenario that still loads designs
    // its LQR gains (≈ 0.3 s), and the suite stays fast.
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn mutated_shipped_scenarios_load_or_are_an_error(
        file in 0..18usize,
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let (path, text) = &shipped()[file];
        // A scenario is read with read_to_string: what is not UTF-8 never reaches the
        // parser, so the mutation is read as the text it comes closest to.
        let bytes = mutate(text.as_bytes(), &edits);
        let _ = loads(&String::from_utf8_lossy(&bytes), path);
    }
}

proptest! {
    #[test]
    fn arbitrary_bytes_are_not_a_trace(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        // A trace needs a header starting with `t` and a row: random bytes that happen
        // to be one ("t\n0") are read, anything else is an error.
        let looks_like_one = bytes.first() == Some(&b't');
        prop_assert!(looks_like_one || !reads(&bytes));
    }

    #[test]
    fn mutated_traces_read_or_are_an_error(
        file in 0..TRACES.len(),
        edits in prop::collection::vec(edit(), 1..8),
    ) {
        let _ = reads(&mutate(TRACES[file].as_bytes(), &edits));
    }

    #[test]
    fn mutated_parquet_traces_read_or_are_an_error(
        edits in prop::collection::vec(edit(), 1..8),
    ) {
        let _ = reads(&mutate(small_parquet(), &edits));
    }
}

proptest! {
    #[test]
    fn arbitrary_text_is_not_a_sweep(text in any::<String>()) {
        prop_assert!(Sweep::parse(&text, &Path::new(ROOT).join("sweeps/mutated.toml")).is_err());
    }

    #[test]
    fn mutated_shipped_sweeps_load_or_are_an_error(
        file in any::<prop::sample::Index>(),
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let (path, text) = &shipped_sweeps()[file.index(shipped_sweeps().len())];
        let bytes = mutate(text.as_bytes(), &edits);
        if let Ok(sweep) = Sweep::parse(&String::from_utf8_lossy(&bytes), path) {
            // What a sweep does before it simulates: count, draw and apply its cases.
            let n = slung_harness::sweep::case_count(&sweep);
            if let Ok(base) = slung_harness::sweep::Base::load(&sweep) {
                for i in 0..n.min(3) {
                    if let Ok(c) = slung_harness::sweep::cases::case(&sweep, i) {
                        let _ = slung_harness::sweep::case_apply::apply(&sweep, &base, &c);
                    }
                }
            }
        }
    }
}

proptest! {
    // Each case builds a replay page of a Ch. 3 run (two overlaid).
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn mutated_run_records_replay_or_are_an_error(edits in prop::collection::vec(edit(), 1..8)) {
        let _ = replays(&mutate(RUN_RECORD.as_bytes(), &edits), TRACES[0].as_bytes());
    }

    #[test]
    fn mutated_run_traces_replay_or_are_an_error(edits in prop::collection::vec(edit(), 1..8)) {
        let _ = replays(RUN_RECORD.as_bytes(), &mutate(TRACES[0].as_bytes(), &edits));
    }
}

#[test]
fn the_unmutated_inputs_load() {
    for (path, text) in shipped_sweeps() {
        assert!(
            Sweep::parse(text, path).is_ok(),
            "{} does not load",
            path.display()
        );
    }
    assert!(
        replays(RUN_RECORD.as_bytes(), TRACES[0].as_bytes()),
        "the small run does not replay"
    );
    for (path, text) in shipped() {
        assert!(loads(text, path), "{} does not load", path.display());
    }
    for t in TRACES {
        assert!(reads(t.as_bytes()));
    }
}
