//! The replay inputs (`RunDir::from_parts`, the checks `slung replay` makes on a run
//! directory's `run.json`, `trace.csv` and `control.csv` after reading them, and
//! `replay::build_from_runs`, the scene, frames and page built from them). An input is
//! the three files joined by NUL bytes: `run.json \0 trace.csv [\0 control.csv]`. On a
//! run that reads, the page is built from it alone and overlaid on itself (with and
//! without interpolation, at two frame rates).

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use slung_harness::replay::{build_from_runs, ReplayOptions, RunDir};
use slung_harness::trace_read::Trace;

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(3, |&b| b == 0);
    let (Some(record), Some(trace)) = (parts.next(), parts.next()) else {
        return;
    };
    let Ok(record) = std::str::from_utf8(record) else {
        return;
    };
    let dir = Path::new("fuzz-run");
    let Ok(trace) = Trace::from_reader(trace, &dir.join("trace.csv")) else {
        return;
    };
    let control = match parts.next() {
        None => None,
        Some(c) => match Trace::from_reader(c, &dir.join("control.csv")) {
            Ok(c) => Some(c),
            Err(_) => return,
        },
    };
    let Ok(run) = RunDir::from_parts(dir, trace, &dir.join("run.json"), record, control) else {
        return;
    };
    for (fps, interpolate) in [(30.0, false), (1.0e3, true)] {
        let o = ReplayOptions { fps, interpolate };
        let _ = build_from_runs(std::slice::from_ref(&run), &o);
        let _ = build_from_runs(&[run.clone(), run.clone()], &o);
    }
});
