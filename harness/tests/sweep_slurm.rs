//! `docs/sweeps/slurm-array.sh` under a real Slurm: a two-task array submitted with
//! `sbatch --wait`, its shards merged with `slung sweep merge`, equal to the unsharded run
//! in every column but the wall times. `sweep_runs.rs` runs the same script with the
//! environment of an array task but no Slurm (`the_slurm_array_script_shards_and_merges`).
//!
//! `#[ignore]`d: it needs slurmctld and slurmd. A private single-node Slurm on this
//! machine (root; installs Debian's slurm-wlm and munge if missing):
//!
//! ```sh
//! scripts/slurm-single-node.sh start && eval "$(scripts/slurm-single-node.sh env)"
//! cargo test -p slung-harness --test sweep_slurm -- --ignored
//! scripts/slurm-single-node.sh stop
//! ```
//!
//! Without `sbatch` on PATH or without `SLURM_CONF` it prints why and passes, except with
//! `CI=true`, where it fails.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use slung_harness::sweep::table;

/// How long the array may take before the test cancels it (each task runs in well
/// under a second; the rest is Slurm's scheduling, a few seconds).
const ARRAY_TIMEOUT: Duration = Duration::from_secs(300);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn run(c: &mut Command) -> Output {
    let o = c
        .output()
        .unwrap_or_else(|e| panic!("cannot run {c:?}: {e}"));
    assert!(
        o.status.success(),
        "{c:?}: {}\n{}{}",
        o.status,
        text(&o.stdout),
        text(&o.stderr)
    );
    o
}

/// Why this machine cannot run the test, if it cannot.
fn no_slurm() -> Option<String> {
    if std::env::var_os("SLURM_CONF").is_none_or(|v| v.is_empty()) {
        return Some(
            "SLURM_CONF is not set (scripts/slurm-single-node.sh start, then eval its env)".into(),
        );
    }
    match Command::new("sbatch").arg("--version").output() {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(format!("sbatch --version failed: {}", text(&o.stderr))),
        Err(e) => Some(format!("sbatch is not on PATH ({e})")),
    }
}

/// The table without its wall-time columns, as CSV text.
fn without_wall(dir: &Path) -> String {
    table::without_wall_times(dir).unwrap()
}

#[test]
#[ignore = "needs a running Slurm: scripts/slurm-single-node.sh start (docs/sweeps.md)"]
fn the_slurm_array_script_runs_under_slurm_and_merges() {
    let test = "the_slurm_array_script_runs_under_slurm_and_merges";
    if let Some(why) = no_slurm() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("{test}: CI=true and {why}");
        }
        let _ = writeln!(std::io::stderr(), "SKIP {test}: {why}");
        return;
    }
    let slung = env!("CARGO_BIN_EXE_slung");
    let tmp = tempfile::tempdir().unwrap();
    // The sweep of the fake-Slurm test: five offsets of the Ch. 3 five-link scenario.
    let sweep = tmp.path().join("sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "scenario = {:?}\nduration = 0.05\n[judge]\nsettle = 0.01\nposition = 1.0\n\
             [[dimension]]\nkey = \"initial.x_offset\"\naxis = [0, 0, 1]\n\
             linspace = [-0.2, 0.2, 5]\n",
            root().join("scenarios/ch3-five-link.toml")
        ),
    )
    .unwrap();
    let whole = tmp.path().join("whole");
    run(Command::new(slung)
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(&whole)
        .arg("--quiet"));

    // The array, as docs/sweeps.md submits it; sbatch passes its environment (SLUNG,
    // SLURM_CONF) to the tasks, and --wait returns the highest exit code of the tasks.
    let out = tmp.path().join("array");
    let started = Instant::now();
    let mut child = Command::new("sbatch")
        .args(["--parsable", "--wait", "--array=1-2"])
        .arg(format!("--chdir={}", tmp.path().display()))
        .arg(root().join("docs/sweeps/slurm-array.sh"))
        .arg(&sweep)
        .arg(&out)
        .env("SLUNG", slung)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot run sbatch");
    // --parsable prints "jobid" (or "jobid;cluster") at once; read it while sbatch waits,
    // so that a timeout cancels this job only.
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut line);
        let _ = tx.send(line.split(';').next().unwrap_or("").trim().to_string());
    });
    let mut job = String::new();
    let status = loop {
        if let Ok(j) = rx.try_recv() {
            job = j;
        }
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > ARRAY_TIMEOUT {
            let _ = child.kill();
            if !job.is_empty() {
                let _ = Command::new("scancel").arg(&job).status();
            }
            let queue = Command::new("squeue")
                .arg("-l")
                .output()
                .map(|o| text(&o.stdout));
            panic!(
                "{test}: array job {job:?} did not finish in {ARRAY_TIMEOUT:?}; squeue: {queue:?}"
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let elapsed = started.elapsed();
    if job.is_empty() {
        job = rx.recv_timeout(Duration::from_secs(5)).unwrap_or_default();
    }
    let o = child.wait_with_output().unwrap();
    let logs = || {
        let mut s = String::new();
        for k in 1..=2 {
            let f = tmp.path().join(format!("slung-sweep-{job}_{k}.out"));
            s += &format!(
                "--- {}:\n{}\n",
                f.display(),
                std::fs::read_to_string(&f).unwrap_or_default()
            );
        }
        s
    };
    assert!(
        status.success(),
        "sbatch --wait: {status}\n{}{}\n{}",
        job,
        text(&o.stderr),
        logs()
    );
    assert!(
        !job.is_empty() && job.chars().all(|c| c.is_ascii_digit()),
        "sbatch --parsable printed {job:?}"
    );
    let _ = writeln!(
        std::io::stderr(),
        "{test}: array job {job} finished in {:.1} s",
        elapsed.as_secs_f64()
    );

    // It ran under Slurm: one output file per task in --chdir, named by the job id and the
    // task id (#SBATCH --output=slung-sweep-%A_%a.out), and both tasks COMPLETED.
    for k in 1..=2 {
        let f = tmp.path().join(format!("slung-sweep-{job}_{k}.out"));
        assert!(f.is_file(), "no {}", f.display());
    }
    let shown = text(&run(Command::new("scontrol").args(["show", "job", "-o", &job])).stdout);
    let tasks: Vec<&str> = shown.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(tasks.len(), 2, "scontrol show job {job}:\n{shown}");
    for k in 1..=2 {
        assert!(
            tasks.iter().any(
                |l| l.contains(&format!("ArrayJobId={job} ArrayTaskId={k} "))
                    && l.contains("JobState=COMPLETED")
                    && l.contains("ExitCode=0:0")
            ),
            "task {k} is not COMPLETED with exit 0:\n{shown}"
        );
    }

    let merged = out.join("merged");
    run(Command::new(slung)
        .args(["sweep", "merge"])
        .arg(out.join("shard-1"))
        .arg(out.join("shard-2"))
        .arg("--out")
        .arg(&merged));
    let reference = without_wall(&whole);
    assert_eq!(reference.lines().count(), 1 + 5);
    assert_eq!(without_wall(&merged), reference);
}
