//! The O(n) solves on long, strongly bent chains of light links (n = 50 … 200), where the
//! articulated recursion that the joint-force solve replaced lost 18 N of momentum at
//! n = 100: for point masses (tension solve) and for links with inertia (joint-force
//! solve), against the thesis' dense ELwm solve, against an independent Cartesian
//! derivation (Lagrange multipliers eliminated through K⁻¹, written here), and against
//! Newton's law for the whole chain.

// The benchmarks' Ch. 3 vehicle (n links of 0.1 m sharing 0.5 kg) and its hover input.
#[path = "../benches/models/mod.rs"]
mod models;

use nalgebra::{DMatrix, DVector};
use slung_analytic::{Accelerations, Solver, VectorField};
use slung_geometry::{project_tangent, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, State};

/// |d/dt (total momentum) − (external forces)|, N: zero for a correct solve (the link
/// inertia carries no linear momentum).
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

/// n links of 0.1 m sharing 0.5 kg, each with inertia `j`, bent by up to ±0.9 rad with
/// large rates.
fn bent_chain(n: usize, j: f64) -> (VehicleModel, State, Input) {
    let m = models::vehicle(n, j);
    let mut s = State::hanging(&m, Vec3::zeros());
    for (i, l) in s.links.iter_mut().enumerate() {
        let a = 0.9 * ((i as f64) * 0.7).sin();
        l.q = Vec3::new(a.sin(), 0.5 * a.cos(), a.cos()).normalize();
        l.omega = project_tangent(&l.q, &Vec3::new(5.0 * (i as f64).sin(), -4.0, 3.0));
    }
    (m, s, models::hover(n))
}

/// The accelerations of the point masses from the Cartesian model: K P̈ = F + Gᵀλ with
/// K = diag(m) + Σ βᵢ(eᵢ − eᵢ₋₁)(eᵢ − eᵢ₋₁)ᵀ (βᵢ = jᵢ/lᵢ², per axis), the rod
/// constraints φᵢ = ½(‖dᵢ‖² − lᵢ²) differentiated twice, dᵢ·d̈ᵢ + ‖ḋᵢ‖² = 0, and λ from
/// (G K⁻¹ Gᵀ) λ = −‖ḋ‖² − G K⁻¹ F (dense). Returns P̈₀ … P̈ₙ.
fn cartesian_point_accelerations(m: &VehicleModel, s: &State, u: &Input) -> Vec<Vec3> {
    let n = m.link_count();
    let np = n + 1;
    let mut k = DMatrix::<f64>::zeros(np, np);
    k[(0, 0)] = m.quadrotor.mass;
    for (i, l) in m.cable.iter().enumerate() {
        k[(i + 1, i + 1)] += l.mass;
        let b = l.inertia / (l.length * l.length);
        let (a, c) = (i, i + 1);
        k[(a, a)] += b;
        k[(c, c)] += b;
        k[(a, c)] -= b;
        k[(c, a)] -= b;
    }
    let k_inv = k.try_inverse().expect("K is SPD");
    // F per point, 3 columns.
    let mut f = DMatrix::<f64>::zeros(np, 3);
    let thrust = -s.body.r.column(2) * u.f;
    for c in 0..3 {
        f[(0, c)] = thrust[c];
    }
    f[(0, 2)] += m.quadrotor.mass * GRAVITY;
    for (i, l) in m.cable.iter().enumerate() {
        f[(i + 1, 2)] += l.mass * GRAVITY;
    }
    let kf = &k_inv * &f; // K⁻¹F, per point.
    let d: Vec<Vec3> = m
        .cable
        .iter()
        .zip(&s.links)
        .map(|(c, l)| l.q * c.length)
        .collect();
    let dd: Vec<Vec3> = m
        .cable
        .iter()
        .zip(&s.links)
        .map(|(c, l)| l.omega.cross(&l.q) * c.length)
        .collect();
    // (G K⁻¹ Gᵀ)_ik = (dᵢ·d_k)(K⁻¹ᵢₖ − K⁻¹ᵢ,ₖ₋₁ − K⁻¹ᵢ₋₁,ₖ + K⁻¹ᵢ₋₁,ₖ₋₁), points i and i−1
    // of rod i (rod index 1 … n ↔ points i, i−1).
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut rhs = DVector::<f64>::zeros(n);
    for i in 0..n {
        for kk in 0..n {
            let (pi, pim) = (i + 1, i);
            let (pk, pkm) = (kk + 1, kk);
            let w = k_inv[(pi, pk)] - k_inv[(pi, pkm)] - k_inv[(pim, pk)] + k_inv[(pim, pkm)];
            a[(i, kk)] = d[i].dot(&d[kk]) * w;
        }
        let rel = Vec3::new(
            kf[(i + 1, 0)] - kf[(i, 0)],
            kf[(i + 1, 1)] - kf[(i, 1)],
            kf[(i + 1, 2)] - kf[(i, 2)],
        );
        rhs[i] = -dd[i].norm_squared() - d[i].dot(&rel);
    }
    let lambda = a.lu().solve(&rhs).expect("non-singular");
    // P̈ = K⁻¹(F + Gᵀλ): rod i adds λᵢdᵢ at point i and −λᵢdᵢ at point i−1.
    let mut g = f.clone();
    for i in 0..n {
        for c in 0..3 {
            g[(i + 1, c)] += lambda[i] * d[i][c];
            g[(i, c)] -= lambda[i] * d[i][c];
        }
    }
    let p = &k_inv * g;
    (0..np)
        .map(|i| Vec3::new(p[(i, 0)], p[(i, 1)], p[(i, 2)]))
        .collect()
}

