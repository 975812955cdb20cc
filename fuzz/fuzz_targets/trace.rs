//! The trace reader behind `slung diff` and `slung plot` (`Trace::from_bytes`, the body
//! of `Trace::read`: CSV text, or Parquet when the bytes start with its magic), and on a
//! trace that reads, the comparison `slung diff` makes (with
//! itself and with a small fixed trace, both ways, with and without interpolation, all
//! columns and one) and the figures `slung plot` would draw.

#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use slung_harness::trace_diff::{diff, DiffOptions};
use slung_harness::trace_read::Trace;

fn fixed() -> &'static Trace {
    static T: OnceLock<Trace> = OnceLock::new();
    T.get_or_init(|| {
        let text = "t,quadrotor.x1,quadrotor.x2,quadrotor.x3,quadrotor.f\n\
                    0,0,0,0,4.9\n0.01,0.001,0,-0.002,4.9\n0.02,0.002,0.001,-0.004,5.0\n";
        Trace::from_reader(text.as_bytes(), Path::new("fixed.csv")).expect("the fixed trace reads")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(t) = Trace::from_bytes(data, Path::new("fuzz.csv")) else {
        return;
    };
    let _ = t.times();
    let one = t.columns.get(1).cloned();
    for interpolate in [false, true] {
        for columns in [Vec::new(), one.clone().into_iter().collect()] {
            let o = DiffOptions {
                atol: 1e-9,
                rtol: 1e-6,
                columns,
                interpolate,
            };
            for (a, b) in [(&t, &t), (&t, fixed()), (fixed(), &t)] {
                if let Ok(d) = diff(a, b, &o) {
                    let _ = (d.first_divergence(), d.agrees(!o.columns.is_empty()));
                }
            }
        }
    }
    let _ = slung_harness::plot::figures(&t, None);
    // `slung plot` reads a control.csv only when its times are the trace's (plot_dir).
    let _ = slung_harness::plot::figures(&t, Some(&t));
});
