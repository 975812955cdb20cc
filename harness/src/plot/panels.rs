//! The figures of a run, after the thesis' figure panels (Figs. 2.5–2.6, 3.3–3.4, 5.x):
//! Ψ, e_R, e_Ω, Ω vs Ω_d, x vs x_d, v, rotor thrusts, the control force u, e_q and e_ω,
//! link deflections, R vs R_c, the adaptive estimates / integrals, and the input.
//! Figures whose columns are absent (an open-loop run has no control.csv) are left out.

use crate::trace_read::Trace;

use super::figure::{Figure, Panel, Series, Stroke};

const AXES: [&str; 3] = ["1", "2", "3"];

struct Cols<'a> {
    trace: &'a Trace,
    control: Option<&'a Trace>,
    quad: String,
    links: Vec<String>,
}

impl Cols<'_> {
    fn t(&self) -> Vec<f64> {
        self.trace.times()
    }

    fn tc(&self) -> Vec<f64> {
        self.control.map(|c| c.times()).unwrap_or_default()
    }

    fn col(tr: &Trace, name: &str) -> Option<Vec<f64>> {
        let j = tr.column(name)?;
        Some(tr.rows.iter().map(|r| r[j]).collect())
    }

    fn trace(&self, name: &str) -> Option<Vec<f64>> {
        Self::col(self.trace, name)
    }

    fn ctrl(&self, name: &str) -> Option<Vec<f64>> {
        self.control.and_then(|c| Self::col(c, name))
    }

    fn actual(&self, label: &str, name: &str, color: usize) -> Option<Series> {
        let y = self.trace(name)?;
        Some(Series::new(label, &self.t(), &y, Stroke::Solid, color))
    }

    fn ctrl_series(&self, label: &str, name: &str, stroke: Stroke, color: usize) -> Option<Series> {
        let y = self.ctrl(name)?;
        Some(Series::new(label, &self.tc(), &y, stroke, color))
    }
}

fn figure(file: &str, title: &str, panels: Vec<Panel>) -> Option<Figure> {
    let panels: Vec<Panel> = panels
        .into_iter()
        .filter(|p| !p.series.is_empty())
        .collect();
    (!panels.is_empty()).then(|| Figure {
        file: file.into(),
        title: title.into(),
        panels,
    })
}

