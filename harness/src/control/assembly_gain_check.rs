//! `slung check-gains` for an assembly scenario: the eigenvalues of the linearised closed
//! loop 𝔸 of Prop. 4.2 with the designed gains (`closed_loop_eigenvalues`; every one
//! must have Re λ < 0), the PBH controllability report of (A, B_u), with the integral
//! term the decay rate of the augmented loop and the proof's condition ‖Δ‖_∞ < k_zσ, and
//! the Routh–Hurwitz condition of the linearised attitude loop of each vehicle.
//!
//! The report and the conditions shared with Ch. 3 are in [`gain_check`](super::gain_check).

use slung_controllers::{closed_loop_eigenvalues, controllability, PayloadFreeAxis};

use super::gain_check::{
    closed_loop_spectrum, condition, disturbance_condition, eigenvalue_conditions, AttitudeLoop,
    GainReport, ReportSection,
};
use crate::control::payload_assembly::AssemblyControl;
use crate::scenario::AssemblyScenario;
use crate::HarnessError;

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
    // All eigenvalues, whether or not the loop is Hurwitz: the library form refuses a
    // loop that is not, naming the rightmost eigenvalue (the verdict).
    let (ev, verdict) = match closed_loop_eigenvalues(lin, &law.gains) {
        Ok(ev) => (ev, "Hurwitz".to_string()),
        Err(e) => (closed_loop_spectrum(&law.gains.closed_loop(lin)), e),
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
        conditions: eigenvalue_conditions(&ev),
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
                disturbance_condition(delta, i.k_z, i.sigma),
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
        for (which, j) in [("smallest", e.min()), ("largest", e.max())] {
            let attitude = AttitudeLoop {
                j,
                k_r: at.k_r.max(),
                k_omega: at.k_omega.max(),
                k_i: at.k_i,
                c2: at.c2,
            };
            conds.push(attitude.routh_condition(&format!("vehicle {}: ", v + 1), which, ""));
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
