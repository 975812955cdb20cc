//! The examples of `harness/examples/` run as tests, so that they cannot rot: each is
//! included as a module and its `main` must return `Ok`. Each example checks its own
//! result (the cross-validation verdict, a conserved centre of mass, a held hover) and
//! returns an error when it does not hold.

#[path = "../examples/new_assembly.rs"]
mod new_assembly;
#[path = "../examples/own_controller.rs"]
mod own_controller;
#[path = "../examples/step_by_hand.rs"]
mod step_by_hand;

type ExampleMain = fn() -> Result<(), Box<dyn std::error::Error>>;

fn run(name: &str, main: ExampleMain) {
    if let Err(e) = main() {
        panic!("example {name} failed: {e}");
    }
}

#[test]
fn own_controller_runs_and_cross_validates() {
    run("own_controller", own_controller::main);
}

#[test]
fn step_by_hand_keeps_the_centre_of_mass() {
    run("step_by_hand", step_by_hand::main);
}

#[test]
fn new_assembly_holds_its_hover() {
    run("new_assembly", new_assembly::main);
}
