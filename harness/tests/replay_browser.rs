//! `slung replay` pages opened in a real headless Chromium (DevTools protocol, see
//! `browser/mod.rs`): of shipped scenarios, cut short, the page loads with no console
//! error; it holds the frame count the budget gives and, at a chosen time, exactly the
//! trace's positions; its difference readout is `slung diff`'s largest position
//! difference; and a screenshot is not blank and shows the payload where the page's
//! projection puts the trace's payload position.
//!
//! Without Chromium the tests print why and pass, except with `CI=true`, where they fail.

mod browser;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use browser::{chromium_or_skip, Browser};
use serde_json::Value;
use slung_harness::plants::PlantKind;
use slung_harness::trace_read::Trace;

/// One browser at a time: the machine has two cores.
static BROWSER: Mutex<()> = Mutex::new(());

const WIDTH: u32 = 960;
const HEIGHT: u32 = 640;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn slung(args: &[&str]) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(args)
        .output()
        .expect("the slung binary runs");
    assert!(
        o.status.success(),
        "slung {args:?} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Runs the shipped `scenario` cut to `duration` on each plant of `kinds` into
/// `root`/<plant>/, as `slung run` writes a run directory.
fn runs(scenario: &str, duration: f64, kinds: &[PlantKind], root: &Path) -> Vec<PathBuf> {
    let path = repo().join("scenarios").join(scenario);
    let full = slung_harness::load_scenario(&path).unwrap();
    let s = full.with_duration(duration).expect("a shorter duration");
    kinds
        .iter()
        .map(|k| {
            let dir = root.join(k.name());
            let mut plant = s.build_plant(*k).unwrap();
            slung_harness::cli::run::write_run(
                s.as_ref(),
                plant.as_mut(),
                &slung_harness::cli::run::RunOutput {
                    source: &path,
                    plant_name: k.name(),
                    out: &dir,
                    progress: false,
                    max_output: slung_harness::output_budget::OutputLimit::None,
                    extra: None,
                },
            )
            .unwrap();
            dir
        })
        .collect()
}

fn replay(dirs: &[PathBuf], out: &Path, extra: &[&str]) {
    let mut args: Vec<String> = vec!["replay".into()];
    args.extend(dirs.iter().map(|d| d.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    slung(&args);
}

/// `expression`'s value with every number as the string JavaScript prints for it
/// (shortest round trip), so that Rust parses the very doubles the page holds.
fn exact(b: &mut Browser, expression: &str) -> Value {
    let text = b.eval(&format!(
        "JSON.stringify({expression}, function (k, v) {{ return typeof v === 'number' ? String(v) : v; }})"
    ));
    serde_json::from_str(text.as_str().expect("a string")).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_str()
        .unwrap_or_else(|| panic!("not a number string: {v}"))
        .parse()
        .unwrap()
}

/// Opens `page` and checks it came up: ready, no console error.
fn open(b: &mut Browser, page: &Path) {
    b.open(page, "");
    assert_eq!(
        b.eval("window.slungReplay && window.slungReplay.ready"),
        Value::Bool(true),
        "the page did not come up: {:?}",
        b.page_errors()
    );
    let errors = b.page_errors();
    assert!(errors.is_empty(), "console errors: {errors:?}");
}

/// The page's positions at its frame nearest `t` equal the traces' at that row, bit
/// for bit; returns that frame's time.
fn positions_match(b: &mut Browser, dirs: &[PathBuf], t: f64) -> f64 {
    let p = exact(
        b,
        &format!("slungReplay.positionsAt(slungReplay.setTime({t}))"),
    );
    let at = num(&p["t"]);
    for (run, dir) in p["runs"].as_array().unwrap().iter().zip(dirs) {
        let trace = Trace::read(&dir.join("trace.csv")).unwrap();
        let row = trace
            .rows
            .iter()
            .find(|r| r[0] == at)
            .unwrap_or_else(|| panic!("no row at t = {at} in {}", dir.display()));
        let bodies = run["bodies"].as_object().unwrap();
        assert!(!bodies.is_empty());
        for (body, xyz) in bodies {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let j = trace.column(&format!("{body}.{axis}")).unwrap();
                assert_eq!(
                    num(&xyz[k]),
                    row[j],
                    "{body}.{axis} at t = {at} in {}",
                    dir.display()
                );
            }
        }
    }
    at
}

/// Where the page's camera puts world point `p`, in page pixels, computed here from its
/// view-projection matrix and the canvas rectangle.
fn projected(b: &mut Browser, p: [f64; 3]) -> (f64, f64) {
    let m: Vec<f64> = exact(b, "slungReplay.viewProjection()")
        .as_array()
        .unwrap()
        .iter()
        .map(num)
        .collect();
    let r = exact(b, "slungReplay.canvasRect()");
    let clip = |row: usize| m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row];
    let (x, y, w) = (clip(0), clip(1), clip(3));
    assert!(w > 0.0, "the payload is behind the camera");
    (
        num(&r["x"]) + (x / w + 1.0) / 2.0 * num(&r["width"]),
        num(&r["y"]) + (1.0 - y / w) / 2.0 * num(&r["height"]),
    )
}

/// Checks a screenshot: not blank, and payload-coloured (orange: red well above green
/// and blue) around the projection of the payload's trace position at `t`.
fn screenshot_shows_payload(b: &mut Browser, payload: &str, dir: &Path, t: f64, name: &str) {
    b.eval("slungReplay.setPanels(false)");
    b.eval("slungReplay.setFollow(true)");
    let at = num(&exact(b, &format!("slungReplay.setTime({t})")));
    let trace = Trace::read(&dir.join("trace.csv")).unwrap();
    let row = trace.rows.iter().find(|r| r[0] == at).unwrap();
    let c = |a: &str| row[trace.column(&format!("{payload}.{a}")).unwrap()];
    let p = [c("x"), c("y"), c("z")];
    let (px, py) = projected(b, p);
    let page = exact(
        b,
        &format!("slungReplay.project([{}, {}, {}])", p[0], p[1], p[2]),
    );
    assert!(
        (num(&page[0]) - px).abs() < 1e-6 && (num(&page[1]) - py).abs() < 1e-6,
        "the page projects {page} where the matrix gives ({px}, {py})"
    );
    let (w, h, rgba, png) = b.screenshot();
    if let Some(dir) = std::env::var_os("SLUNG_REPLAY_SCREENSHOTS") {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(Path::new(&dir).join(format!("{name}.png")), &png).unwrap();
    }
    assert_eq!((w, h), (WIDTH, HEIGHT), "screenshot size");
    let px_at = |x: u32, y: u32| {
        let i = 4 * (y * w + x) as usize;
        [rgba[i] as i32, rgba[i + 1] as i32, rgba[i + 2] as i32]
    };
    let bg = px_at(2, 2);
    let differing = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let q = px_at(x, y);
            (0..3).any(|k| (q[k] - bg[k]).abs() > 12)
        })
        .count();
    assert!(
        differing > (w * h / 100) as usize,
        "{name}: the screenshot is blank ({differing} pixels differ from the background {bg:?})"
    );
    let (cx, cy) = (px.round() as i64, py.round() as i64);
    assert!(
        cx >= 3 && cy >= 3 && cx < w as i64 - 3 && cy < h as i64 - 3,
        "{name}: the payload projects outside the screenshot at ({px}, {py})"
    );
    let mut orange = 0;
    for y in cy - 3..=cy + 3 {
        for x in cx - 3..=cx + 3 {
            let q = px_at(x as u32, y as u32);
            if q[0] > q[2] + 40 && q[0] * 10 > q[1] * 13 {
                orange += 1;
            }
        }
    }
    assert!(
        orange > 49 / 2,
        "{name}: only {orange} of 49 pixels around ({px:.1}, {py:.1}) are payload-coloured (centre {:?}, background {bg:?})",
        px_at(cx as u32, cy as u32)
    );
}

