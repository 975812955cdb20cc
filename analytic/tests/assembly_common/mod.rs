//! Models and states shared by the Ch. 4 tests (built inline: models/ presets are being
//! written elsewhere).
#![allow(dead_code)]

use nalgebra::Matrix3;
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::{CableLink, Carrier, Payload, PayloadAssembly, Quadrotor};
use slung_plant::{AssemblyState, LinkState};

/// A quadrotor with its cable joined at the centre of mass.
pub fn quadrotor(name: &str, mass: f64, j: Vec3) -> Quadrotor {
    Quadrotor {
        name: name.into(),
        mass,
        inertia: Matrix3::from_diagonal(&j),
        rotors: None,
        cable_attachment: Vec3::zeros(),
    }
}

/// Cable links (mass, length), point mass at the payload end, inertia `j`.
pub fn cable(prefix: &str, links: &[(f64, f64)], j: f64) -> Vec<CableLink> {
    links
        .iter()
        .enumerate()
        .map(|(k, &(mass, length))| CableLink {
            name: format!("{prefix}_link{}", k + 1),
            mass,
            length,
            inertia: j,
            axial_inertia: j,
            center_of_mass: length,
        })
        .collect()
}

/// The thesis' quadrotor of §4.5: 0.755 kg, J = diag[0.557, 0.557, 1.05]·1e-2 kg m².
pub fn thesis_quadrotor(name: &str) -> Quadrotor {
    quadrotor(name, 0.755, Vec3::new(0.557e-2, 0.557e-2, 1.05e-2))
}

/// J₀ of a solid box a × b × c (a along b₁).
pub fn box_inertia(m: f64, a: f64, b: f64, c: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (m / 12.0)
}

/// The four-vehicle box of thesis §4.5 with `n` links per cable of `link_mass`, `link_length`.
pub fn thesis_box(
    n: usize,
    link_mass: f64,
    link_length: f64,
    link_inertia: f64,
) -> PayloadAssembly {
    let corners = [(0.3, 0.4), (0.3, -0.4), (-0.3, -0.4), (-0.3, 0.4)];
    PayloadAssembly {
        name: "ch4-box".into(),
        payload: Payload {
            name: "payload".into(),
            mass: 0.5,
            inertia: box_inertia(0.5, 0.6, 0.8, 0.2),
        },
        carriers: corners
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| {
                let name = format!("quad{}", i + 1);
                Carrier {
                    quadrotor: thesis_quadrotor(&name),
                    cable: cable(&name, &vec![(link_mass, link_length); n], link_inertia),
                    attachment: Vec3::new(x, y, -0.1),
                }
            })
            .collect(),
    }
}

/// The 4×5 box of §4.5: cables of five 0.01 kg, 0.15 m links.
pub fn thesis_box_4x5() -> PayloadAssembly {
    thesis_box(5, 0.01, 0.15, 0.0)
}

/// An asymmetric assembly: three different vehicles on cables of 1, 3 and 4 links of
/// different masses and lengths, attached off-centre, a payload with a full inertia.
pub fn asymmetric(link_inertia: f64) -> PayloadAssembly {
    let j0 = Matrix3::new(
        0.031, 0.004, -0.002, 0.004, 0.052, 0.003, -0.002, 0.003, 0.071,
    );
    PayloadAssembly {
        name: "asymmetric".into(),
        payload: Payload {
            name: "payload".into(),
            mass: 0.8,
            inertia: j0,
        },
        carriers: vec![
            Carrier {
                quadrotor: quadrotor("qa", 0.6, Vec3::new(0.5e-2, 0.6e-2, 1.0e-2)),
                cable: cable("qa", &[(0.05, 0.5)], link_inertia),
                attachment: Vec3::new(0.35, 0.1, -0.05),
            },
            Carrier {
                quadrotor: quadrotor("qb", 0.75, Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
                cable: cable(
                    "qb",
                    &[(0.02, 0.2), (0.04, 0.15), (0.03, 0.25)],
                    link_inertia,
                ),
                attachment: Vec3::new(-0.2, 0.3, -0.1),
            },
            Carrier {
                quadrotor: quadrotor("qc", 0.9, Vec3::new(0.7e-2, 0.65e-2, 1.2e-2)),
                cable: cable(
                    "qc",
                    &[(0.01, 0.1), (0.03, 0.12), (0.02, 0.1), (0.05, 0.14)],
                    link_inertia,
                ),
                attachment: Vec3::new(-0.15, -0.35, 0.02),
            },
        ],
    }
}

/// A deterministic pseudo-random number in [−1, 1) (no dependency on a RNG crate).
pub fn wobble(seed: usize) -> f64 {
    let x = ((seed as f64) * 12.9898 + 78.233).sin() * 43758.5453;
    2.0 * (x - x.floor()) - 1.0
}

/// A lively 3-D state: tilted, turning payload and vehicles, every link tilted from the
/// vertical by up to `tilt` with rates up to `rate` rad/s.
pub fn lively_state(model: &PayloadAssembly, tilt: f64, rate: f64) -> AssemblyState {
    let mut s = AssemblyState::hanging(model, Vec3::zeros());
    let w = |k: usize| Vec3::new(wobble(3 * k), wobble(3 * k + 1), wobble(3 * k + 2));
    s.payload.v = w(1) * 0.3;
    s.payload.r = exp_so3(&(w(2) * 0.3));
    s.payload.omega = w(3) * 1.0;
    let mut k = 10;
    for c in &mut s.carriers {
        c.r = exp_so3(&(w(k) * 0.3));
        c.omega = w(k + 1) * 1.5;
        k += 2;
        for l in &mut c.links {
            let q = (Vec3::z() + w(k) * tilt).normalize();
            *l = LinkState {
                q,
                omega: project_tangent(&q, &(w(k + 1) * rate)),
            };
            k += 2;
        }
    }
    s
}

/// A swing without tumbling: `lively_state`'s cables, vehicles nearly level and slowly
/// turning, the payload turning at ≤ 0.3 rad/s.
pub fn swing_state(model: &PayloadAssembly, tilt: f64, rate: f64) -> AssemblyState {
    let mut s = lively_state(model, tilt, rate);
    s.payload.omega *= 0.3;
    for (i, c) in s.carriers.iter_mut().enumerate() {
        c.r = exp_so3(&(Vec3::new(wobble(100 + i), wobble(200 + i), wobble(300 + i)) * 0.05));
        c.omega *= 0.1;
    }
    s
}
