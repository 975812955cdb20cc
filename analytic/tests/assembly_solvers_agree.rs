//! The two solves of the Ch. 4 equations agree, and the thesis' own matrix form N Ẍ = P
//! (Prop. 4.1) agrees with them once its misprints are corrected — while the printed N is
//! singular for every cable of two or more links.
//!
//! * `structured_equals_dense`: the O(Σnᵢ) tension/Schur solve and the dense solve in
//!   minimal generalised speeds are two different eliminations of the same mechanics; on
//!   random assemblies (1–4 vehicles, 1–6 links each, random masses, lengths, attachments,
//!   attitudes, rates, thrusts, moments, disturbances) they agree to ≤ 1e-10 relative
//!   (observed ~1e-14: round-off); also with link inertia on some cables
//!   (j = m l²·10^(−3…0)), which the structured solve takes through the joint-force
//!   solve of `chain_joint_force.rs`, and on two cables of 100 strongly bent links.
//! * `corrected_matrix_form_equals_the_solves`: N Ẍ = P assembled term by term from
//!   Prop. 4.1 with the three corrections of docs/derivation-ch4.md §7 (coefficient
//!   M₀,ᵢ,min(j,k) in N_qqi, the row's q̂_ij² on the off-diagonal blocks, l_ij in the
//!   ‖q̇‖² term of P_ij), solved by LU, and converted by ω̇ = q × q̈.
//! * `printed_n_is_singular_for_two_or_more_links`: the smallest singular value of the
//!   printed N relative to its largest, per cable length.
//! * `link_inertia_is_a_smooth_perturbation_of_the_point_mass_model`: the dense solve
//!   with link inertia j tends linearly to the point-mass solve as j → 0 (relative gap
//!   4.8e-6, 4.8e-5, 4.8e-4 at j = 1e-9, 1e-8, 1e-7 kg m² on the box, ≈ j/(m l²)).

mod assembly_common;

use assembly_common::*;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use slung_analytic::assembly::{
    assembly_accelerations_with, AssemblyAccelerations, AssemblySolver,
};
use slung_geometry::{exp_so3, hat, project_tangent, Vec3};
use slung_models::{Carrier, Payload, PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, LinkState};

/// A random assembly and state from `seed`.
fn random_case(
    seed: usize,
    vehicles: usize,
    links: &[usize],
) -> (
    PayloadAssembly,
    AssemblyState,
    Vec<Input>,
    AssemblyDisturbance,
) {
    let r = |k: usize| wobble(seed * 7919 + k);
    let pos = |k: usize, lo: f64, hi: f64| lo + (hi - lo) * 0.5 * (r(k) + 1.0);
    let mut k = 0;
    let mut next = || {
        k += 1;
        k
    };
    let j0 = {
        let d = Vec3::new(
            pos(next(), 0.03, 0.05),
            pos(next(), 0.03, 0.05),
            pos(next(), 0.03, 0.05),
        );
        let rot = exp_so3(&Vec3::new(r(next()), r(next()), r(next())));
        rot * nalgebra::Matrix3::from_diagonal(&d) * rot.transpose()
    };
    let model = PayloadAssembly {
        name: "random".into(),
        payload: Payload {
            name: "payload".into(),
            mass: pos(next(), 0.2, 1.5),
            inertia: j0,
        },
        carriers: (0..vehicles)
            .map(|i| {
                let name = format!("q{i}");
                let ls: Vec<(f64, f64)> = (0..links[i])
                    .map(|_| (pos(next(), 0.005, 0.2), pos(next(), 0.05, 0.4)))
                    .collect();
                Carrier {
                    quadrotor: quadrotor(
                        &name,
                        pos(next(), 0.3, 1.2),
                        Vec3::new(0.5e-2, 0.6e-2, 1.1e-2),
                    ),
                    cable: cable(&name, &ls, 0.0),
                    attachment: Vec3::new(r(next()) * 0.4, r(next()) * 0.4, r(next()) * 0.1),
                }
            })
            .collect(),
    };
    let mut s = AssemblyState::hanging(&model, Vec3::new(r(next()), r(next()), r(next())));
    s.payload.v = Vec3::new(r(next()), r(next()), r(next()));
    s.payload.r = exp_so3(&(Vec3::new(r(next()), r(next()), r(next())) * 1.5));
    s.payload.omega = Vec3::new(r(next()), r(next()), r(next())) * 2.0;
    for c in &mut s.carriers {
        c.r = exp_so3(&(Vec3::new(r(next()), r(next()), r(next())) * 0.8));
        c.omega = Vec3::new(r(next()), r(next()), r(next())) * 2.0;
        for l in &mut c.links {
            let q = (Vec3::z() + Vec3::new(r(next()), r(next()), r(next())) * 0.9).normalize();
            *l = LinkState {
                q,
                omega: project_tangent(&q, &(Vec3::new(r(next()), r(next()), r(next())) * 4.0)),
            };
        }
    }
    let inputs = (0..vehicles)
        .map(|_| Input {
            f: pos(next(), 0.0, 25.0),
            moment: Vec3::new(r(next()), r(next()), r(next())) * 0.05,
        })
        .collect();
    let d = AssemblyDisturbance {
        vehicle_force: (0..vehicles)
            .map(|_| Vec3::new(r(next()), r(next()), r(next())) * 0.3)
            .collect(),
        vehicle_moment: (0..vehicles)
            .map(|_| Vec3::new(r(next()), r(next()), r(next())) * 0.05)
            .collect(),
    };
    (model, s, inputs, d)
}

