//! Small, rounded summaries of a run for golden snapshots (DESIGN.md §7): a few metrics
//! and a coarse trace sampled every 0.1 s, at a fixed number of significant digits, so
//! that insta's exact text comparison catches any change of behaviour but not noise.

use std::fmt::Write;

use crate::plants::PlantKind;
use crate::recorded_run::run_recorded;
use crate::scenario::VehicleScenario;
use crate::HarnessError;

/// Significant digits of every number in a summary.
pub const DIGITS: usize = 6;
/// Magnitudes below this print as 0 (round-off around zero is not behaviour).
pub const ZERO_FLOOR: f64 = 1e-9;
/// Sampling interval of the coarse trace, s.
pub const SAMPLE_INTERVAL: f64 = 0.1;

/// `v` with [`DIGITS`] significant digits, or `0` below [`ZERO_FLOOR`].
pub fn round(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < ZERO_FLOOR {
        return "0".into();
    }
    format!("{:.*e}", DIGITS - 1, v)
}

/// A full-rate run of `scenario` on `kind`, in memory: the trace columns and rows.
pub fn run_in_memory(
    scenario: &VehicleScenario,
    kind: PlantKind,
) -> Result<(Vec<String>, Vec<Vec<f64>>), HarnessError> {
    let r = run_recorded(scenario, kind)?;
    Ok((r.trace_columns, r.trace))
}

/// The golden summary of `scenario` on `kind`.
pub fn summary(scenario: &VehicleScenario, kind: PlantKind) -> Result<String, HarnessError> {
    let (cols, rows) = run_in_memory(scenario, kind)?;
    let m = &scenario.model;
    let mut s = String::new();
    let _ = writeln!(s, "scenario: {}", scenario.name);
    let _ = writeln!(s, "plant: {}", kind.name());
    let _ = writeln!(
        s,
        "model: {} ({} cable links, total mass {} kg)",
        m.name,
        m.link_count(),
        round(m.total_mass())
    );
    let _ = writeln!(
        s,
        "steps: {} of {} s, output every {} s",
        scenario.steps,
        round(scenario.control_step),
        round(scenario.control_step * scenario.output_every as f64)
    );
    // Metrics: the final state of every body, and the extremes of the payload.
    let last = &rows[rows.len() - 1];
    let _ = writeln!(s, "final:");
    let q = &m.quadrotor.name;
    let mut bodies = vec![q.clone()];
    bodies.extend(m.cable.iter().map(|l| l.name.clone()));
    let idx = |name: &str| cols.iter().position(|c| c == name);
    for b in &bodies {
        let vals: Vec<String> = ["x", "y", "z", "vx", "vy", "vz"]
            .iter()
            .filter_map(|k| idx(&format!("{b}.{k}")).map(|j| round(last[j])))
            .collect();
        let _ = writeln!(s, "  {b} x,v: {}", vals.join(" "));
    }
    let payload = bodies[bodies.len() - 1].clone();
    if let (Some(jx), Some(jz)) = (idx(&format!("{payload}.x")), idx(&format!("{payload}.z"))) {
        let zmax = rows.iter().map(|r| r[jz]).fold(f64::NEG_INFINITY, f64::max);
        let zmin = rows.iter().map(|r| r[jz]).fold(f64::INFINITY, f64::min);
        let x0 = &rows[0][jx..jx + 3];
        let dmax = rows
            .iter()
            .map(|r| {
                ((r[jx] - x0[0]).powi(2)
                    + (r[jx + 1] - x0[1]).powi(2)
                    + (r[jx + 2] - x0[2]).powi(2))
                .sqrt()
            })
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  {payload} z range: {} .. {}, max distance from start {}",
            round(zmin),
            round(zmax),
            round(dmax)
        );
    }
    // The coarse trace.
    let every = ((SAMPLE_INTERVAL / (scenario.control_step * scenario.output_every as f64)).round()
        as usize)
        .max(1);
    let mut keep: Vec<String> = vec!["t".into()];
    for k in [
        "x", "y", "z", "R13", "R23", "R33", "Wx", "Wy", "Wz", "f", "M1", "M2", "M3",
    ] {
        keep.push(format!("{q}.{k}"));
    }
    if m.link_count() > 0 {
        for k in ["x", "y", "z"] {
            keep.push(format!("{payload}.{k}"));
        }
    }
    let js: Vec<usize> = keep.iter().filter_map(|c| idx(c)).collect();
    let _ = writeln!(s, "trace every {} s:", round(SAMPLE_INTERVAL));
    let _ = writeln!(s, "  {}", keep.join(" "));
    for r in rows.iter().step_by(every) {
        let vals: Vec<String> = js.iter().map(|&j| round(r[j])).collect();
        let _ = writeln!(s, "  {}", vals.join(" "));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::round;

    #[test]
    fn rounding_is_stable_around_zero_and_keeps_six_digits() {
        assert_eq!(round(-1e-17), "0");
        assert_eq!(round(1e-17), "0");
        assert_eq!(round(1.23456789), "1.23457e0");
        assert_eq!(round(-0.000123456789), "-1.23457e-4");
    }
}
