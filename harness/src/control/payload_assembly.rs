//! `[controller] kind = "payload-assembly"`: the Ch. 4 controller of Prop. 4.3
//! (`slung_controllers::PayloadAssemblyController`) as a scenario table, and the open-loop
//! alternative. Defaults are those of the controller crate and its closed-loop tests
//! (controllers/tests/closed_loop_ch4.rs, docs/controllers.md §8).

use serde::Deserialize;
use slung_controllers::{
    AssemblyAttitudeGains, AssemblyLqrScales, AssemblyPrediction, Controller, Gain, Integrated,
    OpenLoopSchedule, PayloadAssemblyController, PayloadFreeAxis,
};
use slung_geometry::Vec3;
use slung_models::PayloadAssembly;
use slung_plant::Input;

use crate::scenario::values::{finite, vec3};

/// What drives the vehicles of an assembly scenario.
#[derive(Clone, Debug)]
pub enum AssemblyControl {
    /// One constant input per vehicle, held for the whole run.
    OpenLoop(Vec<Input>),
    /// The Ch. 4 controller.
    PayloadAssembly(Box<AssemblyControllerSpec>),
}

/// The resolved controller: the designed law and how it was asked for.
#[derive(Clone, Debug)]
pub struct AssemblyControllerSpec {
    /// The law (linearisation, gains, integral, attitude gains, prediction).
    pub law: PayloadAssemblyController,
    /// The LQR scales it was designed with.
    pub scales: AssemblyLqrScales,
    /// Whether the rotors of vehicles with rotor data are saturated.
    pub mixer: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ControllerSection {
    kind: String,
    x0_d: Option<[f64; 3]>,
    #[serde(default)]
    integral: bool,
    free_axis: Option<FreeAxisValue>,
    #[serde(rename = "k_R")]
    k_r: Option<f64>,
    #[serde(rename = "k_Omega")]
    k_omega: Option<f64>,
    #[serde(rename = "k_I")]
    k_i: Option<f64>,
    c2: Option<f64>,
    k_z: Option<f64>,
    sigma: Option<f64>,
    prediction: Option<String>,
    tau: Option<f64>,
    #[serde(default)]
    mixer: bool,
    #[serde(default)]
    lqr: LqrSection,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum FreeAxisValue {
    Named(String),
    Vector([f64; 3]),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct LqrSection {
    position: Option<f64>,
    attitude: Option<f64>,
    link: Option<f64>,
    velocity: Option<f64>,
    angular_velocity: Option<f64>,
    link_rate: Option<f64>,
    input: Option<f64>,
}

fn positive(key: &str, v: Option<f64>, default: f64) -> Result<f64, String> {
    match v {
        None => Ok(default),
        Some(v) => {
            finite(key, v)?;
            if v <= 0.0 {
                return Err(format!("{key} must be positive, got {v}"));
            }
            Ok(v)
        }
    }
}

/// The axis every attachment lies on (through the payload's centre of mass), if there is
/// one: the rod of §4.5, whose spin about that axis no cable can control
/// (docs/controllers.md §8.2).
pub fn collinear_axis(model: &PayloadAssembly) -> Option<Vec3> {
    let rho: Vec<Vec3> = model.carriers.iter().map(|c| c.attachment).collect();
    let a = rho.iter().max_by(|x, y| x.norm().total_cmp(&y.norm()))?;
    if a.norm() < 1e-9 {
        return None;
    }
    let mut a = a.normalize();
    // A sign convention, so that the rod's axis reads +b₁ whichever end is listed first.
    if let Some(c) = a.iter().find(|c| c.abs() > 1e-12) {
        if *c < 0.0 {
            a = -a;
        }
    }
    rho.iter()
        .all(|r| r.cross(&a).norm() <= 1e-9 * (1.0 + r.norm()))
        .then_some(a)
}

pub(crate) fn resolve_controller(
    c: &ControllerSection,
    model: &PayloadAssembly,
) -> Result<AssemblyControl, String> {
    if c.kind != "payload-assembly" {
        return Err(format!(
            "controller.kind = \"{}\": an assembly scenario takes kind = \"payload-assembly\" \
             (thesis Prop. 4.3)",
            c.kind
        ));
    }
    let x0_d = match c.x0_d {
        Some(v) => vec3("controller.x0_d", Some(v))?,
        None => return Err("controller.x0_d is missing (the payload set point, m)".into()),
    };
    let free_axis = match &c.free_axis {
        None => match collinear_axis(model) {
            Some(a) => PayloadFreeAxis::Axis(a),
            None => PayloadFreeAxis::None,
        },
        Some(FreeAxisValue::Named(n)) if n == "none" => PayloadFreeAxis::None,
        Some(FreeAxisValue::Named(n)) => {
            return Err(format!(
                "controller.free_axis = \"{n}\": expected \"none\" or a payload body axis [a, b, c]"
            ))
        }
        Some(FreeAxisValue::Vector(v)) => {
            let a = vec3("controller.free_axis", Some(*v))?;
            if a.norm() < 1e-12 {
                return Err("controller.free_axis must not be zero".into());
            }
            PayloadFreeAxis::Axis(a.normalize())
        }
    };
    let d = AssemblyLqrScales::default();
    let l = &c.lqr;
    let scales = AssemblyLqrScales {
        position: positive("controller.lqr.position", l.position, d.position)?,
        attitude: positive("controller.lqr.attitude", l.attitude, d.attitude)?,
        link: positive("controller.lqr.link", l.link, d.link)?,
        velocity: positive("controller.lqr.velocity", l.velocity, d.velocity)?,
        angular_velocity: positive(
            "controller.lqr.angular_velocity",
            l.angular_velocity,
            d.angular_velocity,
        )?,
        link_rate: positive("controller.lqr.link_rate", l.link_rate, d.link_rate)?,
        input: positive("controller.lqr.input", l.input, d.input)?,
    };
    let da = AssemblyAttitudeGains::default();
    if !c.integral {
        for (key, v) in [
            ("k_I", c.k_i.is_some()),
            ("k_z", c.k_z.is_some()),
            ("sigma", c.sigma.is_some()),
        ] {
            if v {
                return Err(format!(
                    "controller.{key} is not used when integral = false"
                ));
            }
        }
    }
    let attitude = AssemblyAttitudeGains {
        k_r: Gain::scalar(positive("controller.k_R", c.k_r, da.k_r.max())?),
        k_omega: Gain::scalar(positive("controller.k_Omega", c.k_omega, da.k_omega.max())?),
        k_i: positive("controller.k_I", c.k_i, da.k_i)?,
        c2: positive("controller.c2", c.c2, da.c2)?,
    };
    let prediction = match (c.prediction.as_deref(), c.tau) {
        (None | Some("momentum-residual"), tau) => {
            let t = match tau {
                None => match AssemblyPrediction::default() {
                    AssemblyPrediction::MomentumResidual { tau } => tau,
                    AssemblyPrediction::LinearModel => 0.0,
                },
                Some(t) => {
                    finite("controller.tau", t)?;
                    if t < 0.0 {
                        return Err(format!("controller.tau must not be negative, got {t}"));
                    }
                    t
                }
            };
            AssemblyPrediction::MomentumResidual { tau: t }
        }
        (Some("linear-model"), None) => AssemblyPrediction::LinearModel,
        (Some("linear-model"), Some(_)) => {
            return Err("controller.tau is not used with prediction = \"linear-model\"".into())
        }
        (Some(other), _) => {
            return Err(format!(
                "controller.prediction = \"{other}\": expected \"momentum-residual\" or \
                 \"linear-model\""
            ))
        }
    };
    if c.mixer && model.carriers.iter().all(|v| v.quadrotor.rotors.is_none()) {
        return Err(
            "controller.mixer is on but no vehicle of the model has rotor data".to_string(),
        );
    }
    let k_z = match c.k_z {
        Some(k) => Some(positive("controller.k_z", Some(k), 1.0)?),
        None => None,
    };
    let mut law = PayloadAssemblyController::design_with_k_z(
        model, free_axis, x0_d, &scales, attitude, c.integral, k_z,
    )
    .map_err(|e| format!("[controller]: the gain design failed: {e}"))?;
    law.prediction = prediction;
    if let Some(i) = law.integral.as_mut() {
        if let Some(s) = c.sigma {
            i.sigma = positive("controller.sigma", Some(s), 1.0)?;
        }
    }
    Ok(AssemblyControl::PayloadAssembly(Box::new(
        AssemblyControllerSpec {
            law,
            scales,
            mixer: c.mixer,
        },
    )))
}

/// The controller an assembly scenario asks for, at its initial own state: its
/// constant open-loop inputs, or the Ch. 4 law with the §4.5 diagnostics of
/// `control.csv` ([`super::instrumented::Instrumented`]).
pub fn controller_for(scenario: &crate::scenario::AssemblyScenario) -> Box<dyn Controller> {
    match &scenario.control {
        AssemblyControl::OpenLoop(u) => Box::new(OpenLoopSchedule::constant(u.clone())),
        AssemblyControl::PayloadAssembly(c) => {
            let inner = Integrated::new(c.law.clone());
            let inner = if c.mixer {
                inner.with_rotors_of(&scenario.system)
            } else {
                inner
            };
            Box::new(super::instrumented::Instrumented::new(
                inner,
                &scenario.system,
            ))
        }
    }
}
