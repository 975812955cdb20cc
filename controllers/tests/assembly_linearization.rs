//! Prop. 4.2 as derived (controllers/src/assembly_linearization.rs) against (a) the
//! Lagrangian evaluated numerically through the plant crate's kinematics, (b) a
//! finite-difference Jacobian of the nonlinear analytic plant; the printed matrices where
//! they differ; controllability; the LQR closed loop; the rod.

#[path = "common/assembly.rs"]
mod assembly_models;

use assembly_models::{asymmetric, realise, rod, state_at, thesis_box};
use nalgebra::{DMatrix, DVector};
use slung_analytic::assembly::assembly_accelerations;
use slung_controllers::assembly_linearization::printed_g_eta;
use slung_controllers::gain_design::is_hurwitz;
use slung_controllers::{
    closed_loop_eigenvalues, controllability, uncontrollable_modes, AssemblyGains,
    AssemblyIntegral, AssemblyLinearization, AssemblyLqrScales, EquilibriumThrust, PayloadFreeAxis,
};
use slung_geometry::{hat, Vec3};
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, Input};

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
}

/// Every point mass of the assembly as (mass, position) at chart coordinates 𝐱 (rest),
/// from the plant crate's kinematics (eqs. `xi`, `xij`).
fn points(
    model: &PayloadAssembly,
    lin: &AssemblyLinearization,
    x: &DVector<f64>,
) -> Vec<(f64, Vec3)> {
    let d = lin.dim();
    let mut z = DVector::zeros(2 * d);
    z.rows_mut(0, d).copy_from(x);
    let s = state_at(model, lin, &Vec3::zeros(), &z);
    let mut out = vec![(model.payload.mass, s.payload.x)];
    for (i, c) in model.carriers.iter().enumerate() {
        for (p, l) in s.link_points(model, i).iter().zip(&c.cable) {
            out.push((l.mass, p.x));
        }
        out.push((c.quadrotor.mass, s.vehicle_point(model, i).x));
    }
    out
}

/// U = −Σ m g e₃·x + Σ fᵢ* e₃·xᵢ: gravity and the constant equilibrium forces.
fn potential(model: &PayloadAssembly, lin: &AssemblyLinearization, x: &DVector<f64>) -> f64 {
    let d = lin.dim();
    let mut z = DVector::zeros(2 * d);
    z.rows_mut(0, d).copy_from(x);
    let s = state_at(model, lin, &Vec3::zeros(), &z);
    let grav: f64 = points(model, lin, x)
        .iter()
        .map(|(m, p)| -m * GRAVITY * p.z)
        .sum();
    let thrust: f64 = (0..model.vehicle_count())
        .map(|i| lin.equilibrium.thrust[i] * s.vehicle_point(model, i).x.z)
        .sum();
    grav + thrust
}