/// Largest difference between two results relative to the size of the accelerations.
fn relative_gap(a: &AssemblyAccelerations, b: &AssemblyAccelerations) -> f64 {
    let mut scale = 1.0 + b.payload_acceleration.norm() + b.payload_angular_acceleration.norm();
    let mut gap = (a.payload_acceleration - b.payload_acceleration)
        .norm()
        .max((a.payload_angular_acceleration - b.payload_angular_acceleration).norm());
    for (ca, cb) in a.carriers.iter().zip(&b.carriers) {
        gap = gap.max((ca.angular_acceleration - cb.angular_acceleration).norm());
        scale = scale.max(cb.angular_acceleration.norm());
        for (wa, wb) in ca
            .link_angular_accelerations
            .iter()
            .zip(&cb.link_angular_accelerations)
        {
            gap = gap.max((wa - wb).norm());
            scale = scale.max(wb.norm());
        }
    }
    gap / scale
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn structured_equals_dense(
        seed in 0usize..1_000_000,
        links in prop::collection::vec(1usize..=6, 1..=4),
        inertia in any::<bool>(),
    ) {
        // With link inertia on some cables, those take the joint-force solve
        // (chain_joint_force.rs) inside the structured solve; the dense solve carries the
        // inertia in its mass matrix.
        let (model, state, inputs, d) = random_case(seed, links.len(), &links);
        let model = if inertia { with_link_inertia(model, seed) } else { model };
        let a = assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Structured).unwrap();
        let b = assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Dense).unwrap();
        let gap = relative_gap(&a, &b);
        prop_assert!(gap < 1e-10, "relative gap {gap:.3e}");
        for (c, cs) in a.carriers.iter().zip(&state.carriers) {
            for (w, l) in c.link_angular_accelerations.iter().zip(&cs.links) {
                prop_assert!(w.dot(&l.q).abs() < 1e-10 * (1.0 + w.norm()), "ω̇ not tangent");
            }
        }
    }
}

/// The worst relative gap between the structured and the dense solve over 300 random
/// assemblies, with link inertia on some cables or none.
fn worst_structured_vs_dense(inertia: bool) -> f64 {
    let mut worst: f64 = 0.0;
    for seed in 0..300 {
        let links: Vec<usize> = (0..1 + seed % 4).map(|i| 1 + (seed + 3 * i) % 6).collect();
        let (model, state, inputs, d) = random_case(seed, links.len(), &links);
        let model = if inertia {
            with_link_inertia(model, seed)
        } else {
            model
        };
        let a =
            assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Structured)
                .unwrap();
        let b = assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Dense)
            .unwrap();
        worst = worst.max(relative_gap(&a, &b));
    }
    worst
}

#[test]
fn structured_equals_dense_worst_case_is_round_off() {
    for inertia in [false, true] {
        let worst = worst_structured_vs_dense(inertia);
        eprintln!(
            "structured vs dense, 300 random assemblies (link inertia on some cables: \
             {inertia}): worst relative gap {worst:.3e}"
        );
        assert!(
            worst < 1e-12,
            "link inertia {inertia}: worst relative gap {worst:.3e}"
        );
    }
}

/// `model` with link inertia on some cables: cable i keeps point masses when
/// (seed + i) % 3 = 0, otherwise link j gets j_ij = m l² · 10^(−6 … 0), random.
fn with_link_inertia(mut model: PayloadAssembly, seed: usize) -> PayloadAssembly {
    for (i, c) in model.carriers.iter_mut().enumerate() {
        if (seed + i).is_multiple_of(3) {
            continue;
        }
        for (k, l) in c.cable.iter_mut().enumerate() {
            let e = -3.0 + 3.0 * wobble(seed * 131 + i * 17 + k);
            l.inertia = l.mass * l.length * l.length * 10f64.powf(e);
        }
    }
    model
}

