//! `slung check-gains` for a vehicle scenario (one quadrotor with its cable): the
//! sufficient stability conditions of Chs. 2 and 3 for its controller, each with its
//! numbers.
//!
//! * **geometric** (Ch. 2): Prop. 2.2 for every attitude phase, Prop. 2.3 for every
//!   position phase (`slung_controllers::stability`). The domain constants the
//!   propositions leave to the user come from one run of the scenario on the analytic
//!   plant (so they describe the flight that is actually flown), each overridable:
//!   - ψ₂ (Prop. 2.2, Ψ < ψ₂ < 2): the conditions only get easier as ψ₂ grows, so the
//!     midpoint (Ψ_start + 2)/2 of the admissible range is used;
//!   - ψ₁ (Prop. 2.3, Ψ(R(0), R_c(0)) < ψ₁ < 1): the conditions get harder as ψ₁ grows,
//!     so ψ₁ = Ψ_start + 0.01; when Ψ_start ≥ 0.99 Prop. 2.4 applies instead, which asks
//!     the same conditions for some ψ₁ < 1, and ψ₁ = 0.01 is used;
//!   - e_x,max = sup ‖e_x‖ over the phase, B₁ = sup ‖−mge₃ + mẍ_d‖ over the phase
//!     (+1e-6 relative, the bound is strict), sup ‖Ω_d‖ from the reference (attitude
//!     mode) or of Ω_c along the run (position mode), B_W B_θ = B_θ (W_x = I) when
//!     adaptive, 0 otherwise (θ̄_x ≡ 0).
//!
//!   Per-axis gains are evaluated twice, with the smallest and with the largest
//!   component (the propositions are stated for scalars).
//! * **flexible-cable** (Ch. 3): the eigenvalues of the closed loop 𝔸 of the linearised
//!   model (each must have Re λ < 0), with the integral term the proof's condition
//!   ‖Δ_x‖_∞ < k_zσ (eq. `disturbancecond`, δ = ‖Δ_x‖_∞ of the scenario) and λ_min(P) > 0,
//!   and the Routh–Hurwitz condition of the linearised attitude loop
//!   J s³ + k_Ω s² + (k_R + k_I) s + k_I c₂ about the extreme principal axes.
//!
//! The report and the conditions shared with Ch. 4 are in
//! [`gain_check`](super::gain_check).

use slung_controllers::gain_design::min_symmetric_eigenvalue;
use slung_controllers::stability::{prop_2_2, prop_2_3, AttitudeModeData, PositionModeData};
use slung_controllers::{FlightMode, Gain};
use slung_models::GRAVITY;

use super::cable::CableSpec;
use super::gain_check::{
    closed_loop_spectrum, condition, disturbance_condition, eigenvalue_conditions, AttitudeLoop,
    DomainOverrides, GainReport, ReportSection,
};
use super::geometric::GeometricSpec;
use crate::plants::PlantKind;
use crate::recorded_run::run_recorded;
use crate::scenario::{ControlSpec, VehicleScenario};
use crate::HarnessError;

/// The report for `scenario`'s controller.
pub fn check_vehicle_gains(
    scenario: &VehicleScenario,
    o: &DomainOverrides,
) -> Result<GainReport, HarnessError> {
    let err = |m: String| HarnessError::scenario(&scenario.path, m);
    for (key, v) in [
        ("--psi1", o.psi1),
        ("--psi2", o.psi2),
        ("--ex-max", o.ex_max),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(HarnessError::Other(format!(
                    "{key} must be finite and positive, got {v}"
                )));
            }
        }
    }
    match &scenario.control {
        ControlSpec::OpenLoop(_) => Err(err(
            "check-gains needs a [controller]; this scenario is open loop ([input])".into(),
        )),
        ControlSpec::Geometric(g) => geometric(scenario, g, o),
        ControlSpec::FlexibleCable(c) => Ok(cable(scenario, c)),
    }
}

