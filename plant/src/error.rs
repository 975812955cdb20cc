use thiserror::Error;

/// Why a plant could not be built or could not take a step.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PlantError {
    /// The model cannot be simulated.
    #[error("model: {0}")]
    Model(#[from] slung_models::ModelError),
    /// The initial state is not on the configuration manifold or does not fit the model.
    #[error("initial state: {0}")]
    InitialState(String),
    /// An input or an option is not usable.
    #[error("{0}")]
    Input(String),
    /// The simulation produced a non-finite number or left the manifold.
    #[error("simulation diverged at t = {t} s: {what}")]
    Diverged { t: f64, what: String },
    /// This plant cannot run this model.
    #[error("unsupported: {0}")]
    Unsupported(String),
}
