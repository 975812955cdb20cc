//! The Ch. 2–3 vehicle in the engine: one quadrotor with a cable of n ≥ 0 links, the
//! tree rooted at the quadrotor.
//!
//! One concept per file:
//! - `build`: the tree of a [`VehicleModel`](slung_models::VehicleModel);
//! - `state`: a [`State`](slung_plant::State) written into the joint coordinates, and
//!   read back;
//! - `points`: where the engine has the quadrotor, the joints and the point masses;
//! - `plant`: [`RapierPlant`], the engine plant over this tree.

mod build;
mod plant;
mod points;
mod state;

pub use plant::RapierPlant;
pub use points::BodyPoints;
