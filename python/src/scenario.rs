//! Models and scenarios, describing themselves.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use slung_models::System;

use crate::errors::{self, Phase};
use crate::state;

/// A JSON value as Python objects.
pub fn json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

fn mat<'py>(py: Python<'py>, m: &nalgebra::Matrix3<f64>) -> PyResult<Bound<'py, PyAny>> {
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    Ok(numpy::PyArray2::from_vec2(py, &rows)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?
        .into_any())
}

/// A vehicle (Ch. 2–3: one quadrotor and its cable) or an assembly (Ch. 4: quadrotors on
/// cables carrying one rigid payload), as `slung.load_model` reads it from URDF.
#[pyclass(frozen, module = "slung._slung", name = "Model")]
pub struct ModelPy {
    pub system: Arc<System>,
    pub path: Option<PathBuf>,
}

#[pymethods]
impl ModelPy {
    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        self.system.name()
    }

    /// `quadrotor` (Ch. 2), `quadrotor_cable` (Ch. 3) or `multi_quad_payload` (Ch. 4).
    #[getter]
    fn kind(&self) -> &str {
        self.system.kind()
    }

    /// Number of quadrotors.
    #[getter]
    fn vehicle_count(&self) -> usize {
        self.system.vehicle_count()
    }

    /// Links per cable, one count per vehicle.
    #[getter]
    fn link_counts(&self) -> Vec<usize> {
        (0..self.system.vehicle_count())
            .map(|i| self.system.cable(i).len())
            .collect()
    }

    /// Mass of everything, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.system.total_mass()
    }

    /// The thrust that holds everything at rest, N (all vehicles together).
    #[getter]
    fn hover_thrust(&self) -> f64 {
        self.system.hover_thrust()
    }

    /// The names of every body, as the trace names them.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.system
            .body_names()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// The file it was read from, if any.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// Everything about it as a dict: per vehicle its name, mass, inertia J (body
    /// frame) and cable (per link: name, mass, length, inertia); the rigid payload (Ch.
    /// 4); the totals.
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.system;
        let d = PyDict::new(py);
        d.set_item("name", s.name())?;
        d.set_item("kind", s.kind())?;
        let vehicles = pyo3::types::PyList::empty(py);
        for i in 0..s.vehicle_count() {
            let v = PyDict::new(py);
            if let Some(q) = s.quadrotor(i) {
                v.set_item("name", &q.name)?;
                v.set_item("mass", q.mass)?;
                v.set_item("inertia", mat(py, &q.inertia)?)?;
            }
            let cable = pyo3::types::PyList::empty(py);
            for l in s.cable(i) {
                let c = PyDict::new(py);
                c.set_item("name", &l.name)?;
                c.set_item("mass", l.mass)?;
                c.set_item("length", l.length)?;
                c.set_item("inertia", l.inertia)?;
                cable.append(c)?;
            }
            v.set_item("cable", cable)?;
            vehicles.append(v)?;
        }
        d.set_item("vehicles", vehicles)?;
        match s.rigid_payload() {
            Some(p) => {
                let pd = PyDict::new(py);
                pd.set_item("name", &p.name)?;
                pd.set_item("mass", p.mass)?;
                pd.set_item("inertia", mat(py, &p.inertia)?)?;
                d.set_item("payload", pd)?;
            }
            None => d.set_item("payload", py.None())?,
        }
        d.set_item("total_mass", s.total_mass())?;
        d.set_item("hover_thrust", s.hover_thrust())?;
        d.set_item("body_names", self.body_names())?;
        Ok(d)
    }

    /// Everything at rest and level, every cable straight down, the root body (the
    /// vehicle, or the payload) at `x` (default the origin): a state dict.
    #[pyo3(signature = (x = None))]
    fn hanging<'py>(
        &self,
        py: Python<'py>,
        x: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = match x {
            Some(x) => nalgebra::Vector3::from_column_slice(&state::numbers(&x, "x", &[3])?),
            None => nalgebra::Vector3::zeros(),
        };
        state::to_dict(
            py,
            &self.system,
            &slung_plant::SystemState::hanging(&self.system, x),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, kind={:?}, vehicles={}, links={:?})",
            self.system.name(),
            self.system.kind(),
            self.system.vehicle_count(),
            self.link_counts()
        )
    }
}

/// A checked scenario file: model, initial state, time grid, plant options, and a
/// controller (closed loop) or an input schedule (open loop).
#[pyclass(frozen, module = "slung._slung", name = "Scenario")]
pub struct ScenarioPy {
    pub inner: Arc<dyn slung_harness::Scenario>,
}

impl ScenarioPy {
    /// `geometric`, `flexible-cable`, `payload-assembly` or `open-loop`.
    pub fn controller_kind(&self) -> String {
        self.inner.resolved_json()["control"]["kind"]
            .as_str()
            .unwrap_or("unknown")
            .to_owned()
    }
}

#[pymethods]
impl ScenarioPy {
    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Its description.
    #[getter]
    fn description(&self) -> &str {
        self.inner.description()
    }

    /// The file it was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path().to_path_buf()
    }

    /// The model it simulates.
    #[getter]
    fn model(&self) -> ModelPy {
        ModelPy {
            system: Arc::new(self.inner.system().clone()),
            path: None,
        }
    }

    /// Simulated time, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The control step (the input hold), s.
    #[getter]
    fn control_step(&self) -> f64 {
        self.inner.grid().control_step
    }

    /// Control steps of a run.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.grid().steps
    }

    /// One trace row every this many control steps.
    #[getter]
    fn output_every(&self) -> usize {
        self.inner.grid().output_every
    }

    /// True for a closed loop (a `[controller]`), false for an input schedule.
    #[getter]
    fn closed_loop(&self) -> bool {
        self.inner.is_closed_loop()
    }

    /// `geometric`, `flexible-cable`, `payload-assembly` or `open-loop`.
    #[getter]
    fn controller(&self) -> String {
        self.controller_kind()
    }

    /// The initial state, a dict of numpy arrays.
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        state::to_dict(py, self.inner.system(), &self.inner.initial_state())
    }

    /// The scenario as resolved (every default filled in), as run.json records it.
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json(py, &self.inner.resolved_json())
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, path={:?}, controller={:?})",
            self.inner.name(),
            self.inner.path().display().to_string(),
            self.controller_kind()
        )
    }
}

/// Reads a vehicle or an assembly from a URDF file.
#[pyfunction]
pub fn load_model(py: Python<'_>, path: PathBuf) -> PyResult<ModelPy> {
    let system = py.detach(|| System::load_urdf(&path)).map_err(|e| {
        let e = slung_harness::HarnessError::Model {
            path: path.clone(),
            message: e.to_string(),
        };
        errors::harness(e, Phase::Setup, Some(&path))
    })?;
    Ok(ModelPy {
        system: Arc::new(system),
        path: Some(path),
    })
}

/// Reads and checks a scenario file (TOML) of either kind.
#[pyfunction]
pub fn load_scenario(py: Python<'_>, path: PathBuf) -> PyResult<ScenarioPy> {
    let s = py
        .detach(|| slung_harness::load_scenario(&path))
        .map_err(|e| errors::harness(e, Phase::Setup, Some(&path)))?;
    Ok(ScenarioPy {
        inner: Arc::from(s),
    })
}
