//! Golden snapshots (DESIGN.md §7): every shipped scenario on both plants (the engine at
//! the scenario's `[plant.rapier]` substeps), summarised by `slung_harness::summary` (metrics and a coarse trace every 0.1 s at
//! six significant digits), compared exactly with `golden/`. Any change of behaviour
//! fails here with a readable diff; review it with `cargo insta review` and commit it
//! with the reason the new numbers are right. In CI (`CI=true`) insta writes nothing.
//!
//! Assembly scenarios (thesis Ch. 4) run on the engine plant only for their first
//! [`ASSEMBLY_RAPIER_HORIZON`] s, because rapier costs ≈ 4.5 ms per control step on the
//! 4 × 5-link box even at 4 substeps (release build), ≈ 45 s for a whole 10 s run.

use slung_harness::plants::PlantKind;
use slung_harness::summary::summary;
use slung_harness::{load_scenario, Scenario};

/// Simulated time of an assembly scenario's rapier golden, s.
const ASSEMBLY_RAPIER_HORIZON: f64 = 2.0;

/// The scenario at `path` as its golden runs it on `kind`: whole, or for an assembly on
/// the engine plant its first [`ASSEMBLY_RAPIER_HORIZON`] s.
fn golden_scenario(path: &std::path::Path, kind: PlantKind) -> Box<dyn Scenario> {
    let s = load_scenario(path).unwrap_or_else(|e| panic!("{e}"));
    let assembly = s.system().as_assembly().is_some();
    if kind == PlantKind::Rapier && assembly && s.duration() > ASSEMBLY_RAPIER_HORIZON {
        return s
            .with_duration(ASSEMBLY_RAPIER_HORIZON)
            .unwrap_or_else(|| panic!("{}: the golden horizon is off its grid", s.name()));
    }
    s
}

fn check(kind: PlantKind) {
    insta::glob!("../../scenarios", "*.toml", |path| {
        let scenario = golden_scenario(path, kind);
        let text = summary(scenario.as_ref(), kind).unwrap_or_else(|e| panic!("{e}"));
        let name = scenario.name().to_string();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::with_settings!({
            snapshot_path => "../../golden",
            prepend_module_to_snapshot => false,
            snapshot_suffix => "",
            omit_expression => true,
            description => format!("{} on the {} plant", name, kind.name()),
        }, {
            insta::assert_snapshot!(format!("{stem}.{}", kind.name()), text);
        });
    });
}

#[test]
fn golden_analytic() {
    check(PlantKind::Analytic);
}

#[test]
fn golden_rapier() {
    check(PlantKind::Rapier);
}
