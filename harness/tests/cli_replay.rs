//! `slung replay`, `slung run --replay` and `slung crossval --replay` through the binary,
//! without a browser (replay_browser.rs opens the pages): one self-contained page with
//! no reference to anything outside it, written atomically; every bad input refused with
//! a message naming the file, exit 2, and no page (nor a partial one) written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small closed-loop scenario: one vehicle with a two-link cable, 0.2 s.
fn scenario(mass: f64, duration: f64, output_step: f64) -> String {
    format!(
        r#"
name = "tiny-replay"
description = "a short hover"
duration = {duration}
control_step = 0.001
output_step = {output_step}

[model]
[model.quadrotor]
mass = {mass}
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]
[[model.cable]]
mass = 0.1
length = 0.2
[[model.cable]]
mass = 0.1
length = 0.2

[initial]
x = [0.1, -0.2, -1.0]

[controller]
kind = "flexible-cable"
gains = "lqr"
x_d = [0.0, 0.0, -1.0]
"#
    )
}

fn slung(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Writes a scenario and runs it on `plant` into `dir`.
fn run(root: &Path, name: &str, toml: &str, plant: &str) -> PathBuf {
    let sc = root.join(format!("{name}.toml"));
    std::fs::write(&sc, toml).unwrap();
    let dir = root.join(name);
    let o = slung(&[
        "run",
        sc.to_str().unwrap(),
        "--plant",
        plant,
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    dir
}

/// Asserts that `slung replay dirs… --out out` fails with exit 2 and a message holding
/// every one of `parts`, leaving no page and no partial file; returns the message.
fn refused(dirs: &[&Path], out: &Path, parts: &[&str]) -> String {
    let mut args = vec!["replay".to_string()];
    args.extend(dirs.iter().map(|d| d.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = slung(&args);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "not refused: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for p in parts {
        assert!(err.contains(p), "`{p}` not in: {err}");
    }
    assert!(!out.exists(), "a page was written for bad input");
    let dir = out.parent().unwrap();
    if dir.exists() {
        for e in std::fs::read_dir(dir).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!n.contains("partial"), "left {n}");
        }
    }
    err
}

/// Asserts that `html` refers to nothing outside itself.
fn self_contained(html: &str) {
    assert!(html.starts_with("<!DOCTYPE html>"));
    let lower = html.to_lowercase();
    for bad in [
        "http://",
        "https://",
        "//cdn",
        "ftp://",
        "file://",
        "xmlns",
        "src=",
        "href=",
        "<link",
        "url(",
        "@import",
        "import(",
        "fetch(",
        "xmlhttprequest",
        "websocket",
    ] {
        assert!(!lower.contains(bad), "the page holds `{bad}`");
    }
    // One data block, one script, one style; the script is closed once.
    assert_eq!(lower.matches("<script").count(), 2);
    assert_eq!(lower.matches("</script>").count(), 2);
    assert_eq!(lower.matches("<style>").count(), 1);
}

#[test]
fn a_replay_is_one_self_contained_page_written_in_place() {
    let root = tempfile::tempdir().unwrap();
    let a = run(root.path(), "a", &scenario(0.5, 0.2, 0.01), "analytic");
    let b = run(root.path(), "b", &scenario(0.5, 0.2, 0.01), "rapier");
    let out = root.path().join("pages/replay.html");
    let o = slung(&[
        "replay",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = text(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("11 frames (every 2 trace rows) of analytic, rapier"),
        "{err}"
    );
    assert!(err.contains("largest position difference"), "{err}");
    let html = std::fs::read_to_string(&out).unwrap();
    self_contained(&html);
    assert!(html.contains("tiny-replay"));
    let names: Vec<String> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["replay.html"]);
}

#[test]
fn bad_input_is_refused_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let r = root.path();
    let good = run(r, "good", &scenario(0.5, 0.2, 0.01), "analytic");
    let out = r.join("pages/replay.html");

    // No directory, no trace, only a failed trace.
    let missing = r.join("missing");
    refused(&[&missing], &out, &["missing", "not a run directory"]);
    let empty = r.join("empty");
    std::fs::create_dir(&empty).unwrap();
    refused(
        &[&empty],
        &out,
        &["empty/trace.csv", "no trace in this directory"],
    );
    std::fs::write(empty.join("trace.failed.csv"), "t\n0\n").unwrap();
    refused(&[&empty], &out, &["trace.failed.csv", "failed"]);

    // No run record.
    let no_json = r.join("no-json");
    std::fs::create_dir(&no_json).unwrap();
    std::fs::copy(good.join("trace.csv"), no_json.join("trace.csv")).unwrap();
    refused(&[&no_json], &out, &["no-json/run.json"]);

    // A NaN row.
    let nan = r.join("nan");
    std::fs::create_dir(&nan).unwrap();
    for f in ["run.json", "control.csv"] {
        std::fs::copy(good.join(f), nan.join(f)).unwrap();
    }
    let trace = std::fs::read_to_string(good.join("trace.csv")).unwrap();
    let mut lines: Vec<String> = trace.lines().map(String::from).collect();
    let mut cells: Vec<&str> = lines[4].split(',').collect();
    cells[2] = "NaN";
    lines[4] = cells.join(",");
    std::fs::write(nan.join("trace.csv"), lines.join("\n") + "\n").unwrap();
    refused(
        &[&nan],
        &out,
        &["nan/trace.csv", "line 5", "`quadrotor.y`", "NaN"],
    );

    // Another model.
    let heavier = run(r, "heavier", &scenario(0.6, 0.2, 0.01), "analytic");
    refused(
        &[&good, &heavier],
        &out,
        &["heavier/run.json", "another model", "scenario.model."],
    );

    // Another time grid: refused, or interpolated when asked.
    let coarse = run(r, "coarse", &scenario(0.5, 0.2, 0.02), "analytic");
    refused(
        &[&good, &coarse],
        &out,
        &["different times", "coarse/trace.csv", "--interpolate"],
    );
    let o = slung(&[
        "replay",
        good.to_str().unwrap(),
        coarse.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--interpolate",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("interpolated onto its times"));
    std::fs::remove_file(&out).unwrap();

    // Another span.
    let longer = run(r, "longer", &scenario(0.5, 0.3, 0.01), "analytic");
    refused(
        &[&good, &longer],
        &out,
        &["longer/trace.csv", "different spans"],
    );

    // A bad frame budget.
    let o = slung(&[
        "replay",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--fps",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--fps"));

    // A failed replay leaves an earlier page untouched.
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    std::fs::write(&out, "earlier").unwrap();
    let o = slung(&[
        "replay",
        good.to_str().unwrap(),
        empty.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "earlier");
}

#[test]
fn run_with_replay_writes_both_plants_and_their_page() {
    let root = tempfile::tempdir().unwrap();
    let sc = root.path().join("tiny.toml");
    std::fs::write(&sc, scenario(0.5, 0.1, 0.01)).unwrap();
    let out = root.path().join("out");
    let o = slung(&[
        "run",
        sc.to_str().unwrap(),
        "--plant",
        "analytic,rapier",
        "--out",
        out.to_str().unwrap(),
        "--replay",
        "--quiet",
    ]);
    let err = text(&o.stderr);
    assert!(o.status.success(), "{err}");
    for p in ["analytic", "rapier"] {
        for f in ["trace.csv", "control.csv", "run.json"] {
            assert!(out.join(p).join(f).is_file(), "no {p}/{f}");
        }
    }
    self_contained(&std::fs::read_to_string(out.join("replay.html")).unwrap());
    assert!(err.contains("of analytic, rapier"), "{err}");

    // One plant: the run directory as always, and its page beside the trace.
    let one = root.path().join("one");
    let o = slung(&[
        "run",
        sc.to_str().unwrap(),
        "--out",
        one.to_str().unwrap(),
        "--replay",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(one.join("trace.csv").is_file() && one.join("replay.html").is_file());

    let o = slung(&[
        "run",
        sc.to_str().unwrap(),
        "--plant",
        "rapier,rapier",
        "--out",
        one.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("listed twice"));
}

#[test]
fn crossval_with_replay_writes_the_reference_and_the_finest_rung() {
    let root = tempfile::tempdir().unwrap();
    let sc = root.path().join("tiny.toml");
    std::fs::write(&sc, scenario(0.5, 0.05, 0.01)).unwrap();
    let out = root.path().join("cv");
    let o = slung(&[
        "crossval",
        sc.to_str().unwrap(),
        "--ladder",
        "1,2,4",
        "--out",
        out.to_str().unwrap(),
        "--replay",
    ]);
    let stdout = text(&o.stdout);
    assert!(o.status.code() != Some(2), "{stdout}{}", text(&o.stderr));
    assert!(stdout.contains("replay.html"), "{stdout}");
    let engine: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("replay/engine/run.json")).unwrap())
            .unwrap();
    assert_eq!(engine["crossval_replay"]["rapier_substeps"], 4);
    assert_eq!(engine["plant"], "rapier");
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("replay/reference/run.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(reference["plant"], "analytic");
    self_contained(&std::fs::read_to_string(out.join("replay.html")).unwrap());
}
