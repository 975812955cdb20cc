//! The scenario loaders, both kinds (`VehicleScenario::parse`, `AssemblyScenario::parse`:
//! what `slung run` and `slung crossval` read a file with), with the shipped models on
//! disk where the shipped scenarios look for them (`../models/*.urdf` from a scenario
//! in `scenarios/`). On a scenario that loads: its run record, its trace columns, both
//! plants built, and two control steps of the analytic plant under its controller.

#![no_main]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use slung_harness::plants::PlantKind;
use slung_harness::run::{simulate, RunGrid};
use slung_harness::scenario::{AssemblyScenario, VehicleScenario};
use slung_harness::Scenario;

/// The shipped models, written once into a directory of this process.
const MODELS: [(&str, &str); 8] = [
    (
        "a3-unequal.urdf",
        include_str!("../../models/a3-unequal.urdf"),
    ),
    (
        "ch2-quadrotor.urdf",
        include_str!("../../models/ch2-quadrotor.urdf"),
    ),
    (
        "ch3-five-link.urdf",
        include_str!("../../models/ch3-five-link.urdf"),
    ),
    (
        "ch4-box-heavy.urdf",
        include_str!("../../models/ch4-box-heavy.urdf"),
    ),
    ("ch4-box.urdf", include_str!("../../models/ch4-box.urdf")),
    ("ch4-rod.urdf", include_str!("../../models/ch4-rod.urdf")),
    (
        "ch5-one-link.urdf",
        include_str!("../../models/ch5-one-link.urdf"),
    ),
    (
        "x12-three-link.urdf",
        include_str!("../../models/x12-three-link.urdf"),
    ),
];

/// Where a fuzzed scenario "is": `DIR/scenarios/fuzz.toml` (never written), next to
/// `DIR/models/`.
fn scenario_path() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("slung-fuzz-scenario-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("models")).expect("a temporary directory");
        std::fs::create_dir_all(dir.join("scenarios")).expect("a temporary directory");
        for (name, text) in MODELS {
            std::fs::write(dir.join("models").join(name), text).expect("a model file");
        }
        dir.join("scenarios").join("fuzz.toml")
    })
}

/// What a loaded scenario is used for, cut to two control steps. Runs with many
/// substeps are skipped: they are slow, not wrong (a run's cost is the user's choice).
fn exercise(s: &dyn Scenario) {
    let _ = s.resolved_json();
    let _ = slung_harness::trace::columns(s.system());
    let grid = s.grid();
    let short = RunGrid {
        steps: grid.steps.min(2),
        ..grid
    };
    if s.substeps(PlantKind::Analytic) <= 64 {
        if let Ok(mut plant) = s.build_plant(PlantKind::Analytic) {
            let mut controller = s.controller();
            let _ = simulate(
                &short,
                plant.as_mut(),
                controller.as_mut(),
                false,
                |_, _, _| Ok(()),
            );
        }
    }
    let _ = s.build_plant(PlantKind::Rapier);
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = scenario_path();
    if let Ok(s) = VehicleScenario::parse(text, path) {
        exercise(&s);
    }
    if let Ok(s) = AssemblyScenario::parse(text, path) {
        exercise(&s);
    }
});
