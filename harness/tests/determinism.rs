//! Results do not depend on when, how often or through which door a run is made
//! (docs/reliability.md): the same run twice writes the same bytes, `slung crossval`
//! writes the same reports on one thread and on two, and `slung run` writes the trace
//! the library API writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use slung_harness::plants::PlantKind;
use slung_harness::run::simulate;
use slung_harness::trace::TraceWriter;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn slung(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A copy in `dir` of the shipped scenario `name` run for `duration` s, its model named
/// by an absolute path.
fn shortened(dir: &Path, name: &str, duration: f64) -> PathBuf {
    let shipped = Path::new(ROOT).join("scenarios").join(name);
    let text = std::fs::read_to_string(&shipped).expect("a shipped scenario");
    let mut t: toml::Table = toml::from_str(&text).expect("TOML");
    t.insert("duration".into(), toml::Value::Float(duration));
    if let Some(toml::Value::Table(m)) = t.get_mut("model") {
        if let Some(toml::Value::String(f)) = m.get_mut("file") {
            *f = Path::new(ROOT)
                .join("scenarios")
                .join(&*f)
                .display()
                .to_string();
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, toml::to_string(&t).expect("TOML text")).expect("a scenario copy");
    path
}

fn run(scenario: &Path, plant: &str, out: &Path) {
    ok(&slung(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--plant".as_ref(),
        plant.as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]));
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// (a) The same run twice: trace.csv and control.csv bit for bit, on both plants, for a
/// vehicle and an assembly (run.json differs only in its wall time, and is not compared).
#[test]
fn a_run_repeated_writes_the_same_bytes() {
    let tmp = tempfile::tempdir().expect("a temporary directory");
    for (name, plant, duration) in [
        ("ch3-five-link.toml", "analytic", 1.0),
        ("ch3-five-link.toml", "rapier", 0.2),
        ("ch4-rod.toml", "analytic", 1.0),
        ("ch4-rod.toml", "rapier", 0.1),
    ] {
        let s = shortened(tmp.path(), name, duration);
        let (a, b) = (
            tmp.path().join(format!("{name}-{plant}-a")),
            tmp.path().join(format!("{name}-{plant}-b")),
        );
        run(&s, plant, &a);
        run(&s, plant, &b);
        for file in ["trace.csv", "control.csv"] {
            let (x, y) = (bytes(&a.join(file)), bytes(&b.join(file)));
            assert!(x.len() > 1000, "{name} {plant}: {file} is nearly empty");
            assert!(x == y, "{name} on {plant}: {file} differs between two runs");
        }
    }
}

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("a directory") {
            let p = e.expect("an entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).expect("below dir").to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// summary.md with what depends on the machine masked: the wall-time column of each
/// row and the closing line (wall time and thread count).
fn masked_summary(text: &str) -> String {
    text.lines()
        .map(|l| {
            if l.starts_with("| ") && !l.starts_with("| scenario") {
                let mut cells: Vec<&str> = l.split(" | ").collect();
                if cells.len() > 3 {
                    cells[3] = "(wall time)";
                }
                cells.join(" | ")
            } else if l.contains("wall time") && l.contains("threads") {
                "(wall time and threads)".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// (b) `slung crossval --jobs 1` and `--jobs 2` on two scenarios: every report file the
/// same bytes (crossval.md and the plots of each scenario), and summary.md the same once
/// its wall times and thread count are masked.
#[test]
fn crossval_on_one_thread_and_on_two_writes_the_same_reports() {
    let tmp = tempfile::tempdir().expect("a temporary directory");
    let a = shortened(tmp.path(), "ch3-open-loop-swing.toml", 0.2);
    let b = shortened(tmp.path(), "ch2-flip.toml", 0.2);
    let outs: Vec<PathBuf> = ["1", "2"]
        .iter()
        .map(|jobs| {
            let out = tmp.path().join(format!("jobs{jobs}"));
            let o = slung(&[
                "crossval".as_ref(),
                a.as_os_str(),
                b.as_os_str(),
                "--ladder".as_ref(),
                "1,2,4".as_ref(),
                "--out".as_ref(),
                out.as_os_str(),
                "--jobs".as_ref(),
                jobs.as_ref(),
            ]);
            // Exit 0 or 1 (a verdict); 2 would be an error.
            assert!(
                matches!(o.status.code(), Some(0 | 1)),
                "{}",
                String::from_utf8_lossy(&o.stderr)
            );
            out
        })
        .collect();
    let (one, two) = (files(&outs[0]), files(&outs[1]));
    assert_eq!(one, two, "the two runs wrote different files");
    let reports = one.iter().filter(|f| f.ends_with("crossval.md")).count();
    assert_eq!(reports, 2, "{one:?}");
    for f in &one {
        let (x, y) = (bytes(&outs[0].join(f)), bytes(&outs[1].join(f)));
        if f == Path::new("summary.md") {
            let (x, y) = (String::from_utf8_lossy(&x), String::from_utf8_lossy(&y));
            assert_eq!(masked_summary(&x), masked_summary(&y));
            assert!(
                x.contains("1 threads") && y.contains("2 threads"),
                "{x}\n{y}"
            );
        } else {
            assert!(
                x == y,
                "{}: differs between --jobs 1 and --jobs 2",
                f.display()
            );
        }
    }
}

/// (c) `slung run` and the library (load_scenario, build_plant, controller, simulate,
/// TraceWriter, as in harness/examples/step_by_hand.rs) write the same trace.csv.
#[test]
fn the_cli_and_the_library_write_the_same_trace() {
    let tmp = tempfile::tempdir().expect("a temporary directory");
    for (name, kind, plant) in [
        ("ch3-five-link.toml", PlantKind::Analytic, "analytic"),
        ("ch4-rod.toml", PlantKind::Analytic, "analytic"),
        ("ch5-payload-cable.toml", PlantKind::Rapier, "rapier"),
    ] {
        let s = shortened(tmp.path(), name, 0.3);
        let cli = tmp.path().join(format!("{name}-cli"));
        run(&s, plant, &cli);

        let scenario = slung_harness::load_scenario(&s).expect("the scenario loads");
        let mut p = scenario.build_plant(kind).expect("a plant");
        let mut controller = scenario.controller();
        let lib = tmp.path().join(format!("{name}-lib.csv"));
        let mut trace = TraceWriter::create(&lib, scenario.system()).expect("a trace");
        simulate(
            &scenario.grid(),
            p.as_mut(),
            controller.as_mut(),
            false,
            |state, inputs, _| trace.write(state, inputs),
        )
        .expect("the run");
        trace.finish().expect("the trace is written");

        let (x, y) = (bytes(&cli.join("trace.csv")), bytes(&lib));
        assert!(x.len() > 1000, "{name}: the trace is nearly empty");
        assert!(
            x == y,
            "{name} on {plant}: the CLI's trace.csv is not the library's"
        );
    }
}
