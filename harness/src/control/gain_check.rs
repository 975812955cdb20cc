//! `slung check-gains`: the sufficient stability conditions of the thesis for a
//! scenario's controller, each with its numbers, as one [`GainReport`].
//!
//! [`check_gains`] is the one entry, whichever kind the scenario is
//! ([`crate::scenario::scenario_kind`]): a vehicle's controller is checked by
//! [`vehicle_gain_check`](super::vehicle_gain_check) (Props. 2.2 and 2.3 for the
//! geometric controller of Ch. 2, Prop. 3.2 for the flexible-cable controller of Ch. 3),
//! an assembly's by [`assembly_gain_check`](super::assembly_gain_check) (Prop. 4.2).
//! The conditions the chapters share are here once: the eigenvalues of a linearised
//! closed loop 𝔸 (Props. 3.2 and 4.2), the integral term's bound on the disturbance (eq.
//! `disturbancecond`, Ch. 3, carried to Ch. 4), and the Routh–Hurwitz condition of the
//! linearised attitude loop (the same law in Chs. 3 and 4).

use std::fmt;
use std::path::Path;

use nalgebra::{Complex, DMatrix};
use slung_controllers::stability::Condition;

use super::assembly_gain_check::check_assembly_gains;
use super::vehicle_gain_check::check_vehicle_gains;
use crate::scenario::VehicleScenario;
use crate::scenario::{scenario_kind, AssemblyScenario, ScenarioKind};
use crate::HarnessError;

/// Values that replace the derived domain constants.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DomainOverrides {
    /// ψ₁ of Prop. 2.3.
    pub psi1: Option<f64>,
    /// ψ₂ of Prop. 2.2.
    pub psi2: Option<f64>,
    /// e_x,max of Prop. 2.3, m.
    pub ex_max: Option<f64>,
}

/// A group of conditions with the data they were evaluated for.
#[derive(Clone, Debug)]
pub struct ReportSection {
    /// What is checked.
    pub title: String,
    /// The data, one line each.
    pub notes: Vec<String>,
    /// The conditions.
    pub conditions: Vec<Condition>,
}

/// The whole report.
#[derive(Clone, Debug)]
pub struct GainReport {
    /// The scenario and controller.
    pub header: String,
    /// The groups.
    pub sections: Vec<ReportSection>,
}

impl GainReport {
    /// Every condition.
    pub fn conditions(&self) -> impl Iterator<Item = &Condition> {
        self.sections.iter().flat_map(|s| s.conditions.iter())
    }

    /// True when every condition holds.
    pub fn all_hold(&self) -> bool {
        self.conditions().all(|c| c.holds)
    }
}

impl fmt::Display for GainReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.header)?;
        for s in &self.sections {
            writeln!(f)?;
            writeln!(f, "{}", s.title)?;
            for n in &s.notes {
                writeln!(f, "    {n}")?;
            }
            for c in &s.conditions {
                writeln!(f, "  {c}")?;
            }
        }
        let n = self.conditions().count();
        let ok = self.conditions().filter(|c| c.holds).count();
        writeln!(f)?;
        write!(
            f,
            "{ok} of {n} conditions hold{}",
            if ok == n {
                "."
            } else {
                "; the failing ones are marked FAIL."
            }
        )
    }
}

/// The report for the controller of the scenario at `path`, of either kind. The domain
/// constants `o` are those of Props. 2.2 and 2.3; the Ch. 4 conditions are those of the
/// linearised loop and have none, so an assembly scenario refuses them.
pub fn check_gains(path: &Path, o: &DomainOverrides) -> Result<GainReport, HarnessError> {
    match scenario_kind(path)? {
        ScenarioKind::Assembly => {
            if o.psi1.is_some() || o.psi2.is_some() || o.ex_max.is_some() {
                return Err(HarnessError::Other(
                    "--psi1, --psi2 and --ex-max are for the Ch. 2 geometric controller; an \
                     assembly scenario's check has no domain constants"
                        .into(),
                ));
            }
            check_assembly_gains(&AssemblyScenario::load(path)?)
        }
        ScenarioKind::Vehicle => check_vehicle_gains(&VehicleScenario::load(path)?, o),
    }
}

/// `value relation bound`, with `relation` "<" or ">" (the private constructors of
/// [`Condition`] are for Props. 2.2 and 2.3 only).
pub(crate) fn condition(
    name: impl Into<String>,
    value: f64,
    relation: &'static str,
    bound: f64,
) -> Condition {
    let holds = match relation {
        "<" => value < bound,
        _ => value > bound,
    };
    Condition {
        name: name.into(),
        value,
        relation,
        bound,
        holds,
    }
}