/// (label, scalar gains) sets: one for scalar gains, smallest and largest otherwise.
fn gain_sets(gains: &[Gain]) -> Vec<(&'static str, Vec<f64>)> {
    if gains.iter().all(|g| g.as_scalar().is_some()) {
        vec![("", gains.iter().map(|g| g.0.x).collect())]
    } else {
        vec![
            (
                " (smallest per-axis gains)",
                gains.iter().map(Gain::min).collect(),
            ),
            (
                " (largest per-axis gains)",
                gains.iter().map(Gain::max).collect(),
            ),
        ]
    }
}

struct PhaseStats {
    start: f64,
    end: f64,
    psi_start: f64,
    omega_max: f64,
    ex_max: f64,
    b1: f64,
}

fn geometric(
    scenario: &VehicleScenario,
    g: &GeometricSpec,
    o: &DomainOverrides,
) -> Result<GainReport, HarnessError> {
    let err = |m: String| HarnessError::scenario(&scenario.path, m);
    let law = &g.law;
    let (c1, c2) = match (g.c1, g.c2) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            return Err(err(
                "check-gains needs controller.c1 and controller.c2 (the constants of the \
                 Lyapunov functions of Props. 2.2 and 2.3; §2.5 prints c1 = c2 = 0.1)"
                    .into(),
            ))
        }
    };
    // Every control step, so that the phase windows and suprema are exact on the grid.
    let mut full = scenario.clone();
    full.output_every = 1;
    let run = run_recorded(&full, PlantKind::Analytic)?;
    let col = |n: &str| {
        run.control_series(n)
            .ok_or_else(|| HarnessError::Other(format!("no column {n} in the diagnostics")))
    };
    let (t, mode, psi) = (run.times(), col("mode")?, col("Psi")?);
    let wd: Vec<f64> = {
        let (a, b, c) = (col("Wd1")?, col("Wd2")?, col("Wd3")?);
        (0..t.len())
            .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
            .collect()
    };
    let ex: Vec<f64> = {
        let (a, b, c) = (col("ex1")?, col("ex2")?, col("ex3")?);
        (0..t.len())
            .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
            .collect()
    };
    let phases = law.plan.phases();
    let mut sections = Vec::new();
    let sets = gain_sets(&[
        law.position.k_x,
        law.position.k_v,
        law.attitude.k_r,
        law.attitude.k_omega,
    ]);
    for (i, phase) in phases.iter().enumerate() {
        let idx: Vec<usize> = (0..t.len()).filter(|&k| mode[k] as usize == i).collect();
        let (Some(&first), Some(&last)) = (idx.first(), idx.last()) else {
            sections.push(ReportSection {
                title: format!("Phase {}: never active in the run; not checked", i + 1),
                notes: vec![],
                conditions: vec![],
            });
            continue;
        };
        let mut st = PhaseStats {
            start: t[first],
            end: t[last],
            psi_start: psi[first],
            omega_max: idx.iter().map(|&k| wd[k]).fold(0.0, f64::max),
            ex_max: idx
                .iter()
                .map(|&k| ex[k])
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max),
            b1: 0.0,
        };
        match &phase.mode {
            FlightMode::Attitude { reference, .. } => {
                st.omega_max = idx
                    .iter()
                    .map(|&k| reference.sample(t[k]).omega.norm())
                    .fold(0.0, f64::max);
                let psi2 = o.psi2.unwrap_or((st.psi_start + 2.0) / 2.0);
                for (label, k) in &sets {
                    let data = AttitudeModeData {
                        inertia: law.inertia,
                        k_r: k[2],
                        k_omega: k[3],
                        c2,
                        omega_d_max: st.omega_max,
                        psi2,
                    };
                    let mut conditions = vec![condition(
                        "Ψ at the phase start < ψ₂ (domain D₂)",
                        st.psi_start,
                        "<",
                        psi2,
                    )];
                    conditions.extend(prop_2_2(&data));
                    sections.push(ReportSection {
                        title: format!(
                            "Phase {} (attitude mode, t = {:.4} … {:.4} s): Prop. 2.2{label}",
                            i + 1,
                            st.start,
                            st.end
                        ),
                        notes: vec![
                            format!(
                                "k_R = {}, k_Ω = {}, c₂ = {c2}, λ(J) = {}",
                                k[2],
                                k[3],
                                eigen_list(&law.inertia)
                            ),
                            format!(
                                "sup‖Ω_d‖ = {:.6} rad/s over the phase (reference), B₂ = {:.6}",
                                st.omega_max,
                                data.b2()
                            ),
                            format!(
                                "ψ₂ = {psi2:.6}{} (Ψ at the phase start = {:.6})",
                                if o.psi2.is_some() {
                                    " (--psi2)"
                                } else {
                                    " = (Ψ_start + 2)/2"
                                },
                                st.psi_start
                            ),
                        ],
                        conditions,
                    });
                }
            }
            FlightMode::Position { reference, .. } => {
                let m = law.mass;
                st.b1 = idx
                    .iter()
                    .map(|&k| {
                        let a = reference.sample(t[k]).a;
                        (a * m - slung_geometry::Vec3::z() * (m * GRAVITY)).norm()
                    })
                    .fold(0.0, f64::max)
                    * (1.0 + 1e-6);
                let (psi1, how) = match o.psi1 {
                    Some(p) => (p, "--psi1".to_string()),
                    None if st.psi_start < 0.99 => {
                        (st.psi_start + 0.01, "Ψ_start + 0.01".to_string())
                    }
                    None => (
                        0.01,
                        "Ψ_start ≥ 1: Prop. 2.4 (the conditions of Prop. 2.3 for some ψ₁ < 1)"
                            .to_string(),
                    ),
                };
                let ex_max = o.ex_max.unwrap_or(st.ex_max);
                let bw_btheta = law.adaptive.map(|a| a.x.bound).unwrap_or(0.0);
                for (label, k) in &sets {
                    let data = PositionModeData {
                        attitude: AttitudeModeData {
                            inertia: law.inertia,
                            k_r: k[2],
                            k_omega: k[3],
                            c2,
                            omega_d_max: st.omega_max,
                            psi2: psi1,
                        },
                        mass: m,
                        k_x: k[0],
                        k_v: k[1],
                        c1,
                        psi1,
                        b1: st.b1,
                        bw_btheta,
                        ex_max,
                    };
                    let mut conditions = Vec::new();
                    if o.psi1.is_some() || st.psi_start < 0.99 {
                        conditions.push(condition(
                            "Ψ(R, R_c) at the phase start < ψ₁ (eq. Psi0)",
                            st.psi_start,
                            "<",
                            psi1,
                        ));
                    }
                    conditions.extend(prop_2_3(&data));
                    sections.push(ReportSection {
                        title: format!(
                            "Phase {} (position mode, t = {:.4} … {:.4} s): Prop. 2.3{label}",
                            i + 1,
                            st.start,
                            st.end
                        ),
                        notes: vec![
                            format!(
                                "m = {m:.6} kg, k_x = {}, k_v = {}, k_R = {}, k_Ω = {}, c₁ = {c1}, c₂ = {c2}",
                                k[0], k[1], k[2], k[3]
                            ),
                            format!(
                                "ψ₁ = {psi1:.6} ({how}; Ψ at the phase start = {:.6}), α = {:.6}",
                                st.psi_start,
                                data.alpha()
                            ),
                            format!(
                                "e_x,max = {ex_max:.6} m{}, B₁ = {:.6} N, B_W B_θ = {bw_btheta}, \
                                 sup‖Ω_c‖ = {:.6} rad/s (B₂ = {:.6})",
                                if o.ex_max.is_some() { " (--ex-max)" } else { " (sup over the phase)" },
                                st.b1,
                                st.omega_max,
                                data.attitude.b2()
                            ),
                        ],
                        conditions,
                    });
                }
            }
        }
    }
    Ok(GainReport {
        header: format!(
            "{}: geometric controller ({}), {} phase(s); domain constants from a {} s run on \
             the analytic plant",
            scenario.path.display(),
            law.name,
            phases.len(),
            scenario.duration
        ),
        sections,
    })
}

