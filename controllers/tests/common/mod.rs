//! Shared set-ups of the closed-loop tests.
#![allow(dead_code)]

use nalgebra::Matrix3;
use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_controllers::{ControlError, ControlLaw, Controller, Integrated, StepRecord};
use slung_geometry::Vec3;
use slung_models::{Rotors, VehicleModel};
use slung_plant::{Disturbance, Plant, State};

/// The §2.5 vehicle: m = 0.755 kg, J as printed with each off-diagonal pair replaced by its
/// mean, d = 0.169 m, c_τf = 0.1056, rotors 0…3.2 N.
pub fn flip_model() -> VehicleModel {
    let p = |a: f64, b: f64| 0.5 * (a + b);
    let j = Matrix3::new(
        5.5711,
        p(0.0618, 0.06177),
        p(-0.0251, -0.02502),
        p(0.0618, 0.06177),
        5.5757,
        p(0.0101, 0.01007),
        p(-0.0251, -0.02502),
        p(0.0101, 0.01007),
        1.05053,
    ) * 1e-2;
    let mut m = VehicleModel::quadrotor("quadrotor", 0.755, j);
    m.quadrotor.rotors = Some(Rotors {
        arm_length: 0.169,
        torque_coefficient: 0.1056,
        thrust_min: 0.0,
        thrust_max: 3.2,
    });
    m
}

/// The §3.5 vehicle: m = 0.5 kg, J = diag(0.557, 0.557, 1.05)·10⁻² kg m², five links of
/// 0.1 kg, 0.1 m.
pub fn ch3_model() -> VehicleModel {
    VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5])
}

/// Runs `controller` on the analytic plant for `steps` steps of `dt`, calling `each` with
/// the state at the start of every step, the wrapper's record of that step and the own
/// state after it.
pub fn run<L: ControlLaw<Measured = State>>(
    model: &VehicleModel,
    initial: State,
    disturbance: Disturbance,
    controller: &mut Integrated<L>,
    dt: f64,
    steps: usize,
    mut each: impl FnMut(&State, &StepRecord<L::Diagnostics>, &L::Own),
) -> Result<State, ControlError> {
    let mut plant = AnalyticPlant::new(
        model.clone(),
        initial,
        disturbance,
        AnalyticOptions::default(),
    )
    .expect("plant");
    for k in 0..steps {
        let mut s = plant.vehicle_state();
        s.t = k as f64 * dt;
        let u = controller.step_measured(&s, dt)?.to_vec();
        each(
            &s,
            controller.last_step().expect("a step was taken"),
            controller.own_state(),
        );
        plant.step(&u, dt).map_err(|e| ControlError::Failed {
            name: controller.name().to_string(),
            t: s.t,
            problem: e.to_string(),
        })?;
    }
    let mut s = plant.vehicle_state();
    s.t = steps as f64 * dt;
    Ok(s)
}
