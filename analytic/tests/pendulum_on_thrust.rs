//! With one link (n = 1) the plant is a spherical pendulum on a moving support, and with
//! M = 0, Ω(0) = 0 (no disturbance) three exact facts follow from Newton's laws, derived
//! here independently of Prop. 3.1:
//!
//! 1. Ω stays 0, so R and the thrust −f R e₃ are constant. The rod tension is internal,
//!    so the centre of mass x_c = (m x + m₁x₁)/M₀₀ obeys M₀₀ ẍ_c = M₀₀ g e₃ − f R e₃:
//!    x_c(t) = x_c(0) + v_c(0) t + ½ (g e₃ − f R e₃/M₀₀) t².
//! 2. The relative vector r = x₁ − x = l q obeys (from m ẍ = m g e₃ − f R e₃ + T q and
//!    m₁ẍ₁ = m₁ g e₃ − T q) μ r̈ = μ g_eff − T q with μ = m m₁/M₀₀ and the effective
//!    gravity g_eff = f R e₃ / m (gravity itself cancels): a spherical pendulum of length
//!    l in a uniform field along b₃ = R e₃. Its angular momentum about that axis,
//!    h = (q × q̇)·b₃, is conserved,
//! 3. and so is its energy per unit μ l², e = ½‖q̇‖² − (f/(m l)) b₃·q.
//!
//! The plant integrates x, v, q, ω, not x_c, so each fact holds only up to the
//! integrator's O(h⁴) error: checked at a 1 ms step over 3 s, and checked to shrink
//! ≥ 2^3.5-fold when the step halves (an error in the model would not shrink).

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, LinkState, Plant, RigidBodyState, State};

const M: f64 = 0.755;
const M1: f64 = 0.25;
const L: f64 = 0.7;

struct Deviations {
    /// max ‖R − R₀‖_F.
    attitude: f64,
    /// max ‖x_c − x_c,exact‖, m.
    com: f64,
    /// max |h − h₀|, rad/s.
    momentum: f64,
    /// max |e − e₀|, 1/s².
    energy: f64,
    /// the smallest and largest tilt of the link from b₃, rad (for the record).
    tilt_range: (f64, f64),
}

fn run(h: f64, t_end: f64) -> Deviations {
    let model = VehicleModel::quadrotor(
        "quadrotor",
        M,
        Matrix3::from_diagonal(&Vec3::new(0.0557, 0.0557, 0.105)),
    )
    .with_cable(&[(M1, L)]);
    let r0 = exp_so3(&Vec3::new(0.3, -0.2, 0.1));
    let q0 = Vec3::new(0.5, 0.3, 0.8).normalize();
    let mut initial = State::hanging(&model, Vec3::zeros());
    initial.body = RigidBodyState {
        x: Vec3::new(0.1, 0.2, -0.3),
        v: Vec3::new(0.4, -0.3, -0.5),
        r: r0,
        omega: Vec3::zeros(),
    };
    initial.links[0] = LinkState {
        q: q0,
        omega: project_tangent(&q0, &Vec3::new(1.5, -2.0, 0.7)),
    };
    let f = 1.2 * model.hover_thrust();
    let input = Input {
        f,
        moment: Vec3::zeros(),
    };
    let m00 = M + M1;
    let b3 = r0.column(2).into_owned();
    let a_c = Vec3::z() * GRAVITY - b3 * (f / m00);
    let com = |s: &State| (s.body.x * M + s.link_positions(&model)[0] * M1) / m00;
    let com_v = |s: &State| (s.body.v * M + s.link_velocities(&model)[0] * M1) / m00;
    let momentum = |s: &State| {
        let l = &s.links[0];
        l.q.cross(&l.q_dot()).dot(&b3)
    };
    let energy = |s: &State| {
        let l = &s.links[0];
        0.5 * l.q_dot().norm_squared() - f / (M * L) * b3.dot(&l.q)
    };
    let (xc0, vc0, h0, e0) = (
        com(&initial),
        com_v(&initial),
        momentum(&initial),
        energy(&initial),
    );

    let mut plant = AnalyticPlant::new(
        model.clone(),
        initial,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .unwrap();
    let mut d = Deviations {
        attitude: 0.0,
        com: 0.0,
        momentum: 0.0,
        energy: 0.0,
        tilt_range: (f64::INFINITY, 0.0),
    };
    let steps = (t_end / h).round() as usize;
    for k in 1..=steps {
        plant.step(&[input], h).unwrap();
        let s = plant.state_ref();
        let t = k as f64 * h;
        let exact = xc0 + vc0 * t + a_c * (0.5 * t * t);
        d.attitude = d.attitude.max((s.body.r - r0).norm());
        d.com = d.com.max((com(s) - exact).norm());
        d.momentum = d.momentum.max((momentum(s) - h0).abs());
        d.energy = d.energy.max((energy(s) - e0).abs());
        let tilt = b3.dot(&s.links[0].q).clamp(-1.0, 1.0).acos();
        d.tilt_range = (d.tilt_range.0.min(tilt), d.tilt_range.1.max(tilt));
    }
    d
}

#[test]
fn one_link_vehicle_is_a_spherical_pendulum_under_fixed_thrust() {
    let coarse = run(2e-3, 3.0);
    let fine = run(1e-3, 3.0);
    eprintln!(
        "h = 2 ms / 1 ms over 3 s: ‖R − R₀‖ {:.1e} / {:.1e}; centre of mass vs ½at² {:.3e} / {:.3e} m; \
         h about b₃ {:.3e} / {:.3e} rad/s; relative energy {:.3e} / {:.3e} 1/s²; \
         tilt from b₃ between {:.2} and {:.2} rad",
        coarse.attitude, fine.attitude, coarse.com, fine.com, coarse.momentum, fine.momentum,
        coarse.energy, fine.energy, fine.tilt_range.0, fine.tilt_range.1
    );
    // A real 3-D swing, not a small oscillation about b₃.
    assert!(fine.tilt_range.1 - fine.tilt_range.0 > 0.3);
    // Fact 1: the thrust direction does not move at all (Ω̇ = 0 exactly).
    assert!(fine.attitude <= 1e-15, "R moved by {:.3e}", fine.attitude);
    // Facts 1–3 to integrator accuracy at 1 ms …
    assert!(fine.com <= 1e-9, "centre of mass off by {:.3e} m", fine.com);
    assert!(fine.momentum <= 1e-9, "h drifted by {:.3e}", fine.momentum);
    assert!(fine.energy <= 1e-9, "e drifted by {:.3e}", fine.energy);
    // … and the residuals are integrator error: they shrink at about 4th order.
    for (what, c, f) in [
        ("centre of mass", coarse.com, fine.com),
        ("angular momentum", coarse.momentum, fine.momentum),
        ("relative energy", coarse.energy, fine.energy),
    ] {
        let order = (c / f).log2();
        eprintln!("{what}: observed order {order:.2}");
        assert!(
            order >= 3.5,
            "{what}: residual shrinks only at order {order:.2}"
        );
    }
}
