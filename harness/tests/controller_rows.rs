//! The diagnostics row a closed-loop controller reports for a step
//! (`Controller::last_diagnostics`, the rows of `control.csv`) is what the pure law gives
//! at that step's measured state and own state: the row `probe_diagnostics` gives just
//! before the step. The row is built when it is read, so it is checked read at every
//! step, at every third step only (a row not read must not be what a later read
//! returns), and read twice.

use std::path::Path;

use slung_harness::plants::PlantKind;
use slung_plant::Input;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn bits(row: &[f64]) -> Vec<u64> {
    row.iter().map(|v| v.to_bits()).collect()
}

fn check(name: &str, read_every: usize) {
    let path = Path::new(ROOT).join("scenarios").join(name);
    let scenario = slung_harness::load_scenario(&path).expect("the scenario loads");
    let mut plant = scenario.build_plant(PlantKind::Analytic).expect("a plant");
    let mut controller = scenario.controller();
    let dt = scenario.grid().control_step;
    let mut inputs = vec![Input::zero(); plant.model().vehicle_count()];
    let mut state = plant.state();
    assert!(
        controller.last_diagnostics().is_none(),
        "{name}: a row before the first step"
    );
    for k in 0..12 {
        plant.read_state(&mut state);
        state.set_t(k as f64 * dt);
        let expected = controller
            .probe_diagnostics(&state)
            .expect("the law evaluates")
            .expect("a closed-loop law reports a row");
        controller
            .step(&state, dt, &mut inputs)
            .expect("the controller steps");
        if k % read_every == 0 {
            let row = controller.last_diagnostics().expect("a row after a step");
            assert_eq!(
                bits(row),
                bits(&expected),
                "{name}, step {k}: the row is not the law's at the step's state"
            );
            let again = controller.last_diagnostics().expect("the row again");
            assert_eq!(bits(again), bits(&expected), "{name}, step {k}: read twice");
        }
        plant.step(&inputs, dt).expect("the plant steps");
    }
}

#[test]
fn each_steps_row_is_the_laws_at_its_measured_state() {
    for name in [
        "ch2-flip.toml",
        "ch3-five-link.toml",
        "ch4-box.toml",
        "ch5-payload-cable.toml",
    ] {
        check(name, 1);
        check(name, 3);
    }
}