#[test]
fn structured_equals_dense_on_long_bent_cables() {
    // Two vehicles on cables of 100 light links each (Σnᵢ = 200), bent by up to ±0.9 rad
    // with large rates: where round-off carried along a chain would show. Point masses
    // (tension solves) and link inertia (joint-force solves).
    for inertia in [0.0, 1e-6, 1e-3] {
        let (mut model, mut state, inputs, d) = random_case(7, 2, &[100, 100]);
        for c in &mut model.carriers {
            for l in &mut c.cable {
                (l.mass, l.length, l.inertia, l.center_of_mass) = (0.005, 0.05, inertia, 0.05);
            }
        }
        for (i, c) in state.carriers.iter_mut().enumerate() {
            for (k, l) in c.links.iter_mut().enumerate() {
                let a = 0.9 * ((k as f64) * 0.7 + i as f64).sin();
                l.q = Vec3::new(a.sin(), 0.5 * a.cos(), a.cos()).normalize();
                l.omega = project_tangent(&l.q, &Vec3::new(5.0 * (k as f64).sin(), -4.0, 3.0));
            }
        }
        let a =
            assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Structured)
                .unwrap();
        let b = assembly_accelerations_with(&model, &state, &inputs, &d, AssemblySolver::Dense)
            .unwrap();
        let gap = relative_gap(&a, &b);
        eprintln!(
            "2 × 100 bent links, j = {inertia:e}: structured vs dense relative gap {gap:.3e}"
        );
        assert!(gap < 1e-10, "j = {inertia:e}: relative gap {gap:.3e}");
    }
}

/// How to read the printed Prop. 4.1.
#[derive(Clone, Copy, Debug)]
struct Reading {
    /// Coefficient of q̈_ik in row (i, j): M₀,ᵢ,min(j,k) (true) or the printed M₀ᵢⱼ.
    min_coefficient: bool,
    /// Off-diagonal N_qqi blocks use the row's q̂_ij² (true) or the printed column q̂_ik².
    row_projection: bool,
    /// P_ij carries M₀ᵢⱼ l_ij‖q̇_ij‖² q_ij (true) or the printed M₀ᵢⱼ‖q̇_ij‖² q_ij.
    length_in_p: bool,
}

const CORRECTED: Reading = Reading {
    min_coefficient: true,
    row_projection: true,
    length_in_p: true,
};

