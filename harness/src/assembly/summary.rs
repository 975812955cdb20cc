//! Golden summaries of assembly runs (DESIGN.md §7), next to [`crate::summary`]: a few
//! metrics and a coarse trace every 0.1 s at six significant digits.

use std::fmt::Write;

use super::scenario::AssemblyScenario;
use crate::plants::PlantKind;
use crate::recorded_run::run_recorded;
use crate::summary::{round, SAMPLE_INTERVAL};
use crate::HarnessError;

/// The golden summary of `s` on `kind` (run for the scenario's whole duration).
pub fn summary(s: &AssemblyScenario, kind: PlantKind) -> Result<String, HarnessError> {
    let r = run_recorded(s, kind)?;
    let m = &s.model;
    let mut out = String::new();
    let _ = writeln!(out, "scenario: {}", s.name);
    let _ = writeln!(out, "plant: {}", kind.name());
    let _ = writeln!(
        out,
        "model: {} ({} vehicles, {} cable links, total mass {} kg)",
        m.name,
        m.vehicle_count(),
        m.link_count(),
        round(m.total_mass())
    );
    let _ = writeln!(
        out,
        "steps: {} of {} s, output every {} s",
        s.steps,
        round(s.control_step),
        round(s.output_step())
    );
    let col = |name: &str| r.series(name);
    let last = r.trace.len() - 1;
    let p = &m.payload.name;
    let _ = writeln!(out, "final:");
    let mut bodies = vec![p.clone()];
    bodies.extend(m.carriers.iter().map(|c| c.quadrotor.name.clone()));
    for b in &bodies {
        let vals: Vec<String> = ["x", "y", "z", "vx", "vy", "vz"]
            .iter()
            .filter_map(|k| col(&format!("{b}.{k}")).map(|v| round(v[last])))
            .collect();
        let _ = writeln!(out, "  {b} x,v: {}", vals.join(" "));
    }
    if let (Some(ex), Some(ey), Some(ez)) = (col("ex1"), col("ex2"), col("ex3")) {
        let e: Vec<f64> = (0..ex.len())
            .map(|k| (ex[k] * ex[k] + ey[k] * ey[k] + ez[k] * ez[k]).sqrt())
            .collect();
        let t = r.times();
        let settle = (0..e.len())
            .rev()
            .find(|&k| e[k] > 0.01)
            .map(|k| t[(k + 1).min(last)])
            .unwrap_or(0.0);
        let _ = writeln!(
            out,
            "  |e_x0| {}, last above 1 cm at {} s",
            round(e[last]),
            round(settle)
        );
        let n = m.vehicle_count();
        let psi_i = (1..=n)
            .filter_map(|i| col(&format!("Psi{i}")).map(|v| v[last]))
            .fold(0.0, f64::max);
        let (mut fmin, mut fmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 1..=n {
            if let Some(f) = col(&format!("f{i}")) {
                for v in f {
                    fmin = fmin.min(v);
                    fmax = fmax.max(v);
                }
            }
        }
        let _ = writeln!(
            out,
            "  Psi0 {}, max Psi_i {}, e_q {}, e_omega {}",
            round(col("Psi0").map(|v| v[last]).unwrap_or(f64::NAN)),
            round(psi_i),
            round(col("e_q").map(|v| v[last]).unwrap_or(f64::NAN)),
            round(col("e_omega").map(|v| v[last]).unwrap_or(f64::NAN)),
        );
        let _ = writeln!(out, "  f_i range {} .. {} N", round(fmin), round(fmax));
    }
    let every = ((SAMPLE_INTERVAL / s.output_step()).round() as usize).max(1);
    let mut keep: Vec<String> = vec!["t".into()];
    for k in ["x", "y", "z", "R13", "R23", "R33"] {
        keep.push(format!("{p}.{k}"));
    }
    for c in &m.carriers {
        keep.push(format!("{}.f", c.quadrotor.name));
        keep.push(format!("{}.R33", c.quadrotor.name));
    }
    keep.push("e_q".into());
    let series: Vec<(String, Vec<f64>)> = keep
        .iter()
        .filter_map(|c| col(c).map(|v| (c.clone(), v)))
        .collect();
    let _ = writeln!(out, "trace every {} s:", round(SAMPLE_INTERVAL));
    let names: Vec<&str> = series.iter().map(|(n, _)| n.as_str()).collect();
    let _ = writeln!(out, "  {}", names.join(" "));
    for k in (0..r.trace.len()).step_by(every) {
        let vals: Vec<String> = series.iter().map(|(_, v)| round(v[k])).collect();
        let _ = writeln!(out, "  {}", vals.join(" "));
    }
    Ok(out)
}
