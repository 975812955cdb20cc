//! The resolved form of an assembly scenario in `run.json` (`crate::run_record` writes
//! the rest of the record, for every kind).

use serde_json::{json, Value};

use crate::run_record::{m3, v3};

use super::control::AssemblyControl;
use super::scenario::AssemblyScenario;
use slung_controllers::{AssemblyPrediction, PayloadFreeAxis};

/// The scenario as resolved (thesis frame).
pub fn scenario_json(s: &AssemblyScenario) -> Value {
    let m = &s.model;
    let control = match &s.control {
        AssemblyControl::OpenLoop(u) => json!({
            "kind": "open-loop",
            "vehicles": u.iter().map(|u| json!({"f": u.f, "M": v3(&u.moment)})).collect::<Vec<_>>(),
        }),
        AssemblyControl::PayloadAssembly(c) => {
            let l = &c.law;
            json!({
                "kind": "payload-assembly",
                "name": l.name,
                "x0_d": v3(&l.x0_d),
                "free_axis": match l.lin.free_axis {
                    PayloadFreeAxis::None => Value::Null,
                    PayloadFreeAxis::Axis(a) => v3(&a),
                },
                "equilibrium_thrust": l.lin.equilibrium.thrust,
                "lqr_scales": {
                    "position": c.scales.position, "attitude": c.scales.attitude,
                    "link": c.scales.link, "velocity": c.scales.velocity,
                    "angular_velocity": c.scales.angular_velocity,
                    "link_rate": c.scales.link_rate, "input": c.scales.input,
                },
                "k_R": l.attitude.k_r.max(), "k_Omega": l.attitude.k_omega.max(),
                "k_I": l.attitude.k_i, "c2": l.attitude.c2,
                "integral": l.integral.as_ref().map(|i| json!({"k_z": i.k_z, "sigma": i.sigma})),
                "prediction": match l.prediction {
                    AssemblyPrediction::MomentumResidual { tau } => json!({"momentum-residual": {"tau": tau}}),
                    AssemblyPrediction::LinearModel => json!("linear-model"),
                },
                "mixer": c.mixer,
            })
        }
    };
    json!({
        "path": s.path.display().to_string(),
        "name": s.name,
        "description": s.description,
        "kind": "assembly",
        "model_source": s.model_source,
        "model": {
            "name": m.name,
            "payload": {"name": m.payload.name, "mass": m.payload.mass, "inertia": m3(&m.payload.inertia)},
            "vehicles": m.carriers.iter().map(|c| json!({
                "name": c.quadrotor.name,
                "mass": c.quadrotor.mass,
                "inertia": m3(&c.quadrotor.inertia),
                "attachment": v3(&c.attachment),
                "cable": c.cable.iter().map(|l| json!({
                    "name": l.name, "mass": l.mass, "length": l.length, "inertia": l.inertia,
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "total_mass": m.total_mass(),
        },
        "initial": {
            "x": v3(&s.initial.payload.x),
            "v": v3(&s.initial.payload.v),
            "R": m3(&s.initial.payload.r),
            "Omega": v3(&s.initial.payload.omega),
            "vehicles": s.initial.carriers.iter().map(|c| json!({
                "R": m3(&c.r),
                "Omega": v3(&c.omega),
                "links": c.links.iter().map(|l| json!({"q": v3(&l.q), "omega": v3(&l.omega)})).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        },
        "disturbance": (0..m.vehicle_count()).map(|i| json!({
            "delta_x": v3(&s.disturbance.force(i)),
            "delta_R": v3(&s.disturbance.moment(i)),
        })).collect::<Vec<_>>(),
        "control": control,
        "duration": s.duration,
        "control_step": s.control_step,
        "output_step": s.output_step(),
        "plant": {
            "analytic": {
                "substeps": s.analytic.substeps,
                "solver": format!("{:?}", s.analytic.solver).to_lowercase(),
                "integrator": "RKMK4 (Lie-group Runge–Kutta–Munthe-Kaas, order 4)",
            },
            "rapier": serde_json::to_value(&s.rapier).unwrap_or(Value::Null),
        },
    })
}