/// N and P of Prop. 4.1 for Ẍ = [ẍ₀, Ω̇₀, q̈_11 … q̈_n,nₙ] (no disturbance: the thesis has
/// none in Ch. 4).
fn matrix_form(
    model: &PayloadAssembly,
    s: &AssemblyState,
    inputs: &[Input],
    rd: Reading,
) -> (DMatrix<f64>, DVector<f64>) {
    let n_links = model.link_count();
    let dim = 6 + 3 * n_links;
    let mut n = DMatrix::<f64>::zeros(dim, dim);
    let mut p = DVector::<f64>::zeros(dim);
    let e3 = Vec3::z();
    let g = GRAVITY;
    let r0 = s.payload.r;
    let w0 = s.payload.omega;
    let mt = model.total_mass();
    let mut jbar = model.payload.inertia;
    let mut n_xw = nalgebra::Matrix3::zeros();
    let mut p_x = e3 * (mt * g);
    let mut p_w = Vec3::zeros();
    let mut col = 6;
    for (i, c) in model.carriers.iter().enumerate() {
        let rho = c.attachment;
        let rh = hat(&rho);
        let mit = c.total_mass();
        let u = -s.carriers[i].r.column(2) * inputs[i].f;
        jbar -= rh * rh * mit;
        n_xw -= r0 * rh * mit;
        p_x += u - r0 * hat(&w0) * hat(&w0) * rho * mit;
        p_w += rh * r0.transpose() * (e3 * (mit * g) + u);
        // M₀ᵢⱼ = mᵢ + Σ_{a<j} m_ia (eq. def3).
        let m0: Vec<f64> = (0..c.cable.len())
            .map(|j| c.quadrotor.mass + c.cable[..j].iter().map(|l| l.mass).sum::<f64>())
            .collect();
        let q: Vec<Vec3> = s.carriers[i].links.iter().map(|l| l.q).collect();
        let qd2: Vec<f64> = s.carriers[i]
            .links
            .iter()
            .map(|l| l.q_dot().norm_squared())
            .collect();
        for j in 0..c.cable.len() {
            let lj = c.cable[j].length;
            let cj = col + 3 * j;
            // Row blocks x₀ and Ω₀, column q_ij.
            n.view_mut((0, cj), (3, 3))
                .copy_from(&(-nalgebra::Matrix3::identity() * (m0[j] * lj)));
            n.view_mut((3, cj), (3, 3))
                .copy_from(&(-(rh * r0.transpose()) * (m0[j] * lj)));
            // Row q_ij.
            let qj2 = hat(&q[j]) * hat(&q[j]);
            n.view_mut((cj, 0), (3, 3)).copy_from(&(-qj2 * m0[j]));
            n.view_mut((cj, 3), (3, 3))
                .copy_from(&(qj2 * r0 * rh * m0[j]));
            for k in 0..c.cable.len() {
                let ck = col + 3 * k;
                let lk = c.cable[k].length;
                let coeff = if rd.min_coefficient {
                    m0[j.min(k)]
                } else {
                    m0[j]
                };
                let blk = if j == k {
                    -nalgebra::Matrix3::identity() * (coeff * lk)
                } else if rd.row_projection {
                    qj2 * (coeff * lk)
                } else {
                    hat(&q[k]) * hat(&q[k]) * (coeff * lk)
                };
                n.view_mut((cj, ck), (3, 3)).copy_from(&blk);
            }
            let lp = if rd.length_in_p { lj } else { 1.0 };
            let pij = -qj2 * (u + e3 * (m0[j] * g))
                + qj2 * r0 * hat(&w0) * hat(&w0) * rho * m0[j]
                + q[j] * (m0[j] * lp * qd2[j]);
            p.rows_mut(cj, 3).copy_from(&pij);
        }
        col += 3 * c.cable.len();
    }
    p_w -= w0.cross(&(jbar * w0));
    n.view_mut((0, 0), (3, 3))
        .copy_from(&(nalgebra::Matrix3::identity() * mt));
    n.view_mut((0, 3), (3, 3)).copy_from(&n_xw);
    n.view_mut((3, 0), (3, 3)).copy_from(&n_xw.transpose());
    n.view_mut((3, 3), (3, 3)).copy_from(&jbar);
    p.rows_mut(0, 3).copy_from(&p_x);
    p.rows_mut(3, 3).copy_from(&p_w);
    (n, p)
}

/// Largest difference of the matrix-form solution from the plant's accelerations,
/// relative to their size.
fn matrix_form_gap(
    model: &PayloadAssembly,
    s: &AssemblyState,
    inputs: &[Input],
    rd: Reading,
) -> f64 {
    let (n, p) = matrix_form(model, s, inputs, rd);
    let x = n.lu().solve(&p).expect("N is invertible");
    let none = AssemblyDisturbance::default();
    let a =
        assembly_accelerations_with(model, s, inputs, &none, AssemblySolver::Structured).unwrap();
    let mut scale = 1.0 + a.payload_acceleration.norm() + a.payload_angular_acceleration.norm();
    let mut gap = (Vec3::new(x[0], x[1], x[2]) - a.payload_acceleration)
        .norm()
        .max((Vec3::new(x[3], x[4], x[5]) - a.payload_angular_acceleration).norm());
    let mut row = 6;
    for (c, cs) in a.carriers.iter().zip(&s.carriers) {
        for (w, l) in c.link_angular_accelerations.iter().zip(&cs.links) {
            let q_ddot = Vec3::new(x[row], x[row + 1], x[row + 2]);
            // q̈ = ω̇ × q − ‖q̇‖² q, so q × q̈ = ω̇ and q·q̈ = −‖q̇‖².
            gap = gap.max((l.q.cross(&q_ddot) - w).norm());
            gap = gap.max((l.q.dot(&q_ddot) + l.q_dot().norm_squared()).abs());
            scale = scale.max(w.norm());
            row += 3;
        }
    }
    gap / scale
}

