//! The Python package `slung` (its compiled half, `slung._slung`): models and scenarios
//! that describe themselves, either plant stepped from numpy, runs of the harness on a
//! controller written in Python or on the scenario's own, the thesis controllers stepped
//! from Python, cross-validation, traces and their comparison. A thin layer over the
//! library crates (docs/library.md); the Python half is `python/slung/__init__.py`.

use pyo3::prelude::*;

mod controller;
mod errors;
mod plant;
mod run;
mod scenario;
mod state;

#[pymodule]
fn _slung(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add(
        "SimulationError",
        m.py().get_type::<errors::SimulationError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::ModelPy>()?;
    m.add_class::<scenario::ScenarioPy>()?;
    m.add_class::<plant::AnalyticPlantPy>()?;
    m.add_class::<plant::RapierPlantPy>()?;
    m.add_class::<controller::ThesisController>()?;
    m.add_function(wrap_pyfunction!(scenario::load_model, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::read_trace, m)?)?;
    m.add_function(wrap_pyfunction!(run::diff, m)?)?;
    m.add_function(wrap_pyfunction!(run::crossval, m)?)?;
    Ok(())
}
