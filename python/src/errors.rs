//! Harness and model errors as Python exceptions, with the messages the CLI prints.
//!
//! * a file that does not exist: `FileNotFoundError`;
//! * any other failure to read or write: `OSError`;
//! * a scenario, model, state, input or option that is not usable: `ValueError`;
//! * a run that fails once started (divergence, a plant step that fails, the scenario's
//!   own controller failing): `slung.SimulationError`;
//! * an interrupted run: `KeyboardInterrupt`.

use std::path::Path;

use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use slung_harness::HarnessError;
use slung_plant::PlantError;

pyo3::create_exception!(
    slung,
    SimulationError,
    PyRuntimeError,
    "A run or a plant step that failed once started: the state diverged (NaN, or the \
     root body ran off), or the plant or the scenario's controller could not step."
);

/// Where an error arose: loading and building, or a simulation under way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Reading files, building models, plants and controllers.
    Setup,
    /// Stepping.
    Simulation,
}

/// `e` as a Python exception; `path`, when given, is the file the call was about (an
/// error about a file that is not there becomes `FileNotFoundError`).
pub fn harness(e: HarnessError, phase: Phase, path: Option<&Path>) -> PyErr {
    let message = e.to_string();
    let missing = path.is_some_and(|p| !p.exists());
    match e {
        HarnessError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        HarnessError::Io { .. } => PyOSError::new_err(message),
        HarnessError::Interrupted { .. } => PyKeyboardInterrupt::new_err(message),
        HarnessError::Plant(p) => plant(p, phase),
        _ if missing => PyFileNotFoundError::new_err(message),
        _ if phase == Phase::Simulation => SimulationError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// A plant's error: a divergence is a `SimulationError`; a model, state, input or
/// option it refuses is a `ValueError` before a run, a `SimulationError` during one.
pub fn plant(e: PlantError, phase: Phase) -> PyErr {
    match (&e, phase) {
        (PlantError::Diverged { .. }, _) | (_, Phase::Simulation) => {
            SimulationError::new_err(e.to_string())
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}
