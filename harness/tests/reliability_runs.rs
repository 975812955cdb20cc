//! What `slung run` promises when a run does not end normally (docs/reliability.md):
//! SIGINT and SIGTERM stop it within a control step, keep every row written so far as
//! `trace.failed.csv` / `control.failed.csv` with `run.failed.json`, remove the hidden
//! partial files, leave earlier outputs untouched and exit 130 / 143; a run whose
//! output could not fit is refused before it starts; a disk that fills up mid-run
//! gives an error naming the file, with the same guarantees. An interrupted `slung
//! sweep` keeps the rows of its finished cases and `--resume` completes the table.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const MODELS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");

/// The Ch. 3 five-link vehicle hovering open loop, hanging cable at rest (an
/// equilibrium: it stays where it is however long it runs), for `duration` s, a row
/// every `output_step` s.
fn swing(duration: f64, output_step: f64) -> String {
    format!(
        r#"
name = "long-hover"
duration = {duration:?}
control_step = 0.001
output_step = {output_step:?}

[model]
file = "{MODELS}/ch3-five-link.urdf"

[[input.segments]]
f = "hover"
"#
    )
}

/// The Ch. 4 box held by its controller for `duration` s, a row every control step
/// (a closed loop, so that control.csv is written too).
fn box_closed_loop(duration: f64) -> String {
    format!(
        r#"
name = "box-hold"
duration = {duration:?}
control_step = 0.001

[model]
file = "{MODELS}/ch4-box.urdf"

[initial]
x = [0.44, 0.78, -0.5]

[controller]
kind = "payload-assembly"
x0_d = [0.44, 0.78, -0.5]

[plant.rapier]
substeps = 4
"#
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the slung binary starts")
}

/// Waits until `path` exists and holds more than `bytes` bytes (the run is under way).
fn wait_for(path: &Path, bytes: u64, child: &mut Child) {
    let start = Instant::now();
    loop {
        if std::fs::metadata(path).is_ok_and(|m| m.len() > bytes) {
            return;
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the run ended ({status}) before {} grew", path.display());
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "{} did not grow",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn hidden_partials(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') || n.contains("partial"))
        .collect()
}

fn interrupted_by(signal: i32, expected_exit: i32, name: &str, twice: bool) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    // An earlier complete run's files, which must survive.
    std::fs::write(out.join("trace.csv"), "earlier trace\n").unwrap();
    std::fs::write(out.join("run.json"), "{\"earlier\": true}\n").unwrap();
    let sc = write(dir.path(), "long.toml", &swing(1e4, 0.1));
    let mut child = spawn(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    // Rows exist to be kept: 300 kB, some 200 rows of ≈ 1.5 kB (blocks of the writer
    // thread are ≈ 49 rows of this model).
    wait_for(&out.join(".trace.partial.csv"), 300_000, &mut child);
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as i32, signal) };
    if twice {
        unsafe { libc::kill(child.id() as i32, signal) };
    }
    let start = Instant::now();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{name}: slow to stop"
    );
    assert_eq!(o.status.code(), Some(expected_exit), "{name}: {err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert_eq!(
        std::fs::read_to_string(out.join("trace.csv")).unwrap(),
        "earlier trace\n"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("run.json")).unwrap(),
        "{\"earlier\": true}\n"
    );
    assert!(
        hidden_partials(&out).is_empty(),
        "{:?}",
        hidden_partials(&out)
    );
    if twice {
        // The second signal may end the process before it tidies up; it must still
        // end at once and with the signal's status.
        return;
    }
    assert!(
        err.contains(name) && err.contains("trace.failed.csv"),
        "{err}"
    );
    let kept = std::fs::read_to_string(out.join("trace.failed.csv")).unwrap();
    let rows = kept.lines().count() - 1;
    assert!(rows > 100, "only {rows} rows kept");
    // Every kept row is whole: as many values as the header has names, all numbers.
    let width = kept.lines().next().unwrap().split(',').count();
    for line in kept.lines().skip(1) {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), width);
    }
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.failed.json")).unwrap())
            .unwrap();
    assert_eq!(record["status"], "interrupted");
    assert_eq!(record["trace_rows"].as_u64(), Some(rows as u64));
    assert_eq!(record["kept_whole"], true);
}

