//! The Ch. 4 controller (Prop. 4.3) on the analytic assembly plant: the §4.5 box transfer,
//! and the rod under fixed disturbances with and without the integral terms.

#[path = "common/assembly.rs"]
mod assembly_models;

use assembly_models::{rod, rod_controller, thesis_box};
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions};
use slung_controllers::AssemblyPrediction;
use slung_controllers::{
    AssemblyAttitudeGains, AssemblyDiagnostics, AssemblyLqrScales, Integrated,
    PayloadAssemblyController, PayloadFreeAxis, StepRecord,
};
use slung_geometry::{exp_so3, Vec3};
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyDisturbance, AssemblyState, Plant};

/// Runs the controller on the analytic plant for `steps` steps of `dt`, calling `each`
/// with the state at the start of every step and the wrapper's record of that step.
fn run(
    model: &PayloadAssembly,
    initial: AssemblyState,
    disturbance: AssemblyDisturbance,
    controller: &mut Integrated<PayloadAssemblyController>,
    dt: f64,
    steps: usize,
    mut each: impl FnMut(&AssemblyState, &StepRecord<AssemblyDiagnostics>),
) -> AssemblyState {
    let mut plant = AssemblyAnalyticPlant::new(
        model.clone(),
        initial,
        disturbance,
        AssemblyOptions::default(),
    )
    .unwrap();
    for _ in 0..steps {
        let s = plant.assembly_state();
        let u = controller.step_measured(&s, dt).unwrap().to_vec();
        each(&s, controller.last_step().unwrap());
        plant.step(&u, dt).unwrap();
    }
    plant.assembly_state()
}

/// Largest tilt of any vehicle, rad.
fn tilt(s: &AssemblyState) -> f64 {
    s.carriers
        .iter()
        .map(|c| c.r[(2, 2)].clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max)
}

#[derive(Debug, Default)]
struct Summary {
    e_x0: f64,
    psi0: f64,
    psi_i: f64,
    e_omega_i: f64,
    e_q: f64,
    f_min: f64,
    f_max: f64,
    tilt_max: f64,
    /// Last time ‖e_x₀‖ was above 1 cm, s.
    t_1cm: f64,
    /// Largest ‖v₀‖, m/s.
    v_max: f64,
}

fn box_run(seconds: f64) -> (Summary, AssemblyState) {
    let model = thesis_box();
    let x0_d = Vec3::new(0.44, 0.78, -0.5);
    let law = PayloadAssemblyController::design(
        &model,
        PayloadFreeAxis::None,
        x0_d,
        &AssemblyLqrScales::default(),
        AssemblyAttitudeGains::default(),
        false,
    )
    .unwrap();
    let mut c = Integrated::new(law);
    let initial = AssemblyState::hanging(&model, Vec3::new(1.0, 4.8, 0.0));
    let dt = 1e-3;
    let mut sum = Summary {
        f_min: f64::INFINITY,
        ..Default::default()
    };
    let end = run(
        &model,
        initial,
        AssemblyDisturbance::default(),
        &mut c,
        dt,
        (seconds / dt).round() as usize,
        |s, rec| {
            for v in &rec.diagnostics.vehicles {
                sum.f_min = sum.f_min.min(v.f);
                sum.f_max = sum.f_max.max(v.f);
            }
            sum.tilt_max = sum.tilt_max.max(tilt(s));
            let d = &rec.diagnostics;
            sum.e_x0 = d.e_x0.norm();
            if sum.e_x0 > 0.01 {
                sum.t_1cm = s.t;
            }
            sum.v_max = sum.v_max.max(d.e_v0.norm());
            sum.psi0 = d.psi0;
            sum.psi_i = d
                .vehicles
                .iter()
                .map(|v| v.attitude.psi)
                .fold(0.0, f64::max);
            sum.e_omega_i = d
                .vehicles
                .iter()
                .map(|v| v.attitude.e_omega.norm())
                .fold(0.0, f64::max);
            sum.e_q = d.e_q;
        },
    );
    (sum, end)
}

#[test]
fn box_is_carried_from_the_ground_to_the_set_point() {
    let (s, end) = box_run(15.0);
    println!("§4.5 box after 15 s: {s:#?}");
    println!("x₀(15) = {:?}", end.payload.x);
    // Measured: ‖e_x0‖ = 9.4e-6 m, e_q = 5.8e-6, Ψ₀ = 2e-14, Ψᵢ = 0 (round-off).
    assert!(s.e_x0 < 3e-5, "{s:?}");
    assert!(s.psi0 < 1e-10 && s.psi_i < 1e-10 && s.e_q < 2e-5, "{s:?}");
}

