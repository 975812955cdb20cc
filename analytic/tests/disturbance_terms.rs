//! The fixed disturbances of Ch. 2 (W_x θ_x, W_R θ_R with W = I) and Ch. 3 (Δ_x, Δ_R)
//! enter exactly where the thesis puts them:
//!
//! * Δ_x is an inertial force on the vehicle: a bare quadrotor at R = I, Ω = 0, M = 0
//!   has the uniform acceleration a = g e₃ − f e₃/m + Δ_x/m. RK4 integrates a constant
//!   acceleration exactly, so x(t) = x₀ + v₀t + ½at² holds to round-off at every step.
//!   At a tilted attitude Δ_x is still inertial (not rotated with the body).
//! * Δ_R is a body-frame moment: Ω̇(0) = J⁻¹(M + Δ_R − Ω × JΩ) at any attitude, with the
//!   full Ch. 2 inertia, and a run with Δ_R is bit-for-bit the run with M + Δ_R.
//! * On a cable vehicle Δ_x is one more external force on the whole system:
//!   m ẍ + Σ mᵢẍᵢ = M₀₀ g e₃ − f R e₃ + Δ_x at any state.

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Rates, Solver, VectorField};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, LinkState, Plant, RigidBodyState, State};

/// θ_x and θ_R of the thesis' flip example (§2.5).
const DELTA_X: [f64; 3] = [0.25, 0.125, 0.2];
const DELTA_R: [f64; 3] = [0.03, -0.06, 0.09];
const MASS: f64 = 0.755;

fn ch2_inertia() -> Matrix3<f64> {
    Matrix3::new(
        5.5711, 0.061785, -0.02506, //
        0.061785, 5.5757, 0.010085, //
        -0.02506, 0.010085, 1.05053,
    ) * 1e-2
}

fn bare() -> VehicleModel {
    VehicleModel::quadrotor("quadrotor", MASS, ch2_inertia())
}

fn options() -> AnalyticOptions {
    AnalyticOptions {
        substeps: 1,
        solver: Solver::Recursive,
    }
}

#[test]
fn fixed_delta_x_gives_a_bare_level_quadrotor_exactly_uniform_acceleration() {
    let model = bare();
    let dx = Vec3::from(DELTA_X);
    let (x0, v0) = (Vec3::new(0.3, -0.2, 0.1), Vec3::new(-0.5, 0.4, 0.2));
    let mut initial = State::hanging(&model, x0);
    initial.body.v = v0;
    let f = 6.0;
    let input = Input {
        f,
        moment: Vec3::zeros(),
    };
    let a = Vec3::z() * GRAVITY - Vec3::z() * (f / MASS) + dx / MASS;
    let disturbance = Disturbance::fixed(dx, Vec3::zeros());

    let mut field = VectorField::new(model.clone(), disturbance.clone(), Solver::Recursive);
    let a_field = field.accelerations(&initial, &input).x_ddot;
    assert!(
        (a_field - a).norm() <= 1e-15 * a.norm(),
        "ẍ(0) = {a_field:?}, expected {a:?}"
    );

    let mut plant = AnalyticPlant::new(model, initial, disturbance, options()).unwrap();
    let h = 1e-3;
    let (mut ex, mut ev) = (0.0f64, 0.0f64);
    for k in 1..=1000 {
        plant.step(&[input], h).unwrap();
        let t = k as f64 * h;
        let s = plant.state_ref();
        let x = x0 + v0 * t + a * (0.5 * t * t);
        let v = v0 + a * t;
        ex = ex.max((s.body.x - x).norm() / (1.0 + x.norm()));
        ev = ev.max((s.body.v - v).norm() / (1.0 + v.norm()));
        assert!((s.body.r - Matrix3::identity()).norm() <= 1e-15);
    }
    eprintln!(
        "Δ_x = {dx:?} N: a = {a:?} m/s²; over 1 s, max relative error of x {ex:.3e}, of v {ev:.3e}"
    );
    assert!(
        ex <= 1e-13 && ev <= 1e-13,
        "x error {ex:.3e}, v error {ev:.3e}"
    );
}

#[test]
fn fixed_delta_x_stays_inertial_at_a_tilted_attitude() {
    let model = bare();
    let dx = Vec3::from(DELTA_X);
    let mut s = State::hanging(&model, Vec3::zeros());
    s.body = RigidBodyState {
        x: Vec3::zeros(),
        v: Vec3::new(0.2, 0.1, -0.3),
        r: exp_so3(&Vec3::new(0.7, -0.4, 1.1)),
        omega: Vec3::new(1.0, 2.0, -0.5),
    };
    let input = Input {
        f: 6.0,
        moment: Vec3::new(0.01, 0.0, -0.02),
    };
    let expected = Vec3::z() * GRAVITY - s.body.r.column(2) * (input.f / MASS) + dx / MASS;
    let got = VectorField::new(model, Disturbance::fixed(dx, Vec3::zeros()), Solver::Dense)
        .accelerations(&s, &input)
        .x_ddot;
    eprintln!("tilted: ẍ = {got:?}, expected {expected:?}");
    assert!((got - expected).norm() <= 1e-14 * expected.norm());
}

