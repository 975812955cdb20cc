//! Closed loop on the analytic plant: the five-link example of thesis §3.5 with and
//! without the integral terms, the steady states they reach, the cause of the old
//! steady-state error (Ω_c predicted without Δ_x), and an LQR design on another vehicle.

mod common;

use common::{ch3_model, run};
use slung_controllers::cable::AccelerationPrediction;
use slung_controllers::gain_design::spectral_abscissa;
use slung_controllers::{FlexibleCableController, Integrated, PositionIntegral};
use slung_geometry::{link_errors, Vec3};
use slung_plant::{Disturbance, LinkState, State};

/// Δ_x of §3.5, N (inertial).
const DELTA_X: [f64; 3] = [-0.0125, 0.0125, 0.01];
/// Δ_R of §3.5, N m (body).
const DELTA_R: [f64; 3] = [0.03, -0.02, 0.01];

fn disturbance() -> Disturbance {
    Disturbance::fixed(Vec3::from(DELTA_X), Vec3::from(DELTA_R))
}

/// x(0) = [0.6, −0.7, 0.2], at rest, level; the cable curved in the e₁–e₃ plane with link
/// i at 15°·i from the vertical (the thesis shows a curved cable but gives no numbers).
fn initial() -> State {
    let model = ch3_model();
    let mut s = State::hanging(&model, Vec3::new(0.6, -0.7, 0.2));
    s.links = (1..=5)
        .map(|i| {
            let a = (15.0 * i as f64).to_radians();
            LinkState {
                q: Vec3::new(a.sin(), 0.0, a.cos()),
                omega: Vec3::zeros(),
            }
        })
        .collect();
    s
}

pub struct Ch3Result {
    pub e_x: f64,
    pub e_q: f64,
    pub e_omega: f64,
    pub psi: f64,
    /// max over the last second of the run.
    pub e_x_max_last_second: f64,
    pub e_q_max_last_second: f64,
    /// e_R, e_Ω, Ω_c and Ω at the last step.
    pub e_r: Vec3,
    pub e_omega_att: Vec3,
    pub omega_c: Vec3,
    pub omega: Vec3,
    /// The first three components of e_𝐱 (zero without the position integral).
    pub e_int_x: Vec3,
    /// k_I e_I.
    pub k_i_e_i: Vec3,
    pub label: String,
}

impl Ch3Result {
    fn print(&self, seconds: f64) {
        println!(
            "{:<44} t = {seconds:>2} s: |e_x| = {:.3e} m, e_q = {:.3e}, e_ω = {:.3e} rad/s, Ψ = {:.3e}; \
             |e_R| = {:.2e}, |e_Ω| = {:.2e}, |Ω_c| = {:.2e}, |Ω| = {:.2e}; e_𝐱,δx = [{:+.5}, {:+.5}, {:+.5}], \
             k_I e_I = [{:+.5}, {:+.5}, {:+.5}]",
            self.label,
            self.e_x,
            self.e_q,
            self.e_omega,
            self.psi,
            self.e_r.norm(),
            self.e_omega_att.norm(),
            self.omega_c.norm(),
            self.omega.norm(),
            self.e_int_x.x,
            self.e_int_x.y,
            self.e_int_x.z,
            self.k_i_e_i.x,
            self.k_i_e_i.y,
            self.k_i_e_i.z
        );
    }
}

fn five_link(integral: Option<(f64, f64)>, seconds: f64) -> Ch3Result {
    five_link_with(integral, seconds, |_| {})
}

