//! A case applied to the base scenario: the scenario its plants start from (initial
//! state and disturbance changed) and the system they simulate (the model changed),
//! while the controller keeps the scenario's nominal model, so model error is what is
//! swept (docs/sweeps.md); gain keys change the controller's gains. One quadrotor with
//! its cable (Ch. 2–3) and the payload assembly (Ch. 4) are the two forms a base takes;
//! the case runner sees neither.

use slung_geometry::{exp_so3, Mat3, Vec3};
use slung_models::{CableLink, System};

use super::cases::Case;
use super::file::{Applies, Dimension, Sweep, Target};
use slung_controllers::Gain;

use crate::control::payload_assembly::AssemblyControl;
use crate::scenario::{AssemblyScenario, ControlSpec, Scenario, ScenarioKind, VehicleScenario};
use crate::HarnessError;

/// The base scenario of a sweep, in its own form.
#[derive(Clone, Debug)]
pub enum BaseScenario {
    /// One quadrotor with its cable (Ch. 2–3).
    Vehicle(VehicleScenario),
    /// Several quadrotors carrying a rigid payload (Ch. 4).
    Assembly(AssemblyScenario),
}

/// The base scenario of a sweep, loaded and checked once and shared by the cases.
#[derive(Clone, Debug)]
pub struct Base {
    /// The scenario (duration replaced when the sweep says so).
    pub scenario: BaseScenario,
}

/// A case ready to run.
pub struct AppliedCase {
    /// The scenario the plants start from; its own system is the nominal one, which its
    /// controller is designed on.
    pub scenario: Box<dyn Scenario>,
    /// The system the plants simulate (the case's model changes applied).
    pub plant_system: System,
    /// Per vehicle: the factor the plant's rotors apply to the commanded f and M.
    pub thrust_scale: Vec<f64>,
}

impl Base {
    /// Loads the base scenario of `sweep` and checks every dimension and threshold
    /// against it.
    pub fn load(sweep: &Sweep) -> Result<Self, HarnessError> {
        let err = |m: String| HarnessError::scenario(&sweep.path, m);
        let duration_err = |step: f64| {
            err(format!(
                "duration = {} is not a whole number of control steps ({step} s)",
                sweep.duration.unwrap_or(0.0)
            ))
        };
        let scenario = match crate::scenario::scenario_kind(&sweep.scenario)? {
            ScenarioKind::Vehicle => {
                let mut s = VehicleScenario::load(&sweep.scenario)?;
                if let Some(d) = sweep.duration {
                    s = s
                        .with_duration(d)
                        .ok_or_else(|| duration_err(s.control_step))?;
                }
                BaseScenario::Vehicle(s)
            }
            ScenarioKind::Assembly => {
                let mut s = AssemblyScenario::load(&sweep.scenario)?;
                if let Some(d) = sweep.duration {
                    s = s
                        .with_duration(d)
                        .ok_or_else(|| duration_err(s.control_step))?;
                }
                BaseScenario::Assembly(s)
            }
        };
        let base = Self { scenario };
        for d in &sweep.dimensions {
            base.check_dimension(d).map_err(err)?;
        }
        let j = &sweep.judge;
        match &base.scenario {
            BaseScenario::Vehicle(s) => {
                if j.payload_position.is_some() && s.model.cable.is_empty() {
                    return Err(err(
                        "judge.payload_position: the scenario's model has no cable (no payload)"
                            .into(),
                    ));
                }
            }
            BaseScenario::Assembly(_) => {
                if j.position.is_some() {
                    return Err(err(
                        "judge.position (a vehicle's): an assembly scenario (Ch. 4) is judged \
                         by its payload: use payload_position and psi (Ψ of the payload)"
                            .into(),
                    ));
                }
            }
        }
        Ok(base)
    }

    /// The number of vehicles of the base system.
    pub fn vehicle_count(&self) -> usize {
        self.scenario().system().vehicle_count()
    }

    /// The base scenario through the one interface.
    pub fn scenario(&self) -> &dyn Scenario {
        match &self.scenario {
            BaseScenario::Vehicle(s) => s,
            BaseScenario::Assembly(s) => s,
        }
    }

