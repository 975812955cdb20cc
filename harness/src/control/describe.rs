//! The resolved controller as JSON for `run.json`: the table as written and what it
//! resolved to (masses, gains, the designed K_x, K_ẋ and the closed loop's slowest mode).

use serde_json::{json, Value};
use slung_controllers::gain_design::spectral_abscissa;
use slung_controllers::{FlightMode, Gain, RotorMixer, SwitchCondition, ThrustPolicy};

use super::cable::CableSpec;
use super::geometric::GeometricSpec;

fn gain(g: &Gain) -> Value {
    match g.as_scalar() {
        Some(k) => json!(k),
        None => json!([g.0.x, g.0.y, g.0.z]),
    }
}

fn mixer(m: &Option<RotorMixer>) -> Value {
    match m {
        None => Value::Null,
        Some(m) => json!({
            "arm_length": m.arm_length,
            "torque_coefficient": m.torque_coefficient,
            "thrust_min": if m.thrust_min.is_finite() { json!(m.thrust_min) } else { json!("-inf") },
            "thrust_max": m.thrust_max,
        }),
    }
}

/// `kind = "geometric"`.
pub fn geometric(g: &GeometricSpec) -> Value {
    let l = &g.law;
    let phases: Vec<Value> = l
        .plan
        .phases()
        .iter()
        .map(|p| {
            let mode = match &p.mode {
                FlightMode::Attitude { thrust, .. } => json!({
                    "mode": "attitude",
                    "thrust": match thrust {
                        ThrustPolicy::Constant(f) => json!(f),
                        ThrustPolicy::Track(_) => json!("track"),
                    },
                }),
                FlightMode::Position { .. } => json!({ "mode": "position" }),
            };
            let until = match &p.until {
                None => Value::Null,
                Some(SwitchCondition::AtTime(t)) => json!({ "t": t }),
                Some(SwitchCondition::AttitudeErrorBelow(v)) => json!({ "psi_below": v }),
                Some(SwitchCondition::PositionErrorBelow(v)) => {
                    json!({ "position_error_below": v })
                }
                Some(SwitchCondition::Custom(_)) => json!("custom"),
            };
            json!({ "phase": mode, "until": until })
        })
        .collect();
    json!({
        "kind": "geometric",
        "name": l.name,
        "as_written": serde_json::to_value(&g.section).unwrap_or(Value::Null),
        "resolved": {
            "mass": l.mass,
            "k_x": gain(&l.position.k_x),
            "k_v": gain(&l.position.k_v),
            "k_R": gain(&l.attitude.k_r),
            "k_Omega": gain(&l.attitude.k_omega),
            "c1": g.c1,
            "c2": g.c2,
            "adaptive": l.adaptive.map(|a| json!({
                "gamma_x": a.x.gamma, "c1": a.x.c1, "B_theta": a.x.bound,
                "gamma_R": a.gamma_r, "c2": a.c2,
            })),
            "phases": phases,
            "mixer": mixer(&g.mixer),
        },
    })
}

/// `kind = "flexible-cable"`.
pub fn cable(c: &CableSpec) -> Value {
    let l = &c.law;
    let rows = |m: &nalgebra::DMatrix<f64>| -> Value {
        json!((0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>())
    };
    json!({
        "kind": "flexible-cable",
        "name": l.name,
        "as_written": serde_json::to_value(&c.section).unwrap_or(Value::Null),
        "resolved": {
            "gains": c.gains,
            "x_d": [l.x_d.x, l.x_d.y, l.x_d.z],
            "K_x": rows(&l.gains.kx),
            "K_xdot": rows(&l.gains.kxdot),
            "closed_loop_spectral_abscissa": spectral_abscissa(&l.gains.closed_loop(&l.lin)),
            "integral": l.integral.as_ref().map(|i| json!({
                "k_z": i.k_z[(0, 0)], "sigma": i.sigma, "anti_windup": i.anti_windup,
            })),
            "k_R": gain(&l.attitude.k_r),
            "k_Omega": gain(&l.attitude.k_omega),
            "k_I": l.attitude.k_i,
            "c2": l.attitude.c2,
            "mixer": mixer(&c.mixer),
        },
    })
}
