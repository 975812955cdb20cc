//! The figures of a vehicle run (one quadrotor with its cable), after the thesis' figure
//! panels (Figs. 2.5–2.6, 3.3–3.4, 5.x): Ψ, e_R, e_Ω, Ω vs Ω_d, x vs x_d, v, rotor
//! thrusts, the control force u, e_q and e_ω, link deflections, R vs R_c, the adaptive
//! estimates / integrals, and the input. Figures whose columns are absent (an open-loop
//! run has no control.csv) are left out.

use super::columns::{bodies, first_rigid_body, Columns};
use super::figure::{Figure, Panel, Series, Stroke};
use crate::trace_read::Trace;

const AXES: [&str; 3] = ["1", "2", "3"];

/// A figure of one panel, captioned by the figure's title.
fn single(
    file: &str,
    title: &str,
    y_label: &str,
    series: impl IntoIterator<Item = Series>,
) -> Option<Figure> {
    Figure::new(file, title, [Panel::new(title, y_label, series)])
}

/// Every figure the columns of `trace` (and `control`, when given) allow.
pub fn figures(trace: &Trace, control: Option<&Trace>) -> Vec<Figure> {
    let q = first_rigid_body(trace, "quadrotor");
    let links: Vec<String> = bodies(trace, ".qx").collect();
    let c = Columns::new(trace, control);
    let mut out = Vec::new();
    // The components k = 1, 2, 3 of a vector of control.csv, columns `{name}k`.
    let components = |label: &str, name: &str| -> Vec<Series> {
        (0..3)
            .filter_map(|k| {
                c.controller(
                    format!("{label}{}", AXES[k]),
                    &format!("{name}{}", AXES[k]),
                    Stroke::Solid,
                    k,
                )
            })
            .collect()
    };
    // Component k of a desired value of control.csv, dashed over the actual one.
    let desired = |label: &str, name: &str, k: usize| {
        c.controller(
            format!("{label}{}", AXES[k]),
            &format!("{name}{}", AXES[k]),
            Stroke::Dashed,
            5,
        )
    };
    out.push(single(
        "psi.svg",
        "Attitude error function Ψ",
        "Ψ",
        c.controller("Ψ", "Psi", Stroke::Solid, 2),
    ));
    out.push(single(
        "e_R.svg",
        "Attitude error e_R",
        "e_R (rad)",
        components("e_R", "eR"),
    ));
    out.push(single(
        "e_Omega.svg",
        "Angular velocity error e_Ω",
        "e_Ω (rad/s)",
        components("e_Ω", "eW"),
    ));
    let w = ["Wx", "Wy", "Wz"];
    out.push(Figure::new(
        "Omega.svg",
        "Angular velocity Ω (solid) and Ω_d (dashed; Ω_c in position mode), rad/s",
        (0..3).map(|k| {
            Panel::new(
                format!("Ω{}", AXES[k]),
                "rad/s",
                vec![
                    c.actual(format!("Ω{}", AXES[k]), &format!("{q}.{}", w[k]), k),
                    desired("Ω_d", "Wc", k),
                ]
                .into_iter()
                .flatten(),
            )
        }),
    ));
    let xyz = ["x", "y", "z"];
    let payload = links.last().cloned();
    out.push(Figure::new(
        "x.svg",
        "Position x (solid), x_d (dashed) and the payload (thesis frame, e₃ down)",
        (0..3).map(|k| {
            let mut s = vec![
                c.actual(format!("x{}", AXES[k]), &format!("{q}.{}", xyz[k]), 0),
                desired("x_d", "xd", k),
            ];
            if let Some(p) = &payload {
                s.push(c.actual(format!("{p} {}", xyz[k]), &format!("{p}.{}", xyz[k]), 2));
            }
            Panel::new(format!("x{}", AXES[k]), "m", s.into_iter().flatten())
        }),
    ));
    let v = ["vx", "vy", "vz"];
    out.push(Figure::new(
        "v.svg",
        "Velocity v (solid) and ẋ_d (dashed)",
        (0..3).map(|k| {
            Panel::new(
                format!("v{}", AXES[k]),
                "m/s",
                vec![
                    c.actual(format!("v{}", AXES[k]), &format!("{q}.{}", v[k]), 0),
                    desired("ẋ_d", "vd", k),
                ]
                .into_iter()
                .flatten(),
            )
        }),
    ));
    out.push(single(
        "rotors.svg",
        "Thrust of each rotor f_i",
        "N",
        (1..=4).filter_map(|i| {
            c.controller(format!("f{i}"), &format!("rotor{i}"), Stroke::Solid, i - 1)
        }),
    ));
    out.push(single(
        "u.svg",
        "Control force u = −f R e₃ (inertial)",
        "N",
        components("u", "u"),
    ));
    out.push(Figure::new(
        "input.svg",
        "Input held over each step: f and M",
        vec![
            Panel::new("f", "N", c.actual("f", &format!("{q}.f"), 0)),
            Panel::new(
                "M",
                "N m",
                (0..3).filter_map(|k| {
                    c.actual(format!("M{}", AXES[k]), &format!("{q}.M{}", AXES[k]), k)
                }),
            ),
        ],
    ));
    if !links.is_empty() {
        let t = &c.t;
        let n = t.len();
        let mut e_q = vec![0.0; n];
        let mut e_w = vec![0.0; n];
        let mut defl = Vec::new();
        for l in &links {
            let get = |s: &str| c.trace(&format!("{l}.{s}"));
            if let (Some(qx), Some(qy), Some(qz), Some(wx), Some(wy), Some(wz)) = (
                get("qx"),
                get("qy"),
                get("qz"),
                get("wx"),
                get("wy"),
                get("wz"),
            ) {
                let mut d = vec![0.0; n];
                for k in 0..n {
                    e_q[k] += (qx[k].powi(2) + qy[k].powi(2) + (qz[k] - 1.0).powi(2)).sqrt();
                    e_w[k] += (wx[k].powi(2) + wy[k].powi(2) + wz[k].powi(2)).sqrt();
                    d[k] = qz[k].clamp(-1.0, 1.0).acos().to_degrees();
                }
                defl.push((l.clone(), d));
            }
        }
        out.push(Figure::new(
            "links.svg",
            "Link errors e_q = Σ‖q_i − e₃‖ and e_ω = Σ‖ω_i‖",
            vec![
                Panel::new(
                    "e_q",
                    "e_q",
                    vec![Series::new("e_q", t, &e_q, Stroke::Solid, 0)],
                ),
                Panel::new(
                    "e_ω",
                    "rad/s",
                    vec![Series::new("e_ω", t, &e_w, Stroke::Solid, 2)],
                ),
            ],
        ));
        out.push(single(
            "deflection.svg",
            "Link deflection from the vertical, acos(q_i · e₃)",
            "deg",
            defl.iter()
                .enumerate()
                .map(|(i, (l, d))| Series::new(l.as_str(), t, d, Stroke::Solid, i)),
        ));
    }
    out.push(Figure::new(
        "attitude.svg",
        "Attitude R (solid) and R_c / R_d (dashed), row by row",
        (1..=3).map(|i| {
            let mut s = Vec::new();
            for j in 1..=3 {
                s.push(c.actual(format!("R{i}{j}"), &format!("{q}.R{i}{j}"), j - 1));
                s.push(c.controller(
                    format!("Rc{i}{j}"),
                    &format!("Rc{i}{j}"),
                    Stroke::Dashed,
                    j - 1,
                ));
            }
            Panel::new(format!("row {i}"), "", s.into_iter().flatten())
        }),
    ));
    out.push(Figure::new(
        "estimates.svg",
        "Controller state: adaptive estimates θ̄_x, θ̄_R or integrals e_𝐱 (δx block), e_I",
        vec![
            Panel::new("θ̄_x", "N", components("θ̄_x", "theta_x")),
            Panel::new("θ̄_R", "N m", components("θ̄_R", "theta_R")),
            Panel::new("e_𝐱 (δx block)", "", components("e_𝐱", "ez")),
            Panel::new("e_I", "", components("e_I", "eI")),
        ],
    ));
    out.into_iter().flatten().collect()
}
