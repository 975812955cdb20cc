//! Ch. 4 assemblies used by the tests, and the chart of the linearisation's coordinates.
#![allow(dead_code)]

use nalgebra::{DVector, Matrix3};
use slung_controllers::{
    AssemblyAttitudeGains, AssemblyLinearization, AssemblyLqrScales, PayloadAssemblyController,
    PayloadFreeAxis,
};
use slung_geometry::{exp_so3, Vec3};
use slung_models::{CableLink, Carrier, Payload, PayloadAssembly, Quadrotor};
use slung_plant::{AssemblyState, CarrierState, LinkState, RigidBodyState};

fn quad(name: &str, mass: f64, j: Vec3) -> Quadrotor {
    Quadrotor {
        name: name.into(),
        mass,
        inertia: Matrix3::from_diagonal(&j),
        rotors: None,
        cable_attachment: Vec3::zeros(),
    }
}

fn cable(prefix: &str, links: &[(f64, f64)], inertia: f64) -> Vec<CableLink> {
    links
        .iter()
        .enumerate()
        .map(|(j, &(mass, length))| CableLink {
            name: format!("{prefix}-link{}", j + 1),
            mass,
            length,
            inertia,
            axial_inertia: 0.0,
            center_of_mass: length,
        })
        .collect()
}

/// §4.5 first case: four 0.755 kg quadrotors (J = diag(0.557, 0.557, 1.05)·10⁻² kg m²),
/// each on five links of 0.01 kg and 0.15 m, a 0.5 kg box of 0.6 × 0.8 × 0.2 m attached at
/// ρ = [±0.3, ±0.4, −0.1] m.
pub fn thesis_box() -> PayloadAssembly {
    let (a, b, c, m0) = (0.6f64, 0.8f64, 0.2f64, 0.5);
    let j0 = Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m0 / 12.0);
    let rho = [
        Vec3::new(0.3, -0.4, -0.1),
        Vec3::new(0.3, 0.4, -0.1),
        Vec3::new(-0.3, -0.4, -0.1),
        Vec3::new(-0.3, 0.4, -0.1),
    ];
    PayloadAssembly {
        name: "ch4-box".into(),
        payload: Payload {
            name: "payload".into(),
            mass: m0,
            inertia: Matrix3::from_diagonal(&j0),
        },
        carriers: rho
            .iter()
            .enumerate()
            .map(|(i, r)| Carrier {
                quadrotor: quad(
                    &format!("quadrotor{}", i + 1),
                    0.755,
                    Vec3::new(0.557e-2, 0.557e-2, 1.05e-2),
                ),
                cable: cable(&format!("cable{}", i + 1), &[(0.01, 0.15); 5], 0.0),
                attachment: *r,
            })
            .collect(),
    }
}

/// Three different vehicles on cables of 2, 1 and 3 unequal links with link inertias, a
/// payload with a full inertia matrix, attachments at no symmetric positions.
pub fn asymmetric() -> PayloadAssembly {
    let j0 = Matrix3::new(
        0.031, 0.002, -0.001, 0.002, 0.024, 0.003, -0.001, 0.003, 0.045,
    );
    // (vehicle mass, diagonal of its inertia, links (mass, length), attachment).
    type Spec<'a> = (f64, Vec3, &'a [(f64, f64)], Vec3);
    let spec: [Spec; 3] = [
        (
            0.6,
            Vec3::new(4e-3, 5e-3, 8e-3),
            &[(0.02, 0.3), (0.01, 0.2)],
            Vec3::new(0.4, 0.1, -0.05),
        ),
        (
            0.8,
            Vec3::new(6e-3, 6e-3, 1.1e-2),
            &[(0.03, 0.25)],
            Vec3::new(-0.2, 0.35, -0.1),
        ),
        (
            0.7,
            Vec3::new(5e-3, 5.5e-3, 9e-3),
            &[(0.01, 0.1), (0.02, 0.15), (0.015, 0.2)],
            Vec3::new(-0.15, -0.3, 0.05),
        ),
    ];
    PayloadAssembly {
        name: "asymmetric".into(),
        payload: Payload {
            name: "payload".into(),
            mass: 0.7,
            inertia: j0,
        },
        carriers: spec
            .iter()
            .enumerate()
            .map(|(i, (m, j, links, rho))| Carrier {
                quadrotor: quad(&format!("quadrotor{}", i + 1), *m, *j),
                cable: cable(&format!("cable{}", i + 1), links, 2e-5 * (i + 1) as f64),
                attachment: *rho,
            })
            .collect(),
    }
}