    fn check_dimension(&self, d: &Dimension) -> Result<(), String> {
        let assembly = matches!(self.scenario, BaseScenario::Assembly(_));
        match (d.target.applies(), assembly) {
            (Applies::Vehicle, true) => {
                return Err(format!(
                    "dimension key = \"{}\": a key of one quadrotor (Ch. 2–3); the scenario is \
                     an assembly (Ch. 4)",
                    d.key
                ))
            }
            (Applies::Assembly, false) => {
                return Err(format!(
                    "dimension key = \"{}\": a key of a payload assembly (Ch. 4); the \
                     scenario is one quadrotor (Ch. 2–3)",
                    d.key
                ))
            }
            _ => {}
        }
        if d.target.is_gain() {
            let supported = match &self.scenario {
                BaseScenario::Vehicle(s) => match &s.control {
                    ControlSpec::Geometric(_) => true,
                    ControlSpec::FlexibleCable(_) => {
                        matches!(d.target, Target::GainKR | Target::GainKOmega)
                    }
                    ControlSpec::OpenLoop(_) => false,
                },
                BaseScenario::Assembly(s) => {
                    matches!(s.control, AssemblyControl::PayloadAssembly(_))
                }
            };
            if !supported {
                return Err(format!(
                    "dimension key = \"{}\": the scenario's controller has no such gain (k_R \
                     and k_Omega: every closed loop; k_x and k_v: kind = \"geometric\"; an \
                     open loop has none)",
                    d.key
                ));
            }
        }
        if let BaseScenario::Vehicle(s) = &self.scenario {
            let needs_cable = matches!(
                d.target,
                Target::LinkDeflection
                    | Target::PayloadMass
                    | Target::LinkMass
                    | Target::LinkLength
            );
            if needs_cable && s.model.cable.is_empty() {
                return Err(format!(
                    "dimension key = \"{}\": the scenario's model has no cable",
                    d.key
                ));
            }
        }
        if let Some(i) = d.vehicle {
            let n = self.vehicle_count();
            if i >= n {
                return Err(format!(
                    "dimension key = \"{}\": vehicle = {} but the model has {n} vehicle{}",
                    d.key,
                    i + 1,
                    if n == 1 { "" } else { "s" }
                ));
            }
        }
        Ok(())
    }
}

