//! Prop. 3.2 against a finite-difference Jacobian of the nonlinear analytic plant, the
//! Hurwitz check of the printed §3.5 gains, and controllability of the linearised model.

use nalgebra::{DMatrix, DVector, Matrix3};
use slung_analytic::VectorField;
use slung_controllers::gain_design::{is_hurwitz, kalman_rank, pbh_test, spectral_abscissa};
use slung_controllers::{CableGains, CableLinearization, LinkBlock, LqrWeights};
use slung_geometry::{exp_so3, hat, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, LinkState, State};

fn ch3_model() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5])
}

/// A chain with different masses and lengths and a small link inertia.
fn uneven_model() -> VehicleModel {
    let mut m = VehicleModel::quadrotor(
        "quadrotor",
        0.8,
        Matrix3::from_diagonal(&Vec3::new(0.01, 0.012, 0.02)),
    )
    .with_cable(&[(0.05, 0.3), (0.2, 0.15), (0.12, 0.4)]);
    for (i, l) in m.cable.iter_mut().enumerate() {
        l.inertia = 1e-4 * (i + 1) as f64;
    }
    m
}

/// The state with coordinates (𝐱, 𝐱̇): qᵢ = exp(ξ̂ᵢ) e₃ with ξᵢ = C𝐱ᵢ (so δqᵢ = ξᵢ × e₃),
/// ωᵢ = C𝐱̇ᵢ projected onto the tangent plane at qᵢ.
fn state_at(n: usize, z: &DVector<f64>) -> State {
    let d = 3 + 2 * n;
    let links = (0..n)
        .map(|i| {
            let xi = Vec3::new(z[3 + 2 * i], z[3 + 2 * i + 1], 0.0);
            let q = exp_so3(&xi) * Vec3::z();
            let w = Vec3::new(z[d + 3 + 2 * i], z[d + 3 + 2 * i + 1], 0.0);
            LinkState {
                q,
                omega: w - q * q.dot(&w),
            }
        })
        .collect();
    State {
        t: 0.0,
        body: slung_plant::RigidBodyState {
            x: Vec3::new(z[0], z[1], z[2]),
            v: Vec3::new(z[d], z[d + 1], z[d + 2]),
            r: Matrix3::identity(),
            omega: Vec3::zeros(),
        },
        links,
    }
}

/// The input and attitude that realise the force u = −fRe₃ = −M₀₀ g e₃ + δu exactly.
fn realise(state: &mut State, m00: f64, du: &Vec3) -> Input {
    let u = -Vec3::z() * (m00 * GRAVITY) + du;
    let f = u.norm();
    let b3 = -u / f;
    let axis = Vec3::z().cross(&b3);
    let angle = axis.norm().atan2(Vec3::z().dot(&b3));
    state.body.r = if axis.norm() > 0.0 {
        exp_so3(&(axis.normalize() * angle))
    } else {
        Matrix3::identity()
    };
    Input {
        f,
        moment: Vec3::zeros(),
    }
}

/// [ẍ, Cᵀω̇₁, …, Cᵀω̇ₙ] of the nonlinear plant.
fn output(field: &mut VectorField, state: &State, input: &Input) -> DVector<f64> {
    let acc = field.accelerations(state, input);
    let n = state.links.len();
    let mut y = DVector::zeros(3 + 2 * n);
    for k in 0..3 {
        y[k] = acc.x_ddot[k];
    }
    for (i, w) in acc.link_omega_dot.iter().enumerate() {
        y[3 + 2 * i] = w.x;
        y[3 + 2 * i + 1] = w.y;
    }
    y
}

