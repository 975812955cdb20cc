//! Small, rounded summaries of a run for golden snapshots (DESIGN.md §7): a few metrics
//! and a coarse trace sampled every 0.1 s, at a fixed number of significant digits, so
//! that insta's exact text comparison catches any change of behaviour but not noise.
//! One summary for every kind of scenario; what it measures follows the system: the
//! payload's excursion for a vehicle with its cable (Ch. 2–3), the payload errors of
//! §4.5 and the thrust range for an assembly (Ch. 4).

use std::fmt::Write;

use slung_models::System;

use crate::plants::PlantKind;
use crate::recorded_run::{run_recorded, RecordedRun};
use crate::{HarnessError, Scenario};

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

/// The golden summary of `scenario` on `kind` (run for the scenario's whole duration).
pub fn summary(scenario: &dyn Scenario, kind: PlantKind) -> Result<String, HarnessError> {
    let r = run_recorded(scenario, kind)?;
    let system = scenario.system();
    let grid = scenario.grid();
    let output_step = grid.control_step * grid.output_every as f64;
    let mut out = String::new();
    let _ = writeln!(out, "scenario: {}", scenario.name());
    let _ = writeln!(out, "plant: {}", kind.name());
    let vehicles = match system {
        System::Vehicle(_) => String::new(),
        System::Assembly(a) => format!("{} vehicles, ", a.vehicle_count()),
    };
    let _ = writeln!(
        out,
        "model: {} ({vehicles}{} cable links, total mass {} kg)",
        system.name(),
        system.link_count(),
        round(system.total_mass())
    );
    let _ = writeln!(
        out,
        "steps: {} of {} s, output every {} s",
        grid.steps,
        round(grid.control_step),
        round(output_step)
    );
    let last = r.trace.len() - 1;
    let _ = writeln!(out, "final:");
    for b in summarised_bodies(system) {
        let vals: Vec<String> = ["x", "y", "z", "vx", "vy", "vz"]
            .iter()
            .filter_map(|k| r.series(&format!("{b}.{k}")).map(|v| round(v[last])))
            .collect();
        let _ = writeln!(out, "  {b} x,v: {}", vals.join(" "));
    }
    match system {
        System::Vehicle(_) => payload_excursion(&r, system, &mut out),
        System::Assembly(a) => payload_errors(&r, a.vehicle_count(), &mut out),
    }
    let every = ((SAMPLE_INTERVAL / output_step).round() as usize).max(1);
    let series: Vec<(String, Vec<f64>)> = coarse_columns(system)
        .into_iter()
        .filter_map(|c| r.series(&c).map(|v| (c, v)))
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

/// The bodies whose final position and velocity a summary states: the quadrotor and
/// every link of a vehicle's cable; an assembly's payload and its quadrotors.
fn summarised_bodies(system: &System) -> Vec<String> {
    match system {
        System::Vehicle(_) => system.body_names().iter().map(|s| s.to_string()).collect(),
        System::Assembly(a) => std::iter::once(a.payload.name.clone())
            .chain(a.carriers.iter().map(|c| c.quadrotor.name.clone()))
            .collect(),
    }
}

/// The name of the body at the cable's end (the quadrotor itself without a cable).
fn cable_end(system: &System) -> String {
    system
        .body_names()
        .last()
        .map(|s| s.to_string())
        .unwrap_or_default()
}

/// The columns of the coarse trace: the quadrotor's pose, rates and inputs and the
/// cable end's position (Ch. 2–3); the payload's position and e₃ column of R₀, each
/// vehicle's thrust and R e₃ component, and e_q (Ch. 4).
fn coarse_columns(system: &System) -> Vec<String> {
    let mut keep: Vec<String> = vec!["t".into()];
    match system {
        System::Vehicle(m) => {
            let q = &m.quadrotor.name;
            for k in [
                "x", "y", "z", "R13", "R23", "R33", "Wx", "Wy", "Wz", "f", "M1", "M2", "M3",
            ] {
                keep.push(format!("{q}.{k}"));
            }
            if m.link_count() > 0 {
                let p = cable_end(system);
                for k in ["x", "y", "z"] {
                    keep.push(format!("{p}.{k}"));
                }
            }
        }
        System::Assembly(a) => {
            let p = &a.payload.name;
            for k in ["x", "y", "z", "R13", "R23", "R33"] {
                keep.push(format!("{p}.{k}"));
            }
            for c in &a.carriers {
                keep.push(format!("{}.f", c.quadrotor.name));
                keep.push(format!("{}.R33", c.quadrotor.name));
            }
            keep.push("e_q".into());
        }
    }
    keep
}

/// The cable end's height range and largest distance from its start.
fn payload_excursion(r: &RecordedRun, system: &System, out: &mut String) {
    let payload = cable_end(system);
    let (Some(x), Some(y), Some(z)) = (
        r.series(&format!("{payload}.x")),
        r.series(&format!("{payload}.y")),
        r.series(&format!("{payload}.z")),
    ) else {
        return;
    };
    let zmax = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let zmin = z.iter().copied().fold(f64::INFINITY, f64::min);
    let dmax = (0..x.len())
        .map(|k| ((x[k] - x[0]).powi(2) + (y[k] - y[0]).powi(2) + (z[k] - z[0]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let _ = writeln!(
        out,
        "  {payload} z range: {} .. {}, max distance from start {}",
        round(zmin),
        round(zmax),
        round(dmax)
    );
}

/// The §4.5 quantities of a closed-loop assembly run: ‖e_x₀‖ at the end and when it
/// last exceeded 1 cm, Ψ₀, the largest Ψᵢ, e_q, e_ω at the end, and the range of fᵢ.
fn payload_errors(r: &RecordedRun, n: usize, out: &mut String) {
    let (Some(ex), Some(ey), Some(ez)) = (r.series("ex1"), r.series("ex2"), r.series("ex3")) else {
        return;
    };
    let last = ex.len() - 1;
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
    let psi_i = (1..=n)
        .filter_map(|i| r.series(&format!("Psi{i}")).map(|v| v[last]))
        .fold(0.0, f64::max);
    let (mut fmin, mut fmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 1..=n {
        if let Some(f) = r.series(&format!("f{i}")) {
            for v in f {
                fmin = fmin.min(v);
                fmax = fmax.max(v);
            }
        }
    }
    let at_end = |c: &str| r.series(c).map(|v| v[last]).unwrap_or(f64::NAN);
    let _ = writeln!(
        out,
        "  Psi0 {}, max Psi_i {}, e_q {}, e_omega {}",
        round(at_end("Psi0")),
        round(psi_i),
        round(at_end("e_q")),
        round(at_end("e_omega")),
    );
    let _ = writeln!(out, "  f_i range {} .. {} N", round(fmin), round(fmax));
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
