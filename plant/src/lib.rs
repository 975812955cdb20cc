//! The one interface through which controllers and the harness drive any plant.
//!
//! A plant owns an immutable [`VehicleModel`](slung_models::VehicleModel) and a mutable
//! [`State`]; [`Plant::step`] advances it by one control step with the input held
//! constant (zero-order hold, DESIGN.md §4). Every state a plant reports is in the thesis
//! frame (e₃ down), whatever the plant uses inside.

mod assembly_plant;
mod assembly_state;
mod disturbance;
mod error;
mod input;
mod plant_trait;
mod state;

pub use assembly_plant::{AssemblyDisturbance, AssemblyPlant};
pub use assembly_state::{AssemblyState, CarrierState, PointMotion};
pub use disturbance::{Disturbance, Regressor, RegressorFn};
pub use error::PlantError;
pub use input::Input;
pub use plant_trait::Plant;
pub use state::{LinkState, RigidBodyState, State};