/// Every figure the columns of `trace` (and `control`, when given) allow.
pub fn figures(trace: &Trace, control: Option<&Trace>) -> Vec<Figure> {
    let quad = trace
        .columns
        .iter()
        .find_map(|c| c.strip_suffix(".R11").map(str::to_string))
        .unwrap_or_else(|| "quadrotor".into());
    let links: Vec<String> = trace
        .columns
        .iter()
        .filter_map(|c| c.strip_suffix(".qx").map(str::to_string))
        .collect();
    let c = Cols {
        trace,
        control,
        quad,
        links,
    };
    let q = c.quad.clone();
    let mut out = Vec::new();
    let single = |file: &str, title: &str, y: &str, series: Vec<Option<Series>>| {
        figure(
            file,
            title,
            vec![Panel::new(title, y, series.into_iter().flatten().collect())],
        )
    };
    out.push(single(
        "psi.svg",
        "Attitude error function Ψ",
        "Ψ",
        vec![c.ctrl_series("Ψ", "Psi", Stroke::Solid, 2)],
    ));
    out.push(single(
        "e_R.svg",
        "Attitude error e_R",
        "e_R (rad)",
        (0..3)
            .map(|k| {
                c.ctrl_series(
                    &format!("e_R{}", AXES[k]),
                    &format!("eR{}", AXES[k]),
                    Stroke::Solid,
                    k,
                )
            })
            .collect(),
    ));
    out.push(single(
        "e_Omega.svg",
        "Angular velocity error e_Ω",
        "e_Ω (rad/s)",
        (0..3)
            .map(|k| {
                c.ctrl_series(
                    &format!("e_Ω{}", AXES[k]),
                    &format!("eW{}", AXES[k]),
                    Stroke::Solid,
                    k,
                )
            })
            .collect(),
    ));
    let w = ["Wx", "Wy", "Wz"];
    out.push(figure(
        "Omega.svg",
        "Angular velocity Ω (solid) and Ω_d (dashed; Ω_c in position mode), rad/s",
        (0..3)
            .map(|k| {
                Panel::new(
                    format!("Ω{}", AXES[k]),
                    "rad/s",
                    vec![
                        c.actual(&format!("Ω{}", AXES[k]), &format!("{q}.{}", w[k]), k),
                        c.ctrl_series(
                            &format!("Ω_d{}", AXES[k]),
                            &format!("Wc{}", AXES[k]),
                            Stroke::Dashed,
                            5,
                        ),
                    ]
                    .into_iter()
                    .flatten()
                    .collect(),
                )
            })
            .collect(),
    ));
    let xyz = ["x", "y", "z"];
    let payload = c.links.last().cloned();
    out.push(figure(
        "x.svg",
        "Position x (solid), x_d (dashed) and the payload (thesis frame, e₃ down)",
        (0..3)
            .map(|k| {
                let mut s = vec![
                    c.actual(&format!("x{}", AXES[k]), &format!("{q}.{}", xyz[k]), 0),
                    c.ctrl_series(
                        &format!("x_d{}", AXES[k]),
                        &format!("xd{}", AXES[k]),
                        Stroke::Dashed,
                        5,
                    ),
                ];
                if let Some(p) = &payload {
                    s.push(c.actual(&format!("{p} {}", xyz[k]), &format!("{p}.{}", xyz[k]), 2));
                }
                Panel::new(
                    format!("x{}", AXES[k]),
                    "m",
                    s.into_iter().flatten().collect(),
                )
            })
            .collect(),
    ));
    let v = ["vx", "vy", "vz"];
    out.push(figure(
        "v.svg",
        "Velocity v (solid) and ẋ_d (dashed)",
        (0..3)
            .map(|k| {
                Panel::new(
                    format!("v{}", AXES[k]),
                    "m/s",
                    vec![
                        c.actual(&format!("v{}", AXES[k]), &format!("{q}.{}", v[k]), 0),
                        c.ctrl_series(
                            &format!("ẋ_d{}", AXES[k]),
                            &format!("vd{}", AXES[k]),
                            Stroke::Dashed,
                            5,
                        ),
                    ]
                    .into_iter()
                    .flatten()
                    .collect(),
                )
            })
            .collect(),
    ));
    out.push(single(
        "rotors.svg",
        "Thrust of each rotor f_i",
        "N",
        (1..=4)
            .map(|i| c.ctrl_series(&format!("f{i}"), &format!("rotor{i}"), Stroke::Solid, i - 1))
            .collect(),
    ));
    out.push(single(
        "u.svg",
        "Control force u = −f R e₃ (inertial)",
        "N",
        (0..3)
            .map(|k| {
                c.ctrl_series(
                    &format!("u{}", AXES[k]),
                    &format!("u{}", AXES[k]),
                    Stroke::Solid,
                    k,
                )
            })
            .collect(),
    ));
    out.push(figure(
        "input.svg",
        "Input held over each step: f and M",
        vec![
            Panel::new(
                "f",
                "N",
                vec![c.actual("f", &format!("{q}.f"), 0)]
                    .into_iter()
                    .flatten()
                    .collect(),
            ),
            Panel::new(
                "M",
                "N m",
                (0..3)
                    .filter_map(|k| {
                        c.actual(&format!("M{}", AXES[k]), &format!("{q}.M{}", AXES[k]), k)
                    })
                    .collect(),
            ),
        ],
    ));
    if !c.links.is_empty() {
        let t = c.t();
        let n = t.len();
        let mut e_q = vec![0.0; n];
        let mut e_w = vec![0.0; n];
        let mut defl = Vec::new();
        for l in &c.links {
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
        out.push(figure(
            "links.svg",
            "Link errors e_q = Σ‖q_i − e₃‖ and e_ω = Σ‖ω_i‖",
            vec![
                Panel::new(
                    "e_q",
                    "e_q",
                    vec![Series::new("e_q", &t, &e_q, Stroke::Solid, 0)],
                ),
                Panel::new(
                    "e_ω",
                    "rad/s",
                    vec![Series::new("e_ω", &t, &e_w, Stroke::Solid, 2)],
                ),
            ],
        ));
        out.push(single(
            "deflection.svg",
            "Link deflection from the vertical, acos(q_i · e₃)",
            "deg",
            defl.iter()
                .enumerate()
                .map(|(i, (l, d))| Some(Series::new(l.as_str(), &t, d, Stroke::Solid, i)))
                .collect(),
        ));
    }
    out.push(figure(
        "attitude.svg",
        "Attitude R (solid) and R_c / R_d (dashed), row by row",
        (1..=3)
            .map(|i| {
                let mut s = Vec::new();
                for j in 1..=3 {
                    s.push(c.actual(&format!("R{i}{j}"), &format!("{q}.R{i}{j}"), j - 1));
                    s.push(c.ctrl_series(
                        &format!("Rc{i}{j}"),
                        &format!("Rc{i}{j}"),
                        Stroke::Dashed,
                        j - 1,
                    ));
                }
                Panel::new(format!("row {i}"), "", s.into_iter().flatten().collect())
            })
            .collect(),
    ));
    let est = |names: [&str; 3], labels: [&str; 3]| -> Vec<Series> {
        (0..3)
            .filter_map(|k| c.ctrl_series(labels[k], names[k], Stroke::Solid, k))
            .collect()
    };
    out.push(figure(
        "estimates.svg",
        "Controller state: adaptive estimates θ̄_x, θ̄_R or integrals e_𝐱 (δx block), e_I",
        vec![
            Panel::new(
                "θ̄_x",
                "N",
                est(
                    ["theta_x1", "theta_x2", "theta_x3"],
                    ["θ̄_x1", "θ̄_x2", "θ̄_x3"],
                ),
            ),
            Panel::new(
                "θ̄_R",
                "N m",
                est(
                    ["theta_R1", "theta_R2", "theta_R3"],
                    ["θ̄_R1", "θ̄_R2", "θ̄_R3"],
                ),
            ),
            Panel::new(
                "e_𝐱 (δx block)",
                "",
                est(["ez1", "ez2", "ez3"], ["e_𝐱1", "e_𝐱2", "e_𝐱3"]),
            ),
            Panel::new(
                "e_I",
                "",
                est(["eI1", "eI2", "eI3"], ["e_I1", "e_I2", "e_I3"]),
            ),
        ],
    ));
    out.into_iter().flatten().collect()
}