/// (𝐌, 𝐆, 𝐁, ∇U) from the Lagrangian by finite differences: 𝐌 = Σ m JᵀJ (+ J₀ and the
/// link inertias), 𝐆 the Hessian of U (second differences, Richardson-extrapolated),
/// 𝐁 = [∂xᵢ/∂𝐱]ᵀ.
fn lagrangian_matrices(
    model: &PayloadAssembly,
    lin: &AssemblyLinearization,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
    let d = lin.dim();
    let n = model.vehicle_count();
    let h = 1e-6;
    let e = |k: usize, s: f64| {
        let mut v = DVector::zeros(d);
        v[k] = s;
        v
    };
    let np = points(model, lin, &DVector::zeros(d)).len();
    let mut jac = vec![DMatrix::<f64>::zeros(3, d); np];
    for k in 0..d {
        let p = points(model, lin, &e(k, h));
        let m = points(model, lin, &e(k, -h));
        for (a, (pp, mm)) in p.iter().zip(&m).enumerate() {
            jac[a].set_column(k, &((pp.1 - mm.1) / (2.0 * h)));
        }
    }
    let masses: Vec<f64> = points(model, lin, &DVector::zeros(d))
        .iter()
        .map(|p| p.0)
        .collect();
    let mut mm = DMatrix::<f64>::zeros(d, d);
    for (j, m) in jac.iter().zip(&masses) {
        mm += j.transpose() * j * *m;
    }
    // Ω₀ = η̇₀ at the identity; ω_ij = C𝐱̇_ij at q = e₃.
    let mut jw = DMatrix::<f64>::zeros(3, d);
    for r in 0..3 {
        jw[(r, 3 + r)] = 1.0;
    }
    mm += jw.transpose() * model.payload.inertia * &jw;
    for (i, c) in model.carriers.iter().enumerate() {
        for (j, l) in c.cable.iter().enumerate() {
            let k = lin.link_index(i, j);
            mm[(k, k)] += l.inertia;
            mm[(k + 1, k + 1)] += l.inertia;
        }
    }
    // B from the vehicles' Jacobians (the last point of each cable block).
    let mut b = DMatrix::<f64>::zeros(d, 3 * n);
    let mut a = 1;
    for (i, c) in model.carriers.iter().enumerate() {
        a += c.cable.len();
        b.view_mut((0, 3 * i), (d, 3))
            .copy_from(&jac[a].transpose());
        a += 1;
    }
    let hess = |h: f64| {
        let mut g = DMatrix::<f64>::zeros(d, d);
        for r in 0..d {
            for c in r..d {
                let f = |sr: f64, sc: f64| potential(model, lin, &(e(r, sr * h) + e(c, sc * h)));
                let v = (f(1.0, 1.0) - f(1.0, -1.0) - f(-1.0, 1.0) + f(-1.0, -1.0)) / (4.0 * h * h);
                g[(r, c)] = v;
                g[(c, r)] = v;
            }
        }
        g
    };
    let (g1, g2) = (hess(2e-3), hess(1e-3));
    let g = (g2 * 4.0 - g1) / 3.0;
    let grad = DVector::from_iterator(
        d,
        (0..d).map(|k| {
            (potential(model, lin, &e(k, h)) - potential(model, lin, &e(k, -h))) / (2.0 * h)
        }),
    );
    (mm, g, b, grad)
}

#[test]
fn prop_4_2_closed_form_matches_the_lagrangian_evaluated_numerically() {
    for model in [thesis_box(), asymmetric(), rod()] {
        let lin = AssemblyLinearization::new(&model).unwrap();
        let (m, g, b, grad) = lagrangian_matrices(&model, &lin);
        let (em, eg, eb) = (rel(&lin.m, &m), rel(&lin.g, &g), rel(&lin.b, &b));
        println!(
            "{}: D = {}, ‖∇U‖ = {:.2e}, rel. error 𝐌 {em:.2e}, 𝐆 {eg:.2e}, 𝐁 {eb:.2e}",
            model.name,
            lin.dim(),
            grad.norm()
        );
        // The equilibrium thrusts make the configuration stationary.
        assert!(grad.norm() < 1e-8 * model.total_mass(), "{grad}");
        assert!(em < 1e-8 && eb < 1e-8, "{em} {eb}");
        assert!(eg < 1e-6, "{eg}\n{}\n{}", lin.g, g);
    }
}

/// [ẍ₀, Ω̇₀, Cᵀω̇_ij …] of the analytic plant at chart coordinates z with the force
/// uᵢ = uᵢ* + δuᵢ realised exactly by fᵢ and a tilted Rᵢ.
fn plant_output(
    model: &PayloadAssembly,
    lin: &AssemblyLinearization,
    z: &DVector<f64>,
    du: &DVector<f64>,
) -> DVector<f64> {
    let x0_d = Vec3::new(0.44, 0.78, -0.5);
    let mut s = state_at(model, lin, &x0_d, z);
    let mut inputs = Vec::new();
    for i in 0..model.vehicle_count() {
        let u = lin.equilibrium.force[i] + AssemblyLinearization::vehicle_force(du, i);
        let (r, f) = realise(&u);
        s.carriers[i].r = r;
        inputs.push(Input {
            f,
            moment: Vec3::zeros(),
        });
    }
    let acc = assembly_accelerations(model, &s, &inputs, &AssemblyDisturbance::default()).unwrap();
    let d = lin.dim();
    let mut y = DVector::zeros(d);
    for k in 0..3 {
        y[k] = acc.payload_acceleration[k];
        y[3 + k] = acc.payload_angular_acceleration[k];
    }
    for (i, c) in acc.carriers.iter().enumerate() {
        for (j, w) in c.link_angular_accelerations.iter().enumerate() {
            let k = lin.link_index(i, j);
            y[k] = w.x;
            y[k + 1] = w.y;
        }
    }
    y
}