fn five_link_with(
    integral: Option<(f64, f64)>,
    seconds: f64,
    edit: impl Fn(&mut FlexibleCableController),
) -> Ch3Result {
    let model = ch3_model();
    let mut law = FlexibleCableController::thesis_ch3(&model, integral).unwrap();
    edit(&mut law);
    let label = format!(
        "k_I = {}, {}, {}",
        law.attitude.k_i,
        match &law.integral {
            Some(i) => format!(
                "e_𝐱 (k_z = {}, σ = {}, q_x = {:.0})",
                i.k_z[(0, 0)],
                i.sigma,
                i.q[(0, 0)]
            ),
            None => "no e_𝐱".into(),
        },
        match law.prediction {
            AccelerationPrediction::MomentumEstimate { .. } => "momentum Δ̂",
            AccelerationPrediction::LinearModel => "linear-model 𝐱̈",
        }
    );
    let mut c = Integrated::new(law);
    let dt = 1e-3;
    let steps = (seconds / dt).round() as usize;
    let mut max_x: f64 = 0.0;
    let mut max_q: f64 = 0.0;
    let end = run(
        &model,
        initial(),
        disturbance(),
        &mut c,
        dt,
        steps,
        |s, _, _| {
            if s.t > seconds - 1.0 {
                let q: Vec<Vec3> = s.links.iter().map(|l| l.q).collect();
                let w: Vec<Vec3> = s.links.iter().map(|l| l.omega).collect();
                let le = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
                max_x = max_x.max(s.body.x.norm());
                max_q = max_q.max(le.e_q);
            }
        },
    )
    .unwrap();
    let q: Vec<Vec3> = end.links.iter().map(|l| l.q).collect();
    let w: Vec<Vec3> = end.links.iter().map(|l| l.omega).collect();
    let le = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
    let d = &c.last_step().unwrap().diagnostics;
    let own = c.own_state();
    Ch3Result {
        e_x: end.body.x.norm(),
        e_q: le.e_q,
        e_omega: le.e_omega,
        psi: d.attitude.psi,
        e_x_max_last_second: max_x,
        e_q_max_last_second: max_q,
        e_r: d.attitude.e_r,
        e_omega_att: d.attitude.e_omega,
        omega_c: d.omega_c,
        omega: end.body.omega,
        e_int_x: Vec3::new(own.e_x[0], own.e_x[1], own.e_x[2]),
        k_i_e_i: own.e_i * c.law().attitude.k_i,
        label,
    }
}

/// k_z and σ of the position integral (not printed in the thesis): k_zσ = 0.04 N > δ =
/// ‖Δ_x‖_∞ = 0.0125 N, the proof's condition δ < k_zσ.
const INTEGRAL: (f64, f64) = (1.0, 0.04);

/// The attitude integral alone (k_I = 1.5, no e_𝐱).
fn attitude_integral_only(law: &mut FlexibleCableController) {
    law.attitude.k_i = 1.5;
}

#[test]
fn five_link_without_integral_terms_keeps_a_steady_state_error() {
    let r = five_link(None, 10.0);
    r.print(10.0);
    // Stable: the links have come down from e_q(0) = 3.76 and nearly stopped swinging.
    assert!(r.e_q < 0.05 && r.e_omega < 0.1);
    // A steady offset from Δ_R (tilt) and Δ_x remains.
    assert!(r.e_x > 0.02 && r.psi > 1e-3);
}

#[test]
fn five_link_integral_terms_remove_the_position_and_attitude_offset() {
    let with = five_link(Some(INTEGRAL), 10.0);
    let without = five_link(None, 10.0);
    with.print(10.0);
    without.print(10.0);
    println!(
        "max over [9, 10] s: |e_x| {:.3e} vs {:.3e} m, e_q {:.3e} vs {:.3e}",
        with.e_x_max_last_second,
        without.e_x_max_last_second,
        with.e_q_max_last_second,
        without.e_q_max_last_second
    );
    // The thesis claim, at 10 s: position error and Ψ much smaller with the integral terms
    // (measured: 1.9e-3 vs 4.1e-2 m, ×22, and 6.7e-3 vs 4.7e-2 m over the last second, ×7:
    // still converging with the slowest mode −0.34 s⁻¹; Ψ 3.9e-6 vs 1.7e-3, ×400), and the
    // links no longer kept swinging (e_ω was 0.28 rad/s with the linear-model prediction).
    assert!(
        with.e_x < without.e_x / 10.0
            && with.e_x_max_last_second < without.e_x_max_last_second / 5.0,
        "position error with {:.3e}, without {:.3e}",
        with.e_x,
        without.e_x
    );
    assert!(with.psi < without.psi / 100.0);
    assert!(with.e_omega < 0.05);
    // e_q is still the decaying transient in both runs at 10 s (no factor between them is
    // claimed: without the integrals the chain also hangs straight at rest, see below).
    assert!(with.e_q_max_last_second < 0.03 && without.e_q_max_last_second < 0.03);
}

