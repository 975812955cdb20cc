//! The engine plant: the slung-load systems simulated by rapier (`rapier3d-f64`), the
//! independent second opinion against which the analytic plant is cross-validated
//! (DESIGN.md §1, §5).
//!
//! Every system is one rapier multibody tree in reduced coordinates: the quadrotor is the
//! free-floating root of a Ch. 2–3 vehicle, the rigid payload the root of a Ch. 4
//! assembly, and each cable link and carried quadrotor a rigid body joined to its parent
//! by a spherical multibody joint (DESIGN.md §4). One plant, [`EnginePlant`], runs either
//! tree: [`RapierPlant`] is it over the vehicle's, [`RapierAssemblyPlant`] over the
//! assembly's. Everything the plant reports is in the thesis frame (e₃ down); rapier
//! works z-up, and the two meet in `boundary` only, through `slung_geometry::frames`.
//!
//! One concept per file:
//! - `options`: the plant's options ([`EngineOptions`]);
//! - `boundary`: thesis (nalgebra, e₃ down) ↔ rapier (glam, z up);
//! - `settings`: every rapier default that had to change, and why;
//! - `mass`: mass properties of the quadrotor, the payload and each link, and the
//!   models the engine therefore simulates;
//! - `link_frame`: a cable link's own frame, whichever end the tree grows from (public:
//!   `slung export` writes the same frames for MuJoCo, Drake and PyBullet);
//! - `tree`: the one multibody tree and the steps that build it (bodies, spherical
//!   joints, a cable hung link by link, multibody indices);
//! - `initial_state`: a thesis-frame state written into the tree's joint coordinates
//!   (the root's pose and twist, each chain's rotations and angular velocities);
//! - `readback`: a rigid body's or a cable link's state read back in the thesis frame;
//! - `verify`: how far the state read back is from the initial state written;
//! - `forcing`: thrust, moment and disturbance applied at every engine step;
//! - `system_tree`: what the plant needs from a kind of system (`SystemTree`);
//! - `plant`: [`EnginePlant`], the [`Plant`](slung_plant::Plant) implementation;
//! - `vehicle`: the Ch. 2–3 vehicle's tree, state, body points and [`RapierPlant`];
//! - `assembly`: the Ch. 4 assembly's tree, state, energy and [`RapierAssemblyPlant`].
//!
//! The integrator is rapier's: first order (semi-implicit Euler on the generalised
//! velocities, with a linearised implicit treatment of the gyroscopic and Coriolis
//! terms). Compare it with the analytic plant by a convergence study, never by one fixed
//! tolerance (DESIGN.md §4, §5; `docs/engine-convergence.md`).

pub mod assembly;
mod boundary;
mod forcing;
mod initial_state;
pub mod link_frame;
mod mass;
mod options;
mod plant;
mod readback;
mod settings;
mod system_tree;
mod tree;
mod vehicle;
mod verify;

pub use assembly::{engine_equivalent_assembly, RapierAssemblyPlant};
pub use mass::engine_equivalent_model;
pub use options::EngineOptions;
pub use plant::EnginePlant;
pub use vehicle::{BodyPoints, RapierPlant};