fn eigen_list(j: &slung_geometry::Mat3) -> String {
    let mut e: Vec<f64> = j.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    format!("[{:.6e}, {:.6e}, {:.6e}] kg m²", e[0], e[1], e[2])
}

fn cable(scenario: &VehicleScenario, c: &CableSpec) -> GainReport {
    let law = &c.law;
    let a = law.gains.closed_loop(&law.lin);
    let eig = closed_loop_spectrum(&a);
    let mut sections = vec![ReportSection {
        title: format!(
            "Closed loop 𝔸 of the linearised model (Prop. 3.2, {} links, {} gains): every \
             eigenvalue in the left half plane",
            law.lin.n, c.gains
        ),
        notes: vec![
            format!(
                "dim z₁ = {}, spectral abscissa {:.6}",
                a.nrows(),
                eig.first().map(|l| l.re).unwrap_or(f64::NAN)
            ),
            format!(
                "K_x δx block diag = [{:.4}, {:.4}, {:.4}], K_ẋ δẋ block diag = [{:.4}, {:.4}, {:.4}]",
                law.gains.kx[(0, 0)],
                law.gains.kx[(1, 1)],
                law.gains.kx[(2, 2)],
                law.gains.kxdot[(0, 0)],
                law.gains.kxdot[(1, 1)],
                law.gains.kxdot[(2, 2)]
            ),
        ],
        conditions: eigenvalue_conditions(&eig),
    }];
    if let Some(i) = &law.integral {
        let kz = i.k_z[(0, 0)];
        let delta = scenario.delta_x.amax();
        sections.push(ReportSection {
            title: "Position integral e_𝐱 (eqs. exterm, disturbancecond)".into(),
            notes: vec![format!(
                "k_z = {kz}, σ = {}, δ = ‖Δ_x‖_∞ of the scenario = {delta}",
                i.sigma
            )],
            conditions: vec![
                disturbance_condition(delta, kz, i.sigma),
                condition(
                    "λ_min(P) of 𝔸ᵀP + P𝔸 = −Q",
                    min_symmetric_eigenvalue(&i.p),
                    ">",
                    0.0,
                ),
            ],
        });
    }
    let at = &law.attitude;
    let e = law.inertia.symmetric_eigenvalues();
    let mut conds = Vec::new();
    for (which, j) in [("smallest", e.min()), ("largest", e.max())] {
        for (k_r, k_omega) in [
            (at.k_r.min(), at.k_omega.min()),
            (at.k_r.max(), at.k_omega.max()),
        ] {
            let attitude = AttitudeLoop {
                j,
                k_r,
                k_omega,
                k_i: at.k_i,
                c2: at.c2,
            };
            let gains = format!(", k_R = {k_r}, k_Ω = {k_omega}");
            conds.push(attitude.routh_condition("", which, &gains));
        }
    }
    conds.dedup_by(|a, b| a.name == b.name);
    sections.push(ReportSection {
        title: "Attitude loop J ė_Ω = −k_R e_R − k_Ω e_Ω − k_I e_I, linearised: \
                J s³ + k_Ω s² + (k_R + k_I) s + k_I c₂ Hurwitz (Routh)"
            .into(),
        notes: vec![format!(
            "k_R = {:?}, k_Ω = {:?}, k_I = {}, c₂ = {}",
            at.k_r.0.as_slice(),
            at.k_omega.0.as_slice(),
            at.k_i,
            at.c2
        )],
        conditions: conds,
    });
    GainReport {
        header: format!(
            "{}: flexible-cable controller ({})",
            scenario.path.display(),
            law.name
        ),
        sections,
    }
}
