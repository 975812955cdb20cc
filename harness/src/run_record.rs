//! `run.json`: the scenario as resolved, versions, wall time and step count of one run,
//! for scenarios of every kind (the vehicle scenario's resolved form is here, the
//! assembly's in `crate::assembly::record`).

use std::path::Path;

use serde_json::{json, Value};
use slung_geometry::Vec3;
use slung_models::VehicleModel;

use crate::run::RunOutcome;
use crate::scenario::{ControlSpec, VehicleScenario};
use crate::{HarnessError, Scenario};

pub(crate) fn v3(v: &Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

pub(crate) fn m3(m: &nalgebra::Matrix3<f64>) -> Value {
    json!([
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]]
    ])
}

/// The model as a JSON value (thesis frame).
pub fn model_json(model: &VehicleModel) -> Value {
    let q = &model.quadrotor;
    json!({
        "name": model.name,
        "quadrotor": {
            "name": q.name,
            "mass": q.mass,
            "inertia": m3(&q.inertia),
            "rotors": q.rotors.as_ref().map(|r| json!({
                "arm_length": r.arm_length,
                "torque_coefficient": r.torque_coefficient,
                "thrust_min": r.thrust_min,
                "thrust_max": r.thrust_max,
            })),
            "cable_attachment": v3(&q.cable_attachment),
        },
        "cable": model.cable.iter().map(|l| json!({
            "name": l.name,
            "mass": l.mass,
            "length": l.length,
            "inertia": l.inertia,
            "axial_inertia": l.axial_inertia,
            "center_of_mass": l.center_of_mass,
        })).collect::<Vec<_>>(),
        "total_mass": model.total_mass(),
        "hover_thrust": model.hover_thrust(),
    })
}

/// The scenario as resolved.
pub fn scenario_json(s: &VehicleScenario) -> Value {
    let control = match &s.control {
        ControlSpec::OpenLoop(sch) => json!({
            "kind": "open-loop",
            "segments": sch.segments().iter().map(|g| json!({
                "start": g.start, "f": g.inputs[0].f, "M": v3(&g.inputs[0].moment)
            })).collect::<Vec<_>>(),
        }),
        ControlSpec::Geometric(g) => crate::control::describe::geometric(g),
        ControlSpec::FlexibleCable(c) => crate::control::describe::cable(c),
    };
    json!({
        "path": s.path.display().to_string(),
        "name": s.name,
        "description": s.description,
        "model_source": s.model_source,
        "model": model_json(&s.model),
        "initial": {
            "x": v3(&s.initial.body.x),
            "v": v3(&s.initial.body.v),
            "R": m3(&s.initial.body.r),
            "Omega": v3(&s.initial.body.omega),
            "links": s.initial.links.iter().map(|l| json!({"q": v3(&l.q), "omega": v3(&l.omega)})).collect::<Vec<_>>(),
        },
        "disturbance": {"delta_x": v3(&s.delta_x), "delta_R": v3(&s.delta_r)},
        "control": control,
        "duration": s.duration,
        "control_step": s.control_step,
        "output_step": s.control_step * s.output_every as f64,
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

/// The whole record of one run of `s` on `plant`, of either kind.
pub fn record(s: &dyn Scenario, plant: &str, outcome: &RunOutcome, rows: usize) -> Value {
    json!({
        "slung_version": env!("CARGO_PKG_VERSION"),
        "plant": plant,
        "scenario": s.resolved_json(),
        "steps": outcome.steps,
        "trace_rows": rows,
        "wall_time_s": outcome.wall_seconds,
        "real_time_factor": s.duration() / outcome.wall_seconds.max(1e-12),
    })
}

/// Writes `value` to `path` through a temporary file and a rename.
pub fn write_json_atomic(path: &Path, value: &Value) -> Result<(), HarnessError> {
    let tmp = path.with_extension("json.partial");
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| HarnessError::Other(format!("{}: {e}", path.display())))?;
    std::fs::write(&tmp, text + "\n").map_err(|source| HarnessError::Io {
        path: tmp.clone(),
        what: "cannot write",
        source,
    })?;
    std::fs::rename(&tmp, path).map_err(|source| HarnessError::Io {
        path: path.to_path_buf(),
        what: "cannot move into place",
        source,
    })
}
