//! Sweeps end to end: the verdicts, model error reaching the plant but not the
//! controller, determinism over shards and threads, merging, resumption, Parquet.

use std::path::{Path, PathBuf};

use slung_harness::atomic_csv::TableFormat;
use slung_harness::sweep::{self, table, Sweep, SweepOptions};
use slung_harness::trace_read::Trace;

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name)
}

fn sweep_file(dir: &Path, body: &str) -> Sweep {
    let path = dir.join("sweep.toml");
    let text = format!("scenario = {:?}\n{body}", scenario("ch3-five-link.toml"));
    std::fs::write(&path, text).unwrap();
    Sweep::load(&path).unwrap()
}

fn options(out: &Path) -> SweepOptions {
    SweepOptions {
        out: out.to_path_buf(),
        shard: None,
        jobs: Some(1),
        keep_traces: None,
        resume: false,
        progress: false,
    }
}

/// The table without its wall-time columns, as CSV text.
fn without_wall(dir: &Path) -> String {
    table::without_wall_times(dir).unwrap()
}

fn column(dir: &Path, name: &str) -> Vec<String> {
    let (header, rows) = table::read_csv(&dir.join(table::CSV_NAME)).unwrap();
    let i = header.iter().position(|h| h == name).unwrap();
    rows.iter().map(|r| r[i].clone()).collect()
}

/// `--keep-traces=parquet` keeps each case's trace and control trace as Parquet: the
/// same columns and bits as `--keep-traces` keeps as CSV.
#[test]
fn kept_traces_can_be_parquet() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.3\n[judge]\nsettle = 0.1\nposition = 10.0\n\
         [[dimension]]\nkey = \"model.payload_mass\"\nvalues = [1.0, 1.5]\n",
    );
    let (csv, parquet) = (tmp.path().join("csv"), tmp.path().join("parquet"));
    let mut o = options(&csv);
    o.keep_traces = Some(TableFormat::Csv);
    sweep::run(&s, &o).unwrap();
    // Through the command line, as a user writes it.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
        .args([
            "sweep",
            "--quiet",
            "--jobs",
            "1",
            "--keep-traces=parquet",
            "--out",
        ])
        .arg(&parquet)
        .arg(&s.path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for case in ["c000000", "c000001"] {
        for stem in ["trace", "control"] {
            let dir = |root: &Path| root.join("traces").join(case).join("analytic");
            assert!(!dir(&parquet).join(format!("{stem}.csv")).exists());
            let a = Trace::read(&dir(&csv).join(format!("{stem}.csv"))).unwrap();
            let b = Trace::read(&dir(&parquet).join(format!("{stem}.parquet"))).unwrap();
            assert_eq!(a.columns, b.columns, "{case} {stem}");
            assert_eq!(a.rows.len(), b.rows.len(), "{case} {stem}");
            for (x, y) in a.rows.iter().flatten().zip(b.rows.iter().flatten()) {
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "{case} {stem}: {x:e} came back as {y:e}"
                );
            }
        }
    }
}

#[test]
fn converged_and_diverged_cases_are_judged_right() {
    let tmp = tempfile::tempdir().unwrap();
    // Nominal: the §3.5 loop holds the vehicle within 5 cm after 4.5 s of 5 s. A 50 N
    // push along e₁ carries it metres away: the threshold is blown.
    let s = sweep_file(
        tmp.path(),
        "duration = 5.0\n[judge]\nsettle = 4.8\nposition = 0.05\n\
         [[dimension]]\nkey = \"disturbance.delta_x\"\nvalues = [0.0, 50.0]\n",
    );
    let out = tmp.path().join("out");
    let summary = sweep::run(&s, &options(&out)).unwrap();
    assert_eq!(
        (summary.cases, summary.converged, summary.diverged),
        (2, 1, 1)
    );
    assert_eq!(column(&out, "analytic_verdict"), ["converged", "diverged"]);
    let err: Vec<f64> = column(&out, "analytic_final_position_error")
        .iter()
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(err[0] < 0.05 && err[1] > 1.0, "{err:?}");
    let settle: f64 = column(&out, "analytic_settling_time")[0].parse().unwrap();
    assert!(settle > 0.5 && settle <= 4.8, "settling time {settle}");
}

