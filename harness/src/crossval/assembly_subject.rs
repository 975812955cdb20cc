//! A Ch. 4 assembly scenario as a [`Subject`] of the cross-validation study: the
//! reference is the analytic assembly plant on the model the engine simulates (its link
//! inertia modelled, so the dense solve) at four times the scenario's substeps; the
//! engine is the rapier tree rooted at the payload.

use slung_geometry::{exp_so3, project_tangent, Vec3};

use super::quantities::{sample, Layout, Sample};
use super::sensitivity::{tilt, INERTIA_CHANGE, TILT};
use super::study::Subject;
use crate::plants::PlantKind;
use crate::run::simulate;
use crate::scenario::AssemblyScenario;
use crate::{HarnessError, Scenario};

/// An assembly scenario to cross-validate.
pub struct AssemblySubject<'a> {
    /// The scenario (possibly cut at the comparison horizon).
    pub scenario: &'a AssemblyScenario,
    /// True when `scenario` was cut short of the file's duration.
    pub truncated: bool,
}

fn run(
    s: &AssemblyScenario,
    kind: PlantKind,
    model: &slung_models::PayloadAssembly,
    substeps: usize,
) -> Result<Vec<Sample>, HarnessError> {
    let plant_model = &slung_models::System::Assembly(model.clone());
    let mut plant = s.build_plant_with(kind, plant_model, substeps)?;
    let mut controller = s.controller();
    let mut out = Vec::new();
    simulate(
        &s.grid(),
        plant.as_mut(),
        controller.as_mut(),
        false,
        |state, inputs, c| {
            out.push(sample(plant_model, state, inputs, c.unwrap_or(&[])));
            Ok(())
        },
    )?;
    Ok(out)
}

/// The assembly the engine plant actually simulates.
fn engine_equivalent(s: &AssemblyScenario) -> slung_models::PayloadAssembly {
    slung_engine::assembly::engine_equivalent_assembly(&s.model, s.rapier.link_inertia)
}

impl AssemblySubject<'_> {
    fn reference_of(&self, s: &AssemblyScenario) -> Result<Vec<Sample>, HarnessError> {
        let model = engine_equivalent(s);
        run(s, PlantKind::Analytic, &model, s.analytic.substeps * 4)
    }
}

impl Subject for AssemblySubject<'_> {
    fn name(&self) -> String {
        self.scenario.name.clone()
    }
    fn layout(&self) -> Layout {
        Layout::assembly(&self.scenario.model)
    }
    fn control_step(&self) -> f64 {
        self.scenario.control_step
    }
    fn output_step(&self) -> f64 {
        self.scenario.output_step()
    }
    fn reference(&self) -> Result<Vec<Sample>, HarnessError> {
        self.reference_of(self.scenario)
    }
    /// The payload's attitude and vehicle 1's rotated by 1e-9 rad about b₁, the link at
    /// vehicle 1 (the free end of its cable) tilted by 1e-9 rad, and every link inertia (as
    /// the engine has it) changed by 1 %.
    fn perturbed_references(&self) -> Result<Vec<(String, Vec<Sample>)>, HarnessError> {
        let base = self.scenario;
        let mut out = Vec::new();
        let mut s = base.clone();
        s.initial.payload.r *= exp_so3(&(Vec3::x() * TILT));
        out.push((
            format!("payload attitude rotated by {TILT:e} rad about b₁"),
            self.reference_of(&s)?,
        ));
        let mut s = base.clone();
        s.initial.carriers[0].r *= exp_so3(&(Vec3::x() * TILT));
        out.push((
            format!("vehicle 1 attitude rotated by {TILT:e} rad about b₁"),
            self.reference_of(&s)?,
        ));
        let mut s = base.clone();
        if let Some(l) = s.initial.carriers[0].links.first_mut() {
            l.q = tilt(&l.q);
            l.omega = project_tangent(&l.q, &l.omega);
            out.push((
                format!("link 1 of cable 1 tilted by {TILT:e} rad"),
                self.reference_of(&s)?,
            ));
        }
        let mut model = engine_equivalent(base);
        for c in &mut model.carriers {
            for l in &mut c.cable {
                l.inertia *= 1.0 + INERTIA_CHANGE;
                l.axial_inertia *= 1.0 + INERTIA_CHANGE;
            }
        }
        out.push((
            format!("link inertias × {}", 1.0 + INERTIA_CHANGE),
            run(
                base,
                PlantKind::Analytic,
                &model,
                base.analytic.substeps * 4,
            )?,
        ));
        Ok(out)
    }
    fn engine(&self, substeps: usize) -> Result<Vec<Sample>, HarnessError> {
        run(
            self.scenario,
            PlantKind::Rapier,
            &self.scenario.model,
            substeps,
        )
    }
    fn control_columns(&self) -> Option<Vec<String>> {
        let c = self.scenario.controller().diagnostic_columns();
        (!c.is_empty()).then_some(c)
    }
    fn truncated(&self) -> bool {
        self.truncated
    }
}