#[test]
#[ignore = "20 s of the box; the 15 s run above is the default"]
fn box_after_twenty_seconds() {
    let (s, end) = box_run(20.0);
    println!("§4.5 box after 20 s: {s:#?}\nx₀(20) = {:?}", end.payload.x);
    // Measured: 4.1e-8 m.
    assert!(s.e_x0 < 2e-7, "{s:?}");
}

#[derive(Debug, Default)]
struct RodSummary {
    /// Mean ‖e_x₀‖ over the last second, m.
    e_x0: f64,
    /// Mean rod direction error 1 − b₁·R₀b₁ over the last second.
    psi0: f64,
    /// Mean of max Ψᵢ over the last second.
    psi_i: f64,
    /// Mean e_q over the last second.
    e_q: f64,
    /// Mean max ‖Ω_ic‖ over the last second, rad/s.
    omega_c: f64,
    f_min: f64,
    f_max: f64,
    /// k_z sat(eᵤ,ᵢ) at the end, N.
    integral_force: Vec<Vec3>,
    /// k_I e_Iᵢ at the end, N m.
    integral_moment: Vec<Vec3>,
}

fn rod_disturbance() -> AssemblyDisturbance {
    AssemblyDisturbance {
        vehicle_force: vec![Vec3::new(0.2, -0.1, 0.15), Vec3::new(-0.1, 0.15, 0.1)],
        vehicle_moment: vec![Vec3::new(0.02, -0.01, 0.01), Vec3::new(-0.01, 0.02, -0.01)],
    }
}

fn rod_run(integral: bool, prediction: AssemblyPrediction, seconds: f64) -> RodSummary {
    let model = rod();
    let x0_d = Vec3::new(0.0, 0.0, -1.0);
    let mut law = rod_controller(x0_d, integral);
    law.prediction = prediction;
    if let Some(i) = &law.integral {
        println!("rod integral: k_z = {:.4} 1/s, σ = {} N s", i.k_z, i.sigma);
    }
    let mut c = Integrated::new(law);
    // Large initial errors: payload 0.7 m off, rod yawed 0.5 rad and tilted 0.3 rad,
    // vehicle 1 pitched −35° (as the §4.5 second case).
    let mut initial = AssemblyState::hanging(&model, x0_d + Vec3::new(0.5, -0.4, 0.3));
    initial.payload.r = exp_so3(&Vec3::new(0.0, 0.0, 0.5)) * exp_so3(&Vec3::new(0.0, 0.3, 0.0));
    initial.carriers[0].r = exp_so3(&Vec3::new(0.0, -35f64.to_radians(), 0.0));
    let dt = 1e-3;
    let steps = (seconds / dt).round() as usize;
    let tail = (1.0 / dt) as usize;
    let mut sum = RodSummary {
        f_min: f64::INFINITY,
        ..Default::default()
    };
    let mut k = 0;
    run(
        &model,
        initial,
        rod_disturbance(),
        &mut c,
        dt,
        steps,
        |_, rec| {
            let d = &rec.diagnostics;
            for v in &d.vehicles {
                sum.f_min = sum.f_min.min(v.f);
                sum.f_max = sum.f_max.max(v.f);
            }
            if k + tail >= steps {
                let w = 1.0 / tail as f64;
                sum.e_x0 += d.e_x0.norm() * w;
                sum.psi0 += d.psi0 * w;
                sum.psi_i += d
                    .vehicles
                    .iter()
                    .map(|v| v.attitude.psi)
                    .fold(0.0, f64::max)
                    * w;
                sum.e_q += d.e_q * w;
                sum.omega_c += d
                    .vehicles
                    .iter()
                    .map(|v| v.omega_c.norm())
                    .fold(0.0, f64::max)
                    * w;
            }
            k += 1;
        },
    );
    let own = c.own_state();
    if let Some(i) = &c.law().integral {
        sum.integral_force = (0..2)
            .map(|v| Vec3::from_fn(|r, _| own.e_u[3 * v + r].clamp(-i.sigma, i.sigma) * i.k_z))
            .collect();
    }
    sum.integral_moment = own.e_i.iter().map(|e| e * c.law().attitude.k_i).collect();
    sum
}

