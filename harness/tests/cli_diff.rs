//! `slung diff A B` through the binary: exit 0 on agreement, 1 on a difference with the
//! first divergence named, 2 with a clear message on unusable input; never a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(dir: &Path, a: &str, b: &str, extra: &[&str]) -> (i32, String, String) {
    let pa = write(dir, "a.csv", a);
    let pb = write(dir, "b.csv", b);
    let mut args = vec!["diff", pa.to_str().unwrap(), pb.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = slung(&args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        err,
    )
}

const A: &str = "t,q.x,q.y\n0,0,1\n0.1,0.5,1\n0.2,1.0,1\n";

#[test]
fn identical_traces_agree() {
    let d = tempfile::tempdir().unwrap();
    let (code, out, _) = run(d.path(), A, A, &[]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("SAME"));
}

#[test]
fn a_difference_names_the_first_divergence_and_exits_1() {
    let d = tempfile::tempdir().unwrap();
    let b = "t,q.x,q.y\n0,0,1\n0.1,0.5,1.001\n0.2,1.2,1\n";
    let (code, out, _) = run(d.path(), A, b, &["--atol", "1e-6"]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("first divergence: t = 0.1 s in `q.y`"),
        "{out}"
    );
    // Within a looser tolerance, restricted to one column, they agree.
    let (code, out, _) = run(d.path(), A, b, &["--atol", "0.01", "--columns", "q.y"]);
    assert_eq!(code, 0, "{out}");
}

#[test]
fn a_run_directory_is_refused_with_the_trace_it_holds() {
    // `slung diff a b`, which must refuse with exit 2; its message.
    let refused = |a: &Path, b: &Path| {
        let o = slung(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{err}");
        err
    };
    let d = tempfile::tempdir().unwrap();
    let run_dir = d.path().join("run");
    std::fs::create_dir(&run_dir).unwrap();
    let trace = write(&run_dir, "trace.csv", A);
    let err = refused(&run_dir, &trace);
    let said = format!(
        "{}: a directory, not a trace file; the trace in it is {}",
        run_dir.display(),
        trace.display()
    );
    assert!(err.contains(&said), "{err}");
    // An empty directory: no file to point at.
    let empty = d.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = refused(&trace, &empty);
    let said = format!("{}: a directory, not a trace file", empty.display());
    assert!(
        err.contains(&said) && !err.contains("the trace in it"),
        "{err}"
    );
}

#[test]
fn relative_tolerance_scales_with_the_values() {
    let d = tempfile::tempdir().unwrap();
    let b = "t,q.x,q.y\n0,0,1\n0.1,0.5005,1\n0.2,1.001,1\n";
    let (code, _, _) = run(d.path(), A, b, &["--atol", "0", "--rtol", "2e-3"]);
    assert_eq!(code, 0);
    let (code, _, _) = run(d.path(), A, b, &["--atol", "0", "--rtol", "1e-4"]);
    assert_eq!(code, 1);
}

#[test]
fn different_sample_times_are_refused_or_interpolated() {
    let d = tempfile::tempdir().unwrap();
    let b = "t,q.x,q.y\n0,0,1\n0.2,1.0,1\n";
    let (code, _, err) = run(d.path(), A, b, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("different times") && err.contains("--interpolate"),
        "{err}"
    );
    let (code, out, _) = run(d.path(), A, b, &["--interpolate"]);
    assert_eq!(code, 0, "{out}");
}

#[test]
fn missing_columns_and_lengths_are_differences() {
    let d = tempfile::tempdir().unwrap();
    let (code, out, _) = run(d.path(), A, "t,q.x\n0,0\n0.1,0.5\n0.2,1.0\n", &[]);
    assert_eq!(code, 1);
    assert!(out.contains("only in") && out.contains("q.y"), "{out}");
    let (code, out, _) = run(d.path(), A, "t,q.x,q.y\n0,0,1\n0.1,0.5,1\n", &[]);
    assert_eq!(code, 1);
    assert!(out.contains("different spans"), "{out}");
    let (code, _, err) = run(d.path(), A, A, &["--columns", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("`nope`"), "{err}");
}

#[test]
fn non_numeric_cells_and_bad_files_are_errors() {
    let d = tempfile::tempdir().unwrap();
    let (code, _, err) = run(d.path(), A, "t,q.x,q.y\n0,0,1\n0.1,abc,1\n", &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("b.csv")
            && err.contains("line 3")
            && err.contains("`q.x`")
            && err.contains("abc"),
        "{err}"
    );
    let (code, _, err) = run(d.path(), A, "x,y\n1,2\n", &[]);
    assert_eq!(code, 2);
    assert!(err.contains("first column must be `t`"), "{err}");
    let (code, _, err) = run(d.path(), A, "t,q.x,q.y\n0,0,1\n0.1,0.5\n", &[]);
    assert_eq!(code, 2);
    assert!(err.contains("line 3"), "{err}");
    let o = slung(&["diff", "/nonexistent/a.csv", "/nonexistent/b.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/a.csv"));
}

/// A reader that stops reading (`slung diff a b | head -1`) ends the command quietly with
/// 141, as a shell reports one stopped by SIGPIPE: no panic, no message.
#[test]
fn a_closed_standard_output_ends_quietly_with_141() {
    let d = tempfile::tempdir().unwrap();
    let pa = write(d.path(), "a.csv", A);
    let pb = write(d.path(), "b.csv", A);
    // The reading end closed before the command starts, so that its first write fails
    // whatever the scheduling (closing it after the spawn raced the command, which could
    // write its report into the pipe first and exit 0).
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(["diff", pa.to_str().unwrap(), pb.to_str().unwrap()])
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("the slung binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.is_empty(), "{err}");
    assert_eq!(o.status.code(), Some(141));
}
