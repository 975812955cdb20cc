//! A controller of your own on slung's plants: a hover PD (a position PD and an
//! attitude PD giving f and M from the measured state) for the thesis' Ch. 3 vehicle, a
//! quadrotor with a cable of five links (`models/ch3-five-link.urdf`). It runs from a
//! displaced start on the analytic plant and on the rapier engine, and is then
//! cross-validated: the analytic plant against rapier at a ladder of engine substeps,
//! with the harness' convergence study (docs/crossval.md).
//!
//! ```sh
//! cargo run --release -p slung-harness --example own_controller
//! ```

use std::error::Error;
use std::path::Path;

use slung_analytic::{AnalyticOptions, AnalyticPlant};
use slung_controllers::{ControlError, Controller};
use slung_engine::{engine_equivalent_model, EngineOptions, RapierPlant};
use slung_geometry::{exp_so3, project_tangent, vee, Mat3, Vec3};
use slung_harness::cli::crossval::describe;
use slung_harness::crossval::{
    sample, study, tilt, write_report, Layout, Sample, StudyOptions, Subject, INERTIA_CHANGE, TILT,
};
use slung_harness::run::{simulate, RunGrid};
use slung_harness::scenario::CrossvalOptions;
use slung_harness::HarnessError;
use slung_models::{System, VehicleModel, GRAVITY};
use slung_plant::{Disturbance, Input, Plant, State, SystemState};

// ANCHOR: controller
/// Hover at `target`: a PD on the vehicle's position gives the thrust vector the
/// vehicle must produce, and a PD on SO(3) turns the vehicle's b₃ along it. Thesis
/// frame: e₃ down, gravity +g e₃, thrust −f R e₃.
pub struct HoverPd {
    target: Vec3,
    mass: f64,     // what the thrust carries: vehicle and cable, kg
    inertia: Mat3, // the vehicle's J, kg m², body frame
    kx: f64,
    kv: f64,
    kr: f64,
    kw: f64,
}

impl HoverPd {
    /// Gains for the Ch. 3 vehicle (1 kg in all, J ≈ diag(5.6, 5.6, 10.5) g m²).
    pub fn new(model: &VehicleModel, target: Vec3) -> Self {
        let (kx, kv, kr, kw) = (4.0, 3.0, 0.65, 0.11);
        let (mass, inertia) = (model.total_mass(), model.quadrotor.inertia);
        Self {
            target,
            mass,
            inertia,
            kx,
            kv,
            kr,
            kw,
        }
    }
}

impl Controller for HoverPd {
    fn name(&self) -> &str {
        "hover-pd"
    }

    fn step(
        &mut self,
        measured: &SystemState,
        _dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let fail = |problem: &str| ControlError::Failed {
            name: self.name().into(),
            t: measured.t(),
            problem: problem.into(),
        };
        let (Some(s), [u]) = (measured.as_vehicle(), inputs) else {
            return Err(fail("this controller flies one vehicle"));
        };
        let b = &s.body;
        // Position PD: the force f R e₃ that makes M ẍ = −k_x e_x − k_v e_v.
        let a = self.mass * GRAVITY * Vec3::z() + self.kx * (b.x - self.target) + self.kv * b.v;
        if a.norm() < 1e-6 {
            return Err(fail("no thrust direction (commanded free fall)"));
        }
        // The attitude that points b₃ along it, heading b₁ ≈ e₁.
        let b3 = a.normalize();
        let b2 = b3
            .cross(&Vec3::x())
            .try_normalize(1e-9)
            .ok_or_else(|| fail("b₃ along e₁"))?;
        let rd = Mat3::from_columns(&[b2.cross(&b3), b2, b3]);
        // Attitude PD on SO(3): e_R = ½ (R_dᵀR − RᵀR_d)^∨, e_Ω = Ω (hover: Ω_d = 0).
        let e_r = 0.5 * vee(&(rd.transpose() * b.r - b.r.transpose() * rd));
        let moment = -self.kr * e_r - self.kw * b.omega + b.omega.cross(&(self.inertia * b.omega));
        *u = Input {
            f: a.dot(&(b.r * Vec3::z())),
            moment,
        };
        Ok(())
    }
}
// ANCHOR_END: controller

/// Control step and horizon: 1.5 s at 1 ms, a sample every 10 ms.
fn grid() -> RunGrid {
    RunGrid {
        name: "own-controller".into(),
        steps: 1500,
        control_step: 1e-3,
        output_every: 10,
    }
}

/// The cross-validation of [`HoverPd`] on one vehicle and start, as a study
/// [`Subject`]: the reference is the analytic plant on the model the engine simulates
/// (the engine's small link inertia included) at 4 RKMK4 steps per control step; the
/// engine is rapier at each substep count of the ladder.
struct HoverStudy {
    model: VehicleModel,
    start: State,
    target: Vec3,
}

impl HoverStudy {
    /// The samples of one closed-loop run of a fresh controller on `plant`.
    fn samples(&self, plant: &mut dyn Plant) -> Result<Vec<Sample>, HarnessError> {
        let system = plant.model().clone();
        let mut controller = HoverPd::new(&self.model, self.target);
        let mut out = Vec::new();
        simulate(&grid(), plant, &mut controller, false, |s, u, _| {
            out.push(sample(&system, s, u, &[]));
            Ok(())
        })?;
        Ok(out)
    }

