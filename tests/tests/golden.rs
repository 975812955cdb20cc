//! Golden snapshots (DESIGN.md §7): every shipped scenario on both plants (the engine at
//! the scenario's `[plant.rapier]` substeps), summarised by `slung_harness::summary` (metrics and a coarse trace every 0.1 s at
//! six significant digits), compared exactly with `golden/`. Any change of behaviour
//! fails here with a readable diff; review it with `cargo insta review` and commit it
//! with the reason the new numbers are right. In CI (`CI=true`) insta writes nothing.
//!
//! Assembly scenarios (thesis Ch. 4, told apart by `scenario_kind`) are summarised by
//! `slung_harness::assembly::summary`; on the engine plant only their first
//! [`ASSEMBLY_RAPIER_HORIZON`] s, because rapier costs ≈ 4.5 ms per control step on the
//! 4 × 5-link box even at 4 substeps (release build), ≈ 45 s for a whole 10 s run.

use slung_harness::assembly::{scenario_kind, AssemblyScenario, ScenarioKind};
use slung_harness::plants::PlantKind;
use slung_harness::scenario::VehicleScenario;
use slung_harness::summary::summary;

/// Simulated time of an assembly scenario's rapier golden, s.
const ASSEMBLY_RAPIER_HORIZON: f64 = 2.0;

fn assembly_summary(path: &std::path::Path, kind: PlantKind) -> String {
    let s = AssemblyScenario::load(path).unwrap_or_else(|e| panic!("{e}"));
    let s = match kind {
        PlantKind::Rapier if s.duration > ASSEMBLY_RAPIER_HORIZON => s
            .with_duration(ASSEMBLY_RAPIER_HORIZON)
            .unwrap_or_else(|| panic!("{}: the golden horizon is off its grid", s.name)),
        _ => s,
    };
    slung_harness::assembly::summary::summary(&s, kind).unwrap_or_else(|e| panic!("{e}"))
}

fn check(kind: PlantKind) {
    insta::glob!("../../scenarios", "*.toml", |path| {
        let (name, text) = match scenario_kind(path).unwrap_or_else(|e| panic!("{e}")) {
            ScenarioKind::Assembly => {
                let name = AssemblyScenario::load(path)
                    .unwrap_or_else(|e| panic!("{e}"))
                    .name;
                (name, assembly_summary(path, kind))
            }
            ScenarioKind::Vehicle => {
                let scenario = VehicleScenario::load(path).unwrap_or_else(|e| panic!("{e}"));
                let text = summary(&scenario, kind).unwrap_or_else(|e| panic!("{e}"));
                (scenario.name, text)
            }
        };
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
