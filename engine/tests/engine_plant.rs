//! Behaviour of the rapier plant on cases with known answers. Each test is named after
//! the mistake it would catch.

use nalgebra::Matrix3;
use slung_analytic::{mechanical_energy, AnalyticOptions, AnalyticPlant, Solver};
use slung_engine::{EngineOptions, RapierPlant};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, LinkState, Plant, PlantError, State};

/// The Ch. 3 quadrotor (thesis §3.5): m = 0.5 kg, J = diag[0.557, 0.557, 1.05]·10⁻² kg m².
fn ch3_quadrotor() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
}

/// The Ch. 3 vehicle: five 0.1 kg, 0.1 m links.
fn ch3_vehicle() -> VehicleModel {
    ch3_quadrotor().with_cable(&[(0.1, 0.1); 5])
}

fn engine(model: &VehicleModel, s: State, substeps: usize) -> RapierPlant {
    RapierPlant::new(
        model.clone(),
        s,
        Disturbance::none(),
        EngineOptions {
            substeps,
            link_inertia: 1e-7,
        },
    )
    .expect("the engine builds the vehicle")
}

/// A bent cable with link rates (the Ch. 3 open-loop swing scenario's initial state).
fn swinging(model: &VehicleModel, rate_scale: f64) -> State {
    let mut s = State::hanging(model, Vec3::zeros());
    s.body.v = Vec3::new(0.1, -0.2, 0.05);
    s.body.omega = Vec3::new(0.2, -0.1, 0.3);
    let q = [
        [0.0, 0.6, 0.8],
        [0.6, 0.0, 0.8],
        [0.36, 0.48, 0.8],
        [-0.48, 0.36, 0.8],
        [0.0, -0.6, 0.8],
    ];
    let w = [
        [1.0, 0.8, -0.6],
        [0.8, -1.5, -0.6],
        [0.8, -0.6, 0.0],
        [0.6, 0.8, 0.0],
        [0.5, 0.8, 0.6],
    ];
    s.links = q
        .iter()
        .zip(&w)
        .map(|(q, w)| {
            let q = Vec3::from(*q);
            LinkState {
                q,
                omega: project_tangent(&q, &(Vec3::from(*w) * rate_scale)),
            }
        })
        .collect();
    s
}

#[test]
fn hover_at_total_weight_stays_at_rest_so_gravity_and_thrust_balance() {
    let m = ch3_vehicle();
    let s0 = State::hanging(&m, Vec3::new(0.3, -0.2, -1.0));
    let mut p = engine(&m, s0.clone(), 1);
    let u = Input {
        f: m.hover_thrust(),
        moment: Vec3::zeros(),
    };
    for _ in 0..2000 {
        p.step(&[u], 1e-3).unwrap();
    }
    let s = p.vehicle_state();
    assert!((s.t - 2.0).abs() < 1e-12);
    let drift = (s.body.x - s0.body.x).norm();
    let payload = (s.payload_position(&m) - s0.payload_position(&m)).norm();
    let tilt = s
        .links
        .iter()
        .map(|l| (l.q - Vec3::z()).norm())
        .fold(0.0, f64::max);
    assert!(drift < 1e-9, "vehicle drifted {drift:.3e} m in 2 s");
    assert!(payload < 1e-9, "payload drifted {payload:.3e} m in 2 s");
    assert!(tilt < 1e-9, "cable tilted by {tilt:.3e}");
    assert!(s.body.v.norm() < 1e-9 && s.body.omega.norm() < 1e-9);
}

/// Yaw angle ψ of R = exp(ψ ê₃) (thesis frame).
fn yaw(r: &Matrix3<f64>) -> f64 {
    r[(1, 0)].atan2(r[(0, 0)])
}