#[test]
fn five_link_steady_states() {
    let seconds = 30.0;
    let none = five_link(None, seconds);
    let att = five_link_with(None, seconds, attitude_integral_only);
    let both = five_link(Some(INTEGRAL), seconds);
    for r in [&none, &att, &both] {
        r.print(seconds);
    }
    let dx = Vec3::from(DELTA_X);
    let k_x = 12.8;
    // Without integral terms: a steady position offset and attitude error, but the chain
    // hangs straight (no steady-state e_q, e_ω, unlike the thesis' remark on its figures:
    // Δ_x acts on the vehicle only, so at rest every link is vertical).
    assert!(none.e_x > 0.04 && none.psi > 1.5e-3);
    assert!(none.e_q < 1e-5 && none.e_omega < 1e-5);
    // The command is exact at rest: Ω_c = 0 (it was 0.049 rad/s, docs §5.2).
    assert!(none.omega_c.norm() < 1e-5 && none.omega.norm() < 1e-5);
    // The attitude integral alone cancels Δ_R exactly (e_R → 0), leaving the offset of
    // Δ_x against the position gain, |Δ_x|/k_x = 1.59e-3 m.
    assert!(att.e_r.norm() < 1e-5 && att.psi < 1e-9);
    assert!((att.k_i_e_i - Vec3::from(DELTA_R)).amax() < 1e-4);
    assert!((att.e_x - dx.norm() / k_x).abs() < 0.01 * dx.norm() / k_x);
    // Both: converged, K_z sat(e_𝐱) = Δ_x (k_z = 1).
    assert!(both.e_x < 1e-4 && both.e_r.norm() < 1e-5);
    assert!((both.e_int_x - dx / INTEGRAL.0).amax() < 1e-3);
    assert!(both.e_q < 1e-4 && both.e_omega < 1e-4);
    assert!((both.k_i_e_i - Vec3::from(DELTA_R)).amax() < 1e-4);
}

#[test]
fn linear_model_prediction_biases_the_command_at_rest() {
    // The cause of the old result: 𝐱̈ predicted as 𝐌⁻¹(𝐁(δu + K_z sat(e_𝐱)) − 𝐆𝐱) is
    // 𝐌⁻¹𝐁(K_z sat(e_𝐱) − Δ_x) ≠ 0 at rest, so Ω_c ≠ 0 while the vehicle is still, and the
    // attitude integral settles where ė_I = e_Ω + c₂e_R = 0, i.e. e_R = −e_Ω/c₂ ≠ 0.
    let old = |law: &mut FlexibleCableController| {
        law.attitude.k_i = 1.5;
        law.prediction = AccelerationPrediction::LinearModel;
    };
    let r = five_link_with(None, 30.0, old);
    r.print(30.0);
    assert!(r.omega.norm() < 1e-5, "at rest");
    assert!(
        r.omega_c.norm() > 0.04,
        "Ω_c = {:.3e} at rest",
        r.omega_c.norm()
    );
    assert!((r.e_omega_att + r.e_r * 0.7).norm() < 1e-6 && r.e_r.norm() > 0.06);
    // Worse than no integral at all (4.29e-2 m).
    assert!(r.e_x > 0.05);
}

#[test]
fn momentum_estimate_recovers_the_external_force() {
    let model = ch3_model();
    let law = FlexibleCableController::thesis_ch3(&model, Some(INTEGRAL)).unwrap();
    // p = M₀₀v + Σ M₀ᵢ ωᵢ × qᵢ against the point masses directly.
    let mut s = initial();
    s.body.v = Vec3::new(0.3, -0.2, 0.1);
    for (i, l) in s.links.iter_mut().enumerate() {
        l.omega = Vec3::new(0.0, 1.0 + i as f64, 0.0);
    }
    let mut p = s.body.v * model.quadrotor.mass;
    let mut vi = s.body.v;
    for (c, l) in model.cable.iter().zip(&s.links) {
        vi += l.omega.cross(&l.q) * c.length;
        p += vi * c.mass;
    }
    assert!((law.momentum(&s) - p).norm() < 1e-12);

    let dx = Vec3::from(DELTA_X);
    let mut c = Integrated::new(law);
    let (mut early, mut late) = (0.0f64, 0.0f64);
    run(
        &model,
        initial(),
        disturbance(),
        &mut c,
        1e-3,
        10_000,
        |s, _, own| {
            let e = (own.momentum.unwrap().delta - dx).norm();
            if s.t <= 0.2 {
                early = early.max(e);
            } else {
                late = late.max(e);
            }
        },
    )
    .unwrap();
    println!("|Δ̂ − Δ_x|: ≤ {early:.3e} N for t ≤ 0.2 s (filter start-up), ≤ {late:.3e} N after");
    assert!(late < 1e-4);
}