#[test]
fn fixed_delta_r_gives_the_euler_equation_rate_in_the_body_frame() {
    let model = bare();
    let j = ch2_inertia();
    let dr = Vec3::from(DELTA_R);
    let moment = Vec3::new(0.01, -0.02, 0.005);
    let omega = Vec3::new(1.0, -0.5, 2.0);
    let expected = j.try_inverse().unwrap() * (moment + dr - omega.cross(&(j * omega)));
    let input = Input { f: 7.0, moment };
    let disturbance = Disturbance::fixed(Vec3::zeros(), dr);
    // The same Ω̇ whatever the attitude: Δ_R is a body moment.
    for rv in [
        Vec3::zeros(),
        Vec3::new(0.7, -0.4, 1.1),
        Vec3::new(-2.0, 0.3, 0.9),
    ] {
        let mut s = State::hanging(&model, Vec3::zeros());
        s.body.r = exp_so3(&rv);
        s.body.omega = omega;
        let mut field = VectorField::new(model.clone(), disturbance.clone(), Solver::Recursive);
        let mut rates = Rates::with_links(0);
        field.evaluate(&s, &input, &mut rates);
        eprintln!(
            "R = exp({rv:?}): Ω̇(0) = {:?}, expected {expected:?}",
            rates.omega_dot
        );
        assert!(
            (rates.omega_dot - expected).norm() <= 1e-13 * expected.norm(),
            "Ω̇(0) = {:?}, expected {expected:?}",
            rates.omega_dot
        );
    }

    // Along a whole trajectory, Δ_R is indistinguishable from adding it to M.
    let mut s = State::hanging(&model, Vec3::zeros());
    s.body.r = exp_so3(&Vec3::new(0.7, -0.4, 1.1));
    s.body.omega = omega;
    let mut with_dr = AnalyticPlant::new(model.clone(), s.clone(), disturbance, options()).unwrap();
    let mut with_m = AnalyticPlant::new(model, s, Disturbance::none(), options()).unwrap();
    let summed = Input {
        f: 7.0,
        moment: moment + dr,
    };
    for _ in 0..500 {
        with_dr.step(&[input], 1e-3).unwrap();
        with_m.step(&[summed], 1e-3).unwrap();
    }
    let (a, b) = (with_dr.state_ref(), with_m.state_ref());
    let gaps = (
        (a.body.omega - b.body.omega).norm(),
        (a.body.r - b.body.r).norm(),
        (a.body.x - b.body.x).norm(),
    );
    eprintln!(
        "after 0.5 s: ‖ΔΩ‖ = {:.1e} rad/s, ‖ΔR‖ = {:.1e}, ‖Δx‖ = {:.1e} m",
        gaps.0, gaps.1, gaps.2
    );
    // Identical up to the order of floating-point additions.
    assert!(
        gaps.0 <= 1e-12 && gaps.1 <= 1e-13 && gaps.2 <= 1e-13,
        "{gaps:?}"
    );
}

#[test]
fn fixed_delta_x_is_an_external_force_on_the_whole_cable_vehicle() {
    let model = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1), (0.05, 0.2), (0.2, 0.15)]);
    let mut s = State::hanging(&model, Vec3::zeros());
    s.body = RigidBodyState {
        x: Vec3::zeros(),
        v: Vec3::new(0.3, -0.1, 0.2),
        r: exp_so3(&Vec3::new(0.2, -0.3, 0.5)),
        omega: Vec3::new(0.5, 0.2, -0.4),
    };
    let dirs = [
        Vec3::new(0.3, 0.1, 0.9),
        Vec3::new(-0.4, 0.5, 0.7),
        Vec3::new(0.6, -0.2, 0.5),
    ];
    let rates = [
        Vec3::new(1.0, -2.0, 0.5),
        Vec3::new(-1.5, 0.5, 2.0),
        Vec3::new(3.0, 1.0, -1.0),
    ];
    for (l, (d, w)) in s.links.iter_mut().zip(dirs.iter().zip(&rates)) {
        let q = d.normalize();
        *l = LinkState {
            q,
            omega: project_tangent(&q, w),
        };
    }
    let input = Input {
        f: 1.3 * model.hover_thrust(),
        moment: Vec3::zeros(),
    };
    let dx = Vec3::from(DELTA_X);
    for solver in [Solver::Recursive, Solver::Dense] {
        let momentum_rate = |d: Disturbance| {
            let acc = VectorField::new(model.clone(), d, solver).accelerations(&s, &input);
            // ẍᵢ = ẍ + Σ_{a≤i} l_a q̈_a, q̈ = ω̇ × q + ω × q̇.
            let mut xi = acc.x_ddot;
            let mut p = acc.x_ddot * model.quadrotor.mass;
            for (i, (l, c)) in s.links.iter().zip(&model.cable).enumerate() {
                let q_ddot = acc.link_omega_dot[i].cross(&l.q) + l.omega.cross(&l.q_dot());
                xi += q_ddot * c.length;
                p += xi * c.mass;
            }
            p
        };
        let external = Vec3::z() * (model.total_mass() * GRAVITY) - s.body.r.column(2) * input.f;
        let with = momentum_rate(Disturbance::fixed(dx, Vec3::zeros()));
        let without = momentum_rate(Disturbance::none());
        eprintln!(
            "{solver:?}: ṗ − (M₀₀ g e₃ − fRe₃ + Δ_x) = {:.3e} N; ṗ(Δ_x) − ṗ(0) − Δ_x = {:.3e} N",
            (with - external - dx).norm(),
            (with - without - dx).norm()
        );
        assert!((with - external - dx).norm() <= 1e-12 * external.norm());
        assert!((without - external).norm() <= 1e-12 * external.norm());
        assert!((with - without - dx).norm() <= 1e-12 * external.norm());
    }
}