#[test]
fn prop_4_2_matches_the_finite_difference_jacobian_of_the_analytic_plant() {
    for model in [thesis_box(), asymmetric(), rod()] {
        let lin = AssemblyLinearization::new(&model).unwrap();
        let d = lin.dim();
        let m = 3 * model.vehicle_count();
        let h = 1e-6;
        let zero_u = DVector::zeros(m);
        let y0 = plant_output(&model, &lin, &DVector::zeros(2 * d), &zero_u);
        let mut jz = DMatrix::<f64>::zeros(d, 2 * d);
        for k in 0..2 * d {
            let mut zp = DVector::zeros(2 * d);
            zp[k] = h;
            let col = (plant_output(&model, &lin, &zp, &zero_u)
                - plant_output(&model, &lin, &(-&zp), &zero_u))
                / (2.0 * h);
            jz.set_column(k, &col);
        }
        let mut ju = DMatrix::<f64>::zeros(d, m);
        for k in 0..m {
            let mut up = DVector::zeros(m);
            up[k] = h;
            let z0 = DVector::zeros(2 * d);
            let col = (plant_output(&model, &lin, &z0, &up)
                - plant_output(&model, &lin, &z0, &(-&up)))
                / (2.0 * h);
            ju.set_column(k, &col);
        }
        let stiff = -&lin.m_inv * &lin.g;
        let input = &lin.m_inv * &lin.b;
        let e_pos = rel(&jz.columns(0, d).clone_owned(), &stiff);
        let e_vel = jz.columns(d, d).norm();
        let e_u = rel(&ju, &input);
        println!(
            "{}: ‖ẍ(eq)‖ = {:.1e}, rel. error −𝐌⁻¹𝐆 {e_pos:.2e}, 𝐌⁻¹𝐁 {e_u:.2e}, \
             ‖∂/∂𝐱̇‖ = {e_vel:.1e}",
            model.name,
            y0.norm()
        );
        assert!(y0.norm() < 1e-9, "not an equilibrium: {y0}");
        assert!(e_pos < 1e-6, "{e_pos}");
        assert!(e_u < 1e-6, "{e_u}");
        assert!(e_vel < 1e-6 * stiff.norm(), "{e_vel}");
    }
}

#[test]
fn printed_prop_4_2_differs_from_the_derivation_where_documented() {
    let model = thesis_box();
    let lin = AssemblyLinearization::new(&model).unwrap();
    let m0 = model.payload.mass;
    // Symmetric attachments: the minimum-norm balance is the printed m₀/n share, and the
    // derived 𝐆_ηη equals the printed Σ(m₀/n)gρ̂ᵢê₃.
    for (c, f) in model.carriers.iter().zip(&lin.equilibrium.thrust) {
        let printed = (c.total_mass() + m0 / 4.0) * GRAVITY;
        assert!((f - printed).abs() < 1e-12, "{f} vs {printed}");
    }
    let g_eta = lin.g.view((3, 3), (3, 3)).clone_owned();
    let printed = printed_g_eta(&model);
    println!("box 𝐆_ηη = {g_eta}printed {printed}");
    assert!((g_eta - printed).norm() < 1e-12);
    // The printed 𝐌_Ω₀i = M₀ij l_ij ρ̂ᵢC (no ê₃) is not the η₀–link block of the kinetic
    // energy: for link 1 of cable 1 of the box it differs by a whole block.
    let k = lin.link_index(0, 0);
    let c = lin.m.view((3, k), (3, 2)).clone_owned();
    let m01 = model.carriers[0].quadrotor.mass;
    let l = model.carriers[0].cable[0].length;
    let cm = nalgebra::Matrix3x2::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    let rho = hat(&model.carriers[0].attachment);
    let derived = rho * hat(&Vec3::z()) * cm * (m01 * l);
    let print = rho * cm * (m01 * l);
    assert!((c.clone() - derived).norm() < 1e-14);
    println!(
        "𝐌_η,11 = {c}printed 𝐌_Ω₀1 block {print}difference {:.3}",
        (&c - print).norm()
    );
    // Link stiffness: l_ij(fᵢ* − M₀ij g) > 0, the opposite sign of the printed 𝐆ᵢ on the
    // left-hand side of eq. `EOMLin`.
    for i in 0..4 {
        for j in 0..5 {
            let k = lin.link_index(i, j);
            let m0ij = 0.755 + 0.01 * j as f64;
            let expect = 0.15 * (lin.equilibrium.thrust[i] - m0ij * GRAVITY);
            assert!((lin.g[(k, k)] - expect).abs() < 1e-12 && expect > 0.0);
        }
    }
    // Asymmetric attachments: the printed share m₀/n does not balance the payload.
    let a = asymmetric();
    let eq = EquilibriumThrust::minimum_norm(&a).unwrap();
    let share = vec![a.payload.mass * GRAVITY / 3.0; 3];
    let err = EquilibriumThrust::from_tensions(&a, &share).unwrap_err();
    println!("asymmetric: tᵢ = {:?} N; m₀g/n gives: {err}", eq.tension);
}

