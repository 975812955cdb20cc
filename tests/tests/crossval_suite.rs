//! Cross-validation of every shipped scenario (DESIGN.md §5, issue 5): the engine plant
//! against the analytic reference at each scenario's ladder (the CI-sized default
//! 1, 2, 4, 8, 16 unless the scenario says otherwise), the verdict of `slung crossval`
//! asserted for each. Scenarios run in parallel as the command runs them.
//!
//! `cargo test --release -p slung-tests --test crossval_suite -- --ignored` runs the
//! long ladder 2, 4, …, 64 as well (minutes; not in CI).

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use slung_harness::cli::crossval::{crossval_file, expand};

fn scenarios() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    expand(&[dir]).expect("the scenarios directory lists")
}

fn check_all(long: bool) {
    let out = tempfile::tempdir().expect("a temporary directory");
    let results: Vec<(PathBuf, Result<String, String>)> = scenarios()
        .par_iter()
        .map(|f| {
            let dir = out.path().join(f.file_stem().unwrap());
            let r = crossval_file(f, &[], long, None, &dir)
                .map_err(|e| e.to_string())
                .and_then(|(study, report)| {
                    let text = slung_harness::cli::crossval::describe(&study, &report);
                    if study.pass {
                        Ok(text)
                    } else {
                        Err(text)
                    }
                });
            (f.clone(), r)
        })
        .collect();
    let mut failures = Vec::new();
    for (f, r) in &results {
        match r {
            Ok(text) => println!("{text}"),
            Err(text) => failures.push(format!("{}:\n{text}", f.display())),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} scenarios fail cross-validation:\n{}",
        failures.len(),
        results.len(),
        failures.join("\n")
    );
}

#[test]
fn every_scenario_passes_crossval_at_its_ladder() {
    check_all(false);
}

#[test]
#[ignore = "the long ladder takes minutes; run with --ignored"]
fn every_scenario_passes_crossval_at_the_long_ladder() {
    check_all(true);
}
