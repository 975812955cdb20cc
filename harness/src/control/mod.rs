//! Closed-loop control in scenarios: the `[controller]` table (docs/scenario-format.md,
//! "Closed loop"), the controllers it builds from `slung_controllers`, the per-step
//! diagnostics written to `control.csv` (docs/trace-format.md), and the stability checks
//! of `slung check-gains`.
//!
//! * [`file`](mod@file): the table as written; [`checks`]: value checks naming keys;
//! * [`references`], [`reference_spec`]: references x_d(t), R_d(t) and their tables;
//! * [`geometric`], [`cable`]: the two kinds resolved into laws;
//! * [`instrumented`]: the controller a run steps, recording its diagnostics;
//!   [`control_trace`]: `control.csv`;
//! * [`gain_check`]: `slung check-gains` of either kind of scenario as a report, with
//!   [`vehicle_gain_check`] (Props. 2.2, 2.3 and the eigenvalues of 𝔸 of Prop. 3.2) and
//!   [`assembly_gain_check`] (the eigenvalues of 𝔸 of Prop. 4.2, per-vehicle attitude
//!   loops).

pub mod assembly_diagnostics;
pub mod assembly_gain_check;
pub mod cable;
pub mod checks;
pub mod control_trace;
pub mod describe;
pub mod file;
pub mod gain_check;
pub mod geometric;
pub mod instrumented;
pub mod payload_assembly;
pub mod reference_spec;
pub mod references;
pub mod vehicle_diagnostics;
pub mod vehicle_gain_check;

use instrumented::Instrumented;
use slung_controllers::{Controller, Integrated, OpenLoopSchedule, RotorMixer};
use slung_models::VehicleModel;

use crate::scenario::{ControlSpec, VehicleScenario};
use file::{ControllerSection, MixerChoice};

/// The controller a vehicle scenario asks for, at its initial own state: its open-loop
/// schedule, or its closed-loop law with the diagnostics of `control.csv`
/// ([`instrumented::Instrumented`]).
pub fn controller_for(scenario: &VehicleScenario) -> Box<dyn Controller> {
    match &scenario.control {
        ControlSpec::OpenLoop(s) => Box::new(OpenLoopSchedule::clone(s)),
        ControlSpec::Geometric(g) => Box::new(Instrumented::new(
            Integrated::new(g.law.clone()).with_mixers(vec![g.mixer]),
            &scenario.system,
        )),
        ControlSpec::FlexibleCable(c) => Box::new(Instrumented::new(
            Integrated::new(c.law.clone()).with_mixers(vec![c.mixer]),
            &scenario.system,
        )),
    }
}

/// The rotor mixer `choice` asks for on `model`.
pub fn mixer(
    choice: &Option<MixerChoice>,
    model: &VehicleModel,
) -> Result<Option<RotorMixer>, String> {
    let on = match choice {
        None | Some(MixerChoice::Flag(false)) => return Ok(None),
        Some(MixerChoice::Flag(true)) => false,
        Some(MixerChoice::Named(n)) if n == "max-only" => true,
        Some(MixerChoice::Named(n)) => {
            return Err(format!(
                "controller.mixer = \"{n}\": expected true, false or \"max-only\""
            ))
        }
    };
    let rotors = model.quadrotor.rotors.as_ref().ok_or_else(|| {
        "controller.mixer is on but the model has no rotors (give arm_length, \
         torque_coefficient and thrust_max)"
            .to_string()
    })?;
    let mut m = RotorMixer::new(rotors);
    if on {
        // §2.5: "any thrust command above the maximum thrust is saturated".
        m.thrust_min = f64::NEG_INFINITY;
    }
    Ok(Some(m))
}