#[test]
fn a_case_the_plant_cannot_build_fails_with_its_message() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.05\nseed = 1\nsamples = 40\n[judge]\nsettle = 0.01\nposition = 10.0\n\
         [[dimension]]\nkey = \"model.link_length\"\nnormal = [0.0, 1.0]\n",
    );
    let out = tmp.path().join("out");
    let summary = sweep::run(&s, &options(&out)).unwrap();
    // About half the draws are negative lengths: failed, naming the model's problem.
    assert!(summary.failed > 5 && summary.failed < 35, "{summary:?}");
    let verdicts = column(&out, "analytic_verdict");
    let errors = column(&out, "analytic_error");
    for (v, e) in verdicts.iter().zip(&errors) {
        // Negative lengths fail naming the model; very short links may diverge, with
        // the run loop's message; a converged case has none.
        match v.as_str() {
            "failed" => assert!(e.contains("model") && e.contains("length"), "{e}"),
            "diverged" => assert!(e.is_empty() || e.contains("diverged"), "{e}"),
            _ => assert!(e.is_empty(), "{v}: {e}"),
        }
    }
}

#[test]
fn model_error_reaches_the_plant_but_not_the_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.5\n[judge]\nsettle = 0.1\nposition = 10.0\n\
         [[dimension]]\nkey = \"model.payload_mass\"\nvalues = [1.0, 1.5]\n",
    );
    let out = tmp.path().join("out");
    let mut o = options(&out);
    o.keep_traces = Some(TableFormat::Csv);
    sweep::run(&s, &o).unwrap();
    let read = |case: &str, file: &str| {
        table::read_csv(&out.join("traces").join(case).join("analytic").join(file)).unwrap()
    };
    // The controller's first command is the same: it was designed on the nominal model
    // and sees the same initial state.
    let (h, nominal) = read("c000000", "control.csv");
    let (_, heavier) = read("c000001", "control.csv");
    let f = h.iter().position(|c| c == "f_cmd").unwrap();
    assert_eq!(nominal[0][f], heavier[0][f]);
    // The plant is not: the heavier payload pulls the vehicle down (+e₃) more.
    let (h, nominal) = read("c000000", "trace.csv");
    let (_, heavier) = read("c000001", "trace.csv");
    let z = h.iter().position(|c| c == "quadrotor.z").unwrap();
    let last = nominal.len() - 1;
    let (zn, zh): (f64, f64) = (
        nominal[last][z].parse().unwrap(),
        heavier[last][z].parse().unwrap(),
    );
    assert!(zh > zn + 1e-4, "nominal z {zn}, heavier payload z {zh}");
    // And the scenario's own model is untouched by the case.
    let base = sweep::Base::load(&s).unwrap();
    let payload_mass =
        |system: &slung_models::System| system.as_vehicle().unwrap().cable.last().unwrap().mass;
    let nominal_mass = payload_mass(base.scenario().system());
    let case = sweep::cases::case(&s, 1).unwrap();
    let applied = sweep::case_apply::apply(&s, &base, &case).unwrap();
    assert_eq!(payload_mass(applied.scenario.system()), nominal_mass);
    assert_eq!(payload_mass(&applied.plant_system), 1.5 * nominal_mass);
}

#[test]
fn shards_merge_to_the_unsharded_table_at_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    // Grids times seeded random draws, on both plants.
    let s = sweep_file(
        tmp.path(),
        "plants = [\"analytic\", \"rapier\"]\nduration = 0.1\nseed = 7\nsamples = 3\n\
         [judge]\nsettle = 0.05\nposition = 1.0\npsi = 0.5\n\
         [[dimension]]\nkey = \"initial.link_deflection\"\nvalues = [0.1, 0.4]\n\
         [[dimension]]\nkey = \"model.payload_mass\"\nuniform = [0.8, 1.2]\n\
         [[dimension]]\nkey = \"initial.random_rotation\"\npsi = [0.0, 0.3]\n\
         [[dimension]]\nkey = \"initial.Omega\"\naxis = [0, 0, 1]\nlognormal = [-1.0, 0.5]\n",
    );
    let whole = tmp.path().join("whole");
    sweep::run(&s, &options(&whole)).unwrap();
    let reference = without_wall(&whole);
    assert_eq!(reference.lines().count(), 1 + 6);
    assert!(reference.contains("plant_position_difference"));
    for threads in [1, 2] {
        for n in [1, 2, 3] {
            let dirs: Vec<PathBuf> = (1..=n)
                .map(|k| {
                    let d = tmp.path().join(format!("t{threads}-s{k}of{n}"));
                    let mut o = options(&d);
                    o.jobs = Some(threads);
                    o.shard = Some((k, n));
                    sweep::run(&s, &o).unwrap();
                    d
                })
                .collect();
            let merged = tmp.path().join(format!("t{threads}-merged{n}"));
            assert_eq!(sweep::merge(&dirs, &merged).unwrap(), 6);
            assert_eq!(
                without_wall(&merged),
                reference,
                "{n} shards, {threads} threads"
            );
        }
    }
    // Merging refuses a missing shard and a shard given twice.
    let one = tmp.path().join("t1-s1of2");
    let two = tmp.path().join("t1-s2of2");
    let e = sweep::merge(std::slice::from_ref(&one), &tmp.path().join("m1")).unwrap_err();
    assert!(e.to_string().contains("missing"), "{e}");
    let e = sweep::merge(&[one.clone(), one, two], &tmp.path().join("m2")).unwrap_err();
    assert!(e.to_string().contains("appears in"), "{e}");
}