#[test]
fn rod_integral_terms_remove_the_steady_error_of_fixed_disturbances() {
    let p = AssemblyPrediction::default();
    let plain = rod_run(false, p, 20.0);
    let with = rod_run(true, p, 20.0);
    println!("rod, no integral, last second of 20 s: {plain:#?}");
    println!("rod, integral, last second of 20 s: {with:#?}");
    let dist = rod_disturbance();
    // The plain loop is left with a steady error of centimetres (measured 7.8e-2 m); the
    // integral one removes it, limited by the decay of its slowest mode (≈ e^{−0.59·20}):
    // measured 3.7e-5 m.
    assert!(plain.e_x0 > 5e-2, "{plain:?}");
    assert!(with.e_x0 < 1e-4, "{with:?}");
    assert!(with.psi_i < 1e-8 && with.omega_c < 1e-4, "{with:?}");
    for i in 0..2 {
        // At rest the integrals carry the disturbances.
        assert!((with.integral_moment[i] - dist.vehicle_moment[i]).norm() < 1e-4);
        assert!((with.integral_force[i] - dist.vehicle_force[i]).norm() < 1e-3);
    }
}

#[test]
fn bare_linear_prediction_biases_the_attitude_integral_at_rest() {
    // Ch. 3's lesson, for n vehicles: predicting 𝐱̈ with the linear model alone (d̂ = 0)
    // commands Ω_c ≠ 0 with the assembly at rest under the disturbance, and the attitude
    // integral then settles at e_R = −e_Ω/c₂ ≠ 0 instead of Ψᵢ → 0.
    let bare = rod_run(true, AssemblyPrediction::LinearModel, 20.0);
    let residual = rod_run(true, AssemblyPrediction::default(), 20.0);
    println!(
        "rod with integral, last second of 20 s: bare linear prediction ‖Ω_c‖ = {:.3e} rad/s, \
         Ψᵢ = {:.3e}, ‖e_x0‖ = {:.3e} m; residual estimate ‖Ω_c‖ = {:.3e}, Ψᵢ = {:.3e}, \
         ‖e_x0‖ = {:.3e} m",
        bare.omega_c, bare.psi_i, bare.e_x0, residual.omega_c, residual.psi_i, residual.e_x0
    );
    assert!(bare.omega_c > 100.0 * residual.omega_c, "{bare:?}");
    assert!(bare.psi_i > 100.0 * residual.psi_i, "{bare:?}");
}

#[test]
fn per_vehicle_rotor_saturation_is_applied() {
    let mut model = thesis_box();
    // §2.5 rotors on vehicle 2 only.
    model.carriers[1].quadrotor.rotors = Some(slung_models::Rotors {
        arm_length: 0.169,
        torque_coefficient: 0.1056,
        thrust_min: 0.0,
        thrust_max: 3.2,
    });
    let law = PayloadAssemblyController::design(
        &model,
        PayloadFreeAxis::None,
        Vec3::new(0.44, 0.78, -0.5),
        &AssemblyLqrScales::default(),
        AssemblyAttitudeGains::default(),
        false,
    )
    .unwrap();
    let mut c = Integrated::new(law).with_rotors_of(&slung_models::System::Assembly(model.clone()));
    // Vehicles 1 and 2 upside down: each commands a moment far beyond its rotors.
    let mut s = AssemblyState::hanging(&model, Vec3::new(0.44, 0.78, -0.5));
    for i in 0..2 {
        s.carriers[i].r = exp_so3(&Vec3::new(3.0, 0.0, 0.0));
    }
    let applied = c.step_measured(&s, 1e-3).unwrap().to_vec();
    let rec = c.last_step().unwrap();
    println!(
        "commanded {:?}\napplied {:?}\nsaturated {:?}",
        rec.commanded, rec.applied, rec.saturated
    );
    assert_eq!(rec.saturated, vec![false, true, false, false]);
    assert_eq!(applied[0], rec.commanded[0]);
    assert!(applied[1] != rec.commanded[1]);
    let mixer =
        slung_controllers::RotorMixer::new(model.carriers[1].quadrotor.rotors.as_ref().unwrap());
    let rotors = mixer.allocation_matrix()
        * nalgebra::Vector4::new(
            applied[1].f,
            applied[1].moment.x,
            applied[1].moment.y,
            applied[1].moment.z,
        );
    assert!(
        rotors.iter().all(|f| *f >= -1e-12 && *f <= 3.2 + 1e-12),
        "{rotors}"
    );
}