/// The controller `section` describes, for `model` on a control grid of `control_step`.
pub fn resolve(
    section: &ControllerSection,
    model: &VehicleModel,
    control_step: f64,
) -> Result<ControlSpec, String> {
    let mixer = mixer(&section.mixer, model)?;
    match section.kind.as_str() {
        "geometric" => Ok(ControlSpec::Geometric(Box::new(geometric::resolve(
            section,
            model,
            control_step,
            mixer,
        )?))),
        "flexible-cable" => Ok(ControlSpec::FlexibleCable(Box::new(cable::resolve(
            section, model, mixer,
        )?))),
        other => Err(format!(
            "controller.kind = \"{other}\": expected \"geometric\" or \"flexible-cable\""
        )),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::scenario::{ControlSpec, VehicleScenario};

    const HEAD: &str = r#"
duration = 0.1
control_step = 0.001
[model]
[model.quadrotor]
mass = 0.5
inertia_diagonal = [0.557e-2, 0.557e-2, 1.05e-2]
rotors = { arm_length = 0.169, torque_coefficient = 0.1056, thrust_max = 3.2 }
"#;

    const GEOMETRIC: &str = r#"
[controller]
kind = "geometric"
k_x = 6.0
k_v = 3.0
k_R = 0.7
k_Omega = 0.12
[[controller.phases]]
mode = "position"
position = { kind = "hover", x = [0.0, 0.0, 0.0] }
"#;

    fn parse(text: &str) -> Result<VehicleScenario, String> {
        VehicleScenario::parse(&format!("{HEAD}{text}"), Path::new("s.toml"))
            .map_err(|e| e.to_string())
    }

    fn rejected(text: &str, needle: &str) {
        match parse(text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => {
                assert!(e.contains(needle), "`{needle}` not in: {e}");
                assert!(e.contains("s.toml"), "file not named: {e}");
            }
        }
    }

    #[test]
    fn a_geometric_controller_resolves() {
        let s = parse(GEOMETRIC).unwrap();
        let ControlSpec::Geometric(g) = &s.control else {
            panic!("not geometric")
        };
        assert_eq!(g.law.plan.phases().len(), 1);
        assert_eq!(g.law.mass, 0.5);
        assert!(g.mixer.is_none() && g.law.adaptive.is_none());
    }

    #[test]
    fn unknown_keys_are_named() {
        rejected(&GEOMETRIC.replace("k_x = 6.0", "k_xx = 6.0"), "k_xx");
        rejected(&GEOMETRIC.replace("mode = ", "modes = "), "modes");
        rejected(
            &GEOMETRIC.replace("kind = \"hover\"", "kind = \"hover\", xx = 1"),
            "xx",
        );
    }

    #[test]
    fn exactly_one_of_input_and_controller() {
        rejected(
            &format!("{GEOMETRIC}\n[[input.segments]]\nf = \"hover\"\n"),
            "both [input] and [controller]",
        );
        rejected("", "no [input] and no [controller]");
    }

    #[test]
    fn gains_must_be_finite_and_positive() {
        rejected(
            &GEOMETRIC.replace("k_R = 0.7", "k_R = -0.7"),
            "controller.k_R",
        );
        rejected(
            &GEOMETRIC.replace("k_v = 3.0", "k_v = nan"),
            "controller.k_v",
        );
        rejected(
            &GEOMETRIC.replace("k_x = 6.0", "k_x = [6.0, 0.0, 6.0]"),
            "controller.k_x[1]",
        );
        rejected(
            &GEOMETRIC.replace("k_x = 6.0", "k_x = \"six\""),
            "a gain: a number",
        );
        rejected(
            &GEOMETRIC.replace("k_Omega = 0.12\n", ""),
            "controller.k_Omega is missing",
        );
    }

    /// GEOMETRIC with `lines` added to the [controller] table.
    fn geometric_with(lines: &str) -> String {
        GEOMETRIC.replace("k_Omega = 0.12\n", &format!("k_Omega = 0.12\n{lines}\n"))
    }

    #[test]
    fn keys_of_the_other_kind_or_mode_are_refused() {
        rejected(
            &geometric_with("k_z = 1.0"),
            "controller.k_z is not used by kind = \"geometric\"",
        );
        rejected(
            &geometric_with("adaptive = true\nc1 = 0.1\nc2 = 0.1"),
            "controller.gamma_x is missing",
        );
        rejected(
            &geometric_with("gamma_x = 1.0"),
            "controller.gamma_x is not used when adaptive = false",
        );
        rejected(
            &GEOMETRIC.replace(
                "mode = \"position\"",
                "mode = \"position\"\nthrust = \"hover\"",
            ),
            "controller.phases[0].thrust is not used in position mode",
        );
        rejected(
            &GEOMETRIC.replace("\"geometric\"", "\"pid\""),
            "controller.kind = \"pid\"",
        );
    }

    #[test]
    fn phases_switch_on_the_control_grid() {
        let two = GEOMETRIC.replace(
            "mode = \"position\"",
            "mode = \"attitude\"\nuntil = 0.0105\nattitude = { kind = \"fixed\" }\n\
             [[controller.phases]]\nmode = \"position\"",
        );
        rejected(
            &two,
            "controller.phases[0].until = 0.0105 s is not on the control grid",
        );
        let ok = two.replace("0.0105", "0.01");
        let s = parse(&ok).unwrap();
        let ControlSpec::Geometric(g) = &s.control else {
            panic!()
        };
        assert_eq!(g.phase_ends, vec![Some(0.01), None]);
    }

    #[test]
    fn mixer_needs_rotors_and_cable_gains_need_their_model() {
        let no_rotors = format!("{HEAD}{}", geometric_with("mixer = true")).replace(
            "rotors = { arm_length = 0.169, torque_coefficient = 0.1056, thrust_max = 3.2 }\n",
            "",
        );
        let e = VehicleScenario::parse(&no_rotors, Path::new("s.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("the model has no rotors"), "{e}");
        let cable = "[[model.cable]]\nmass = 0.1\nlength = 0.1\n\
                     [controller]\nkind = \"flexible-cable\"\ngains = \"thesis\"\n";
        rejected(cable, "5 links");
        rejected(
            &cable
                .replace("\"thesis\"", "\"lqr\"")
                .replace("[controller]", "[controller]\nk_x = 6.0"),
            "controller.k_x is not used by kind = \"flexible-cable\"",
        );
        rejected(
            &cable
                .replace("\"thesis\"", "\"lqr\"")
                .replace("[controller]", "[controller]\nk_z = 1.0"),
            "controller.k_z is not used when integral = false",
        );
        rejected(
            &cable.replace("\"thesis\"", "\"lqr\"\nintegral = true\nk_z = 1.0"),
            "controller.sigma is missing",
        );
        let s =
            parse(&cable.replace("\"thesis\"", "\"lqr\"\n[controller.lqr]\nq_x = 36.0")).unwrap();
        let ControlSpec::FlexibleCable(c) = &s.control else {
            panic!()
        };
        assert!(
            (c.law.gains.kx[(0, 0)] - 6.0).abs() < 1e-6,
            "k_x = √(q_x/r)"
        );
    }
}
