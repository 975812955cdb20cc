//! `kind = "geometric"`: the Ch. 2 controller (attitude and position flight modes, adaptive
//! terms on or off) resolved from its table.

use std::sync::Arc;

use slung_controllers::reference::{FixedHeading, PositionReference};
use slung_controllers::{
    AdaptiveGains, AdaptiveLawX, FlightMode, FlightPlan, Gain, GeometricController, Phase,
    PositionGains, RotorMixer, SwitchCondition, ThrustPolicy,
};
use slung_geometry::Vec3;
use slung_models::{VehicleModel, GRAVITY};

use super::checks::{direction, gain, on_grid, positive, required, unused};
use super::file::{ControllerSection, MassChoice, PhaseSection, ThrustChoice};
use super::reference_spec;

/// A resolved geometric controller: the law, the mixer, and the analysis constants c₁, c₂
/// (used by the adaptive laws when adaptive, and by `slung check-gains` always).
#[derive(Clone, Debug)]
pub struct GeometricSpec {
    /// The law (parameters and flight plan).
    pub law: GeometricController,
    /// The rotor mixer the command passes through, if any.
    pub mixer: Option<RotorMixer>,
    /// c₁, when given.
    pub c1: Option<f64>,
    /// c₂, when given.
    pub c2: Option<f64>,
    /// The times at which each phase ends when it ends on time (None otherwise), s.
    pub phase_ends: Vec<Option<f64>>,
    /// The table as written (for run.json).
    pub section: ControllerSection,
}

const KEY: &str = "controller";

fn k(n: &str) -> String {
    format!("{KEY}.{n}")
}

/// Resolves `s` (kind = "geometric") for `model`.
pub fn resolve(
    s: &ControllerSection,
    model: &VehicleModel,
    control_step: f64,
    mixer: Option<RotorMixer>,
) -> Result<GeometricSpec, String> {
    unused(
        &[
            (k("gains"), s.gains.is_some()),
            (k("x_d"), s.x_d.is_some()),
            (k("integral"), s.integral.is_some()),
            (k("k_z"), s.k_z.is_some()),
            (k("sigma"), s.sigma.is_some()),
            (k("k_I"), s.k_i.is_some()),
            (k("anti_windup"), s.anti_windup.is_some()),
            (k("lqr"), s.lqr.is_some()),
        ],
        "by kind = \"geometric\" (it is a flexible-cable key)",
    )?;
    let why = "kind = \"geometric\" needs k_R and k_Omega, and k_x, k_v when a phase \
               tracks a position (position mode or thrust = \"track\")";
    let tracks_position = s.phases.iter().any(|p| {
        p.mode == "position" || matches!(&p.thrust, Some(ThrustChoice::Named(n)) if n == "track")
    });
    let position = if tracks_position || s.k_x.is_some() || s.k_v.is_some() {
        PositionGains {
            k_x: gain(&k("k_x"), required(&k("k_x"), s.k_x, why)?)?,
            k_v: gain(&k("k_v"), required(&k("k_v"), s.k_v, why)?)?,
        }
    } else {
        // Attitude mode with a constant thrust only: no position loop (the gains are unused).
        PositionGains {
            k_x: Gain::scalar(0.0),
            k_v: Gain::scalar(0.0),
        }
    };
    let k_r = gain(&k("k_R"), required(&k("k_R"), s.k_r, why)?)?;
    let k_omega = gain(&k("k_Omega"), required(&k("k_Omega"), s.k_omega, why)?)?;
    let c1 = s.c1.map(|v| positive(&k("c1"), v)).transpose()?;
    let c2 = s.c2.map(|v| positive(&k("c2"), v)).transpose()?;
    let adaptive = if s.adaptive.unwrap_or(false) {
        let why = "adaptive = true needs gamma_x, gamma_R, B_theta, c1 and c2";
        Some(AdaptiveGains {
            x: AdaptiveLawX {
                gamma: positive(&k("gamma_x"), required(&k("gamma_x"), s.gamma_x, why)?)?,
                c1: required(&k("c1"), c1, why)?,
                bound: positive(&k("B_theta"), required(&k("B_theta"), s.b_theta, why)?)?,
            },
            gamma_r: positive(&k("gamma_R"), required(&k("gamma_R"), s.gamma_r, why)?)?,
            c2: required(&k("c2"), c2, why)?,
        })
    } else {
        unused(
            &[
                (k("gamma_x"), s.gamma_x.is_some()),
                (k("gamma_R"), s.gamma_r.is_some()),
                (k("B_theta"), s.b_theta.is_some()),
            ],
            "when adaptive = false",
        )?;
        None
    };
    let mass = match &s.mass {
        None => model.quadrotor.mass,
        Some(MassChoice::Kilograms(m)) => positive(&k("mass"), *m)?,
        Some(MassChoice::Named(n)) if n == "quadrotor" => model.quadrotor.mass,
        Some(MassChoice::Named(n)) if n == "total" => model.total_mass(),
        Some(MassChoice::Named(n)) => {
            return Err(format!(
                "{} = \"{n}\": expected kg, \"quadrotor\" or \"total\"",
                k("mass")
            ))
        }
    };
    let heading = direction(&k("heading"), s.heading.unwrap_or([1.0, 0.0, 0.0]))?;
    if s.phases.is_empty() {
        return Err(format!(
            "{KEY} (kind = \"geometric\") needs at least one [[controller.phases]]"
        ));
    }
    let mut phases = Vec::new();
    let mut ends = Vec::new();
    for (i, p) in s.phases.iter().enumerate() {
        let (phase, end) = resolve_phase(i, p, heading, mass, control_step)?;
        phases.push(phase);
        ends.push(end);
    }
    let plan = FlightPlan::new(phases).map_err(|e| format!("[[controller.phases]]: {e}"))?;
    let mut law = GeometricController::new(model, position, k_r, k_omega, adaptive, plan);
    law.mass = mass;
    Ok(GeometricSpec {
        law,
        mixer,
        c1,
        c2,
        phase_ends: ends,
        section: s.clone(),
    })
}

