//! The rapier assembly plant (thesis Ch. 4) on cases with answers computable by hand.
//! Each test is named after the mistake it would catch.

mod assembly_common;

use nalgebra::{DMatrix, DVector};
use slung_engine::{engine_equivalent_assembly, EngineOptions, RapierAssemblyPlant};
use slung_geometry::{exp_so3, project_tangent, Mat3, Vec3};
use slung_models::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec};
use slung_models::thesis_ch4::{ch4_box, ch4_box_heavy, ch4_quadrotor, ch4_rod};
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, LinkState, Plant, PlantError};

const DT: f64 = 1e-3;

fn plant(model: &PayloadAssembly, s: AssemblyState, substeps: usize) -> RapierAssemblyPlant {
    RapierAssemblyPlant::new(
        model.clone(),
        s,
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps,
            link_inertia: 1e-7,
        },
    )
    .unwrap_or_else(|e| panic!("the engine builds {}: {e}", model.name))
}

fn rx(deg: f64) -> Mat3 {
    exp_so3(&(Vec3::x() * deg.to_radians()))
}

fn ry(deg: f64) -> Mat3 {
    exp_so3(&(Vec3::y() * deg.to_radians()))
}

/// The thrusts that hold `model` at rest, level, cables vertical: vehicle i lifts its own
/// cable and vehicle, M_iT g, plus the vertical tension Tᵢ its cable pulls the payload up
/// with. Statics of the payload: Σ Tᵢ = m₀ g and Σ ρᵢ × (−Tᵢ e₃) = 0, i.e. Σ Tᵢ ρᵢ₁ =
/// Σ Tᵢ ρᵢ₂ = 0; the least-norm solution of those three equations (unique for n = 3).
fn static_thrusts(model: &PayloadAssembly) -> Vec<f64> {
    let n = model.carriers.len();
    let a = DMatrix::from_fn(3, n, |r, i| {
        let rho = model.carriers[i].attachment;
        [1.0, rho.x, rho.y][r]
    });
    let b = DVector::from_column_slice(&[model.payload.mass * GRAVITY, 0.0, 0.0]);
    let t = a.clone().pseudo_inverse(1e-12).expect("pseudo-inverse") * b;
    assert!(
        (&a * &t - DVector::from_column_slice(&[model.payload.mass * GRAVITY, 0.0, 0.0])).norm()
            < 1e-12
    );
    model
        .carriers
        .iter()
        .zip(t.iter())
        .map(|(c, t)| c.total_mass() * GRAVITY + t)
        .collect()
}

fn thrusts(f: &[f64]) -> Vec<Input> {
    f.iter()
        .map(|&f| Input {
            f,
            moment: Vec3::zeros(),
        })
        .collect()
}

/// Largest distance of the payload, the link directions and the vehicle attitudes from
/// `s0`, and the largest speed.
fn distance_from(s: &AssemblyState, s0: &AssemblyState) -> (f64, f64) {
    let mut d = (s.payload.x - s0.payload.x)
        .norm()
        .max((s.payload.r - s0.payload.r).norm());
    let mut v = s.payload.v.norm().max(s.payload.omega.norm());
    for (c, c0) in s.carriers.iter().zip(&s0.carriers) {
        d = d.max((c.r - c0.r).norm());
        v = v.max(c.omega.norm());
        for (l, l0) in c.links.iter().zip(&c0.links) {
            d = d.max((l.q - l0.q).norm());
            v = v.max(l.omega.norm());
        }
    }
    (d, v)
}