#[test]
fn position_integral_design_of_the_thesis_controller() {
    let model = ch3_model();
    let law = FlexibleCableController::thesis_ch3(&model, Some(INTEGRAL)).unwrap();
    let i = law.integral.as_ref().unwrap();
    let q_x = i.q[(0, 0)];
    let slowest = spectral_abscissa(&i.augmented_loop(&law.lin, &law.gains));
    let identity = PositionIntegral::design(
        &law.lin,
        &law.gains,
        INTEGRAL.0,
        INTEGRAL.1,
        Some(nalgebra::DMatrix::identity(26, 26)),
    )
    .unwrap();
    let slowest_identity = spectral_abscissa(&identity.augmented_loop(&law.lin, &law.gains));
    let a = law.gains.closed_loop(&law.lin);
    let residual = (a.transpose() * &i.p + &i.p * &a + &i.q).amax();
    let eig = i.p.clone().symmetric_eigen().eigenvalues;
    println!(
        "P: |𝔸ᵀP + P𝔸 + Q|_max = {residual:.2e}, |P − Pᵀ|_max = {:.1e}, λ(P) ∈ [{:.3e}, {:.3e}]",
        (&i.p - i.p.transpose()).amax(),
        eig.min(),
        eig.max()
    );
    assert!(residual < 1e-8 && eig.min() > 0.0);
    let link_weight =
        |pi: &PositionIntegral| (3..13).map(|c| pi.pb_t[(0, c)].abs()).fold(0.0, f64::max);
    println!(
        "chosen q_x = {q_x:.1}: δx gain of (P𝔹)ᵀ {:.3} (q_x/2k_x = {:.3}), max link-angle weight {:.1}, slowest mode {slowest:.4}; \
         Q = I: δx gain {:.4}, link-angle weight {:.1}, slowest mode {slowest_identity:.4}",
        i.pb_t[(2, 2)],
        q_x / (2.0 * 12.8),
        link_weight(i),
        identity.pb_t[(2, 2)],
        link_weight(&identity)
    );
    // The vertical axis is decoupled from the chain: its δx gain is exactly q_x/(2k_x).
    assert!((i.pb_t[(2, 2)] - q_x / 25.6).abs() < 1e-8 * q_x);
    assert!((identity.pb_t[(2, 2)] - 1.0 / 25.6).abs() < 1e-10);
    // Q = I leaves a mode at −0.002 s⁻¹ (integral time ~ 8 min); the chosen Q −0.34 s⁻¹.
    assert!(slowest_identity > -0.01 && slowest < -0.3);
    assert!(q_x > 100.0 && q_x < 300.0);
    // The proof's condition δ = ‖Δ_x‖_∞ < k_zσ.
    assert!(Vec3::from(DELTA_X).amax() < i.k_z[(0, 0)] * i.sigma);
}

#[test]
fn lqr_designed_controller_stabilises_another_vehicle() {
    // Three uneven links under a heavier quadrotor, gains from LqrWeights::default().
    use slung_controllers::{CableAttitudeGains, Gain, LqrWeights};
    let model = slung_models::VehicleModel::quadrotor(
        "quadrotor",
        0.8,
        nalgebra::Matrix3::from_diagonal(&Vec3::new(0.01, 0.012, 0.02)),
    )
    .with_cable(&[(0.05, 0.3), (0.2, 0.15), (0.12, 0.4)]);
    let x_d = Vec3::new(0.0, 0.0, -1.0);
    let mut s0 = State::hanging(&model, Vec3::new(0.3, 0.2, -0.8));
    s0.links[1].q = Vec3::new(0.3, 0.0, 1.0).normalize();
    let fly = |k_i: f64, integral: Option<(f64, f64)>, dist: Disturbance, seconds: f64| {
        let attitude = CableAttitudeGains {
            k_r: Gain::scalar(1.5),
            k_omega: Gain::scalar(0.25),
            k_i,
            c2: 0.7,
        };
        let law =
            FlexibleCableController::lqr(&model, x_d, &LqrWeights::default(), integral, attitude)
                .unwrap();
        let mut c = Integrated::new(law);
        let steps = (seconds / 1e-3).round() as usize;
        let end = run(&model, s0.clone(), dist, &mut c, 1e-3, steps, |_, _, _| {}).unwrap();
        let q: Vec<Vec3> = end.links.iter().map(|l| l.q).collect();
        let w: Vec<Vec3> = end.links.iter().map(|l| l.omega).collect();
        let le = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
        ((end.body.x - x_d).norm(), le.e_q, le.e_omega)
    };
    let (ex, eq, ew) = fly(0.0, None, Disturbance::none(), 10.0);
    println!("LQR, 3 uneven links, no disturbance, t = 10 s: |e_x| = {ex:.3e} m, e_q = {eq:.3e}, e_ω = {ew:.3e}");
    assert!(ex < 1e-3 && eq < 1e-3 && ew < 1e-3);
    // With the §3.5 disturbances: the integral terms remove the offset here too.
    let (ex0, _, _) = fly(0.0, None, disturbance(), 30.0);
    let (ex1, eq1, ew1) = fly(1.5, Some(INTEGRAL), disturbance(), 30.0);
    println!(
        "LQR, 3 uneven links, Δ_x and Δ_R, t = 30 s: without integral terms |e_x| = {ex0:.3e} m; \
         with |e_x| = {ex1:.3e} m, e_q = {eq1:.3e}, e_ω = {ew1:.3e}"
    );
    assert!(ex0 > 0.02 && ex1 < 1e-4 && eq1 < 1e-4 && ew1 < 1e-4);
}
