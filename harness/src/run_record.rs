//! `run.json`: the scenario as resolved, versions, wall time and step count of one run,
//! for scenarios of every kind (docs/trace-format.md, "run.json").

use std::path::Path;

use serde_json::{json, Value};
use slung_geometry::Vec3;
use slung_models::{Rotors, VehicleModel};

use crate::control::payload_assembly::AssemblyControl;
use crate::replay::scene::PayloadShape;
use crate::run::RunOutcome;
use crate::scenario::{AssemblyScenario, ControlSpec, VehicleScenario};
use crate::{HarnessError, Scenario};
use slung_controllers::{AssemblyPrediction, PayloadFreeAxis};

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

/// A vehicle's rotor data, or null.
fn rotors_json(rotors: Option<&Rotors>) -> Value {
    rotors.map_or(Value::Null, |r| {
        json!({
            "arm_length": r.arm_length,
            "torque_coefficient": r.torque_coefficient,
            "thrust_min": r.thrust_min,
            "thrust_max": r.thrust_max,
        })
    })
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
            "rotors": rotors_json(q.rotors.as_ref()),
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

/// A vehicle scenario as resolved.
pub fn vehicle_json(s: &VehicleScenario) -> Value {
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
    let value = json!({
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
    });
    with_common(
        value,
        s,
        s.analytic.substeps,
        format!("{:?}", s.analytic.solver),
    )
}

/// An assembly scenario as resolved.
pub fn assembly_json(s: &AssemblyScenario) -> Value {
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
    let value = json!({
        "kind": "assembly",
        "model_source": s.model_source,
        "model": {
            "name": m.name,
            "payload": {
                "name": m.payload.name, "mass": m.payload.mass, "inertia": m3(&m.payload.inertia),
                "shape": PayloadShape::from_inertia(m.payload.mass, &m.payload.inertia).to_json(),
            },
            "vehicles": m.carriers.iter().map(|c| json!({
                "name": c.quadrotor.name,
                "mass": c.quadrotor.mass,
                "inertia": m3(&c.quadrotor.inertia),
                "rotors": rotors_json(c.quadrotor.rotors.as_ref()),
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
    });
    with_common(
        value,
        s,
        s.analytic.substeps,
        format!("{:?}", s.analytic.solver),
    )
}

/// `value` (a scenario's own resolved parts) with what every scenario resolves the same
/// way: where it came from, its time grid and its plant options.
fn with_common(mut value: Value, s: &dyn Scenario, substeps: usize, solver: String) -> Value {
    let grid = s.grid();
    let common = json!({
        "path": s.path().display().to_string(),
        "name": s.name(),
        "description": s.description(),
        "duration": s.duration(),
        "control_step": grid.control_step,
        "output_step": grid.control_step * grid.output_every as f64,
        "plant": {
            "analytic": {
                "substeps": substeps,
                "solver": solver.to_lowercase(),
                "integrator": "RKMK4 (Lie-group Runge–Kutta–Munthe-Kaas, order 4)",
            },
            "rapier": serde_json::to_value(s.rapier()).unwrap_or(Value::Null),
        },
    });
    if let (Value::Object(v), Value::Object(c)) = (&mut value, common) {
        v.extend(c);
    }
    value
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

/// Writes `value` to `path` through a temporary file and a rename; on any error the
/// temporary is removed and an earlier file at `path` is untouched.
pub fn write_json_atomic(path: &Path, value: &Value) -> Result<(), HarnessError> {
    let tmp = path.with_extension("json.partial");
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| HarnessError::Other(format!("{}: {e}", path.display())))?;
    let written = std::fs::write(&tmp, text + "\n")
        .map_err(|source| HarnessError::Io {
            path: tmp.clone(),
            what: "cannot write",
            source,
        })
        .and_then(|_| {
            std::fs::rename(&tmp, path).map_err(|source| HarnessError::Io {
                path: path.to_path_buf(),
                what: "cannot move into place",
                source,
            })
        });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