#[test]
fn static_hover_thrusts_hold_every_assembly_at_rest_so_attachments_and_masses_are_in_place() {
    for model in [
        ch4_box(),
        ch4_box_heavy(),
        ch4_rod(),
        assembly_common::asymmetric(),
    ] {
        let s0 = AssemblyState::hanging(&model, Vec3::new(1.0, 4.8, 0.0));
        let f = static_thrusts(&model);
        if model.name == "ch4-box" {
            // Symmetric corners: each vehicle lifts a quarter of the box.
            for fi in &f {
                assert!(
                    (fi - (0.755 + 0.05 + 0.125) * GRAVITY).abs() < 1e-12,
                    "{fi}"
                );
            }
        }
        // The equilibrium is exact for any step; 4 substeps keep the test quick.
        let mut p = plant(&model, s0.clone(), 4);
        let u = thrusts(&f);
        for _ in 0..300 {
            p.step(&u, DT).unwrap();
        }
        let (d, v) = distance_from(&p.assembly_state(), &s0);
        assert!(
            d < 1e-10 && v < 1e-10,
            "{}: moved {d:.3e}, speed {v:.3e}",
            model.name
        );
        // And one vehicle with 1 % less thrust does not hold: the test can fail.
        let mut u_off = u.clone();
        u_off[0].f *= 0.99;
        let mut p = plant(&model, s0.clone(), 4);
        for _ in 0..100 {
            p.step(&u_off, DT).unwrap();
        }
        let (d, _) = distance_from(&p.assembly_state(), &s0);
        assert!(
            d > 1e-5,
            "{}: an unbalanced vehicle left it at rest",
            model.name
        );
    }
}

/// The §4.5 tilted case: payload R_x(30°), vehicles R_y(−35°) and I, two cables curved,
/// plus velocities everywhere.
fn tilted_box_state(model: &PayloadAssembly) -> AssemblyState {
    let mut s = AssemblyState::hanging(model, Vec3::new(2.4, 0.8, -1.0));
    s.payload.r = rx(30.0);
    s.payload.v = Vec3::new(0.1, -0.3, 0.2);
    s.payload.omega = Vec3::new(0.4, -0.2, 0.1);
    for (i, c) in s.carriers.iter_mut().enumerate() {
        c.r = if i % 2 == 0 {
            ry(-35.0)
        } else {
            Mat3::identity()
        };
        c.omega = Vec3::new(0.3, -0.1 * i as f64, 0.2);
        let n = c.links.len();
        for (j, l) in c.links.iter_mut().enumerate() {
            // Cables 1 and 3 curve along e₁; the others lean along e₂.
            let a = if i % 2 == 0 {
                0.25 * (j as f64 - 2.0)
            } else {
                0.1
            };
            let q = if i % 2 == 0 {
                Vec3::new(a.sin(), 0.0, a.cos())
            } else {
                Vec3::new(0.0, -a.sin(), a.cos())
            };
            *l = LinkState {
                q,
                omega: project_tangent(&q, &Vec3::new(0.5, -0.3 * j as f64, 0.2 + 0.1 * n as f64)),
            };
        }
    }
    s
}

