//! Either plant, stepped from Python: `slung.AnalyticPlant` (the thesis' equations,
//! RKMK4) and `slung.RapierPlant` (the rapier multibody engine), over one core.

use std::sync::Arc;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use slung_analytic::Solver;
use slung_harness::plants::PlantKind;
use slung_harness::standalone_plant::{standalone_plant, StandaloneOptions};
use slung_models::System;
use slung_plant::{Input, Plant, SystemState};

use crate::errors::{self, Phase};
use crate::scenario::ModelPy;
use crate::state;

/// What both plant classes hold.
pub struct PlantCore {
    kind: PlantKind,
    system: Arc<System>,
    options: StandaloneOptions,
    plant: Box<dyn Plant>,
    inputs: Vec<Input>,
}

impl PlantCore {
    fn new(
        kind: PlantKind,
        model: &ModelPy,
        start: Option<&Bound<'_, PyAny>>,
        options: StandaloneOptions,
    ) -> PyResult<Self> {
        let system = model.system.clone();
        let start = Self::start(&system, start)?;
        let plant = standalone_plant(kind, &system, start, options)
            .map_err(|e| errors::plant(e, Phase::Setup))?;
        Ok(Self {
            kind,
            inputs: vec![Input::zero(); system.vehicle_count()],
            system,
            options,
            plant,
        })
    }

    fn start(system: &System, start: Option<&Bound<'_, PyAny>>) -> PyResult<SystemState> {
        match start {
            Some(s) => state::from_dict(system, s),
            None => Ok(SystemState::hanging(system, nalgebra::Vector3::zeros())),
        }
    }

    fn reset(&mut self, start: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let start = Self::start(&self.system, start)?;
        self.plant = standalone_plant(self.kind, &self.system, start, self.options)
            .map_err(|e| errors::plant(e, Phase::Setup))?;
        Ok(())
    }

    fn step(&mut self, inputs: &Bound<'_, PyAny>, dt: f64) -> PyResult<()> {
        state::read_inputs(inputs, &mut self.inputs)?;
        self.plant
            .step(&self.inputs, dt)
            .map_err(|e| errors::plant(e, Phase::Setup))
    }

    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        state::to_dict(py, &self.system, &self.plant.state())
    }
}

macro_rules! plant_methods {
    ($class:ident, { $($new:tt)* }) => {
        #[pymethods]
        impl $class {
            $($new)*

            /// Puts the plant at `state` (a dict as `state()` gives; default: everything
            /// at rest and level, every cable straight down, the root body at the
            /// origin). The state must lie on its manifold (R a rotation, each q a unit
            /// vector with q · ω = 0) to 1e-9.
            #[pyo3(signature = (state = None))]
            fn reset(&mut self, state: Option<Bound<'_, PyAny>>) -> PyResult<()> {
                self.core.reset(state.as_ref())
            }

            /// Advances the plant by `dt` seconds holding `inputs`: shape (n_vehicles, 4),
            /// one row [f, M1, M2, M3] per vehicle (thrust f, N, along −b₃; moment M, N m,
            /// body frame); (4,) for one vehicle.
            fn step(&mut self, inputs: Bound<'_, PyAny>, dt: f64) -> PyResult<()> {
                self.core.step(&inputs, dt)
            }

            /// The state now: a dict of numpy arrays in the thesis frame (see the
            /// package docs: t, x, v, R, Omega, q, omega, link_x, link_v; payload_* for an
            /// assembly).
            fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                self.core.state(py)
            }

            /// Simulated time, s.
            #[getter]
            fn t(&self) -> f64 {
                self.core.plant.state().t()
            }

            /// The model it simulates.
            #[getter]
            fn model(&self) -> ModelPy {
                ModelPy {
                    system: self.core.system.clone(),
                    path: None,
                }
            }

            /// Integration steps per `step`.
            #[getter]
            fn substeps(&self) -> usize {
                self.core.options.substeps
            }

            /// `analytic` or `rapier`.
            #[getter]
            fn name(&self) -> &'static str {
                self.core.plant.name()
            }

            fn __repr__(&self) -> String {
                format!(
                    "{}(model={:?}, substeps={}, t={})",
                    stringify!($class).trim_end_matches("Py"),
                    self.core.system.name(),
                    self.core.options.substeps,
                    self.core.plant.state().t()
                )
            }
        }
    };
}

/// The analytic plant: the thesis' Euler–Lagrange equations integrated on the
/// manifold by RKMK4, `substeps` steps per `step` call.
#[pyclass(unsendable, module = "slung._slung", name = "AnalyticPlant")]
pub struct AnalyticPlantPy {
    core: PlantCore,
}

/// The rapier multibody engine on the same system, `substeps` engine steps per `step`
/// call; point-mass links get `link_inertia` kg m².
#[pyclass(unsendable, module = "slung._slung", name = "RapierPlant")]
pub struct RapierPlantPy {
    core: PlantCore,
}

plant_methods!(AnalyticPlantPy, {
    /// The analytic plant of `model` at `state` (default: hanging at rest at the origin).
    /// `solver`: `recursive` (O(n), default) or `dense` (the thesis' ELwm matrix), Ch.
    /// 2–3 only.
    #[new]
    #[pyo3(signature = (model, state = None, *, substeps = 1, solver = "recursive"))]
    fn new(
        model: PyRef<'_, ModelPy>,
        state: Option<Bound<'_, PyAny>>,
        substeps: usize,
        solver: &str,
    ) -> PyResult<Self> {
        let solver: Solver = solver
            .parse()
            .map_err(|e: String| PyValueError::new_err(format!("solver: {e}")))?;
        let options = StandaloneOptions {
            substeps,
            solver,
            ..StandaloneOptions::default_for(PlantKind::Analytic)
        };
        Ok(Self {
            core: PlantCore::new(PlantKind::Analytic, &model, state.as_ref(), options)?,
        })
    }
});

plant_methods!(RapierPlantPy, {
    /// The rapier plant of `model` at `state` (default: hanging at rest at the origin).
    #[new]
    #[pyo3(signature = (model, state = None, *, substeps = 16, link_inertia = 1e-7))]
    fn new(
        model: PyRef<'_, ModelPy>,
        state: Option<Bound<'_, PyAny>>,
        substeps: usize,
        link_inertia: f64,
    ) -> PyResult<Self> {
        let options = StandaloneOptions {
            substeps,
            link_inertia,
            ..StandaloneOptions::default_for(PlantKind::Rapier)
        };
        Ok(Self {
            core: PlantCore::new(PlantKind::Rapier, &model, state.as_ref(), options)?,
        })
    }
});
