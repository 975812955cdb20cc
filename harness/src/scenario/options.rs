//! `[plant.analytic]`, `[plant.rapier]` and `[crossval]`: the same keys for every kind
//! of scenario.

use serde::Deserialize;

/// `[plant.analytic]` as written (the same keys for vehicles and assemblies).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AnalyticSection {
    substeps: Option<usize>,
    solver: Option<String>,
}

impl AnalyticSection {
    /// `substeps` as written.
    pub(crate) fn substeps(&self) -> Option<usize> {
        self.substeps
    }

    /// Writes the given substeps and solver (of the plant's own solver type) into the
    /// plant's defaults, or says which key is wrong.
    pub(crate) fn apply<S>(&self, substeps: &mut usize, solver: &mut S) -> Result<(), String>
    where
        S: std::str::FromStr,
        S::Err: std::fmt::Display,
    {
        if let Some(s) = self.substeps {
            if s == 0 {
                return Err("plant.analytic.substeps must be at least 1".into());
            }
            *substeps = s;
        }
        if let Some(name) = &self.solver {
            *solver = name
                .parse::<S>()
                .map_err(|e| format!("plant.analytic.solver: {e}"))?;
        }
        Ok(())
    }
}

/// Options of the rapier engine plant (`[plant.rapier]`).
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RapierOptions {
    /// Engine steps per control step, ≥ 1 (default 16). rapier is first order: on the
    /// Ch. 3 swing at a 1 ms control step the payload error at 0.5 s is ≈ 6.4 mm at 1
    /// substep, 0.42 mm at 16, and 73 keep it under 0.1 mm over 1 s
    /// (docs/engine-convergence.md). Each substep re-applies thrust and moment along
    /// the current body axes.
    #[serde(default = "default_rapier_substeps")]
    pub substeps: usize,
    /// Perpendicular (and axial) moment of inertia the engine gives a cable link whose
    /// model inertia is zero, kg m² (DESIGN.md §4: a point mass needs a small positive
    /// inertia in any engine). Model the same value in the analytic plant when the two
    /// are compared: on the Ch. 3 swing, leaving it out moves the payload by 1.6e-5 m at
    /// 0.5 s, ±10 % of it by 1.6e-6 m (docs/engine-convergence.md).
    #[serde(default = "default_link_inertia")]
    pub link_inertia: f64,
}

fn default_rapier_substeps() -> usize {
    16
}

fn default_link_inertia() -> f64 {
    1e-7
}

impl Default for RapierOptions {
    fn default() -> Self {
        Self {
            substeps: default_rapier_substeps(),
            link_inertia: default_link_inertia(),
        }
    }
}

/// Options of `slung crossval` (`[crossval]`); every key optional. Tolerances left out
/// are derived (docs/crossval.md).
#[derive(Clone, Debug, Default, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrossvalOptions {
    /// Compare up to this time, s (default: derived from the reference's sensitivity).
    pub horizon: Option<f64>,
    /// Engine substep counts of the convergence ladder (default 1, 2, 4, 8, 16).
    pub ladder: Option<Vec<usize>>,
    /// Tolerance on the extrapolated gap of body positions, m.
    pub position: Option<f64>,
    /// … of attitude and link-direction angles, rad.
    pub angle: Option<f64>,
    /// … of velocities, m/s.
    pub velocity: Option<f64>,
    /// … of body and link angular velocities, rad/s.
    pub rate: Option<f64>,
}

/// `[plant.rapier]` values that the engine can run.
pub(crate) fn check_rapier(rapier: &RapierOptions) -> Result<(), String> {
    if rapier.substeps == 0 {
        return Err("plant.rapier.substeps must be at least 1".into());
    }
    if !(rapier.link_inertia.is_finite() && rapier.link_inertia > 0.0) {
        return Err(format!(
            "plant.rapier.link_inertia must be finite and positive, got {}",
            rapier.link_inertia
        ));
    }
    Ok(())
}

/// `[crossval]` values: positive finite tolerances and horizon, an increasing ladder.
pub(crate) fn check_crossval(cv: &CrossvalOptions) -> Result<(), String> {
    for (key, v) in [
        ("crossval.horizon", cv.horizon),
        ("crossval.position", cv.position),
        ("crossval.angle", cv.angle),
        ("crossval.velocity", cv.velocity),
        ("crossval.rate", cv.rate),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{key} must be finite and positive, got {v}"));
            }
        }
    }
    if let Some(l) = &cv.ladder {
        if l.len() < 2 || l.contains(&0) || l.windows(2).any(|w| w[1] <= w[0]) {
            return Err(format!(
                "crossval.ladder must list at least two increasing substep counts ≥ 1, got {l:?}"
            ));
        }
    }
    Ok(())
}
