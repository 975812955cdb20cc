//! The one interface through which controllers and the harness drive any plant.
//!
//! A plant owns an immutable [`System`](slung_models::System) and a mutable
//! [`SystemState`]; [`Plant::step`] advances it by one control step with one input per
//! vehicle held constant (zero-order hold, DESIGN.md §4). Every state a plant reports is in the thesis
//! frame (e₃ down), whatever the plant uses inside.

mod assembly_disturbance;
mod assembly_state;
mod disturbance;
mod error;
mod finite;
mod input;
mod plant_trait;
mod state;
mod system_disturbance;
mod system_state;

pub use assembly_disturbance::AssemblyDisturbance;
pub use assembly_state::{AssemblyState, CarrierState, PointMotion};
pub use disturbance::{Disturbance, Regressor, RegressorFn};
pub use error::PlantError;
pub use input::Input;
pub use plant_trait::{check_step, Plant};
pub use state::{LinkState, RigidBodyState, State};
pub use system_disturbance::SystemDisturbance;
pub use system_state::SystemState;
