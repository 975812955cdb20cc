//! The outcomes a closed-loop thesis example is judged by — final errors, the settling
//! time, the peak thrust — on the reference and on every engine rung, so that a user sees
//! whether the plants agree on what the thesis claims, not only on the trajectory.

use super::quantities::Sample;

/// Fraction of the largest position error that defines settling.
pub const SETTLING_BAND: f64 = 0.05;

/// What one outcome measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutcomeKind {
    /// A distance, m.
    Length,
    /// Ψ, dimensionless.
    Psi,
    /// A time, s.
    Time,
    /// A thrust, N.
    Force,
}

impl OutcomeKind {
    /// The unit, for reports.
    pub fn unit(self) -> &'static str {
        match self {
            OutcomeKind::Length => "m",
            OutcomeKind::Psi => "–",
            OutcomeKind::Time => "s",
            OutcomeKind::Force => "N",
        }
    }

    /// Below this a difference is round-off (or, for a time, the output step).
    pub fn resolution(self, output_step: f64) -> f64 {
        match self {
            OutcomeKind::Length => 1e-9,
            OutcomeKind::Psi => 1e-12,
            OutcomeKind::Time => output_step,
            OutcomeKind::Force => 1e-9,
        }
    }
}

/// The outcomes of one run, by name; a value is `None` when the run does not define it
/// (no position reference, no cable).
pub fn outcomes(samples: &[Sample], columns: &[String]) -> Vec<(String, OutcomeKind, Option<f64>)> {
    let col = |name: &str| columns.iter().position(|c| c == name);
    let last = samples.last();
    let value = |s: &Sample, j: usize| s.control.get(j).copied().filter(|v| v.is_finite());
    let ex_norm = |s: &Sample| -> Option<f64> {
        let (a, b, c) = (col("ex1")?, col("ex2")?, col("ex3")?);
        Some((value(s, a)?.powi(2) + value(s, b)?.powi(2) + value(s, c)?.powi(2)).sqrt())
    };
    let mut out = Vec::new();
    out.push((
        "final ‖e_x‖".to_string(),
        OutcomeKind::Length,
        last.and_then(ex_norm),
    ));
    out.push((
        "final Ψ".to_string(),
        OutcomeKind::Psi,
        // A vehicle's Ψ, or an assembly's payload Ψ₀.
        last.and_then(|s| value(s, col("Psi").or_else(|| col("Psi0"))?)),
    ));
    out.push((
        "final e_q".to_string(),
        OutcomeKind::Length,
        last.and_then(|s| value(s, col("e_q")?)),
    ));
    // Settling: the last time ‖e_x‖ is above SETTLING_BAND of its largest value.
    let errs: Vec<(f64, f64)> = samples
        .iter()
        .filter_map(|s| ex_norm(s).map(|e| (s.t, e)))
        .collect();
    let peak = errs.iter().map(|p| p.1).fold(0.0, f64::max);
    let settling = if errs.is_empty() || peak == 0.0 {
        None
    } else {
        errs.iter()
            .rposition(|p| p.1 > SETTLING_BAND * peak)
            .map(|k| errs[(k + 1).min(errs.len() - 1)].0)
    };
    out.push((
        format!(
            "settling time of ‖e_x‖ ({} % of its peak)",
            SETTLING_BAND * 100.0
        ),
        OutcomeKind::Time,
        settling,
    ));
    out.push((
        "peak thrust f (any vehicle)".to_string(),
        OutcomeKind::Force,
        samples
            .iter()
            .flat_map(|s| s.inputs.iter().map(|u| u.f))
            .reduce(f64::max),
    ));
    out
}

/// One outcome compared between the plants.
#[derive(Clone, Debug)]
pub struct OutcomeResult {
    /// Its name.
    pub name: String,
    /// Its kind (unit).
    pub kind: OutcomeKind,
    /// On the reference.
    pub reference: f64,
    /// On each engine rung.
    pub rungs: Vec<f64>,
    /// Richardson-extrapolated from the two finest rungs (engine order).
    pub extrapolated: f64,
    /// |extrapolated from the two finest − from the next two|.
    pub uncertainty: f64,
    /// The tolerance on |extrapolated − reference|.
    pub tolerance: f64,
    /// Judged only when the run lies within the comparison horizon.
    pub judged: bool,
    /// Within tolerance (or not judged).
    pub pass: bool,
}

