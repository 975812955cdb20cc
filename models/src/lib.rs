//! The system model: an immutable description of what the thesis simulates — one
//! quadrotor and the chain of cable links hanging from it (Ch. 2 for no links, Ch. 3
//! for n ≥ 1, [`VehicleModel`]) or several quadrotors on cables carrying one rigid
//! payload (Ch. 4, [`PayloadAssembly`]) — behind the one type [`System`].
//!
//! Every plant is built from a [`System`], so mass and inertia have one source of
//! truth. Quantities are SI; vectors and inertias are in the thesis body frame
//! (DESIGN.md §2). Models come from URDF files ([`load_urdf`], conventions in
//! models/README.md) or inline scenario tables; [`generator`] writes URDF files.

mod assembly;
mod error;
pub mod generator;
mod mass_coefficients;
mod system;
pub mod thesis;
pub mod thesis_ch4;
pub mod urdf;
mod vehicle_model;

pub use assembly::{Carrier, Payload, PayloadAssembly};
pub use error::ModelError;
pub use mass_coefficients::MassCoefficients;
pub use system::System;
pub use urdf::{
    load_assembly_urdf, load_urdf, parse_assembly_urdf, parse_urdf, read_assembly_urdf, read_urdf,
    urdf_kind, urdf_kind_of, UrdfAssembly, UrdfKind, UrdfVehicle,
};
pub use vehicle_model::{CableLink, Quadrotor, Rotors, VehicleModel};

/// Standard gravity used throughout the thesis and slung, m/s².
pub const GRAVITY: f64 = 9.81;

/// The largest magnitude of a number slung reads from a file (a URDF or a scenario):
/// 1e15. Every quantity of these models in SI units is many orders of magnitude below
/// it, and the plants and controllers form products of several of them (squares of
/// rates and norms, gains times errors, mass matrices), which stay far from the f64
/// overflow at 1.8e308 below it; 1e300 passes a finiteness check and makes the first
/// step overflow. A larger number is refused, naming its key or element.
pub const MAX_MAGNITUDE: f64 = 1e15;
