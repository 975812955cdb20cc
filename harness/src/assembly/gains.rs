//! `slung check-gains` for an assembly scenario: the eigenvalues of the linearised closed
//! loop 𝔸 of Prop. 4.2 with the designed gains (`closed_loop_eigenvalues`; every one
//! must have Re λ < 0), the PBH controllability report of (A, B_u), with the integral
//! term the decay rate of the augmented loop and the proof's condition ‖Δ‖_∞ < k_zσ, and
//! the Routh–Hurwitz condition of the linearised attitude loop of each vehicle.

use nalgebra::Complex;
use slung_controllers::stability::Condition;
use slung_controllers::{closed_loop_eigenvalues, controllability, PayloadFreeAxis};

use crate::control::gain_check::{GainReport, ReportSection};
use crate::control::payload_assembly::AssemblyControl;
use crate::scenario::AssemblyScenario;
use crate::HarnessError;

fn condition(name: impl Into<String>, value: f64, relation: &'static str, bound: f64) -> Condition {
    let holds = if relation == "<" {
        value < bound
    } else {
        value > bound
    };
    Condition {
        name: name.into(),
        value,
        relation,
        bound,
        holds,
    }
}

/// One condition per eigenvalue (a conjugate pair once), repeated ones counted.
fn eigen_conditions(ev: &[Complex<f64>]) -> Vec<Condition> {
    let mut groups: Vec<(Complex<f64>, usize)> = Vec::new();
    for l in ev.iter().filter(|l| l.im >= -1e-9) {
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

/// The report for the controller of `s`.
pub fn check_assembly_gains(s: &AssemblyScenario) -> Result<GainReport, HarnessError> {
    let AssemblyControl::PayloadAssembly(c) = &s.control else {
        return Err(HarnessError::scenario(
            &s.path,
            "check-gains needs a [controller]; this scenario is open loop ([input])",
        ));
    };
    let law = &c.law;
    let lin = &law.lin;
    // All eigenvalues, whether or not the loop is Hurwitz (the library form refuses a
    // loop that is not, naming the rightmost eigenvalue).
    let mut ev: Vec<Complex<f64>> = law
        .gains
        .closed_loop(lin)
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect();
    ev.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    let verdict = match closed_loop_eigenvalues(lin, &law.gains) {
        Ok(_) => "Hurwitz".to_string(),
        Err(e) => e,
    };
    let mut sections = vec![ReportSection {
        title: format!(
            "Closed loop 𝔸 of the linearised model (Prop. 4.2, {} vehicles, D = {}, LQR \
             gains): every eigenvalue in the left half plane",
            lin.vehicles(),
            lin.dim()
        ),
        notes: vec![
            format!(
                "dim z₁ = {}, spectral abscissa {:.6} ({verdict})",
                2 * lin.dim(),
                ev.first().map(|l| l.re).unwrap_or(f64::NAN)
            ),
            format!(
                "LQR scales: δx₀ {} m, η₀ {} rad, links {} rad, δẋ₀ {} m/s, η̇₀ {} rad/s, link \
                 rates {} rad/s, δuᵢ {} N",
                c.scales.position,
                c.scales.attitude,
                c.scales.link,
                c.scales.velocity,
                c.scales.angular_velocity,
                c.scales.link_rate,
                c.scales.input
            ),
            format!(
                "equilibrium thrusts fᵢ* = {:?} N{}",
                lin.equilibrium
                    .thrust
                    .iter()
                    .map(|f| (f * 1e4).round() / 1e4)
                    .collect::<Vec<_>>(),
                match lin.free_axis {
                    PayloadFreeAxis::None => String::new(),
                    PayloadFreeAxis::Axis(a) => format!(
                        "; payload rotation about its axis [{:.3}, {:.3}, {:.3}] dropped \
                         (uncontrollable, docs/controllers.md §8.2)",
                        a.x, a.y, a.z
                    ),
                }
            ),
        ],
        conditions: eigen_conditions(&ev),
    }];

    let mut notes = Vec::new();
    match controllability(lin) {
        Ok(p) => {
            notes.push(format!(
                "PBH test of (A, B_u): worst margin σ_min([A − λI, B_u])/‖[A, B_u]‖_F = {:.3e} \
                 (tolerance {:.0e}): {}",
                p.worst_margin(),
                p.tolerance,
                if p.is_controllable() {
                    "controllable".to_string()
                } else {
                    let u = p.uncontrollable();
                    format!(
                        "{} uncontrollable eigenvalue(s), rightmost Re λ = {:.3e}",
                        u.len(),
                        u.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
                    )
                }
            ));
        }
        Err(e) => notes.push(format!("PBH test failed: {e}")),
    }
    sections.push(ReportSection {
        title: "Controllability of the linearised model (report only)".into(),
        notes,
        conditions: vec![],
    });

    if let Some(i) = &law.integral {
        let delta = (0..s.model.vehicle_count())
            .map(|v| s.disturbance.force(v).amax())
            .fold(0.0, f64::max);
        let rate = i.decay_rate(lin, &law.gains);
        sections.push(ReportSection {
            title: "Position integral eᵤ (docs/controllers.md §8.5)".into(),
            notes: vec![format!(
                "k_z = {:.6} 1/s, σ = {} N s, δ = max ‖Δ_xi‖_∞ of the scenario = {delta} N",
                i.k_z, i.sigma
            )],
            conditions: vec![
                condition("δ = ‖Δ_x‖_∞ < k_z σ", delta, "<", i.k_z * i.sigma),
                condition(
                    "decay rate of the linearised loop with the integral, 1/s",
                    rate,
                    ">",
                    0.0,
                ),
            ],
        });
    }

    let at = &law.attitude;
    let mut conds = Vec::new();
    for (v, j) in law.inertia.iter().enumerate() {
        let e = j.symmetric_eigenvalues();
        for (which, jj) in [("smallest", e.min()), ("largest", e.max())] {
            let (kr, kw) = (at.k_r.max(), at.k_omega.max());
            if at.k_i > 0.0 {
                conds.push(condition(
                    format!(
                        "vehicle {}: k_Ω(k_R + k_I) > J k_I c₂, {which} J = {jj:.4e}",
                        v + 1
                    ),
                    kw * (kr + at.k_i),
                    ">",
                    jj * at.k_i * at.c2,
                ));
            } else {
                conds.push(condition(
                    format!(
                        "vehicle {}: k_R k_Ω > 0 (no k_I), {which} J = {jj:.4e}",
                        v + 1
                    ),
                    kr * kw,
                    ">",
                    0.0,
                ));
            }
        }
    }
    sections.push(ReportSection {
        title: "Attitude loop of each vehicle, linearised: J s³ + k_Ω s² + (k_R + k_I) s + k_I c₂ \
                Hurwitz (Routh)"
            .into(),
        notes: vec![format!(
            "k_R = {}, k_Ω = {}, k_I = {}, c₂ = {}",
            at.k_r.max(),
            at.k_omega.max(),
            at.k_i,
            at.c2
        )],
        conditions: conds,
    });
    Ok(GainReport {
        header: format!(
            "{}: payload-assembly controller ({}, Prop. 4.3)",
            s.path.display(),
            law.name
        ),
        sections,
    })
}
