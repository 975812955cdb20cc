//! Pins the numerical instability of the O(n) recursion on long, strongly bent chains of
//! light links (round-off grows geometrically through the forward pass: its rank-one
//! projectors have norm 1/sin θ at a kink of angle θ) and the remedy: the recursion
//! checks its own Newton–Euler residual and the vector field redoes such a solve with
//! the dense ELwm form. Found when a 100-link benchmark diverged.

use nalgebra::Matrix3;
use slung_analytic::{Accelerations, ChainSolver, Solver, VectorField, RECURSION_RESIDUAL_LIMIT};
use slung_geometry::{project_tangent, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, State};

/// |d/dt (total momentum) − (external forces)|, N: zero for a correct solve.
fn momentum_residual(m: &VehicleModel, s: &State, u: &Input, a: &Accelerations) -> f64 {
    let mut acc = a.x_ddot;
    let mut p = acc * m.quadrotor.mass;
    for (i, l) in s.links.iter().enumerate() {
        let qd = l.omega.cross(&l.q);
        let qdd = a.link_omega_dot[i].cross(&l.q) + l.omega.cross(&qd);
        acc += qdd * m.cable[i].length;
        p += acc * m.cable[i].mass;
    }
    let f = -s.body.r.column(2) * u.f + Vec3::z() * (m.total_mass() * GRAVITY);
    (p - f).norm()
}

fn bent_chain(n: usize) -> (VehicleModel, State, Input) {
    let m = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&vec![(0.5 / n as f64, 0.1); n]);
    let mut s = State::hanging(&m, Vec3::zeros());
    for (i, l) in s.links.iter_mut().enumerate() {
        let a = 0.9 * ((i as f64) * 0.7).sin();
        l.q = Vec3::new(a.sin(), 0.5 * a.cos(), a.cos()).normalize();
        l.omega = project_tangent(&l.q, &Vec3::new(5.0 * (i as f64).sin(), -4.0, 3.0));
    }
    let u = Input {
        f: m.hover_thrust(),
        moment: Vec3::new(1e-3, -2e-3, 5e-4),
    };
    (m, s, u)
}

fn raw_residual(m: &VehicleModel, s: &State, u: &Input) -> f64 {
    let n = m.link_count();
    let mut ch = ChainSolver::new(n);
    let mut wd = vec![Vec3::zeros(); n];
    ch.accelerations(m, s, &(-s.body.r.column(2) * u.f), &mut wd);
    ch.last_residual()
}

#[test]
fn recursion_is_exact_on_short_chains_and_flags_long_bent_ones() {
    let (m, s, u) = bent_chain(5);
    assert!(raw_residual(&m, &s, &u) < 1e-14);
    let (m, s, u) = bent_chain(100);
    let r = raw_residual(&m, &s, &u);
    assert!(
        r > RECURSION_RESIDUAL_LIMIT,
        "the 100-link case no longer loses accuracy ({r:e}): update this test"
    );
}

#[test]
fn vector_field_falls_back_to_the_dense_solve_and_keeps_momentum_exact() {
    for n in [50, 100, 200] {
        let (m, s, u) = bent_chain(n);
        let a = VectorField::new(m.clone(), Disturbance::none(), Solver::Recursive)
            .accelerations(&s, &u);
        let b =
            VectorField::new(m.clone(), Disturbance::none(), Solver::Dense).accelerations(&s, &u);
        let res = momentum_residual(&m, &s, &u, &a);
        assert!(res < 1e-10, "n = {n}: momentum residual {res:e} N");
        assert!((a.x_ddot - b.x_ddot).norm() < 1e-9, "n = {n}");
    }
}