#[test]
fn resume_runs_only_the_missing_cases() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.1\n[judge]\nsettle = 0.05\nposition = 1.0\n\
         [[dimension]]\nkey = \"initial.rotation_angle\"\naxis = [1, 1, 0]\nlinspace = [0.0, 1.0, 5]\n",
    );
    let whole = tmp.path().join("whole");
    sweep::run(&s, &options(&whole)).unwrap();
    // An interrupted sweep: two rows in its rows file (the last one cut short), no table.
    let part = tmp.path().join("part");
    std::fs::create_dir_all(&part).unwrap();
    let (header, rows) = table::read_csv(&whole.join(table::CSV_NAME)).unwrap();
    let mut text = header.join(",") + "\n";
    for r in &rows[..2] {
        text += &(r.join(",") + "\n");
    }
    text += "c000002,0.25";
    std::fs::write(part.join(table::ROWS_NAME), text).unwrap();
    let mut o = options(&part);
    o.resume = true;
    let summary = sweep::run(&s, &o).unwrap();
    assert_eq!((summary.cases, summary.ran), (5, 3));
    assert_eq!(without_wall(&part), without_wall(&whole));
    assert!(!part.join(table::ROWS_NAME).exists());
    // A finished folder resumes to nothing to do.
    let summary = sweep::run(&s, &o).unwrap();
    assert_eq!(summary.ran, 0);
    assert_eq!(without_wall(&part), without_wall(&whole));
}

#[test]
fn the_parquet_table_reads_in_pyarrow() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.05\nseed = 3\nsamples = 4\n[judge]\nsettle = 0.01\nposition = 10.0\n\
         [[dimension]]\nkey = \"model.link_length\"\nnormal = [0.0, 1.0]\n",
    );
    let out = tmp.path().join("out");
    sweep::run(&s, &options(&out)).unwrap();
    let check = std::process::Command::new("python3")
        .args(["-c", "import pyarrow.parquet"])
        .output();
    if !check.map(|o| o.status.success()).unwrap_or(false) {
        println!("skipped: pyarrow is not installed (pip install pyarrow)");
        return;
    }
    let script = format!(
        "import pyarrow.parquet as pq, csv\n\
         t = pq.read_table({p:?}).to_pydict()\n\
         rows = list(csv.DictReader(open({c:?})))\n\
         assert len(rows) == 4 and list(t) == list(rows[0]), (list(t), rows[0])\n\
         for i, r in enumerate(rows):\n\
         \x20   for k, v in r.items():\n\
         \x20       got = t[k][i]\n\
         \x20       want = v if isinstance(got, str) else (float(v) if v else None)\n\
         \x20       assert got == want, (k, i, got, v)\n\
         print('ok')\n",
        p = out.join(table::PARQUET_NAME),
        c = out.join(table::CSV_NAME),
    );
    let o = std::process::Command::new("python3")
        .args(["-c", &script])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The Slurm array script, run as Slurm would run each task (the environment of
/// `sbatch --array=1-2`, without a Slurm), then `slung sweep merge`: equal to the
/// unsharded table. The same under a real single-node Slurm is the ignored test in
/// sweep_slurm.rs (docs/sweeps.md says how to run it).
#[test]
fn the_slurm_array_script_shards_and_merges() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "duration = 0.05\n[judge]\nsettle = 0.01\nposition = 1.0\n\
         [[dimension]]\nkey = \"initial.x_offset\"\naxis = [0, 0, 1]\nlinspace = [-0.2, 0.2, 5]\n",
    );
    let whole = tmp.path().join("whole");
    sweep::run(&s, &options(&whole)).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/sweeps/slurm-array.sh");
    let out = tmp.path().join("array");
    for k in 1..=2 {
        let status = std::process::Command::new("bash")
            .arg(&script)
            .arg(tmp.path().join("sweep.toml"))
            .arg(&out)
            .env("SLUNG", env!("CARGO_BIN_EXE_slung"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_MAX", "2")
            .status()
            .unwrap();
        assert!(status.success(), "task {k}");
    }
    let merged = tmp.path().join("merged");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(["sweep", "merge"])
        .arg(out.join("shard-1"))
        .arg(out.join("shard-2"))
        .arg("--out")
        .arg(&merged)
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(without_wall(&merged), without_wall(&whole));
}