/// The eigenvalues of the closed loop `a`, slowest first (decreasing real part, then
/// imaginary part), the order [`slung_controllers::closed_loop_eigenvalues`] gives them;
/// NaN in place of each when they cannot be computed (a non-finite entry, or no
/// convergence), which fails every condition on them.
pub(crate) fn closed_loop_spectrum(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut ev = slung_controllers::gain_design::eigenvalues(a)
        .unwrap_or_else(|_| vec![Complex::new(f64::NAN, f64::NAN); a.nrows()]);
    ev.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    ev
}

/// Re λ < 0 for every eigenvalue of the linearised closed loop 𝔸 (Props. 3.2 and 4.2),
/// from `ev` sorted as [`closed_loop_spectrum`] sorts them: one condition per conjugate
/// pair (the one with Im λ ≥ 0), repeated eigenvalues once with their multiplicity.
pub(crate) fn eigenvalue_conditions(ev: &[Complex<f64>]) -> Vec<Condition> {
    let mut groups: Vec<(Complex<f64>, usize)> = Vec::new();
    // An eigenvalue that is not a number stays, and fails.
    for l in ev.iter().filter(|l| l.im >= -1e-9 || l.im.is_nan()) {
        match groups.last_mut() {
            Some((p, m))
                if (p.re - l.re).abs() <= 1e-7 * (1.0 + l.re.abs())
                    && (p.im - l.im).abs() <= 1e-7 * (1.0 + l.im.abs()) =>
            {
                *m += 1
            }
            _ => groups.push((*l, 1)),
        }
    }
    groups
        .into_iter()
        .map(|(l, m)| {
            let times = if m > 1 {
                format!(" (×{m})")
            } else {
                String::new()
            };
            let name = if l.im.abs() <= 1e-9 {
                format!("Re λ, λ = {:.6}{times}", l.re)
            } else {
                format!("Re λ, λ = {:.6} ± {:.6}i{times}", l.re, l.im)
            };
            condition(name, l.re, "<", 0.0)
        })
        .collect()
}

/// The condition of the proof with the saturated position integral (eq.
/// `disturbancecond`): the integral's bound k_z σ exceeds the disturbance δ = ‖Δ_x‖_∞.
pub(crate) fn disturbance_condition(delta: f64, k_z: f64, sigma: f64) -> Condition {
    condition("δ = ‖Δ_x‖_∞ < k_z σ", delta, "<", k_z * sigma)
}

/// The attitude loop J ė_Ω = −k_R e_R − k_Ω e_Ω − k_I e_I about one principal axis of
/// inertia J, linearised: J s³ + k_Ω s² + (k_R + k_I) s + k_I c₂ (Chs. 3 and 4 use the
/// same law, Ch. 4 per vehicle).
pub(crate) struct AttitudeLoop {
    /// The principal moment of inertia, kg m².
    pub j: f64,
    /// k_R.
    pub k_r: f64,
    /// k_Ω.
    pub k_omega: f64,
    /// k_I (0 without the integral term).
    pub k_i: f64,
    /// c₂ of the integral term.
    pub c2: f64,
}

impl AttitudeLoop {
    /// Its Routh–Hurwitz condition: with k_I > 0 the coefficients are positive and the
    /// cubic is Hurwitz iff k_Ω(k_R + k_I) > J k_I c₂; without, the loop is
    /// J s² + k_Ω s + k_R, Hurwitz iff k_R k_Ω > 0. The name is `who` (e.g. the vehicle),
    /// the relation, `which` J it is, and with k_I `gains` (the gains the cubic was
    /// evaluated for; the quadratic only asks them to be positive).
    pub fn routh_condition(&self, who: &str, which: &str, gains: &str) -> Condition {
        let j = self.j;
        if self.k_i > 0.0 {
            condition(
                format!("{who}k_Ω(k_R + k_I) > J k_I c₂, {which} J = {j:.4e}{gains}"),
                self.k_omega * (self.k_r + self.k_i),
                ">",
                j * self.k_i * self.c2,
            )
        } else {
            condition(
                format!("{who}k_R k_Ω > 0 (no k_I), {which} J = {j:.4e}"),
                self.k_r * self.k_omega,
                ">",
                0.0,
            )
        }
    }
}