fn max_state_error(a: &AssemblyState, b: &AssemblyState) -> f64 {
    let mut e = [
        (a.payload.x - b.payload.x).norm(),
        (a.payload.v - b.payload.v).norm(),
        (a.payload.r - b.payload.r).norm(),
        (a.payload.omega - b.payload.omega).norm(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    for (c, d) in a.carriers.iter().zip(&b.carriers) {
        e = e.max((c.r - d.r).norm()).max((c.omega - d.omega).norm());
        for (l, m) in c.links.iter().zip(&d.links) {
            e = e.max((l.q - m.q).norm()).max((l.omega - m.omega).norm());
        }
    }
    e
}

#[test]
fn state_written_is_the_state_read_so_the_boundary_frames_agree() {
    let model = ch4_box_heavy();
    let s0 = tilted_box_state(&model);
    let p = plant(&model, s0.clone(), 1);
    let s = p.assembly_state();
    let e = max_state_error(&s, &s0);
    assert!(e < 1e-12, "read back {e:.3e} from what was written");
    assert_eq!(s.t, s0.t);
    assert_eq!(p.name(), "rapier");
    assert_eq!(p.model().as_assembly(), Some(&model));
}

#[test]
fn engine_bodies_sit_where_the_thesis_kinematics_put_them() {
    // x_i = x₀ + R₀ρᵢ − Σ l q and x_ij = x₀ + R₀ρᵢ − Σ_{a>j} l q (eqs. xi, xij), from the
    // engine's own poses: at the start, and after 0.3 s of free swinging (joints hold).
    let model = ch4_box_heavy();
    let s0 = tilted_box_state(&model);
    let mut p = plant(&model, s0, 4);
    for step in 0..=300 {
        if step % 150 == 0 {
            let s = p.assembly_state();
            let pts = p.body_points().unwrap();
            assert!((pts.payload - s.payload.x).norm() < 1e-12);
            for i in 0..model.vehicle_count() {
                let want = s.vehicle_point(&model, i).x;
                let e = (pts.vehicles[i] - want).norm();
                assert!(e < 1e-10, "t = {}: vehicle {i} {e:.3e} m off", s.t);
                for (j, want) in s.link_points(&model, i).iter().enumerate() {
                    let e = (pts.links[i][j] - want.x).norm();
                    assert!(e < 1e-10, "t = {}: link ({i}, {j}) {e:.3e} m off", s.t);
                }
            }
        }
        p.step(&thrusts(&[0.0; 4]), DT).unwrap();
    }
}

#[test]
fn free_fall_moves_everything_like_a_point_in_gravity_so_no_force_is_applied_twice() {
    // Zero input: every body falls with g and the configuration stays as it is. rapier's
    // symplectic Euler gives v_N = N h g and x_N = h² g N(N + 1)/2 = ½ g t (t + h).
    let model = ch4_box();
    let mut s0 = AssemblyState::hanging(&model, Vec3::new(0.5, -0.2, -3.0));
    s0.payload.v = Vec3::new(0.2, -0.1, -1.0);
    for c in &mut s0.carriers {
        for l in &mut c.links {
            l.q = Vec3::new(0.3, 0.4, 0.0).normalize().scale(0.6) + Vec3::new(0.0, 0.0, 0.8);
            l.q.normalize_mut();
        }
    }
    let substeps = 8;
    let h = DT / substeps as f64;
    let mut p = plant(&model, s0.clone(), substeps);
    let steps = 400;
    for _ in 0..steps {
        p.step(&thrusts(&[0.0; 4]), DT).unwrap();
    }
    let s = p.assembly_state();
    let t = steps as f64 * DT;
    let fall = Vec3::new(0.0, 0.0, 0.5 * GRAVITY * t * (t + h));
    let want = s0.payload.x + s0.payload.v * t + fall;
    let e = (s.payload.x - want).norm();
    assert!(e < 1e-9, "payload {e:.3e} m from ½ g t (t + h)");
    let ev = (s.payload.v - (s0.payload.v + Vec3::z() * GRAVITY * t)).norm();
    assert!(ev < 1e-9, "payload velocity {ev:.3e} m/s off");
    let mut rigid = s0.clone();
    rigid.payload = s.payload;
    let (d, _) = distance_from(&s, &rigid);
    assert!(
        d < 1e-9,
        "the configuration changed by {d:.3e} in free fall"
    );
}

/// The exact period of a pendulum of amplitude θ₀ and small-angle frequency ω₀:
/// (2π/ω₀) / AGM(1, cos(θ₀/2)).
fn pendulum_period(omega0: f64, theta0: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (theta0 / 2.0).cos());
    while (a - b).abs() > 1e-16 {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    2.0 * std::f64::consts::PI / omega0 / a
}

/// Period of `angle` (sampled every DT) from its upward zero crossings, linearly
/// interpolated, averaged over every full period seen.
fn measured_period(angle: &[f64]) -> f64 {
    let crossings: Vec<f64> = angle
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(k, w)| (k as f64 + w[0] / (w[0] - w[1])) * DT)
        .collect();
    assert!(crossings.len() >= 3, "only {} crossings", crossings.len());
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// One vehicle (m₁) on one link whose point mass and payload (m₂ = m₀ + m₁₁) hang at the
/// payload's centre of mass (ρ = 0), held by a constant thrust f. The vehicle's attitude
/// cannot change (the joint is at its centre of mass), so the thrust stays vertical, and
/// the relative position r = l q obeys r̈ = (f/m₁) e₃ − (tension) q: a pendulum in
/// gravity f/m₁. With the link's rotational inertia I: ω₀² = μ l (f/m₁) / (μ l² + I),
/// μ = m₁m₂/(m₁ + m₂).
fn pendulum_error(substeps: usize) -> f64 {
    let l = 0.8;
    let model = AssemblySpec::new(
        "pendulum",
        PayloadSpec::solid(
            "bob",
            0.3,
            PayloadShape::Box {
                b1: 0.1,
                b2: 0.1,
                b3: 0.1,
            },
        ),
    )
    .with_carrier(
        ch4_quadrotor(),
        vec![LinkSpec::point_mass(0.02, l)],
        Vec3::zeros(),
    )
    .build()
    .unwrap();
    let theta0: f64 = 0.3;
    let mut s0 = AssemblyState::hanging(&model, Vec3::zeros());
    s0.carriers[0].links[0].q = Vec3::new(theta0.sin(), 0.0, theta0.cos());
    let f = model.hover_thrust();
    let link_inertia = 1e-7;
    let mut p = RapierAssemblyPlant::new(
        model.clone(),
        s0,
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps,
            link_inertia,
        },
    )
    .unwrap();
    let (m1, m2) = (0.755, 0.3 + 0.02);
    let mu = m1 * m2 / (m1 + m2);
    let omega0 = (mu * l * (f / m1) / (mu * l * l + link_inertia)).sqrt();
    let want = pendulum_period(omega0, theta0);
    let u = thrusts(&[f]);
    let mut angle = Vec::new();
    while angle.len() as f64 * DT < 3.2 * want {
        let q = p.assembly_state().carriers[0].links[0].q;
        angle.push(q.x.atan2(q.z));
        p.step(&u, DT).unwrap();
    }
    (measured_period(&angle) - want) / want
}

#[test]
fn one_vehicle_on_one_link_swings_with_the_pendulum_period() {
    // Symplectic Euler's period error for an oscillator is −(ω₀h)²/24 + O(h⁴) relative
    // (≈ 6e-7 at one 1 ms substep here): second order, so 16 substeps cut it 256-fold. The
    // bound is twice the leading term plus 5e-9 for the zero-crossing interpolation of
    // 1 ms samples; a wrong mass, length or gravity would be off by ≥ 1e-3.
    let omega0 = (GRAVITY * 1.075 / 0.755 / 0.8).sqrt();
    let mut errors = Vec::new();
    for substeps in [1, 16] {
        let e = pendulum_error(substeps);
        let h = DT / substeps as f64;
        let bound = (omega0 * h).powi(2) / 12.0 + 5e-9;
        println!(
            "pendulum period relative error at {substeps} substeps: {e:.3e} (bound {bound:.2e})"
        );
        assert!(
            e.abs() < bound,
            "{substeps} substeps: period off by {e:.3e}"
        );
        errors.push(e);
    }
    let ratio = errors[0] / errors[1];
    assert!(
        (128.0..512.0).contains(&ratio),
        "not second order in h: ratio {ratio:.1}"
    );
}

#[test]
fn a_disturbance_moment_is_added_to_the_input_moment_of_its_vehicle() {
    let model = ch4_rod();
    let s0 = tilted_rod_state(&model);
    let m = Vec3::new(0.01, -0.02, 0.005);
    let f = static_thrusts(&model);
    let mut by_input = plant(&model, s0.clone(), 4);
    let mut by_disturbance = RapierAssemblyPlant::new(
        model.clone(),
        s0.clone(),
        AssemblyDisturbance {
            vehicle_force: vec![],
            vehicle_moment: vec![Vec3::zeros(), m],
        },
        EngineOptions {
            substeps: 4,
            link_inertia: 1e-7,
        },
    )
    .unwrap();
    let mut u = thrusts(&f);
    let u_dist = u.clone();
    u[1].moment = m;
    for _ in 0..200 {
        by_input.step(&u, DT).unwrap();
        by_disturbance.step(&u_dist, DT).unwrap();
    }
    let (a, b) = (by_input.assembly_state(), by_disturbance.assembly_state());
    let e = max_state_error(&a, &b);
    assert!(e < 1e-12, "{e:.3e}");
    // The moment did something: vehicle 2 turned.
    assert!((a.carriers[1].r - s0.carriers[1].r).norm() > 1e-3);
}

#[test]
fn a_disturbance_force_acts_on_its_own_vehicle_like_thrust() {
    // The asymmetric assembly at rest with vehicle 2's thrust replaced by the same force
    // as a disturbance on vehicle 2 stays at rest; put on vehicle 1 instead, it does not.
    let model = assembly_common::asymmetric();
    let s0 = AssemblyState::hanging(&model, Vec3::zeros());
    let f = static_thrusts(&model);
    let mut u = thrusts(&f);
    u[1].f = 0.0;
    let lift = Vec3::new(0.0, 0.0, -f[1]);
    for (on, stays) in [(1, true), (0, false)] {
        let mut force = vec![Vec3::zeros(); 3];
        force[on] = lift;
        let mut p = RapierAssemblyPlant::new(
            model.clone(),
            s0.clone(),
            AssemblyDisturbance {
                vehicle_force: force,
                vehicle_moment: vec![],
            },
            EngineOptions {
                substeps: 4,
                link_inertia: 1e-7,
            },
        )
        .unwrap();
        for _ in 0..100 {
            p.step(&u, DT).unwrap();
        }
        let (d, _) = distance_from(&p.assembly_state(), &s0);
        assert_eq!(d < 1e-10, stays, "force on vehicle {on}: moved {d:.3e}");
    }
}

/// Vehicle i is joined at its centre of mass, so the cable exerts no moment on it: with
/// Ωᵢ(0) = 0 and no input moment Rᵢ stays Rᵢ(0) (thesis eq. EOMM4). The engine's
/// reduced coordinates get this only up to its O(h) error (the vehicle's world rotation
/// is composed through every link's joint); a cable joined off the centre of mass would
/// turn the vehicle at O(1).
#[test]
fn a_vehicle_without_moment_keeps_its_attitude_to_first_order_in_h() {
    let model = ch4_rod();
    let mut s0 = tilted_rod_state(&model);
    s0.carriers[1].omega = Vec3::zeros();
    let f = static_thrusts(&model);
    let drift = |substeps: usize| {
        let mut p = plant(&model, s0.clone(), substeps);
        for _ in 0..300 {
            p.step(&thrusts(&f), DT).unwrap();
        }
        let s = p.assembly_state();
        (0..2)
            .map(|i| (s.carriers[i].r - s0.carriers[i].r).norm())
            .fold(0.0, f64::max)
    };
    let d: Vec<f64> = [2, 4, 8].into_iter().map(drift).collect();
    println!("vehicle attitude drift after 0.3 s at 2, 4, 8 substeps: {d:?}");
    assert!(d[0] < 1e-4, "{d:?}");
    for w in d.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.6..2.5).contains(&ratio), "not first order: {d:?}");
    }
}

