//! The O(n) recursion and the thesis' dense ELwm solve give the same accelerations.

use nalgebra::Matrix3;
use proptest::prelude::*;
use slung_analytic::{Solver, VectorField};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, LinkState, RigidBodyState, State};

fn model(links: &[(f64, f64)], inertia: f64) -> VehicleModel {
    let mut m = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(links);
    for l in &mut m.cable {
        l.inertia = inertia;
    }
    m
}

fn v3(r: f64) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn recursive_equals_dense(
        n in 1usize..8,
        seed in prop::collection::vec((v3(1.0), v3(3.0), 0.01..0.5f64, 0.05..0.5f64), 8),
        rot in v3(2.0), v in v3(1.0), f in 0.0..20.0f64, inertia in prop::sample::select(vec![0.0, 1e-6, 1e-3]),
    ) {
        let links: Vec<(f64, f64)> = seed[..n].iter().map(|s| (s.2, s.3)).collect();
        let m = model(&links, inertia);
        let mut st = State::hanging(&m, Vec3::zeros());
        st.body = RigidBodyState { x: Vec3::zeros(), v, r: exp_so3(&rot), omega: Vec3::new(0.3, -0.2, 0.1) };
        for (i, s) in seed[..n].iter().enumerate() {
            let q = (Vec3::z() + s.0).normalize();
            st.links[i] = LinkState { q, omega: project_tangent(&q, &s.1) };
        }
        let input = Input { f, moment: Vec3::new(0.01, -0.02, 0.005) };
        let dist = Disturbance::fixed(Vec3::new(0.1, -0.2, 0.3), Vec3::zeros());
        let a = VectorField::new(m.clone(), dist.clone(), Solver::Recursive).accelerations(&st, &input);
        let b = VectorField::new(m, dist, Solver::Dense).accelerations(&st, &input);
        let scale = 1.0 + b.x_ddot.norm() + b.link_omega_dot.iter().map(|w| w.norm()).fold(0.0, f64::max);
        prop_assert!((a.x_ddot - b.x_ddot).norm() < 1e-9 * scale, "ẍ {:?} vs {:?}", a.x_ddot, b.x_ddot);
        for i in 0..n {
            prop_assert!((a.link_omega_dot[i] - b.link_omega_dot[i]).norm() < 1e-9 * scale,
                "link {i}: {:?} vs {:?}", a.link_omega_dot[i], b.link_omega_dot[i]);
            prop_assert!(a.link_omega_dot[i].dot(&st.links[i].q).abs() < 1e-9 * scale);
        }
    }
}