/// Compares the outcomes of the reference and the rungs. `ladder` are the substep
/// counts, `order` the engine's order; `judged` is false when the run is longer than
/// the horizon (beyond it the reference itself is not reproducible).
pub fn compare_outcomes(
    reference: &[(String, OutcomeKind, Option<f64>)],
    rungs: &[Vec<(String, OutcomeKind, Option<f64>)>],
    ladder: &[usize],
    order: f64,
    output_step: f64,
    judged: bool,
) -> Vec<OutcomeResult> {
    let nr = rungs.len();
    let ext = |fine: usize, coarse: usize, xf: f64, xc: f64| {
        let ratio = ladder[fine] as f64 / ladder[coarse] as f64;
        xf + (xf - xc) / (ratio.powf(order) - 1.0)
    };
    let mut out = Vec::new();
    for (q, (name, kind, r)) in reference.iter().enumerate() {
        let Some(r) = *r else { continue };
        let vals: Option<Vec<f64>> = rungs.iter().map(|o| o[q].2).collect();
        let Some(vals) = vals else { continue };
        if nr < 2 {
            continue;
        }
        let e1 = ext(nr - 1, nr - 2, vals[nr - 1], vals[nr - 2]);
        let uncertainty = if nr >= 3 {
            (e1 - ext(nr - 2, nr - 3, vals[nr - 2], vals[nr - 3])).abs()
        } else {
            f64::NAN
        };
        // A time is a threshold crossing, sampled at the output step: it is compared
        // directly, not extrapolated.
        let (extrapolated, uncertainty) = if *kind == OutcomeKind::Time {
            (vals[nr - 1], 0.0)
        } else {
            (e1, uncertainty)
        };
        let res = kind.resolution(output_step);
        let tolerance = if *kind == OutcomeKind::Time {
            2.0 * res
        } else {
            (3.0 * uncertainty).max(10.0 * res)
        };
        let pass = !judged || (extrapolated - r).abs() <= tolerance;
        out.push(OutcomeResult {
            name: name.clone(),
            kind: *kind,
            reference: r,
            rungs: vals,
            extrapolated,
            uncertainty,
            tolerance,
            judged,
            pass,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_plant::Input;

    fn run(errors: &[f64], thrust: &[f64]) -> (Vec<Sample>, Vec<String>) {
        let cols: Vec<String> = ["t", "Psi", "ex1", "ex2", "ex3"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let samples = errors
            .iter()
            .zip(thrust)
            .enumerate()
            .map(|(k, (e, f))| Sample {
                t: 0.1 * k as f64,
                bodies: Vec::new(),
                inputs: vec![Input {
                    f: *f,
                    moment: nalgebra::Vector3::zeros(),
                }],
                control: vec![0.1 * k as f64, 0.01, 0.0, *e, 0.0],
            })
            .collect();
        (samples, cols)
    }

    #[test]
    fn settling_time_is_the_first_sample_after_the_last_exit_from_the_band() {
        // Peak 1.0; the band is 0.05; the last sample above it is at t = 0.3.
        let (s, c) = run(
            &[0.5, 1.0, 0.2, 0.06, 0.04, 0.01],
            &[1.0, 3.0, 2.0, 1.0, 1.0, 1.0],
        );
        let o = outcomes(&s, &c);
        let get = |n: &str| o.iter().find(|x| x.0.starts_with(n)).unwrap().2;
        assert_eq!(get("settling"), Some(0.4));
        assert_eq!(get("final ‖e_x‖"), Some(0.01));
        assert_eq!(get("peak thrust"), Some(3.0));
        assert_eq!(get("final Ψ"), Some(0.01));
        assert_eq!(get("final e_q"), None);
    }

    #[test]
    fn an_outcome_that_does_not_converge_to_the_reference_fails() {
        let r = vec![("final ‖e_x‖".to_string(), OutcomeKind::Length, Some(1.0))];
        // Engine values converging at first order to 1.0 + 1e-3: a modelling difference.
        let rungs: Vec<_> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|k| {
                vec![(
                    "final ‖e_x‖".to_string(),
                    OutcomeKind::Length,
                    Some(1.001 + 1e-2 / k),
                )]
            })
            .collect();
        let res = compare_outcomes(&r, &rungs, &[1, 2, 4, 8], 1.0, 0.01, true);
        assert!(!res[0].pass, "{res:?}");
        assert!((res[0].extrapolated - 1.001).abs() < 1e-12);
        // Converging to the reference itself: passes.
        let rungs: Vec<_> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|k| {
                vec![(
                    "final ‖e_x‖".to_string(),
                    OutcomeKind::Length,
                    Some(1.0 + 1e-2 / k),
                )]
            })
            .collect();
        assert!(compare_outcomes(&r, &rungs, &[1, 2, 4, 8], 1.0, 0.01, true)[0].pass);
        // Beyond the horizon it is reported, not judged.
        let rungs: Vec<_> = [1.0, 2.0]
            .iter()
            .map(|k| {
                vec![(
                    "final ‖e_x‖".to_string(),
                    OutcomeKind::Length,
                    Some(2.0 + 1e-2 / k),
                )]
            })
            .collect();
        assert!(compare_outcomes(&r, &rungs, &[1, 2], 1.0, 0.01, false)[0].pass);
    }
}