fn slowest(ev: &[nalgebra::Complex<f64>], k: usize) -> String {
    ev.iter()
        .take(k)
        .map(|l| format!("{:.3}{:+.3}i", l.re, l.im))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn lqr_closed_loops_are_hurwitz_and_the_models_controllable() {
    let scales = AssemblyLqrScales::default();
    for (model, free) in [
        (thesis_box(), PayloadFreeAxis::None),
        (asymmetric(), PayloadFreeAxis::None),
        (rod(), PayloadFreeAxis::Axis(Vec3::x())),
    ] {
        let lin = AssemblyLinearization::with_equilibrium(
            &model,
            EquilibriumThrust::minimum_norm(&model).unwrap(),
            free,
        )
        .unwrap();
        let c = controllability(&lin).unwrap();
        let design = AssemblyGains::lqr(&lin, &scales).unwrap();
        let ev = closed_loop_eigenvalues(&lin, &design.gains).unwrap();
        let fastest = ev.last().unwrap();
        let slow_low: Vec<_> = ev.iter().copied().filter(|l| l.im.abs() < 5.0).collect();
        let zeta = ev
            .iter()
            .map(|l| -l.re / l.norm())
            .fold(f64::INFINITY, f64::min);
        let (ka, kb) = (design.gains.kx[(0, 0)], design.gains.kxdot[(0, 0)]);
        println!(
            "{}: D = {}, PBH worst margin {:.2e}; closed loop: rightmost {}; rightmost with \
             |Im| < 5: {}; least damping ratio {zeta:.3}; leftmost {:.2}{:+.2}i; \
             vehicle 1 gains on δx₀,₁: K_x {ka:.3} N/m, K_ẋ {kb:.3} N s/m",
            model.name,
            lin.dim(),
            c.worst_margin(),
            slowest(&ev, 4),
            slowest(&slow_low, 4),
            fastest.re,
            fastest.im
        );
        assert!(c.is_controllable(), "{:?}", c.uncontrollable());
        assert!(ev.iter().all(|l| l.re < 0.0));
        // The design is the LQR optimum: K = R⁻¹B_uᵀP reproduced.
        let (_, bu) = lin.state_space();
        let k = design.r.clone().try_inverse().unwrap() * bu.transpose() * &design.lqr.p;
        assert!(rel(&k, &design.gains.stacked()) < 1e-12);
    }
}

#[test]
fn rod_rotation_about_its_axis_is_uncontrollable_and_dropped() {
    let model = rod();
    let full = AssemblyLinearization::new(&model).unwrap();
    let c = controllability(&full).unwrap();
    let u = c.uncontrollable();
    println!(
        "rod, all of η₀: uncontrollable eigenvalues {u:?} (margins {:?})",
        c.eigenvalues
            .iter()
            .filter(|e| e.margin <= c.tolerance)
            .map(|e| e.margin)
            .collect::<Vec<_>>()
    );
    // λ = 0 (the rigid-body modes of x₀ and η₀, twelve numerically spread copies) is
    // the only uncontrollable eigenvalue, with one left null vector: the spin rate about
    // b₁, d/dt η₀[0], which no vehicle force can change.
    assert!(u.iter().all(|l| l.norm() < 1e-5));
    let modes = uncontrollable_modes(&full, 1e-10).unwrap();
    for m in &modes {
        println!(
            "uncontrollable: λ = {:.1e}, dominant coordinate {} (weight {:.6})",
            m.lambda.norm(),
            m.coordinate,
            m.weights.max()
        );
    }
    assert_eq!(modes.len(), 1);
    assert_eq!(modes[0].coordinate, "d/dt eta0[0]");
    assert!(modes[0].weights.max() > 1.0 - 1e-9);
    // Its row of 𝐁 and its couplings in 𝐌 and 𝐆 are all zero.
    assert!(full.b.row(3).norm() == 0.0);
    for k in 0..full.dim() {
        if k != 3 {
            assert!(full.m[(3, k)].abs() < 1e-15 && full.g[(3, k)].abs() < 1e-15);
        }
    }
    assert!(AssemblyGains::lqr(&full, &AssemblyLqrScales::default()).is_err());
    let reduced = AssemblyLinearization::rod(&model, Vec3::x()).unwrap();
    assert_eq!(reduced.dim(), full.dim() - 1);
    assert!(controllability(&reduced).unwrap().is_controllable());
}

#[test]
fn rod_integral_loop_is_hurwitz() {
    let model = rod();
    let lin = AssemblyLinearization::rod(&model, Vec3::x()).unwrap();
    let design = AssemblyGains::lqr(&lin, &AssemblyLqrScales::default()).unwrap();
    let mut int = AssemblyIntegral::from_lqr(&lin, &design, 1.0, 1.0).unwrap();
    let r1 = int.decay_rate(&lin, &design.gains);
    int.k_z = int.best_gain(&lin, &design.gains).unwrap();
    let rb = int.decay_rate(&lin, &design.gains);
    let aug = int.augmented_loop(&lin, &design.gains);
    println!(
        "rod integral: decay rate {r1:.3} 1/s at k_z = 1, knee k_z = {:.3} gives {rb:.3} 1/s \
         (PD loop alone {:.3})",
        int.k_z,
        -closed_loop_eigenvalues(&lin, &design.gains).unwrap()[0].re
    );
    assert!(is_hurwitz(&aug));
    assert!(rb > 0.0);
}

#[test]
fn measured_rates_are_the_exact_time_derivatives_of_the_measured_coordinates() {
    use slung_geometry::exp_so3;
    for (model, free) in [
        (asymmetric(), PayloadFreeAxis::None),
        (rod(), PayloadFreeAxis::Axis(Vec3::x())),
    ] {
        let lin = AssemblyLinearization::with_equilibrium(
            &model,
            EquilibriumThrust::minimum_norm(&model).unwrap(),
            free,
        )
        .unwrap();
        let x0_d = Vec3::new(0.1, -0.2, -1.0);
        // A state far from the equilibrium, moving.
        let mut s = slung_plant::AssemblyState::hanging(&model, Vec3::new(0.4, 0.3, -0.7));
        s.payload.r = exp_so3(&Vec3::new(0.5, -0.4, 0.9));
        s.payload.v = Vec3::new(0.3, -0.2, 0.1);
        s.payload.omega = Vec3::new(-0.7, 0.4, 1.1);
        for (i, c) in s.carriers.iter_mut().enumerate() {
            for (j, l) in c.links.iter_mut().enumerate() {
                let a = 0.2 + 0.1 * (i + j) as f64;
                l.q = exp_so3(&Vec3::new(a, -0.5 * a, 0.3)) * Vec3::z();
                let w = Vec3::new(0.5 - a, 0.3 + a, -0.4);
                l.omega = w - l.q * l.q.dot(&w);
            }
        }
        let flow = |h: f64| {
            let mut t = s.clone();
            t.payload.x += s.payload.v * h;
            t.payload.r = s.payload.r * exp_so3(&(s.payload.omega * h));
            for c in t.carriers.iter_mut() {
                for l in c.links.iter_mut() {
                    l.q = exp_so3(&(l.omega * h)) * l.q;
                }
            }
            lin.coordinates(&t, &x0_d).unwrap().0
        };
        let h = 1e-6;
        let fd = (flow(h) - flow(-h)) / (2.0 * h);
        let (_, xd) = lin.coordinates(&s, &x0_d).unwrap();
        let e = (&fd - &xd).norm() / xd.norm();
        println!("{}: ‖d𝐱/dt − 𝐱̇‖/‖𝐱̇‖ = {e:.2e}", model.name);
        assert!(e < 1e-8, "{e}");
    }
}

#[test]
fn closed_loop_eigenvalues_refuses_an_unstable_loop() {
    let model = thesis_box();
    let lin = AssemblyLinearization::new(&model).unwrap();
    let d = lin.dim();
    let zero = AssemblyGains {
        kx: DMatrix::zeros(12, d),
        kxdot: DMatrix::zeros(12, d),
    };
    // Without feedback the rigid-body modes sit at 0: not Hurwitz.
    let e = closed_loop_eigenvalues(&lin, &zero).unwrap_err();
    println!("{e}");
    assert!(e.contains("not Hurwitz"));
    let wrong = AssemblyGains {
        kx: DMatrix::zeros(3, d),
        kxdot: DMatrix::zeros(3, d),
    };
    assert!(closed_loop_eigenvalues(&lin, &wrong).is_err());
}

#[test]
fn integral_decay_rate_saturates_in_k_z_while_damping_is_lost() {
    // Why `best_gain` takes the knee and not the maximiser (docs §8.5).
    let model = rod();
    let lin = AssemblyLinearization::rod(&model, Vec3::x()).unwrap();
    let design = AssemblyGains::lqr(&lin, &AssemblyLqrScales::default()).unwrap();
    let mut int = AssemblyIntegral::from_lqr(&lin, &design, 1.0, 1.0).unwrap();
    let mut table = Vec::new();
    for kz in [0.1, 0.3, 1.0, 2.0, 3.0, 10.0, 30.0, 100.0] {
        int.k_z = kz;
        let ev = int
            .augmented_loop(&lin, &design.gains)
            .complex_eigenvalues();
        let ratio = ev
            .iter()
            .filter(|l| l.re < -1e-9)
            .map(|l| (l.im / l.re).abs())
            .fold(0.0, f64::max);
        let rate = int.decay_rate(&lin, &design.gains);
        println!("k_z = {kz}: decay rate {rate:.3} 1/s, max |Im λ/Re λ| = {ratio:.2}");
        table.push((kz, rate, ratio));
    }
    // The rate grows with k_z and then levels off (within 5 % between 30 and 100) …
    let (r1, r30, r100) = (table[2].1, table[6].1, table[7].1);
    assert!(r1 < r30);
    assert!(
        (r100 - r30).abs() < 0.05 * r30,
        "the rate keeps changing: {table:?}"
    );
    // … while the integral's fast modes lose damping.
    assert!(
        table[7].2 > 3.0 * table[2].2,
        "damping is not lost: {table:?}"
    );
}

/// The design's second-order PBH test against the full one on the thesis' models: the
/// same eigenvalues, margins exact or certified lower bounds above the design's
/// tolerance, the same uncontrollable modes (the rod's dropped spin has none left).
#[test]
fn second_order_pbh_agrees_with_the_full_test_on_the_assemblies() {
    use slung_controllers::gain_design::{pbh_test, pbh_test_second_order};
    let certify_above = slung_controllers::gain_design::STABILISABILITY_TOLERANCE;
    for (model, free) in [
        (thesis_box(), PayloadFreeAxis::None),
        (asymmetric(), PayloadFreeAxis::None),
        (rod(), PayloadFreeAxis::Axis(Vec3::x())),
        (rod(), PayloadFreeAxis::None),
    ] {
        let lin = AssemblyLinearization::with_equilibrium(
            &model,
            EquilibriumThrust::minimum_norm(&model).unwrap(),
            free,
        )
        .unwrap();
        let (a, b) = lin.state_space();
        let full = pbh_test(&a, &b, 1e-10).unwrap();
        let fast = pbh_test_second_order(&a, &b, 1e-10, certify_above).unwrap();
        let mut certified = 0;
        for (e, f) in full.eigenvalues.iter().zip(&fast.eigenvalues) {
            assert_eq!(e.lambda, f.lambda);
            if e.margin.to_bits() != f.margin.to_bits() {
                certified += 1;
                assert!(f.margin > certify_above && f.margin <= e.margin * (1.0 + 1e-9));
            }
        }
        println!(
            "{} ({:?}): {} of {} margins certified; worst margin {:.2e}, worst certificate \
             ratio {:.2e}",
            model.name,
            free,
            certified,
            full.eigenvalues.len(),
            full.worst_margin(),
            full.eigenvalues
                .iter()
                .zip(&fast.eigenvalues)
                .map(|(e, f)| f.margin / e.margin)
                .fold(f64::INFINITY, f64::min)
        );
        assert_eq!(full.uncontrollable(), fast.uncontrollable());
        assert_eq!(full.is_controllable(), fast.is_controllable());
        if free == PayloadFreeAxis::None && model.name == rod().name {
            assert!(
                !fast.is_controllable(),
                "the rod's spin is not controllable"
            );
        } else {
            // Most of the modes are certified: the design's saving.
            assert!(
                certified * 2 > full.eigenvalues.len(),
                "{certified} certified"
            );
        }
    }
}
