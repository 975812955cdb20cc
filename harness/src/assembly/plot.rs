//! The panels of thesis Figs. 4.3 and 4.5 (§4.5) from an assembly run directory: payload
//! position x₀ vs x₀d and velocity, Ω₀, Ψ₀, Ψᵢ, ‖e_Ωᵢ‖, fᵢ, and e_q, e_ω of the links.

use crate::plot::figure::{Figure, Panel, Series, Stroke};
use crate::trace_read::Trace;

/// True when `trace` is an assembly trace (more than one vehicle input column `*.f`, or
/// one together with a payload body that has no input).
pub fn is_assembly_trace(trace: &Trace) -> bool {
    let inputs = trace.columns.iter().filter(|c| c.ends_with(".f")).count();
    let bodies = trace.columns.iter().filter(|c| c.ends_with(".R11")).count();
    inputs >= 1 && bodies > inputs
}

fn col(tr: &Trace, name: &str) -> Option<Vec<f64>> {
    let j = tr.column(name)?;
    Some(tr.rows.iter().map(|r| r[j]).collect())
}

fn keep(panels: Vec<Panel>) -> Vec<Panel> {
    panels
        .into_iter()
        .filter(|p| !p.series.is_empty())
        .collect()
}

/// Every figure the columns of `trace` (and `control`, when given) allow.
pub fn figures(trace: &Trace, control: Option<&Trace>) -> Vec<Figure> {
    let t = trace.times();
    let tc = control.map(|c| c.times()).unwrap_or_default();
    // The payload is the first rigid body; vehicles are the bodies with an input.
    let payload = trace
        .columns
        .iter()
        .find_map(|c| c.strip_suffix(".R11").map(str::to_string))
        .unwrap_or_else(|| "payload".into());
    let vehicles: Vec<String> = trace
        .columns
        .iter()
        .filter_map(|c| c.strip_suffix(".f").map(str::to_string))
        .collect();
    let ctrl = |name: &str| control.and_then(|c| col(c, name));
    let solid = |label: &str, y: Option<Vec<f64>>, color: usize| {
        y.map(|y| Series::new(label, &t, &y, Stroke::Solid, color))
    };
    let dashed = |label: &str, y: Option<Vec<f64>>, color: usize| {
        y.map(|y| Series::new(label, &tc, &y, Stroke::Dashed, color))
    };
    let mut out = Vec::new();
    let axes = ["x", "y", "z"];
    let mut fig = |file: &str, title: &str, panels: Vec<Panel>| {
        let panels = keep(panels);
        if !panels.is_empty() {
            out.push(Figure {
                file: file.into(),
                title: title.into(),
                panels,
            });
        }
    };
    fig(
        "payload_x.svg",
        "Payload position x₀ (solid) and x₀d (dashed), thesis frame (e₃ down)",
        (0..3)
            .map(|k| {
                Panel::new(
                    format!("x₀{}", k + 1),
                    "m",
                    [
                        solid(
                            &format!("x₀{}", k + 1),
                            col(trace, &format!("{payload}.{}", axes[k])),
                            2,
                        ),
                        dashed(&format!("x₀d{}", k + 1), ctrl(&format!("x0d{}", k + 1)), 0),
                    ]
                    .into_iter()
                    .flatten()
                    .collect(),
                )
            })
            .collect(),
    );
    let v = ["vx", "vy", "vz"];
    fig(
        "payload_v.svg",
        "Payload velocity v₀",
        vec![Panel::new(
            "v₀",
            "m/s",
            (0..3)
                .filter_map(|k| {
                    solid(
                        &format!("v₀{}", k + 1),
                        col(trace, &format!("{payload}.{}", v[k])),
                        k,
                    )
                })
                .collect(),
        )],
    );
    let w = ["Wx", "Wy", "Wz"];
    fig(
        "payload_Omega.svg",
        "Payload angular velocity Ω₀ (body frame)",
        vec![Panel::new(
            "Ω₀",
            "rad/s",
            (0..3)
                .filter_map(|k| {
                    solid(
                        &format!("Ω₀{}", k + 1),
                        col(trace, &format!("{payload}.{}", w[k])),
                        k,
                    )
                })
                .collect(),
        )],
    );
    let on_tc = |label: &str, name: &str, color: usize| {
        ctrl(name).map(|y| Series::new(label, &tc, &y, Stroke::Solid, color))
    };
    fig(
        "psi0.svg",
        "Payload attitude error Ψ₀",
        vec![Panel::new(
            "Ψ₀",
            "Ψ₀",
            on_tc("Ψ₀", "Psi0", 2).into_iter().collect(),
        )],
    );
    fig(
        "psi_i.svg",
        "Quadrotor attitude errors Ψᵢ",
        vec![Panel::new(
            "Ψᵢ",
            "Ψᵢ",
            (1..=vehicles.len())
                .filter_map(|i| on_tc(&format!("Ψ{i}"), &format!("Psi{i}"), i - 1))
                .collect(),
        )],
    );
    let e_w: Vec<Series> = (1..=vehicles.len())
        .filter_map(|i| {
            let (a, b, c) = (
                ctrl(&format!("eW{i}_1"))?,
                ctrl(&format!("eW{i}_2"))?,
                ctrl(&format!("eW{i}_3"))?,
            );
            let n: Vec<f64> = (0..a.len())
                .map(|k| (a[k] * a[k] + b[k] * b[k] + c[k] * c[k]).sqrt())
                .collect();
            Some(Series::new(
                format!("‖e_Ω{i}‖"),
                &tc,
                &n,
                Stroke::Solid,
                i - 1,
            ))
        })
        .collect();
    fig(
        "e_Omega_i.svg",
        "Quadrotor angular velocity errors ‖e_Ωᵢ‖",
        vec![Panel::new("‖e_Ωᵢ‖", "rad/s", e_w)],
    );
    fig(
        "thrust.svg",
        "Total thrust of each quadrotor fᵢ (as applied)",
        vec![Panel::new(
            "fᵢ",
            "N",
            vehicles
                .iter()
                .enumerate()
                .filter_map(|(i, q)| {
                    solid(&format!("f{}", i + 1), col(trace, &format!("{q}.f")), i)
                })
                .collect(),
        )],
    );
    fig(
        "links.svg",
        "Link direction error e_q = Σ‖q_ij − e₃‖ and angular velocity error e_ω = Σ‖ω_ij‖",
        vec![
            Panel::new("e_q", "e_q", on_tc("e_q", "e_q", 0).into_iter().collect()),
            Panel::new(
                "e_ω",
                "rad/s",
                on_tc("e_ω", "e_omega", 2).into_iter().collect(),
            ),
        ],
    );
    out
}
