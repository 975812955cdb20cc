//! Reduction to Ch. 3: one vehicle whose cable joins the payload at its centre of mass
//! (ρ = 0) is the Ch. 3 vehicle with a cable whose last point mass is m_1n + m₀.
//!
//! With ρ = 0 the cable force passes through the payload's centre of mass, so the payload
//! spins torque-free (J₀Ω̇₀ + Ω₀ × J₀Ω₀ = 0) and translates as a point mass m₀ sitting on
//! the last link's mass m_1n (eq. `xij` with j = n: x_1n = x₀). Ch. 3 orders the links
//! vehicle → payload with q pointing toward the payload, exactly like Ch. 4, and has the
//! vehicle position as a state where Ch. 4 has x₀ = x₁ + Σ l_1j q_1j.
//!
//! Checked: (1) at random states the Ch. 4 accelerations (both solves) equal the Ch. 3
//! plant's (its tension solve and its dense ELwm form): ω̇_j, Ω̇₁, and the vehicle
//! acceleration ẍ₁ = ẍ₀ − Σ l_j q̈_j, to ≤ 1e-12 relative. (2) Over 1 s of a 3-D swing
//! both plants integrate q_j, ω_j, R₁, Ω₁ with the same RKMK4 stages, and none of the
//! forces depends on positions, so those agree to round-off (≤ 1e-10 after 1 s; measured
//! 1e-11 to 4e-11, the 1e-16 differences of the two solves grown by the swing), while
//! the positions differ only by the O(h⁴) error of integrating x₁ versus x₀ (observed
//! order ≈ 4).

mod assembly_common;

use assembly_common::*;
use nalgebra::Matrix3;
use slung_analytic::assembly::{
    assembly_accelerations_with, AssemblyAnalyticPlant, AssemblyOptions, AssemblySolver,
};
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver, VectorField};
use slung_geometry::Vec3;
use slung_models::{Carrier, Payload, PayloadAssembly, VehicleModel};
use slung_plant::{
    AssemblyDisturbance, AssemblyState, Disturbance, Input, LinkState, Plant, RigidBodyState, State,
};

fn one_vehicle() -> PayloadAssembly {
    PayloadAssembly {
        name: "one".into(),
        payload: Payload {
            name: "payload".into(),
            mass: 0.3,
            inertia: Matrix3::new(
                0.004, 0.0005, 0.0, 0.0005, 0.006, -0.0003, 0.0, -0.0003, 0.007,
            ),
        },
        carriers: vec![Carrier {
            quadrotor: thesis_quadrotor("quad"),
            cable: cable(
                "quad",
                &[(0.05, 0.12), (0.02, 0.2), (0.04, 0.1), (0.03, 0.15)],
                0.0,
            ),
            attachment: Vec3::zeros(),
        }],
    }
}

/// The Ch. 3 vehicle equivalent to `m`: the payload's mass joins the last link mass.
fn ch3_equivalent(m: &PayloadAssembly) -> VehicleModel {
    let c = &m.carriers[0];
    let mut cable = c.cable.clone();
    cable.last_mut().unwrap().mass += m.payload.mass;
    VehicleModel {
        name: "ch3".into(),
        quadrotor: c.quadrotor.clone(),
        cable,
    }
}

fn ch3_state(m: &PayloadAssembly, s: &AssemblyState) -> State {
    let veh = s.vehicle(m, 0);
    State {
        t: s.t,
        body: RigidBodyState {
            x: veh.x,
            v: veh.v,
            r: veh.r,
            omega: veh.omega,
        },
        links: s.carriers[0].links.clone(),
    }
}