/// The finite-difference Jacobians of the second-order dynamics at the hanging
/// equilibrium: (∂/∂𝐱, ∂/∂𝐱̇, ∂/∂δu).
fn jacobians(model: &VehicleModel) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = model.link_count();
    let d = 3 + 2 * n;
    let m00 = model.total_mass();
    let mut field = VectorField::new(model.clone(), Disturbance::none(), Default::default());
    let h = 1e-6;
    let eval = |field: &mut VectorField, z: &DVector<f64>, du: &Vec3| {
        let mut s = state_at(n, z);
        let input = realise(&mut s, m00, du);
        output(field, &s, &input)
    };
    let mut jz = DMatrix::zeros(d, 2 * d);
    for k in 0..2 * d {
        let mut zp = DVector::zeros(2 * d);
        zp[k] = h;
        let zm = -&zp;
        let col = (eval(&mut field, &zp, &Vec3::zeros()) - eval(&mut field, &zm, &Vec3::zeros()))
            / (2.0 * h);
        jz.set_column(k, &col);
    }
    let mut ju = DMatrix::zeros(d, 3);
    for k in 0..3 {
        let mut du = Vec3::zeros();
        du[k] = h;
        let z0 = DVector::zeros(2 * d);
        let col = (eval(&mut field, &z0, &du) - eval(&mut field, &z0, &-du)) / (2.0 * h);
        ju.set_column(k, &col);
    }
    (
        jz.columns(0, d).clone_owned(),
        jz.columns(d, d).clone_owned(),
        ju,
    )
}

fn check_against_plant(model: &VehicleModel) {
    let lin = CableLinearization::new(model);
    let (jx, jv, ju) = jacobians(model);
    let expect_x = -&lin.m_inv * &lin.g;
    let expect_u = &lin.m_inv * &lin.b;
    let ex = (&jx - &expect_x).norm() / expect_x.norm();
    let eu = (&ju - &expect_u).norm() / expect_u.norm();
    println!(
        "{}: ‖FD − (−𝐌⁻¹𝐆)‖/‖𝐌⁻¹𝐆‖ = {ex:.2e}, ‖FD − 𝐌⁻¹𝐁‖/‖𝐌⁻¹𝐁‖ = {eu:.2e}, ‖∂/∂𝐱̇‖ = {:.2e}",
        model.name,
        jv.norm()
    );
    assert!(
        ex < 1e-7,
        "position Jacobian differs by {ex:.3e}\nFD {jx}\nclosed form {expect_x}"
    );
    assert!(
        eu < 1e-7,
        "input Jacobian differs by {eu:.3e}\nFD {ju}\nclosed form {expect_u}"
    );
    assert!(jv.norm() < 1e-6, "velocity Jacobian is not zero: {jv}");
}

#[test]
fn prop_3_2_matches_the_finite_difference_jacobian_of_the_plant() {
    check_against_plant(&ch3_model());
}

#[test]
fn prop_3_2_matches_for_uneven_links_with_inertia() {
    let mut m = uneven_model();
    m.name = "uneven".into();
    check_against_plant(&m);
}

#[test]
fn prop_3_2_matrices_have_the_printed_structure() {
    // 𝐌_xq,i = −M₀ᵢ ê₃C, 𝐌_qq,ij = Mᵢⱼ I₂, 𝐆 = diag(Σ_{a≥i} m_a g lᵢ I₂) for the §3.5 vehicle:
    // M₀ᵢ = (6 − i)·0.1·0.1, Mᵢⱼ = (6 − max(i,j))·0.1·0.01.
    let lin = CableLinearization::new(&ch3_model());
    let c = nalgebra::Matrix3x2::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    let e3c = hat(&Vec3::z()) * c;
    for i in 0..5 {
        let hanging = (5 - i) as f64 * 0.1;
        let blk = lin.m.view((0, 3 + 2 * i), (3, 2));
        assert!((blk - (-e3c * hanging * 0.1)).norm() < 1e-15);
        for j in 0..5 {
            let mij = (5 - i.max(j)) as f64 * 0.1 * 0.01;
            let b = lin.m.view((3 + 2 * i, 3 + 2 * j), (2, 2));
            assert!((b - nalgebra::Matrix2::identity() * mij).norm() < 1e-15);
        }
        assert!((lin.g[(3 + 2 * i, 3 + 2 * i)] - hanging * GRAVITY * 0.1).abs() < 1e-14);
    }
    assert!((&lin.m - lin.m.transpose()).norm() == 0.0);
}