fn axis(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// R = exp(θ â) with Ψ(R, I) = 1 − cos θ = `psi`.
fn rotation_with_psi(psi: f64, a: Vec3) -> Mat3 {
    exp_so3(&((1.0 - psi).clamp(-1.0, 1.0).acos() * a))
}

/// Scales a link's length with its centre of mass kept at the same fraction of it.
fn scale_length(l: &mut CableLink, v: f64) {
    l.length *= v;
    l.center_of_mass *= v;
}

/// `g` × `v`.
fn scale(g: &mut Gain, v: f64) {
    g.0 *= v;
}

/// The scenario and plant system of `case`.
pub fn apply(sweep: &Sweep, base: &Base, case: &Case) -> Result<AppliedCase, String> {
    let mut thrust_scale = vec![1.0; base.vehicle_count()];
    let scales = |scale: &mut Vec<f64>, d: &Dimension, v: f64| match d.vehicle {
        Some(i) => scale[i] *= v,
        None => scale.iter_mut().for_each(|s| *s *= v),
    };
    let (scenario, plant_system): (Box<dyn Scenario>, System) = match &base.scenario {
        BaseScenario::Vehicle(b) => {
            let mut s = b.clone();
            let mut model = s.model.clone();
            for (d, &value) in sweep.dimensions.iter().zip(&case.values) {
                let a = axis(&d.axis);
                match d.target {
                    Target::RotationAngle => s.initial.body.r = exp_so3(&(value * a)),
                    Target::Psi => s.initial.body.r = rotation_with_psi(value, a),
                    Target::RandomRotation => {
                        let r = case.rotation.ok_or("random rotation missing")?;
                        s.initial.body.r = Mat3::from_row_slice(&r);
                    }
                    Target::LinkDeflection => {
                        let q = exp_so3(&(value * a)) * Vec3::z();
                        for l in &mut s.initial.links {
                            l.q = q;
                            l.omega = Vec3::zeros();
                        }
                    }
                    Target::Omega => s.initial.body.omega = value * a,
                    Target::Velocity => s.initial.body.v = value * a,
                    Target::PositionOffset => s.initial.body.x += value * a,
                    Target::QuadrotorMass => model.quadrotor.mass *= value,
                    Target::QuadrotorInertia => model.quadrotor.inertia *= value,
                    Target::PayloadMass => {
                        if let Some(last) = model.cable.last_mut() {
                            last.mass *= value;
                        }
                    }
                    Target::LinkMass => model.cable.iter_mut().for_each(|l| l.mass *= value),
                    Target::LinkLength => {
                        model.cable.iter_mut().for_each(|l| scale_length(l, value))
                    }
                    Target::DisturbanceX => s.delta_x = value * a,
                    Target::DisturbanceR => s.delta_r = value * a,
                    Target::ThrustScale => scales(&mut thrust_scale, d, value),
                    // The controller's gains: the law the scenario's controller is built
                    // from (its design, e.g. an LQR, is not redone).
                    Target::GainKR | Target::GainKOmega | Target::GainKx | Target::GainKv => {
                        match &mut s.control {
                            ControlSpec::Geometric(g) => match d.target {
                                Target::GainKR => scale(&mut g.law.attitude.k_r, value),
                                Target::GainKOmega => scale(&mut g.law.attitude.k_omega, value),
                                Target::GainKx => scale(&mut g.law.position.k_x, value),
                                _ => scale(&mut g.law.position.k_v, value),
                            },
                            ControlSpec::FlexibleCable(c) => match d.target {
                                Target::GainKR => scale(&mut c.law.attitude.k_r, value),
                                Target::GainKOmega => scale(&mut c.law.attitude.k_omega, value),
                                _ => {
                                    return Err(format!("{}: not a gain of this controller", d.key))
                                }
                            },
                            ControlSpec::OpenLoop(_) => {
                                return Err(format!("{}: an open loop has no gains", d.key))
                            }
                        }
                    }
                    Target::PayloadTilt | Target::AttachmentOffset => {
                        return Err(format!("{} is a key of an assembly", d.key))
                    }
                }
            }
            model
                .validate()
                .map_err(|e| format!("the case's model: {e}"))?;
            (Box::new(s), System::Vehicle(model))
        }
        BaseScenario::Assembly(b) => {
            let mut s = b.clone();
            let mut model = s.model.clone();
            for (d, &value) in sweep.dimensions.iter().zip(&case.values) {
                let a = axis(&d.axis);
                match d.target {
                    Target::PayloadTilt => s.initial.payload.r = exp_so3(&(value * a)),
                    Target::PositionOffset => s.initial.payload.x += value * a,
                    Target::Velocity => s.initial.payload.v = value * a,
                    Target::LinkDeflection => {
                        let q = exp_so3(&(value * a)) * Vec3::z();
                        for l in s.initial.carriers.iter_mut().flat_map(|c| &mut c.links) {
                            l.q = q;
                            l.omega = Vec3::zeros();
                        }
                    }
                    Target::QuadrotorMass => model
                        .carriers
                        .iter_mut()
                        .for_each(|c| c.quadrotor.mass *= value),
                    Target::QuadrotorInertia => model
                        .carriers
                        .iter_mut()
                        .for_each(|c| c.quadrotor.inertia *= value),
                    // A uniformly denser payload: m₀ and J₀ scale together.
                    Target::PayloadMass => {
                        model.payload.mass *= value;
                        model.payload.inertia *= value;
                    }
                    Target::LinkMass => model
                        .carriers
                        .iter_mut()
                        .flat_map(|c| &mut c.cable)
                        .for_each(|l| l.mass *= value),
                    Target::LinkLength => model
                        .carriers
                        .iter_mut()
                        .flat_map(|c| &mut c.cable)
                        .for_each(|l| scale_length(l, value)),
                    Target::AttachmentOffset => {
                        for (i, c) in model.carriers.iter_mut().enumerate() {
                            if d.vehicle.is_none_or(|k| k == i) {
                                c.attachment += value * a;
                            }
                        }
                    }
                    Target::ThrustScale => scales(&mut thrust_scale, d, value),
                    Target::GainKR | Target::GainKOmega => match &mut s.control {
                        AssemblyControl::PayloadAssembly(c) => {
                            if d.target == Target::GainKR {
                                scale(&mut c.law.attitude.k_r, value)
                            } else {
                                scale(&mut c.law.attitude.k_omega, value)
                            }
                        }
                        AssemblyControl::OpenLoop(_) => {
                            return Err(format!("{}: an open loop has no gains", d.key))
                        }
                    },
                    Target::RotationAngle
                    | Target::Psi
                    | Target::RandomRotation
                    | Target::Omega
                    | Target::DisturbanceX
                    | Target::DisturbanceR
                    | Target::GainKx
                    | Target::GainKv => return Err(format!("{} is a key of one quadrotor", d.key)),
                }
            }
            model
                .validate()
                .map_err(|e| format!("the case's model: {e}"))?;
            (Box::new(s), System::Assembly(model))
        }
    };
    Ok(AppliedCase {
        scenario,
        plant_system,
        thrust_scale,
    })
}