/// The point accelerations that `a` implies: P̈ᵢ = P̈ᵢ₋₁ + lᵢ q̈ᵢ.
fn point_accelerations(m: &VehicleModel, s: &State, a: &Accelerations) -> Vec<Vec3> {
    let mut acc = a.x_ddot;
    let mut out = vec![acc];
    for (i, l) in s.links.iter().enumerate() {
        let qd = l.omega.cross(&l.q);
        acc += (a.link_omega_dot[i].cross(&l.q) + l.omega.cross(&qd)) * m.cable[i].length;
        out.push(acc);
    }
    out
}

fn largest_difference(a: &[Vec3], b: &[Vec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
}

#[test]
fn the_linear_solves_keep_momentum_exact_and_agree_with_the_dense_and_cartesian_forms() {
    // j = 0: the tension solve; j > 0: the joint-force solve (1e-6 kg m² is the size an
    // engine needs for a 0.1 m link of a few grams; 1e-3 is far heavier than the mass).
    for j in [0.0, 1e-6, 1e-3] {
        for n in [5, 50, 100, 200] {
            let (m, s, u) = bent_chain(n, j);
            let a = VectorField::new(m.clone(), Disturbance::none(), Solver::Recursive)
                .accelerations(&s, &u);
            let dense = VectorField::new(m.clone(), Disturbance::none(), Solver::Dense)
                .accelerations(&s, &u);
            let res = momentum_residual(&m, &s, &u, &a);
            // The weight is 1 kg·g ≈ 10 N: the residual is round-off relative to it.
            assert!(
                res < 1e-11,
                "j = {j:e}, n = {n}: momentum residual {res:e} N"
            );
            let pa = point_accelerations(&m, &s, &a);
            let pd = point_accelerations(&m, &s, &dense);
            let pc = cartesian_point_accelerations(&m, &s, &u);
            let scale = pc.iter().map(|v| v.norm()).fold(1.0, f64::max);
            let (vs_dense, vs_cartesian) =
                (largest_difference(&pa, &pd), largest_difference(&pa, &pc));
            // Measured from the Cartesian model: ≤ 1.4e-13 m/s² (j = 0, 1e-6) and 7e-13
            // (j = 1e-3, n = 200), relative ≤ 3e-14; the dense ELwm solve itself drifts to
            // 6e-11 at n = 200; momentum residuals ≤ 2.1e-13 N.
            assert!(
                vs_dense < 1e-10 * scale && vs_cartesian < 1e-12 * scale,
                "j = {j:e}, n = {n}: point accelerations differ from the dense solve by \
                 {vs_dense:e} and from the Cartesian model by {vs_cartesian:e} m/s² (scale {scale:e})"
            );
        }
    }
}