#[test]
fn corrected_matrix_form_equals_the_solves() {
    let cases = [
        ("box 4×5", thesis_box_4x5()),
        ("asymmetric", asymmetric(0.0)),
    ];
    for (name, model) in cases {
        let s = lively_state(&model, 0.5, 3.0);
        let inputs: Vec<Input> = model
            .carriers
            .iter()
            .enumerate()
            .map(|(i, c)| Input {
                f: c.total_mass() * GRAVITY * (1.2 + 0.1 * i as f64),
                moment: Vec3::new(0.01, -0.02, 0.005 * i as f64),
            })
            .collect();
        let gap = matrix_form_gap(&model, &s, &inputs, CORRECTED);
        eprintln!(
            "{name}: corrected Prop. 4.1 N Ẍ = P vs the tension solve: relative gap {gap:.3e}"
        );
        assert!(gap < 1e-12, "{name}: {gap:.3e}");
        // The printed P_ij (no l_ij in the ‖q̇‖² term) breaks q·q̈ = −‖q̇‖²: visible here
        // because no link is 1 m long.
        let printed_p = Reading {
            length_in_p: false,
            ..CORRECTED
        };
        let gap_p = matrix_form_gap(&model, &s, &inputs, printed_p);
        eprintln!("{name}: with the printed P_ij (l_ij missing): relative gap {gap_p:.3e}");
        assert!(gap_p > 1e-3, "{name}: {gap_p:.3e}");
        // The printed column projection q̂_ik² on the off-diagonal N_qqi blocks (with the
        // coefficient corrected) is invertible but wrong.
        let column = Reading {
            row_projection: false,
            ..CORRECTED
        };
        let gap_c = matrix_form_gap(&model, &s, &inputs, column);
        eprintln!("{name}: with the printed q̂_ik² off-diagonal blocks: relative gap {gap_c:.3e}");
        assert!(gap_c > 1e-3, "{name}: {gap_c:.3e}");
    }
}

/// σ_min/σ_max of N.
fn conditioning(n: &DMatrix<f64>) -> f64 {
    let sv = n.clone().svd(false, false).singular_values;
    sv.min() / sv.max()
}

#[test]
fn printed_n_is_singular_for_two_or_more_links() {
    let eomm3 = Reading {
        min_coefficient: false,
        row_projection: true,
        length_in_p: false,
    };
    let n_block = Reading {
        min_coefficient: false,
        row_projection: false,
        length_in_p: false,
    };
    for links in [1usize, 2, 3, 5] {
        let model = thesis_box(links, 0.01, 0.15, 0.0);
        let s = lively_state(&model, 0.4, 2.0);
        let inputs = vec![
            Input {
                f: 8.0,
                moment: Vec3::zeros()
            };
            4
        ];
        let (c_fix, c_eomm3, c_n) = (
            conditioning(&matrix_form(&model, &s, &inputs, CORRECTED).0),
            conditioning(&matrix_form(&model, &s, &inputs, eomm3).0),
            conditioning(&matrix_form(&model, &s, &inputs, n_block).0),
        );
        eprintln!(
            "nᵢ = {links}: σ_min/σ_max of N — corrected {c_fix:.3e}, printed EOMM3 \
             (M₀ᵢⱼ, q̂_ij²) {c_eomm3:.3e}, printed N_qqi (M₀ᵢⱼ, q̂_ik²) {c_n:.3e}"
        );
        assert!(c_fix > 1e-6, "corrected N is well conditioned: {c_fix:.3e}");
        if links == 1 {
            // One link per cable: min(j, k) = j = k, the print is right.
            assert!(c_eomm3 > 1e-6 && c_n > 1e-6);
        } else {
            assert!(c_eomm3 < 1e-15, "printed EOMM3 N: {c_eomm3:.3e}");
        }
    }
}

#[test]
fn link_inertia_is_a_smooth_perturbation_of_the_point_mass_model() {
    // The dense solve with a link inertia j tends to the point-mass solve as j → 0, and
    // to first order in j: the gap grows ×10 per decade of j (the engine's ~1e-7 kg m²
    // of DESIGN.md §4 is a small, smooth perturbation, not a different model).
    let none = AssemblyDisturbance::default();
    let base = thesis_box_4x5();
    let s = lively_state(&base, 0.5, 3.0);
    let inputs = vec![
        Input {
            f: 9.5,
            moment: Vec3::new(0.01, -0.01, 0.002)
        };
        4
    ];
    let a0 =
        assembly_accelerations_with(&base, &s, &inputs, &none, AssemblySolver::Structured).unwrap();
    let gaps: Vec<f64> = [1e-9, 1e-8, 1e-7]
        .iter()
        .map(|&j| {
            let m = thesis_box(5, 0.01, 0.15, j);
            let a =
                assembly_accelerations_with(&m, &s, &inputs, &none, AssemblySolver::Dense).unwrap();
            relative_gap(&a, &a0)
        })
        .collect();
    eprintln!("dense(j) vs point masses at j = 1e-9, 1e-8, 1e-7 kg m²: relative gaps {gaps:?}");
    for k in 0..2 {
        let ratio = gaps[k + 1] / gaps[k];
        assert!(
            (9.0..=11.0).contains(&ratio),
            "gap ratio per decade {ratio:.3}"
        );
    }
}
