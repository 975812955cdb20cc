//! The engine plant of a payload assembly (thesis Ch. 4): n quadrotors, each on its own
//! cable of nᵢ links, carrying one rigid payload, simulated by rapier as ONE multibody
//! tree rooted at the payload (DESIGN.md §4: several quadrotors on one rigid body is
//! still a tree, not a loop).
//!
//! - the payload is the dynamic root with free motion (6 DoF), its frame origin at its
//!   centre of mass;
//! - cable i hangs from it by a spherical joint at ρᵢ: link nᵢ first, then link nᵢ − 1
//!   from the vehicle end of link nᵢ, …, link 1; each link body's frame origin is its
//!   payload-side joint, where the thesis puts its point mass m_ij (eq. `xij`), with the
//!   engine's tiny link inertia ([`EngineOptions::link_inertia`](crate::EngineOptions));
//! - quadrotor i is the leaf, joined to the vehicle end of link 1 by a spherical joint at
//!   its centre of mass (eq. `xi`).
//!
//! The same practices as the single vehicle, by the same code: one tree builder
//! (`tree`), one state write and read-back, one plant (`EnginePlant`): zero joint
//! damping, one solver iteration per engine step with thrust and moment re-applied along
//! the body axes before each one, velocities read as `body_jacobian · q̇`.
//!
//! One concept per file:
//! - `build`: the multibody tree of a [`PayloadAssembly`](slung_models::PayloadAssembly);
//! - `state`: an [`AssemblyState`](slung_plant::AssemblyState) written into the joint
//!   coordinates, and read back;
//! - `energy`: the engine's own mechanical energy and body points;
//! - `plant`: [`RapierAssemblyPlant`], the engine plant over this tree.

mod build;
mod energy;
mod plant;
mod state;

pub use crate::mass::engine_equivalent_assembly;
pub use energy::AssemblyPoints;
pub use plant::RapierAssemblyPlant;