#[test]
fn pure_yaw_moment_gives_the_analytic_ramp_with_a_first_order_error() {
    // Bare quadrotor, M = (0, 0, M₃), level, at rest, thrust balancing gravity:
    // Ω₃(t) = M₃ t / J₃₃ and ψ(t) = ½ M₃ t² / J₃₃.
    let m = ch3_quadrotor();
    let j33 = m.quadrotor.inertia[(2, 2)];
    let m3 = 0.01;
    let alpha = m3 / j33;
    let t = 1.0;
    let u = Input {
        f: m.hover_thrust(),
        moment: Vec3::new(0.0, 0.0, m3),
    };
    let mut yaw_error = Vec::new();
    for substeps in [1usize, 2, 4] {
        let mut p = engine(&m, State::hanging(&m, Vec3::zeros()), substeps);
        for _ in 0..1000 {
            p.step(&[u], 1e-3).unwrap();
        }
        let s = p.vehicle_state();
        let h = 1e-3 / substeps as f64;
        let omega3 = alpha * t;
        assert!(
            (s.body.omega - Vec3::new(0.0, 0.0, omega3)).norm() < 1e-12 * omega3,
            "Ω = {:?}, expected [0, 0, {omega3}]",
            s.body.omega
        );
        let psi = 0.5 * alpha * t * t;
        let err = yaw(&s.body.r) - psi;
        // Symplectic Euler sums ω after each update: ψₙ = ½αt² + ½αht exactly, plus
        // the O(h²) of rapier's linearised rotation update.
        let leading = 0.5 * alpha * h * t;
        assert!(
            err > 0.0 && (err - leading).abs() < 0.01 * leading,
            "substeps {substeps}: yaw error {err:.6e}, first-order term {leading:.6e}"
        );
        assert!(s.body.x.norm() < 1e-12, "a pure yaw moved the vehicle");
        yaw_error.push(err);
    }
    for w in yaw_error.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 1.0).abs() < 0.01, "observed order {order}");
    }
}

#[test]
fn link_lengths_stay_exact_in_a_violent_swing_because_joints_are_reduced_coordinates() {
    let m = ch3_vehicle();
    // Link rates ten times the scenario's (up to ~17 rad/s), and a thrust that jerks
    // the vehicle around.
    let mut p = engine(&m, swinging(&m, 10.0), 2);
    let mut worst = 0.0_f64;
    let mut worst_attachment = 0.0_f64;
    for k in 0..1000 {
        let f = m.hover_thrust() * (1.0 + 0.8 * ((k as f64) * 0.02).sin());
        let u = Input {
            f,
            moment: Vec3::new(2e-3, -1e-3, 3e-3),
        };
        p.step(&[u], 1e-3).unwrap();
        let pts = p.body_points().unwrap();
        worst_attachment = worst_attachment.max((pts.joints[0] - pts.vehicle).norm());
        for i in 0..m.link_count() {
            let next = if i + 1 < m.link_count() {
                pts.joints[i + 1]
            } else {
                pts.centers_of_mass[i]
            };
            let l = m.cable[i].length;
            worst = worst.max(((next - pts.joints[i]).norm() - l).abs() / l);
            let com = (pts.centers_of_mass[i] - pts.joints[i]).norm();
            worst = worst.max((com - m.cable[i].center_of_mass).abs() / l);
        }
    }
    let s = p.vehicle_state();
    let speed = s.links.iter().map(|l| l.omega.norm()).fold(0.0, f64::max);
    assert!(
        speed > 5.0,
        "the swing was not violent: max link rate {speed}"
    );
    assert!(worst < 1e-12, "relative link length error {worst:.3e}");
    assert!(
        worst_attachment < 1e-12,
        "cable left the centre of mass by {worst_attachment:.3e} m"
    );
}

#[test]
fn a_tilted_vehicle_accelerates_where_the_thesis_frame_says() {
    // Thesis: m v̇ = m g e₃ − f R e₃. Roll by 0.3 rad about b₁ and pitch by −0.2 about
    // b₂; with no moment and Ω = 0, R stays fixed and v(t) = a t.
    let m = ch3_quadrotor();
    let r = exp_so3(&Vec3::new(0.3, -0.2, 0.0));
    let mut s0 = State::hanging(&m, Vec3::zeros());
    s0.body.r = r;
    let f = 1.3 * m.hover_thrust();
    let a = Vec3::new(0.0, 0.0, GRAVITY) - r * Vec3::z() * (f / m.quadrotor.mass);
    let mut p = engine(&m, s0, 1);
    let u = Input {
        f,
        moment: Vec3::zeros(),
    };
    for _ in 0..100 {
        p.step(&[u], 1e-3).unwrap();
    }
    let s = p.vehicle_state();
    let expected = a * 0.1;
    assert!(
        (s.body.v - expected).norm() < 1e-12 * expected.norm(),
        "v = {:?}, thesis predicts {expected:?}",
        s.body.v
    );
    // The horizontal push is along −R e₃ projected: a roll about b₁ tilts the thrust
    // toward +e₂ (x₂ grows), a negative pitch about b₂ toward +e₁.
    assert!(s.body.x.y > 0.0 && s.body.x.x > 0.0, "x = {:?}", s.body.x);
    assert!((s.body.r - r).norm() < 1e-12, "the attitude moved");
}