/// The same promise for `--format parquet`: the rows so far are kept as a complete,
/// readable trace.failed.parquet (the writer closes the file with its footer), the
/// earlier trace.parquet is untouched, no hidden partial file is left, and the record
/// counts what the file holds.
#[test]
fn an_interrupted_parquet_run_keeps_a_readable_trace() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("trace.parquet"), "earlier trace\n").unwrap();
    let sc = write(dir.path(), "long.toml", &swing(1e4, 0.1));
    let mut child = spawn(&[
        "run",
        sc.to_str().unwrap(),
        "--format",
        "parquet",
        "--out",
        out.to_str().unwrap(),
    ]);
    // The first row group (1 MiB: 1,579 rows of 83 values) is on disk.
    wait_for(&out.join(".trace.partial.parquet"), 1_000_000, &mut child);
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("trace.failed.parquet"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("trace.parquet")).unwrap(),
        "earlier trace\n"
    );
    assert!(
        hidden_partials(&out).is_empty(),
        "{:?}",
        hidden_partials(&out)
    );
    let kept = slung_harness::trace_read::Trace::read(&out.join("trace.failed.parquet")).unwrap();
    assert!(
        kept.rows.len() >= 1_579,
        "only {} rows kept",
        kept.rows.len()
    );
    assert_eq!(kept.columns.len(), 83);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.failed.json")).unwrap())
            .unwrap();
    assert_eq!(record["status"], "interrupted");
    assert_eq!(record["trace_rows"].as_u64(), Some(kept.rows.len() as u64));
    assert_eq!(record["kept_whole"], true);
}

#[test]
fn sigint_keeps_the_rows_and_exits_130() {
    interrupted_by(libc::SIGINT, 130, "SIGINT", false);
}

#[test]
fn sigterm_keeps_the_rows_and_exits_143() {
    interrupted_by(libc::SIGTERM, 143, "SIGTERM", false);
}

#[test]
fn a_second_signal_exits_at_once() {
    interrupted_by(libc::SIGTERM, 143, "SIGTERM", true);
}

#[test]
fn an_interrupted_closed_loop_keeps_its_control_rows_too() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let sc = write(dir.path(), "box.toml", &box_closed_loop(60.0));
    let mut child = spawn(&[
        "run",
        sc.to_str().unwrap(),
        "--plant",
        "rapier",
        "--out",
        out.to_str().unwrap(),
    ]);
    // More than 256 rows of ≈ 6.6 kB (blocks of the writer thread are 11 rows here).
    wait_for(&out.join(".trace.partial.csv"), 2_000_000, &mut child);
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130));
    let trace = std::fs::read_to_string(out.join("trace.failed.csv")).unwrap();
    let control = std::fs::read_to_string(out.join("control.failed.csv")).unwrap();
    assert_eq!(trace.lines().count(), control.lines().count());
    assert!(trace.lines().count() > 256);
    assert!(
        hidden_partials(&out).is_empty(),
        "{:?}",
        hidden_partials(&out)
    );
}

#[test]
fn absurd_step_counts_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "forever.toml", &swing(1e12, 1.0));
    let out = dir.path().join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("forever.toml") && err.contains("control steps"),
        "{err}"
    );
    assert!(!out.join("trace.csv").exists() && !out.join(".trace.partial.csv").exists());
}

