//! Golden snapshots (DESIGN.md §7): every shipped scenario on both plants (the engine at
//! the scenario's `[plant.rapier]` substeps), summarised by `slung_harness::summary` (metrics and a coarse trace every 0.1 s at
//! six significant digits), compared exactly with `golden/`. Any change of behaviour
//! fails here with a readable diff; review it with `cargo insta review` and commit it
//! with the reason the new numbers are right. In CI (`CI=true`) insta writes nothing.

use slung_harness::plants::PlantKind;
use slung_harness::scenario::Scenario;
use slung_harness::summary::summary;

fn check(kind: PlantKind) {
    insta::glob!("../../scenarios", "*.toml", |path| {
        let scenario = Scenario::load(path).unwrap_or_else(|e| panic!("{e}"));
        let text = summary(&scenario, kind).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::with_settings!({
            snapshot_path => "../../golden",
            prepend_module_to_snapshot => false,
            snapshot_suffix => "",
            omit_expression => true,
            description => format!("{} on the {} plant", scenario.name, kind.name()),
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