#[test]
fn printed_gains_are_hurwitz_only_when_the_links_push_along_their_deflection() {
    let lin = CableLinearization::new(&ch3_model());
    let mut report = Vec::new();
    for b in LinkBlock::ALL {
        let a = CableGains::thesis_ch3(b).closed_loop(&lin);
        let s = spectral_abscissa(&a);
        let mut e: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
        e.sort_by(|x, y| y.re.total_cmp(&x.re));
        println!(
            "{b:?}: max Re λ(𝔸) = {s:.5}; rightmost {:.4}{:+.4}i, {:.4}{:+.4}i",
            e[0].re, e[0].im, e[2].re, e[2].im
        );
        report.push((b, s));
    }
    let s = |b: LinkBlock| report.iter().find(|r| r.0 == b).unwrap().1;
    // As printed (I₃ₓ₂ on Cᵀξᵢ), and its negation: unstable.
    assert!((s(LinkBlock::Printed) - 0.73405).abs() < 1e-4);
    assert!((s(LinkBlock::NegatedPrinted) - 0.73405).abs() < 1e-4);
    assert!((s(LinkBlock::AgainstDeflection) - 4.94805).abs() < 1e-4);
    // Along the deflection: Hurwitz, slowest mode −0.505 ± 1.950i.
    assert!((s(LinkBlock::AlongDeflection) + 0.50521).abs() < 1e-4);
}

#[test]
fn lqr_on_the_thesis_vehicle_is_stabilising() {
    let lin = CableLinearization::new(&ch3_model());
    let (g, design) = CableGains::lqr(&lin, &LqrWeights::default()).unwrap();
    let a = g.closed_loop(&lin);
    assert!(is_hurwitz(&a));
    assert!((&a - &design.closed_loop).norm() < 1e-9 * a.norm());
    println!(
        "LQR (default weights): k_x = {:.3}, k_v = {:.3}, max Re λ = {:.4}",
        g.kx[(0, 0)],
        g.kxdot[(0, 0)],
        spectral_abscissa(&a)
    );
}

#[test]
fn linearised_cable_is_controllable_for_n_up_to_20() {
    for n in [0usize, 1, 2, 5, 10, 20] {
        let model = VehicleModel::quadrotor("q", 0.5, Matrix3::identity() * 0.01)
            .with_cable(&vec![(0.1, 0.1); n]);
        let lin = CableLinearization::new(&model);
        let (a, b) = lin.state_space();
        let c = pbh_test(&a, &b, 1e-10).unwrap();
        println!("n = {n}: PBH worst margin {:.3e}", c.worst_margin());
        assert!(c.is_controllable(), "n = {n}: {:?}", c.uncontrollable());
        // The Kalman matrix is only usable for the smallest chains: its blocks grow like
        // ‖A‖^k (‖A‖ ≈ g/l = 98 1/s²), so already for n = 2 its numerical rank is 8 of 14.
        if n <= 1 {
            assert_eq!(kalman_rank(&a, &b, 1e-10), a.nrows());
        }
    }
}

#[test]
fn lqr_and_lyapunov_for_twenty_links() {
    let model =
        VehicleModel::quadrotor("q", 0.5, Matrix3::identity() * 0.01)
            .with_cable(&vec![(0.05, 0.05); 20]);
    let lin = CableLinearization::new(&model);
    let t0 = std::time::Instant::now();
    let (g, design) = CableGains::lqr(&lin, &LqrWeights::default()).unwrap();
    let (a, b) = lin.state_space();
    let (q, r) = LqrWeights::default().matrices(20);
    let res = slung_controllers::gain_design::care_residual(&a, &b, &q, &r, &design.p);
    let acl = g.closed_loop(&lin);
    assert!(is_hurwitz(&acl));
    let p = slung_controllers::gain_design::lyapunov(&acl, &DMatrix::identity(86, 86)).unwrap();
    let lres =
        slung_controllers::gain_design::lyapunov_residual(&acl, &p, &DMatrix::identity(86, 86));
    println!(
        "n = 20 (86 states): CARE residual {res:.2e} (‖P‖ = {:.2e}), Lyapunov residual {lres:.2e}, {:.2} s",
        design.p.norm(),
        t0.elapsed().as_secs_f64()
    );
    assert!(res < 1e-8 * design.p.norm().max(1.0));
    assert!(lres < 1e-9 * p.norm());
    assert!(p.clone().cholesky().is_some());
}
