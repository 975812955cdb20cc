//! `kind = "flexible-cable"`: the Ch. 3 controller (printed §3.5 gains or LQR, integral
//! terms on or off) resolved from its table.

use std::sync::Arc;

use slung_controllers::reference::FixedHeading;
use slung_controllers::{CableAttitudeGains, FlexibleCableController, LqrWeights, RotorMixer};
use slung_models::VehicleModel;

use super::checks::{direction, gain, nonnegative, positive, required, unused, vec3};
use super::file::{ControllerSection, GainValue};

/// A resolved flexible-cable controller.
#[derive(Clone, Debug)]
pub struct CableSpec {
    /// The law (gains, linearisation, integral design).
    pub law: FlexibleCableController,
    /// The rotor mixer the command passes through, if any.
    pub mixer: Option<RotorMixer>,
    /// "thesis" or "lqr".
    pub gains: String,
    /// The table as written (for run.json).
    pub section: ControllerSection,
}

/// The §3.5 attitude loop: k_R = 0.65, k_Ω = 0.11, k_I = 1.5, c₂ = 0.7.
pub const THESIS_ATTITUDE: (f64, f64, f64, f64) = (0.65, 0.11, 1.5, 0.7);

fn k(n: &str) -> String {
    format!("controller.{n}")
}

/// Resolves `s` (kind = "flexible-cable") for `model`.
pub fn resolve(
    s: &ControllerSection,
    model: &VehicleModel,
    mixer: Option<RotorMixer>,
) -> Result<CableSpec, String> {
    unused(
        &[
            (k("k_x"), s.k_x.is_some()),
            (k("k_v"), s.k_v.is_some()),
            (k("c1"), s.c1.is_some()),
            (k("adaptive"), s.adaptive.is_some()),
            (k("gamma_x"), s.gamma_x.is_some()),
            (k("gamma_R"), s.gamma_r.is_some()),
            (k("B_theta"), s.b_theta.is_some()),
            (k("mass"), s.mass.is_some()),
            (k("phases"), !s.phases.is_empty()),
        ],
        "by kind = \"flexible-cable\" (it is a geometric key)",
    )?;
    if model.link_count() == 0 {
        return Err(
            "kind = \"flexible-cable\" needs a model with a cable ([model] has no links)".into(),
        );
    }
    let gains = s.gains.clone().ok_or_else(|| {
        format!(
            "{} is missing: \"thesis\" (the printed §3.5 gains) or \"lqr\"",
            k("gains")
        )
    })?;
    let integral_on = s.integral.unwrap_or(false);
    let integral = if integral_on {
        let why = "integral = true needs k_z and sigma";
        Some((
            positive(&k("k_z"), required(&k("k_z"), s.k_z, why)?)?,
            positive(&k("sigma"), required(&k("sigma"), s.sigma, why)?)?,
        ))
    } else {
        unused(
            &[
                (k("k_z"), s.k_z.is_some()),
                (k("sigma"), s.sigma.is_some()),
                (k("k_I"), s.k_i.is_some()),
                (k("anti_windup"), s.anti_windup.is_some()),
            ],
            "when integral = false",
        )?;
        None
    };
    let (kr0, kw0, ki0, c20) = THESIS_ATTITUDE;
    let attitude = CableAttitudeGains {
        k_r: gain(&k("k_R"), s.k_r.unwrap_or(GainValue::Scalar(kr0)))?,
        k_omega: gain(&k("k_Omega"), s.k_omega.unwrap_or(GainValue::Scalar(kw0)))?,
        k_i: if integral_on {
            nonnegative(&k("k_I"), s.k_i.unwrap_or(ki0))?
        } else {
            0.0
        },
        c2: positive(&k("c2"), s.c2.unwrap_or(c20))?,
    };
    let x_d = vec3(&k("x_d"), s.x_d.unwrap_or([0.0; 3]))?;
    let heading = direction(&k("heading"), s.heading.unwrap_or([1.0, 0.0, 0.0]))?;
    let mut law = match gains.as_str() {
        "thesis" => {
            unused(&[(k("lqr"), s.lqr.is_some())], "with gains = \"thesis\"")?;
            let mut law = FlexibleCableController::thesis_ch3(model, integral)
                .map_err(|e| format!("{}: {e}", k("gains")))?;
            law.x_d = x_d;
            law.attitude = attitude;
            law
        }
        "lqr" => {
            let l = s.lqr.unwrap_or_default();
            let d = LqrWeights::default();
            let w = |n: &str, v: Option<f64>, dflt: f64| {
                positive(&format!("controller.lqr.{n}"), v.unwrap_or(dflt))
            };
            let weights = LqrWeights {
                position: w("q_x", l.q_x, d.position)?,
                links: w("q_q", l.q_q, d.links)?,
                velocity: w("q_v", l.q_v, d.velocity)?,
                link_rates: w("q_omega", l.q_omega, d.link_rates)?,
                input: w("r", l.r, d.input)?,
            };
            FlexibleCableController::lqr(model, x_d, &weights, integral, attitude).map_err(|e| {
                format!(
                    "{} = \"lqr\": LQR design failed with the weights \
                         controller.lqr.q_x = {}, controller.lqr.q_q = {}, \
                         controller.lqr.q_v = {}, controller.lqr.q_omega = {}, \
                         controller.lqr.r = {}: {e}",
                    k("gains"),
                    weights.position,
                    weights.links,
                    weights.velocity,
                    weights.link_rates,
                    weights.input
                )
            })?
        }
        other => {
            return Err(format!(
                "{} = \"{other}\": expected \"thesis\" or \"lqr\"",
                k("gains")
            ))
        }
    };
    if let (Some(i), Some(aw)) = (law.integral.as_mut(), s.anti_windup) {
        i.anti_windup = aw;
    }
    law.heading = Arc::new(FixedHeading(heading));
    Ok(CableSpec {
        law,
        mixer,
        gains,
        section: s.clone(),
    })
}