fn resolve_phase(
    i: usize,
    p: &PhaseSection,
    heading: Vec3,
    mass: f64,
    control_step: f64,
) -> Result<(Phase, Option<f64>), String> {
    let key = format!("controller.phases[{i}]");
    let k = |n: &str| format!("{key}.{n}");
    let mut conditions = Vec::new();
    let mut end = None;
    if let Some(t) = p.until {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("{} must be a positive time, got {t}", k("until")));
        }
        if !on_grid(t, control_step) {
            return Err(format!(
                "{} = {t} s is not on the control grid (a multiple of {control_step} s): \
                 modes switch at the start of a control step",
                k("until")
            ));
        }
        conditions.push(SwitchCondition::AtTime(t));
        end = Some(t);
    }
    if let Some(v) = p.until_psi_below {
        conditions.push(SwitchCondition::AttitudeErrorBelow(positive(
            &k("until_psi_below"),
            v,
        )?));
    }
    if let Some(v) = p.until_position_error_below {
        conditions.push(SwitchCondition::PositionErrorBelow(positive(
            &k("until_position_error_below"),
            v,
        )?));
    }
    if conditions.len() > 1 {
        return Err(format!(
            "{key} gives more than one of until, until_psi_below, until_position_error_below"
        ));
    }
    let until = conditions.pop();
    let position = |why: &str| -> Result<Arc<dyn PositionReference>, String> {
        let s = p
            .position
            .as_ref()
            .ok_or_else(|| format!("{} is missing: {why}", k("position")))?;
        reference_spec::position(&k("position"), s)
    };
    let mode = match p.mode.as_str() {
        "attitude" => {
            unused(&[(k("heading"), p.heading.is_some())], "in attitude mode")?;
            let a = p.attitude.as_ref().ok_or_else(|| {
                format!("{} is missing: attitude mode tracks R_d(t)", k("attitude"))
            })?;
            let reference = reference_spec::attitude(&k("attitude"), a)?;
            let thrust = match &p.thrust {
                Some(ThrustChoice::Named(n)) if n == "track" => {
                    ThrustPolicy::Track(position("thrust = \"track\" pushes toward x_d(t)")?)
                }
                other => {
                    unused(
                        &[(k("position"), p.position.is_some())],
                        &format!("in attitude mode unless {} = \"track\"", k("thrust")),
                    )?;
                    match other {
                        None => ThrustPolicy::Constant(mass * GRAVITY),
                        Some(ThrustChoice::Named(n)) if n == "hover" => {
                            ThrustPolicy::Constant(mass * GRAVITY)
                        }
                        Some(ThrustChoice::Newtons(f)) => {
                            if !f.is_finite() {
                                return Err(format!("{} must be finite, got {f}", k("thrust")));
                            }
                            ThrustPolicy::Constant(*f)
                        }
                        Some(ThrustChoice::Named(n)) => {
                            return Err(format!(
                                "{} = \"{n}\": expected \"track\", \"hover\" or N",
                                k("thrust")
                            ))
                        }
                    }
                }
            };
            FlightMode::Attitude { reference, thrust }
        }
        "position" => {
            unused(
                &[
                    (k("attitude"), p.attitude.is_some()),
                    (k("thrust"), p.thrust.is_some()),
                ],
                "in position mode",
            )?;
            let h = match p.heading {
                Some(h) => direction(&k("heading"), h)?,
                None => heading,
            };
            FlightMode::Position {
                reference: position("position mode tracks x_d(t)")?,
                heading: Arc::new(FixedHeading(h)),
            }
        }
        other => {
            return Err(format!(
                "{} = \"{other}\": expected \"attitude\" or \"position\"",
                k("mode")
            ))
        }
    };
    Ok((Phase { mode, until }, end))
}
