//! The sweep file loader (`Sweep::parse`: what `slung sweep` reads a file with), at a
//! path in `sweeps/` beside the shipped scenarios and models (written once into a
//! directory of this process), and on a sweep that loads: its case count, its first
//! cases and a shard's, the base scenario, each case applied to it, and the table's
//! columns. The cases are not simulated (a sweep's cost is the user's choice).

#![no_main]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use slung_harness::sweep::case_apply::{apply, Base};
use slung_harness::sweep::cases::{case, case_count, cases};
use slung_harness::sweep::table::columns;
use slung_harness::sweep::Sweep;

/// The shipped scenarios a sweep can name and the models they load.
const FILES: [(&str, &str); 8] = [
    (
        "scenarios/ch3-five-link.toml",
        include_str!("../../scenarios/ch3-five-link.toml"),
    ),
    (
        "scenarios/ch3-open-loop-swing.toml",
        include_str!("../../scenarios/ch3-open-loop-swing.toml"),
    ),
    (
        "scenarios/ch2-flip.toml",
        include_str!("../../scenarios/ch2-flip.toml"),
    ),
    (
        "scenarios/ch4-rod.toml",
        include_str!("../../scenarios/ch4-rod.toml"),
    ),
    (
        "models/ch2-quadrotor.urdf",
        include_str!("../../models/ch2-quadrotor.urdf"),
    ),
    (
        "models/ch3-five-link.urdf",
        include_str!("../../models/ch3-five-link.urdf"),
    ),
    (
        "models/ch4-rod.urdf",
        include_str!("../../models/ch4-rod.urdf"),
    ),
    (
        "models/ch5-one-link.urdf",
        include_str!("../../models/ch5-one-link.urdf"),
    ),
];

/// Where a fuzzed sweep "is": `DIR/sweeps/fuzz.toml` (never written).
fn sweep_path() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("slung-fuzz-sweep-{}", std::process::id()));
        for sub in ["models", "scenarios", "sweeps"] {
            std::fs::create_dir_all(dir.join(sub)).expect("a temporary directory");
        }
        for (name, text) in FILES {
            std::fs::write(dir.join(name), text).expect("a shipped file");
        }
        dir.join("sweeps").join("fuzz.toml")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sweep) = Sweep::parse(text, sweep_path()) else {
        return;
    };
    let _ = columns(&sweep);
    let n = case_count(&sweep);
    let first: Vec<_> = (0..n.min(4)).filter_map(|i| case(&sweep, i).ok()).collect();
    if n <= 64 {
        let _ = cases(&sweep, Some((1, 3)));
    }
    if let Ok(base) = Base::load(&sweep) {
        for c in &first {
            let _ = apply(&sweep, &base, c);
        }
    }
});