#[test]
fn engine_and_analytic_agree_on_initial_accelerations_of_the_cable() {
    // A frame or sign error anywhere (gravity, thrust, link rates, moment) shows up as
    // different accelerations at t = 0. One engine step of h gives v₁ = v₀ + h a₀ + O(h²).
    let m = {
        let mut m = ch3_vehicle();
        for l in &mut m.cable {
            l.inertia = 1e-7;
            l.axial_inertia = 1e-7;
        }
        m
    };
    let mut s0 = swinging(&m, 1.0);
    s0.body.r = exp_so3(&Vec3::new(0.2, 0.1, -0.4));
    let u = Input {
        f: 1.2 * m.hover_thrust(),
        moment: Vec3::new(3e-3, -2e-3, 1e-3),
    };
    let mut a = AnalyticPlant::new(
        m.clone(),
        s0.clone(),
        Disturbance::fixed(Vec3::new(0.3, -0.1, 0.2), Vec3::new(1e-3, 2e-3, -1e-3)),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .unwrap();
    let acc = a.field_mut().accelerations(&s0, &u);
    let mut e = RapierPlant::new(
        m.clone(),
        s0.clone(),
        Disturbance::fixed(Vec3::new(0.3, -0.1, 0.2), Vec3::new(1e-3, 2e-3, -1e-3)),
        EngineOptions {
            substeps: 1,
            link_inertia: 1e-7,
        },
    )
    .unwrap();
    let h = 1e-7;
    e.step(&[u], h).unwrap();
    let s1 = e.vehicle_state();
    let x_ddot = (s1.body.v - s0.body.v) / h;
    let rel = (x_ddot - acc.x_ddot).norm() / acc.x_ddot.norm();
    assert!(rel < 1e-4, "ẍ engine {x_ddot:?} analytic {:?}", acc.x_ddot);
    for i in 0..m.link_count() {
        // The analytic ω̇ᵢ is tangent; the engine's tangential rate changes by ω̇ plus
        // the turn of the tangent plane, an O(h) difference over one step.
        let wd = (s1.links[i].omega - s0.links[i].omega) / h;
        let wd_t = project_tangent(&s0.links[i].q, &wd);
        let rel = (wd_t - acc.link_omega_dot[i]).norm() / acc.link_omega_dot[i].norm();
        assert!(
            rel < 1e-3,
            "link {}: ω̇ engine {wd_t:?} analytic {:?}",
            i + 1,
            acc.link_omega_dot[i]
        );
    }
}

#[test]
fn energy_is_conserved_in_free_fall_so_no_joint_damping_is_left() {
    // Free fall (f = 0, M = 0): gravity does the only work, E = T + V is conserved. rapier's
    // default 0.1 N m s/rad on each joint DoF would drain the swing within the second.
    let m = {
        let mut m = ch3_vehicle();
        for l in &mut m.cable {
            l.inertia = 1e-7;
            l.axial_inertia = 1e-7;
        }
        m
    };
    let s0 = swinging(&m, 3.0);
    let e0 = mechanical_energy(&m, &s0);
    let kinetic0 = e0
        - mechanical_energy(&m, &{
            let mut s = s0.clone();
            s.body.v = Vec3::zeros();
            s.body.omega = Vec3::zeros();
            for l in &mut s.links {
                l.omega = Vec3::zeros();
            }
            s
        });
    let mut drift = Vec::new();
    for substeps in [4usize, 8] {
        let mut p = engine(&m, s0.clone(), substeps);
        for _ in 0..1000 {
            p.step(&[Input::zero()], 1e-3).unwrap();
        }
        drift.push((mechanical_energy(&m, &p.vehicle_state()) - e0).abs() / kinetic0);
    }
    println!("energy drift / kinetic energy: {drift:?}");
    assert!(
        drift[1] < 1.5e-2,
        "energy drift {:.3e} of the kinetic energy",
        drift[1]
    );
    assert!(
        drift[0] / drift[1] > 1.6,
        "drift does not fall with h ({drift:?}): something dissipates"
    );
}

#[test]
fn rejects_what_it_cannot_build_and_names_it() {
    let m = ch3_vehicle();
    let s = State::hanging(&m, Vec3::zeros());
    let bad = |e: Result<RapierPlant, PlantError>| e.unwrap_err().to_string();

    let e = bad(RapierPlant::new(
        m.clone(),
        s.clone(),
        Disturbance::none(),
        EngineOptions {
            substeps: 0,
            link_inertia: 1e-7,
        },
    ));
    assert!(e.contains("substeps"), "{e}");
    let e = bad(RapierPlant::new(
        m.clone(),
        s.clone(),
        Disturbance::none(),
        EngineOptions {
            substeps: 1,
            link_inertia: 0.0,
        },
    ));
    assert!(e.contains("link inertia"), "{e}");

    let mut neg = m.clone();
    neg.cable[2].mass = -0.1;
    let e = bad(RapierPlant::new(
        neg,
        s.clone(),
        Disturbance::none(),
        EngineOptions::default(),
    ));
    assert!(e.contains("link3") && e.contains("mass"), "{e}");

    let mut short = s.clone();
    short.links.pop();
    let e = bad(RapierPlant::new(
        m.clone(),
        short,
        Disturbance::none(),
        EngineOptions::default(),
    ));
    assert!(e.contains("4 link states"), "{e}");

    let mut p = engine(&m, s, 1);
    let e = p
        .step(
            &[Input {
                f: f64::NAN,
                moment: Vec3::zeros(),
            }],
            1e-3,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("not finite"), "{e}");
    assert!(p.step(&[Input::zero()], 0.0).is_err());
}

#[test]
fn offset_attachment_and_mid_link_masses_are_built() {
    // Only the engine can run these (the analytic plant needs the thesis' layout);
    // lengths must still hold.
    let mut m = ch3_vehicle();
    m.quadrotor.cable_attachment = nalgebra::Vector3::new(0.02, -0.01, 0.05);
    for l in &mut m.cable {
        l.center_of_mass = 0.6 * l.length;
    }
    let mut p = engine(&m, swinging(&m, 1.0), 1);
    for _ in 0..200 {
        p.step(
            &[Input {
                f: m.hover_thrust(),
                moment: Vec3::new(1e-3, 0.0, 0.0),
            }],
            1e-3,
        )
        .unwrap();
    }
    let s = p.vehicle_state();
    let pts = p.body_points().unwrap();
    let attach = s.body.x + s.body.r * m.quadrotor.cable_attachment;
    assert!((pts.joints[0] - attach).norm() < 1e-12);
    for i in 0..4 {
        let d = (pts.joints[i + 1] - pts.joints[i]).norm();
        assert!((d - 0.1).abs() < 1e-13, "link {} length {d}", i + 1);
        let c = (pts.centers_of_mass[i] - pts.joints[i]).norm();
        assert!((c - 0.06).abs() < 1e-13, "link {} COM at {c}", i + 1);
        // qᵢ is the joint-to-joint direction.
        let q = (pts.joints[i + 1] - pts.joints[i]) / d;
        assert!((q - s.links[i].q).norm() < 1e-12);
    }
    // The one state puts every link's outboard end where rapier has it: the cable
    // starts at the offset joint x + Rρ_c, not at the centre of mass.
    for (i, p) in s.link_points(&m).iter().enumerate() {
        let end = match pts.joints.get(i + 1) {
            Some(j) => *j,
            None => pts.joints[i] + s.links[i].q * m.cable[i].length,
        };
        assert!(
            (p.x - end).norm() < 1e-12,
            "link {} end {:?} vs rapier {:?}",
            i + 1,
            p.x,
            end
        );
    }
}