#[test]
fn output_over_the_limit_is_refused_with_its_estimate() {
    let dir = tempfile::tempdir().unwrap();
    // 10⁸ steps, a row each: about 2 × 10¹¹ bytes.
    let sc = write(dir.path(), "huge.toml", &swing(1e5, 0.001));
    let out = dir.path().join("out");
    let o = slung(&["run", sc.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("huge.toml") && err.contains("100000001 rows") && err.contains("GiB"),
        "{err}"
    );
    assert!(!out.join(".trace.partial.csv").exists());
    // A small run over a small limit, and the same run with the limit lifted.
    let small = write(dir.path(), "small.toml", &swing(1.0, 0.001));
    let o = slung(&[
        "run",
        small.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-output",
        "100kB",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--max-output"), "{err}");
    let o = slung(&[
        "run",
        small.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-output",
        "none",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bad = slung(&["run", small.to_str().unwrap(), "--max-output", "lots"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--max-output"));
}

/// A tmpfs of `size` mounted on a fresh directory, unmounted on drop; `None` (with the
/// reason printed) where mounting is not permitted.
struct SmallDisk {
    dir: tempfile::TempDir,
}

impl SmallDisk {
    fn mount(size: &str) -> Option<Self> {
        let dir = tempfile::tempdir().unwrap();
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .output();
        match o {
            Ok(o) if o.status.success() => Some(Self { dir }),
            Ok(o) => {
                eprintln!(
                    "skipped: cannot mount a tmpfs here ({})",
                    String::from_utf8_lossy(&o.stderr).trim()
                );
                None
            }
            Err(e) => {
                eprintln!("skipped: no mount command ({e})");
                None
            }
        }
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.dir.path()).status();
    }
}

/// Runs `slung run SCENARIO --plant rapier --out DIR [extra…]` on a 32 MB tmpfs
/// holding an earlier `trace.<ext>`, fills the disk with another file once the run's
/// hidden `.trace.partial.<ext>` exists, and checks what holds for every format: exit 2
/// without a panic, "No space left on device" naming the partial file, the earlier
/// trace untouched, no hidden file left. Returns stderr, or None where no tmpfs can be
/// mounted.
fn run_onto_a_full_disk(scenario: &str, extra: &[&str], ext: &str) -> Option<String> {
    let disk = SmallDisk::mount("32m")?;
    let root = disk.dir.path();
    let out = root.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let earlier = out.join(format!("trace.{ext}"));
    std::fs::write(&earlier, "earlier trace\n").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "full.toml", scenario);
    let mut args = vec![
        "run",
        sc.to_str().unwrap(),
        "--plant",
        "rapier",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let mut child = spawn(&args);
    wait_for(&out.join(format!(".trace.partial.{ext}")), 0, &mut child);
    // Then something else fills the disk, while the run goes on writing: as much as
    // fits.
    {
        use std::io::Write;
        let mut filler = std::fs::File::create(root.join("filler")).unwrap();
        let chunk = vec![0u8; 1 << 16];
        loop {
            match filler.write(&chunk) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) if e.raw_os_error() == Some(libc::ENOSPC) => break,
                Err(e) => panic!("filling the disk: {e}"),
            }
        }
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains("No space left on device") && err.contains(&format!("partial.{ext}")),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&earlier).unwrap(),
        "earlier trace\n"
    );
    assert!(
        hidden_partials(&out).is_empty(),
        "{:?}",
        hidden_partials(&out)
    );
    Some(err)
}

#[test]
fn a_full_disk_is_an_error_naming_the_file_and_loses_nothing() {
    // About 1,200 rows of ≈ 350 values: within the free space when it starts; the
    // writer thread hands over a block every 11 rows here.
    let Some(err) = run_onto_a_full_disk(&box_closed_loop(1.2), &[], "csv") else {
        return;
    };
    assert!(
        err.contains("what reached the disk") && err.contains("cut short"),
        "{err}"
    );
}

/// A full disk under `--format parquet`: the row group that does not fit is an error
/// naming the file, the earlier trace.parquet is untouched and no partial file is left.
#[test]
fn a_full_disk_under_parquet_is_an_error_naming_the_file_and_loses_nothing() {
    // 10,001 rows of 83 values (6.6 MB): row groups of 1,579 rows, about one a second
    // on the rapier plant.
    let Some(err) = run_onto_a_full_disk(&swing(10.0, 0.001), &["--format", "parquet"], "parquet")
    else {
        return;
    };
    assert!(
        err.contains("cut short") && err.contains("without its footer"),
        "{err}"
    );
}

#[test]
fn an_interrupted_crossval_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let sc = write(dir.path(), "box.toml", &box_closed_loop(10.0));
    let out = dir.path().join("cv");
    let mut child = spawn(&[
        "crossval",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    // The study is under way (the box's engine ladder takes tens of seconds).
    std::thread::sleep(Duration::from_secs(3));
    assert!(child.try_wait().unwrap().is_none(), "crossval ended early");
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let start = Instant::now();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "slow to stop: {err}"
    );
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The outcome table of a sweep in `dir` without its wall-time columns.
fn outcomes_without_wall(dir: &Path) -> String {
    use slung_harness::sweep::table;
    let (header, rows) = table::read_csv(&dir.join(table::CSV_NAME)).unwrap();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !table::is_wall_column(&header[i]))
        .collect();
    std::iter::once(&header)
        .chain(&rows)
        .map(|r| {
            keep.iter()
                .map(|&i| r[i].as_str())
                .collect::<Vec<_>>()
                .join(",")
                + "\n"
        })
        .collect()
}

#[test]
fn an_interrupted_sweep_keeps_its_rows_and_resumes_to_the_same_table() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = Path::new(MODELS).join("../scenarios/ch3-five-link.toml");
    // 300 one-second cases of the Ch. 3 five-link closed loop, one thread: a few
    // seconds, and the signal comes after the first rows.
    let sweep = write(
        dir.path(),
        "sweep.toml",
        &format!(
            "scenario = \"{}\"\nduration = 1.0\nseed = 3\nsamples = 300\n\n\
             [judge]\nsettle = 0.5\nposition = 0.5\n\n\
             [[dimension]]\nkey = \"model.payload_mass\"\nuniform = [0.8, 1.2]\n",
            scenario.display()
        ),
    );
    let sweep = sweep.to_str().unwrap();
    let out = dir.path().join("interrupted");
    let o = out.to_str().unwrap();
    let mut child = spawn(&["sweep", sweep, "--out", o, "--jobs", "1", "--quiet"]);
    let rows = out.join("rows.partial.csv");
    // The header and a few rows are there.
    wait_for(&rows, 2_000, &mut child);
    // SAFETY: kill(2) on our own child's pid.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let start = Instant::now();
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert!(start.elapsed() < Duration::from_secs(10), "slow to stop");
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(err.contains("SIGINT") && !err.contains("panicked"), "{err}");
    // The finished cases are kept, whole; no table was written from part of the cases.
    let kept = std::fs::read_to_string(&rows).unwrap();
    let kept_rows = kept.lines().count() - 1;
    assert!((1..300).contains(&kept_rows), "{kept_rows} rows kept");
    assert!(kept.ends_with('\n'));
    assert!(!out.join("outcomes.csv").exists() && !out.join("outcomes.parquet").exists());

    // --resume runs only the missing cases and writes the whole table, which is the
    // uninterrupted sweep's in every column but the wall times.
    let resumed = slung(&[
        "sweep", sweep, "--out", o, "--jobs", "1", "--quiet", "--resume",
    ]);
    // The summary line is on stderr.
    let said = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{said}");
    assert!(
        said.contains(&format!("300 cases ({} run now)", 300 - kept_rows)),
        "{said}"
    );
    assert!(
        !rows.exists(),
        "the rows file is removed once the tables are written"
    );
    let whole = dir.path().join("whole");
    let w = whole.to_str().unwrap();
    let reference = slung(&["sweep", sweep, "--out", w, "--jobs", "1", "--quiet"]);
    assert!(reference.status.success());
    assert_eq!(outcomes_without_wall(&out), outcomes_without_wall(&whole));
}
