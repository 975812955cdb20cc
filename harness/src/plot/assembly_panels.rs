//! The panels of thesis Figs. 4.3 and 4.5 (§4.5) of an assembly run: payload
//! position x₀ vs x₀d and velocity, Ω₀, Ψ₀, Ψᵢ, ‖e_Ωᵢ‖, fᵢ, and e_q, e_ω of the links.

use super::columns::{bodies, first_rigid_body, Columns};
use super::figure::{Figure, Panel, Series, Stroke};
use crate::trace_read::Trace;

/// Every figure the columns of `trace` (and `control`, when given) allow.
pub fn figures(trace: &Trace, control: Option<&Trace>) -> Vec<Figure> {
    // The payload is the first rigid body; vehicles are the bodies with an input.
    let payload = first_rigid_body(trace, "payload");
    let vehicles: Vec<String> = bodies(trace, ".f").collect();
    let c = Columns::new(trace, control);
    let axes = ["x", "y", "z"];
    let v = ["vx", "vy", "vz"];
    let w = ["Wx", "Wy", "Wz"];
    // The components k = 1, 2, 3 of a vector of the payload, columns `payload.{columns[k]}`.
    let payload_components = |label: &str, columns: [&str; 3]| -> Vec<Series> {
        (0..3)
            .filter_map(|k| {
                c.actual(
                    format!("{label}{}", k + 1),
                    &format!("{payload}.{}", columns[k]),
                    k,
                )
            })
            .collect()
    };
    // ‖e_Ωᵢ‖ of each vehicle, from the three components in control.csv.
    let e_omega = (1..=vehicles.len()).filter_map(|i| {
        let (a, b, e) = (
            c.control(&format!("eW{i}_1"))?,
            c.control(&format!("eW{i}_2"))?,
            c.control(&format!("eW{i}_3"))?,
        );
        let n: Vec<f64> = (0..a.len())
            .map(|k| (a[k] * a[k] + b[k] * b[k] + e[k] * e[k]).sqrt())
            .collect();
        Some(Series::new(
            format!("‖e_Ω{i}‖"),
            &c.tc,
            &n,
            Stroke::Solid,
            i - 1,
        ))
    });
    [
        Figure::new(
            "payload_x.svg",
            "Payload position x₀ (solid) and x₀d (dashed), thesis frame (e₃ down)",
            (0..3).map(|k| {
                Panel::new(
                    format!("x₀{}", k + 1),
                    "m",
                    [
                        c.actual(format!("x₀{}", k + 1), &format!("{payload}.{}", axes[k]), 2),
                        c.controller(
                            format!("x₀d{}", k + 1),
                            &format!("x0d{}", k + 1),
                            Stroke::Dashed,
                            0,
                        ),
                    ]
                    .into_iter()
                    .flatten(),
                )
            }),
        ),
        Figure::new(
            "payload_v.svg",
            "Payload velocity v₀",
            [Panel::new("v₀", "m/s", payload_components("v₀", v))],
        ),
        Figure::new(
            "payload_Omega.svg",
            "Payload angular velocity Ω₀ (body frame)",
            [Panel::new("Ω₀", "rad/s", payload_components("Ω₀", w))],
        ),
        Figure::new(
            "psi0.svg",
            "Payload attitude error Ψ₀",
            [Panel::new(
                "Ψ₀",
                "Ψ₀",
                c.controller("Ψ₀", "Psi0", Stroke::Solid, 2),
            )],
        ),
        Figure::new(
            "psi_i.svg",
            "Quadrotor attitude errors Ψᵢ",
            [Panel::new(
                "Ψᵢ",
                "Ψᵢ",
                (1..=vehicles.len()).filter_map(|i| {
                    c.controller(format!("Ψ{i}"), &format!("Psi{i}"), Stroke::Solid, i - 1)
                }),
            )],
        ),
        Figure::new(
            "e_Omega_i.svg",
            "Quadrotor angular velocity errors ‖e_Ωᵢ‖",
            [Panel::new("‖e_Ωᵢ‖", "rad/s", e_omega)],
        ),
        Figure::new(
            "thrust.svg",
            "Total thrust of each quadrotor fᵢ (as applied)",
            [Panel::new(
                "fᵢ",
                "N",
                vehicles
                    .iter()
                    .enumerate()
                    .filter_map(|(i, q)| c.actual(format!("f{}", i + 1), &format!("{q}.f"), i)),
            )],
        ),
        Figure::new(
            "links.svg",
            "Link direction error e_q = Σ‖q_ij − e₃‖ and angular velocity error e_ω = Σ‖ω_ij‖",
            [
                Panel::new("e_q", "e_q", c.controller("e_q", "e_q", Stroke::Solid, 0)),
                Panel::new(
                    "e_ω",
                    "rad/s",
                    c.controller("e_ω", "e_omega", Stroke::Solid, 2),
                ),
            ],
        ),
    ]
    .into_iter()
    .flatten()
    .collect()
}