#[test]
fn accelerations_equal_the_ch3_plant() {
    let m = one_vehicle();
    let ch3 = ch3_equivalent(&m);
    let mut worst: f64 = 0.0;
    for seed in 0..50 {
        let mut s = lively_state(&m, 0.6 + 0.01 * seed as f64, 4.0);
        // Vary the state with the seed.
        for (k, l) in s.carriers[0].links.iter_mut().enumerate() {
            let w = Vec3::new(wobble(seed * 31 + k), wobble(seed * 37 + k), 0.5);
            let q = (l.q + w * 0.5).normalize();
            *l = LinkState {
                q,
                omega: slung_geometry::project_tangent(&q, &(l.omega + w * 2.0)),
            };
        }
        let input = Input {
            f: 5.0 + 10.0 * (0.5 + 0.5 * wobble(seed)),
            moment: Vec3::new(0.01, -0.02, 0.003),
        };
        let dx = Vec3::new(0.2, -0.1, 0.15);
        let dr = Vec3::new(0.01, 0.02, -0.03);
        let d4 = AssemblyDisturbance {
            vehicle_force: vec![dx],
            vehicle_moment: vec![dr],
        };
        let s3 = ch3_state(&m, &s);
        for solver4 in [AssemblySolver::Structured, AssemblySolver::Dense] {
            let a4 = assembly_accelerations_with(&m, &s, &[input], &d4, solver4).unwrap();
            let c4 = &a4.carriers[0];
            // Torque-free payload.
            let j0 = m.payload.inertia;
            let w0 = s.payload.omega;
            let free = j0.try_inverse().unwrap() * (-w0.cross(&(j0 * w0)));
            worst =
                worst.max((a4.payload_angular_acceleration - free).norm() / (1.0 + free.norm()));
            // ẍ₁ = ẍ₀ − Σ l q̈, q̈ = ω̇ × q − ‖q̇‖² q.
            let mut veh_acc = a4.payload_acceleration;
            for ((l, wd), link) in s.carriers[0]
                .links
                .iter()
                .zip(&c4.link_angular_accelerations)
                .zip(&m.carriers[0].cable)
            {
                veh_acc -= (wd.cross(&l.q) - l.q * l.q_dot().norm_squared()) * link.length;
            }
            for solver3 in [Solver::Recursive, Solver::Dense] {
                let mut f3 = VectorField::new(ch3.clone(), Disturbance::fixed(dx, dr), solver3);
                let a3 = f3.accelerations(&s3, &input);
                let scale = 1.0
                    + a3.x_ddot.norm()
                    + a3.link_omega_dot
                        .iter()
                        .map(|w| w.norm())
                        .fold(0.0, f64::max);
                worst = worst.max((veh_acc - a3.x_ddot).norm() / scale);
                for (w4, w3) in c4.link_angular_accelerations.iter().zip(&a3.link_omega_dot) {
                    worst = worst.max((w4 - w3).norm() / scale);
                }
                let j = m.carriers[0].quadrotor.inertia;
                let om = s.carriers[0].omega;
                let att3 = j.try_inverse().unwrap() * (input.moment + dr - om.cross(&(j * om)));
                worst = worst.max((c4.angular_acceleration - att3).norm() / (1.0 + att3.norm()));
            }
        }
    }
    eprintln!("Ch. 4 (ρ = 0, one vehicle) vs Ch. 3 accelerations, 50 states × 2 × 2 solves: worst relative gap {worst:.3e}");
    assert!(worst < 1e-12, "worst relative gap {worst:.3e}");
}

/// (max link/attitude gap, max position gap) over 1 s at step h.
fn trajectory_gap(h: f64) -> (f64, f64) {
    let m = one_vehicle();
    let ch3 = ch3_equivalent(&m);
    let s0 = lively_state(&m, 0.5, 3.0);
    let input = Input {
        f: 1.1 * m.total_mass() * slung_models::GRAVITY,
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    };
    let mut p4 = AssemblyAnalyticPlant::new(
        m.clone(),
        s0.clone(),
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap();
    let mut p3 = AnalyticPlant::new(
        ch3.clone(),
        ch3_state(&m, &s0),
        Disturbance::none(),
        AnalyticOptions::default(),
    )
    .unwrap();
    let (mut rot, mut pos) = (0.0f64, 0.0f64);
    for _ in 0..(1.0 / h).round() as usize {
        p4.step(&[input], h).unwrap();
        p3.step(&[input], h).unwrap();
        let s4 = p4.state_ref();
        let s3 = p3.state_ref();
        let c = &s4.carriers[0];
        rot = rot
            .max((c.r - s3.body.r).norm())
            .max((c.omega - s3.body.omega).norm());
        for (a, b) in c.links.iter().zip(&s3.links) {
            rot = rot.max((a.q - b.q).norm()).max((a.omega - b.omega).norm());
        }
        pos = pos
            .max((s4.vehicle_point(&m, 0).x - s3.body.x).norm())
            .max((s4.payload.x - s3.payload_position(&ch3)).norm());
    }
    (rot, pos)
}

#[test]
fn trajectories_equal_the_ch3_plant() {
    let hs = [2e-3, 1e-3, 5e-4];
    let r: Vec<(f64, f64)> = hs.iter().map(|&h| trajectory_gap(h)).collect();
    for (h, (rot, pos)) in hs.iter().zip(&r) {
        eprintln!(
            "h = {:.1} ms: links/attitude (q, ω, R, Ω) max gap {rot:.3e}; positions max gap {pos:.3e} m",
            h * 1e3
        );
    }
    let orders = [(r[0].1 / r[1].1).log2(), (r[1].1 / r[2].1).log2()];
    eprintln!("position gap observed orders {orders:.2?}");
    for (rot, _) in &r {
        assert!(*rot < 1e-10, "links/attitude differ by {rot:.3e}");
    }
    for p in orders {
        assert!((3.5..=4.6).contains(&p), "position gap order {p:.2}");
    }
}