/// §4.5 third case as set up here (the thesis prints no numbers for it): two 0.755 kg
/// quadrotors, each on one link of 0.02 kg and 0.75 m, holding a 0.5 kg, 1.0 m rod along b₁
/// at its ends ρ = [±0.5, 0, 0] m; J₀ = diag(10⁻⁵, m₀L²/12, m₀L²/12), a tiny axial inertia.
pub fn rod() -> PayloadAssembly {
    let (m0, len) = (0.5, 1.0);
    let jt = m0 * len * len / 12.0;
    PayloadAssembly {
        name: "ch4-rod".into(),
        payload: Payload {
            name: "rod".into(),
            mass: m0,
            inertia: Matrix3::from_diagonal(&Vec3::new(1e-5, jt, jt)),
        },
        carriers: [0.5, -0.5]
            .iter()
            .enumerate()
            .map(|(i, x)| Carrier {
                quadrotor: quad(
                    &format!("quadrotor{}", i + 1),
                    0.755,
                    Vec3::new(0.557e-2, 0.557e-2, 1.05e-2),
                ),
                cable: cable(&format!("cable{}", i + 1), &[(0.02, 0.75)], 0.0),
                attachment: Vec3::new(*x, 0.0, 0.0),
            })
            .collect(),
    }
}

/// The Ch. 4 controller of [`rod`] about `x0_d` (LQR with the default scales, the rod's
/// own axis e₁ dropped), with the integral terms when `integral`.
pub fn rod_controller(x0_d: Vec3, integral: bool) -> PayloadAssemblyController {
    PayloadAssemblyController::design(
        &rod(),
        PayloadFreeAxis::Axis(Vec3::x()),
        x0_d,
        &AssemblyLqrScales::default(),
        AssemblyAttitudeGains::default(),
        integral,
    )
    .unwrap()
}

/// The state at chart coordinates z = (𝐱, 𝐱̇) of the *full* linearisation (three η₀
/// components) about x₀d: R₀ = exp(η̂₀), q_ij = exp(ξ̂_ij)e₃ with ξ_ij = C𝐱_ij (so
/// δq_ij = ξ_ij × e₃), Ω₀ = η̇₀, ω_ij = C𝐱̇_ij projected onto the tangent plane; vehicles
/// level and still.
pub fn state_at(
    model: &PayloadAssembly,
    lin: &AssemblyLinearization,
    x0_d: &Vec3,
    z: &DVector<f64>,
) -> AssemblyState {
    let d = lin.dim();
    assert_eq!(lin.eta_dim(), 3);
    let v3 = |k: usize| Vec3::new(z[k], z[k + 1], z[k + 2]);
    AssemblyState {
        t: 0.0,
        payload: RigidBodyState {
            x: x0_d + v3(0),
            v: v3(d),
            r: exp_so3(&v3(3)),
            omega: v3(d + 3),
        },
        carriers: model
            .carriers
            .iter()
            .enumerate()
            .map(|(i, c)| CarrierState {
                r: Matrix3::identity(),
                omega: Vec3::zeros(),
                links: (0..c.cable.len())
                    .map(|j| {
                        let k = lin.link_index(i, j);
                        let xi = Vec3::new(z[k], z[k + 1], 0.0);
                        let q = exp_so3(&xi) * Vec3::z();
                        let w = Vec3::new(z[d + k], z[d + k + 1], 0.0);
                        LinkState {
                            q,
                            omega: w - q * q.dot(&w),
                        }
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// The vehicle attitude and thrust magnitude that realise the force u = −fRe₃ exactly
/// (R the shortest rotation taking e₃ to −u/‖u‖).
pub fn realise(u: &Vec3) -> (Matrix3<f64>, f64) {
    let f = u.norm();
    let b3 = -u / f;
    let axis = Vec3::z().cross(&b3);
    let angle = axis.norm().atan2(Vec3::z().dot(&b3));
    let r = if axis.norm() > 0.0 {
        exp_so3(&(axis.normalize() * angle))
    } else {
        Matrix3::identity()
    };
    (r, f)
}