/// `slung diff`'s largest position difference of two traces: (value as printed, time).
fn slung_diff_max(a: &Path, b: &Path, columns: &[String]) -> (String, f64) {
    let o = Command::new(env!("CARGO_BIN_EXE_slung"))
        .args([
            "diff",
            a.to_str().unwrap(),
            b.to_str().unwrap(),
            "--columns",
            &columns.join(","),
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    let mut best: Option<(f64, String, f64)> = None;
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() == 4 && columns.iter().any(|c| c == f[0]) {
            let v: f64 = f[1].parse().unwrap();
            if best.as_ref().is_none_or(|b| v > b.0) {
                best = Some((v, f[1].to_string(), f[2].parse().unwrap()));
            }
        }
    }
    let (_, printed, t) = best.unwrap_or_else(|| panic!("no columns in:\n{text}"));
    (printed, t)
}

fn position_columns(trace: &Trace) -> Vec<String> {
    trace.columns[1..]
        .iter()
        .filter(|c| c.ends_with(".x") || c.ends_with(".y") || c.ends_with(".z"))
        .cloned()
        .collect()
}

/// Rust's `{:.6e}` and JavaScript's `toExponential(6)` write exponents differently
/// (`e-3`, `e2` against `e-3`, `e+2`).
fn same_exponential(a: &str, b: &str) -> bool {
    a.replace("e+", "e") == b.replace("e+", "e")
}

#[test]
fn ch4_box_both_plants_replay_in_chromium() {
    let Some(exe) = chromium_or_skip("ch4_box_both_plants_replay_in_chromium") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let dirs = runs(
        "ch4-box.toml",
        0.5,
        &[PlantKind::Analytic, PlantKind::Rapier],
        dir.path(),
    );
    let page = dir.path().join("box.html");
    let all = dir.path().join("box-all-rows.html");
    replay(&dirs, &page, &[]);
    replay(&dirs, &all, &["--fps", "100"]);
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let mut b = Browser::launch(&exe, WIDTH, HEIGHT);

    // The default budget: 60 frames per simulated second of a 100 Hz trace keeps every
    // second row (and the last).
    open(&mut b, &page);
    let rows = Trace::read(&dirs[0].join("trace.csv")).unwrap().rows.len();
    assert_eq!(rows, 51);
    let frames = b.eval("slungReplay.frameCount()").as_u64().unwrap();
    assert_eq!(frames as usize, (rows - 1).div_ceil(2) + 1);
    let runs_shown = b.eval("slungReplay.runs()");
    assert_eq!(runs_shown, serde_json::json!(["analytic", "rapier"]));
    let at = positions_match(&mut b, &dirs, 0.26);
    assert!((at - 0.26).abs() < 1e-9, "{at}");

    // Every row a frame: the readout at slung diff's worst time is slung diff's number.
    open(&mut b, &all);
    assert_eq!(
        b.eval("slungReplay.frameCount()").as_u64().unwrap() as usize,
        rows
    );
    let ta = Trace::read(&dirs[0].join("trace.csv")).unwrap();
    let tb = Trace::read(&dirs[1].join("trace.csv")).unwrap();
    let cols = position_columns(&ta);
    let (printed, t_max) = slung_diff_max(
        &dirs[0].join("trace.csv"),
        &dirs[1].join("trace.csv"),
        &cols,
    );
    b.eval(&format!("slungReplay.setTime({t_max})"));
    let shown = b.eval("document.getElementById('diff-now-1').textContent");
    assert!(
        same_exponential(shown.as_str().unwrap(), &printed),
        "the page shows {shown} at t = {t_max}, slung diff {printed}"
    );
    // And at another time, the exact largest |Δ| of a position column at that row.
    let k = 17;
    let t = ta.rows[k][0];
    let page_value = num(&exact(
        &mut b,
        &format!("slungReplay.differenceAt({t})[0].value"),
    ));
    let expected = cols
        .iter()
        .map(|c| (ta.rows[k][ta.column(c).unwrap()] - tb.rows[k][tb.column(c).unwrap()]).abs())
        .fold(0.0, f64::max);
    assert_eq!(page_value, expected, "difference at t = {t}");
    assert!(expected > 0.0);
    positions_match(&mut b, &dirs, 0.37);

    screenshot_shows_payload(&mut b, "payload", &dirs[0], 0.3, "ch4-box");
    assert!(b.page_errors().is_empty(), "{:?}", b.page_errors());
}

#[test]
fn ch3_five_link_point_payload_replays_in_chromium() {
    let Some(exe) = chromium_or_skip("ch3_five_link_point_payload_replays_in_chromium") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let dirs = runs(
        "ch3-five-link.toml",
        0.5,
        &[PlantKind::Analytic],
        dir.path(),
    );
    let page = dir.path().join("ch3.html");
    replay(&dirs, &page, &[]);
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let mut b = Browser::launch(&exe, WIDTH, HEIGHT);
    open(&mut b, &page);
    assert_eq!(b.eval("slungReplay.followed()"), Value::from("payload"));
    positions_match(&mut b, &dirs, 0.42);
    screenshot_shows_payload(&mut b, "payload", &dirs[0], 0.2, "ch3-five-link");
    assert!(b.page_errors().is_empty(), "{:?}", b.page_errors());
}

#[test]
fn ch2_flip_vehicle_alone_replays_in_chromium() {
    let Some(exe) = chromium_or_skip("ch2_flip_vehicle_alone_replays_in_chromium") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let dirs = runs("ch2-flip.toml", 0.4, &[PlantKind::Analytic], dir.path());
    let page = dir.path().join("ch2.html");
    replay(&dirs, &page, &[]);
    let _one = BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let mut b = Browser::launch(&exe, WIDTH, HEIGHT);
    open(&mut b, &page);
    // An output step of 5 ms: 200 rows per second, every fourth a frame at 60 fps.
    let frames = b.eval("slungReplay.frameCount()").as_u64().unwrap();
    assert_eq!(frames, 21);
    positions_match(&mut b, &dirs, 0.2);
    // The keys and the mouse, as a user presses and drags them.
    let key = |b: &mut Browser, k: &str, code: u32| {
        for t in ["keyDown", "keyUp"] {
            b.call(
                "Input.dispatchKeyEvent",
                serde_json::json!({"type": t, "key": k, "code": k, "windowsVirtualKeyCode": code}),
            );
        }
    };
    b.eval("slungReplay.setFrame(3)");
    key(&mut b, "ArrowRight", 39);
    assert_eq!(b.eval("slungReplay.frame()"), Value::from(4));
    key(&mut b, "End", 35);
    assert_eq!(b.eval("slungReplay.frame()"), Value::from(frames - 1));
    key(&mut b, "f", 70);
    assert_eq!(
        b.eval("document.getElementById('follow').checked"),
        Value::Bool(true)
    );
    let before = b.eval("slungReplay.viewProjection()");
    for (t, x) in [
        ("mousePressed", 400),
        ("mouseMoved", 460),
        ("mouseReleased", 460),
    ] {
        b.call(
            "Input.dispatchMouseEvent",
            serde_json::json!({"type": t, "x": x, "y": 300, "button": "left", "buttons": 1, "clickCount": 1}),
        );
    }
    b.eval("slungReplay.render()");
    assert_ne!(
        b.eval("slungReplay.viewProjection()"),
        before,
        "a drag did not orbit"
    );
    // Play a little, then pause: the clock moved and nothing went wrong.
    b.eval("slungReplay.setTime(0); slungReplay.play()");
    std::thread::sleep(std::time::Duration::from_millis(300));
    b.eval("slungReplay.pause()");
    assert!(num(&exact(&mut b, "slungReplay.time()")) > 0.0);
    assert!(b.page_errors().is_empty(), "{:?}", b.page_errors());
}