    /// The reference run of `model` from `start`.
    fn reference_of(
        &self,
        model: &VehicleModel,
        start: &State,
    ) -> Result<Vec<Sample>, HarnessError> {
        let link_inertia = EngineOptions::default().link_inertia;
        let options = AnalyticOptions {
            substeps: 4,
            ..Default::default()
        };
        let model = engine_equivalent_model(model, link_inertia);
        let mut plant = AnalyticPlant::new(model, start.clone(), Disturbance::none(), options)?;
        self.samples(&mut plant)
    }
}

impl Subject for HoverStudy {
    fn name(&self) -> String {
        "hover-pd on ch3-five-link".into()
    }
    fn layout(&self) -> Layout {
        Layout::vehicle(&self.model)
    }
    fn control_step(&self) -> f64 {
        grid().control_step
    }
    fn output_step(&self) -> f64 {
        grid().control_step * grid().output_every as f64
    }
    fn reference(&self) -> Result<Vec<Sample>, HarnessError> {
        self.reference_of(&self.model, &self.start)
    }
    /// How much the reference itself moves (what no comparison can resolve): the vehicle
    /// turned by 1e-9 rad, the last link tilted by 1e-9 rad, the link inertias × 1.01.
    fn perturbed_references(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError> {
        let mut turned = self.start.clone();
        turned.body.r *= exp_so3(&(Vec3::x() * TILT));
        let mut tilted = self.start.clone();
        if let Some(l) = tilted.links.last_mut() {
            l.q = tilt(&l.q);
            l.omega = project_tangent(&l.q, &l.omega);
        }
        let mut heavier =
            engine_equivalent_model(&self.model, EngineOptions::default().link_inertia);
        for l in &mut heavier.cable {
            l.inertia *= 1.0 + INERTIA_CHANGE;
            l.axial_inertia *= 1.0 + INERTIA_CHANGE;
        }
        Ok(vec![
            (
                "vehicle turned".into(),
                self.reference_of(&self.model, &turned)?,
            ),
            (
                "last link tilted".into(),
                self.reference_of(&self.model, &tilted)?,
            ),
            (
                "link inertias × 1.01".into(),
                self.reference_of(&heavier, &self.start)?,
            ),
        ])
    }
    fn engine(&self, substeps: usize) -> Result<Vec<Sample>, HarnessError> {
        let options = EngineOptions {
            substeps,
            ..Default::default()
        };
        let mut plant = RapierPlant::new(
            self.model.clone(),
            self.start.clone(),
            Disturbance::none(),
            options,
        )?;
        self.samples(&mut plant)
    }
    fn control_columns(&self) -> Option<Vec<String>> {
        None
    }
}

pub fn main() -> Result<(), Box<dyn Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/ch3-five-link.urdf");
    let system = System::load_urdf(&path)?;
    let model = system
        .as_vehicle()
        .ok_or("ch3-five-link.urdf: expected one vehicle with its cable")?
        .clone();
    let target = Vec3::zeros();
    // Displaced 0.3 m from the target (e₃ down: 0.1 m below it), cable hanging, at rest.
    let start = State::hanging(&model, Vec3::new(0.2, -0.2, 0.1));

    // ANCHOR: run
    let analytic = AnalyticPlant::new(
        model.clone(),
        start.clone(),
        Disturbance::none(),
        AnalyticOptions::default(),
    )?;
    let rapier = RapierPlant::new(
        model.clone(),
        start.clone(),
        Disturbance::none(),
        EngineOptions::default(),
    )?;
    let plants: [Box<dyn Plant>; 2] = [Box::new(analytic), Box::new(rapier)];
    for mut plant in plants {
        let mut controller = HoverPd::new(&model, target);
        let outcome = simulate(
            &grid(),
            plant.as_mut(),
            &mut controller,
            false,
            |_, _, _| Ok(()),
        )?;
        let end = outcome.final_state.vehicle(&system, 0);
        println!(
            "{:>8}: after {} s the vehicle is {:.4} m from the target (started {:.4} m away); {:.3} s wall",
            plant.name(),
            outcome.final_state.t(),
            (end.x - target).norm(),
            (start.body.x - target).norm(),
            outcome.wall_seconds
        );
    }
    // ANCHOR_END: run

    // ANCHOR: crossval
    let subject = HoverStudy {
        model,
        start,
        target,
    };
    let options = StudyOptions::from_crossval(&CrossvalOptions {
        ladder: Some(vec![1, 2, 4, 8]),
        ..Default::default()
    });
    let result = study(&subject, &options)?;
    let report = write_report(
        &result,
        &std::env::temp_dir().join("slung-example-own-controller"),
    )?;
    print!("{}", describe(&result, &report));
    if !result.pass {
        return Err(format!(
            "the plants disagree on {} (report: {})",
            result.scenario,
            report.display()
        )
        .into());
    }
    // ANCHOR_END: crossval
    Ok(())
}