fn tilted_rod_state(model: &PayloadAssembly) -> AssemblyState {
    let mut s = AssemblyState::hanging(model, Vec3::new(0.0, 0.0, -2.0));
    s.payload.r = ry(10.0);
    s.carriers[1].r = rx(5.0);
    let q = Vec3::new(0.2, 0.1, 1.0).normalize();
    s.carriers[1].links[0].q = q;
    s
}

#[test]
fn bad_inputs_states_and_disturbances_are_errors_not_panics() {
    let model = ch4_rod();
    let s0 = AssemblyState::hanging(&model, Vec3::zeros());
    let mut p = plant(&model, s0.clone(), 2);
    let e = p.step(&thrusts(&[1.0]), DT).unwrap_err();
    assert!(
        matches!(e, PlantError::Input(ref m) if m.contains("1 inputs") && m.contains("2 vehicles")),
        "{e}"
    );
    let e = p.step(&thrusts(&[1.0, f64::NAN]), DT).unwrap_err();
    assert!(e.to_string().contains("quadrotor2"), "{e}");
    assert!(p.step(&thrusts(&[1.0, 1.0]), 0.0).is_err());

    let mut bad = s0.clone();
    bad.carriers[0].links[0].q = Vec3::new(0.0, 0.0, 2.0);
    let e = RapierAssemblyPlant::new(
        model.clone(),
        bad,
        AssemblyDisturbance::default(),
        EngineOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cable1_link1"), "{e}");

    let d = AssemblyDisturbance {
        vehicle_force: vec![Vec3::zeros(); 3],
        vehicle_moment: vec![],
    };
    let e = RapierAssemblyPlant::new(model.clone(), s0.clone(), d, EngineOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("3 vehicle forces"), "{e}");
    let d = AssemblyDisturbance {
        vehicle_force: vec![],
        vehicle_moment: vec![Vec3::zeros(), Vec3::new(f64::INFINITY, 0.0, 0.0)],
    };
    let e = RapierAssemblyPlant::new(model.clone(), s0.clone(), d, EngineOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("quadrotor2"), "{e}");
    let e = RapierAssemblyPlant::new(
        model,
        s0,
        AssemblyDisturbance::default(),
        EngineOptions {
            substeps: 0,
            link_inertia: 1e-7,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("substeps"), "{e}");
}

#[test]
fn engine_equivalent_assembly_gives_point_masses_the_engine_inertia_only() {
    let mut model = ch4_box();
    model.carriers[1].cable[2].inertia = 3e-6;
    model.carriers[1].cable[2].axial_inertia = 1e-6;
    let eq = engine_equivalent_assembly(&model, 1e-7);
    for (c, ce) in model.carriers.iter().zip(&eq.carriers) {
        for (l, le) in c.cable.iter().zip(&ce.cable) {
            if l.inertia == 0.0 {
                assert_eq!((le.inertia, le.axial_inertia), (1e-7, 1e-7));
            } else {
                assert_eq!((le.inertia, le.axial_inertia), (l.inertia, l.axial_inertia));
            }
            assert_eq!(
                (le.mass, le.length, le.center_of_mass),
                (l.mass, l.length, l.center_of_mass)
            );
        }
    }
    assert_eq!(eq.payload, model.payload);
}

/// The closed-form inertias of the generator's shapes agree with parry's mass properties
/// of the same shapes (parry's cylinder axis is its y; the rod's is b₁).
#[test]
fn payload_shape_inertias_match_parry() {
    use rapier3d_f64::math::Vector;
    use rapier3d_f64::prelude::MassProperties;
    let (m, a, b, c) = (0.5, 0.6, 0.8, 0.2);
    let j = PayloadShape::Box {
        b1: a,
        b2: b,
        b3: c,
    }
    .inertia(m);
    let parry =
        MassProperties::from_cuboid(m / (a * b * c), Vector::new(a / 2.0, b / 2.0, c / 2.0));
    assert!((parry.mass() - m).abs() < 1e-12);
    let pj = parry.principal_inertia();
    for (k, v) in [pj.x, pj.y, pj.z].into_iter().enumerate() {
        assert!(
            (v - j[(k, k)]).abs() < 1e-12 * j[(k, k)].max(1.0),
            "axis {k}: {v} vs {}",
            j[(k, k)]
        );
    }
    let (m, len, r) = (0.5, 1.0, 0.01);
    let j = PayloadShape::Rod {
        length: len,
        radius: r,
    }
    .inertia(m);
    let volume = std::f64::consts::PI * r * r * len;
    let parry = MassProperties::from_cylinder(m / volume, len / 2.0, r);
    let pj = parry.principal_inertia();
    assert!((parry.mass() - m).abs() < 1e-12);
    assert!(
        (pj.y - j[(0, 0)]).abs() < 1e-15,
        "axial {} vs {}",
        pj.y,
        j[(0, 0)]
    );
    assert!(
        (pj.x - j[(1, 1)]).abs() < 1e-12,
        "transverse {} vs {}",
        pj.x,
        j[(1, 1)]
    );
}
