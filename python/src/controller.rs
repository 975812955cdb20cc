//! Controllers across the boundary: a Python controller stepped by the harness
//! ([`PythonController`], a `slung_controllers::Controller`), and the thesis' own
//! controllers stepped from Python ([`ThesisController`]).

use std::sync::Arc;

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use slung_controllers::{ControlError, Controller};
use slung_models::System;
use slung_plant::{Input, SystemState};

use crate::errors::{self, Phase};
use crate::scenario::ScenarioPy;
use crate::state;

/// The function a Python controller is called through: its `step` method when it has
/// one, or the object itself when it is callable.
pub fn step_function(controller: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    if let Ok(step) = controller.getattr("step") {
        if step.is_callable() {
            return Ok(step.unbind());
        }
    }
    if controller.is_callable() {
        return Ok(controller.clone().unbind());
    }
    Err(PyTypeError::new_err(format!(
        "controller: expected a callable `f(t, state) -> inputs` or an object with a method \
         `step(t, state) -> inputs`, got {}",
        controller.get_type().name()?
    )))
}

/// A controller written in Python, as the harness steps it: at each control step the
/// measured state goes to `step(t, state)` as a dict of numpy arrays and the inputs come
/// back as one row [f, M₁, M₂, M₃] per vehicle. The GIL is taken for the call only. What
/// the Python side raises (or a return value of the wrong shape, or not finite) stops
/// the run; the exception is kept in `error` for the caller to raise as it was.
pub struct PythonController {
    step: Py<PyAny>,
    name: String,
    system: Arc<System>,
    /// The Python exception that stopped the run, if one did.
    pub error: Option<PyErr>,
}

impl PythonController {
    /// `step` called on states of `system`.
    pub fn new(step: Py<PyAny>, name: String, system: Arc<System>) -> Self {
        Self {
            step,
            name,
            system,
            error: None,
        }
    }
}

impl Controller for PythonController {
    fn name(&self) -> &str {
        &self.name
    }

    fn step(
        &mut self,
        measured: &SystemState,
        _dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let called = Python::attach(|py| -> PyResult<()> {
            // Ctrl-C while a run holds the loop: a KeyboardInterrupt from here.
            py.check_signals()?;
            let s = state::to_dict(py, &self.system, measured)?;
            let out = self.step.bind(py).call1((measured.t(), s))?;
            state::read_inputs(&out, inputs)
        });
        called.map_err(|e| {
            let problem = Python::attach(|py| {
                e.value(py)
                    .repr()
                    .map(|r| r.to_string())
                    .unwrap_or_else(|_| "a Python exception".into())
            });
            self.error = Some(e);
            ControlError::Failed {
                name: self.name.clone(),
                t: measured.t(),
                problem,
            }
        })
    }
}

/// One of the thesis' controllers (the Ch. 2 geometric controller, the Ch. 3
/// flexible-cable controller, the Ch. 4 payload-assembly controller) as a scenario's
/// `[controller]` table configures it, stepped from Python: `step(t, state)` gives the
/// inputs for the control step that starts at `state` and advances the controller's own
/// state (integral terms) over `dt`, the scenario's control step. Use
/// `slung.controllers.Geometric`, `FlexibleCable` or `PayloadAssembly`.
#[pyclass(unsendable, module = "slung._slung", name = "ThesisController")]
pub struct ThesisController {
    scenario: Arc<dyn slung_harness::Scenario>,
    system: Arc<System>,
    controller: Box<dyn Controller>,
    inputs: Vec<Input>,
    kind: String,
}

#[pymethods]
impl ThesisController {
    /// The controller of `scenario`, which must be of `kind` (`geometric`,
    /// `flexible-cable`, `payload-assembly`).
    #[new]
    fn new(scenario: PyRef<'_, ScenarioPy>, kind: &str) -> PyResult<Self> {
        let found = scenario.controller_kind();
        if found != kind {
            return Err(PyValueError::new_err(format!(
                "{}: its [controller] is `{found}`, not `{kind}`",
                scenario.inner.path().display()
            )));
        }
        let system = Arc::new(scenario.inner.system().clone());
        Ok(Self {
            controller: scenario.inner.controller(),
            inputs: vec![Input::zero(); system.vehicle_count()],
            scenario: scenario.inner.clone(),
            system,
            kind: kind.into(),
        })
    }

    /// The inputs, shape (n_vehicles, 4), one row [f, M1, M2, M3] per vehicle, for the
    /// control step that starts at `state` (a dict as `plant.state()` gives) at time `t`.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        state: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t is {t}, not a finite number"
            )));
        }
        let mut s = state::from_dict(&self.system, state)?;
        s.check(&self.system, 1e-6)
            .map_err(|e| errors::plant(e, Phase::Setup))?;
        s.set_t(t);
        let dt = self.scenario.grid().control_step;
        self.controller
            .step(&s, dt, &mut self.inputs)
            .map_err(|e| errors::harness(e.into(), Phase::Simulation, None))?;
        Ok(state::inputs_array(py, &self.inputs))
    }

    /// Back to the controller's initial own state (integral terms zero).
    fn reset(&mut self) {
        self.controller = self.scenario.controller();
    }

    /// The control step the controller integrates its own state over, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.scenario.grid().control_step
    }

    /// `geometric`, `flexible-cable` or `payload-assembly`.
    #[getter]
    fn kind(&self) -> &str {
        &self.kind
    }

    /// Its name in reports.
    #[getter]
    fn name(&self) -> String {
        self.controller.name().to_owned()
    }

    /// The diagnostics of the last `step` (control.csv's row) as a dict, or None.
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(row) = self.controller.last_diagnostics() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        for (c, v) in self.controller.diagnostic_columns().iter().zip(row) {
            d.set_item(c, v)?;
        }
        Ok(Some(d))
    }

    fn __repr__(&self) -> String {
        format!(
            "ThesisController(kind={:?}, scenario={:?})",
            self.kind,
            self.scenario.path().display().to_string()
        )
    }
}