/// §4.5 second case as set up here: a 1.0 kg box of 1.0 × 1.2 × 0.2 m (the thesis gives
/// no attachment points for it: ρ = [±0.5, ±0.6, −0.1] m, its top corners, as in the
/// first case), x₀(0) = [2.4, 0.8, −1.0] m, R₀(0) = R_x(30°), R₁(0) = R₃(0) = R_y(−35°),
/// cables 2 and 4 curved horizontally (q_2j = q_4j = R_x(0.2 j) e₃, j = 1…5, the last
/// link 57° off the vertical; our choice: the print says only "curved"; 0.25 rad per
/// link still converges, 0.3 diverges, docs §8.6), set point x₀d as in the first case.
#[test]
fn tilted_box_with_curved_cables_is_stabilised() {
    let mut model = thesis_box();
    let (a, b, c, m0) = (1.0f64, 1.2f64, 0.2f64, 1.0);
    model.name = "ch4-box-tilted".into();
    model.payload.mass = m0;
    model.payload.inertia = nalgebra::Matrix3::from_diagonal(
        &(Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m0 / 12.0)),
    );
    for carrier in model.carriers.iter_mut() {
        let r = carrier.attachment;
        carrier.attachment = Vec3::new(0.5 * r.x.signum(), 0.6 * r.y.signum(), -0.1);
    }
    let x0_d = Vec3::new(0.44, 0.78, -0.5);
    let law = PayloadAssemblyController::design(
        &model,
        PayloadFreeAxis::None,
        x0_d,
        &AssemblyLqrScales::default(),
        AssemblyAttitudeGains::default(),
        false,
    )
    .unwrap();
    let mut ctl = Integrated::new(law);
    let mut s = AssemblyState::hanging(&model, Vec3::new(2.4, 0.8, -1.0));
    s.payload.r = exp_so3(&Vec3::new(30f64.to_radians(), 0.0, 0.0));
    for i in [0, 2] {
        s.carriers[i].r = exp_so3(&Vec3::new(0.0, -35f64.to_radians(), 0.0));
    }
    for i in [1, 3] {
        for (j, l) in s.carriers[i].links.iter_mut().enumerate() {
            l.q = exp_so3(&Vec3::new(0.2 * (j + 1) as f64, 0.0, 0.0)) * Vec3::z();
        }
    }
    let dt = 1e-3;
    let (mut f_min, mut f_max, mut psi_max) = (f64::INFINITY, 0.0f64, 0.0f64);
    let mut last = None;
    run(
        &model,
        s,
        AssemblyDisturbance::default(),
        &mut ctl,
        dt,
        15_000,
        |_, rec| {
            for v in &rec.diagnostics.vehicles {
                f_min = f_min.min(v.f);
                f_max = f_max.max(v.f);
                psi_max = psi_max.max(v.attitude.psi);
            }
            last = Some(rec.diagnostics.clone());
        },
    );
    let d = last.unwrap();
    println!(
        "tilted box after 15 s: ‖e_x0‖ = {:.3e} m, Ψ₀ = {:.3e}, e_q = {:.3e}, max Ψᵢ over the \
         run {psi_max:.3}, fᵢ ∈ [{f_min:.2}, {f_max:.2}] N",
        d.e_x0.norm(),
        d.psi0,
        d.e_q
    );
    // Measured: ‖e_x0‖ = 1.1e-5 m, Ψ₀ = 7e-15, e_q = 8.7e-6.
    assert!(
        d.e_x0.norm() < 5e-5 && d.psi0 < 1e-10 && d.e_q < 5e-5,
        "{d:?}"
    );
}

/// The k_z search on the 4 × 5-link box: its 104-state loop's eigenvalues do not
/// converge in nalgebra's Schur iteration, which used to loop for ever; the design now
/// returns an error that says to give k_z, and with k_z given it designs.
#[test]
fn box_integral_design_reports_what_it_cannot_compute() {
    let model = thesis_box();
    let design = |k_z| {
        PayloadAssemblyController::design_with_k_z(
            &model,
            PayloadFreeAxis::None,
            Vec3::new(0.44, 0.78, -0.5),
            &AssemblyLqrScales::default(),
            AssemblyAttitudeGains::default(),
            true,
            k_z,
        )
    };
    let Err(e) = design(None) else {
        panic!("the k_z search cannot succeed here")
    };
    assert!(e.contains("give k_z") && e.contains("104 states"), "{e}");
    let law = design(Some(1.0)).unwrap();
    assert_eq!(law.integral.as_ref().map(|i| i.k_z), Some(1.0));
}
