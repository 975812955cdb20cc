//! The analytic plant `multi_quad_payload` of thesis Ch. 4 (Prop. 4.1): n quadrotors,
//! quadrotor i hanging on its own cable of nᵢ links from the point ρᵢ of one rigid
//! payload, on SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}.
//!
//! The equations are derived from the Lagrangian of thesis eqs. `xi`, `xij` (not from
//! the printed EOMM1–EOMM4, which have typos); `docs/derivation-ch4.md` has the
//! derivation and every difference from the print. Two solves of the same equations:
//!
//! * `structured`: per cable the rod tensions (point masses, the thesis' model) or the
//!   joint forces (links with the inertia `CableLink::inertia` that an engine needs,
//!   `chain_joint_force.rs`) solve a (block-)tridiagonal system whose right-hand side is
//!   affine in the acceleration of the attachment point, so each cable acts on the
//!   payload as an effective mass plus a force; a 6×6 solve for the payload (the Schur
//!   complement of all joint forces) closes it. O(Σnᵢ).
//! * `dense`: the Lagrange–d'Alembert equations in minimal generalised speeds
//!   (ẋ₀, Ω₀ and two tangent components of every ω_ij), a dense SPD mass matrix: the
//!   reference.
//!
//! [`AssemblyAnalyticPlant`] integrates either with the Lie-group RK4 of `lie_rk4`.

mod accelerations;
mod dense;
mod energy;
mod lie_rk4;
mod plant;
mod prepared;
mod structured;

pub use accelerations::{
    assembly_accelerations, assembly_accelerations_with, AssemblyAccelerations, AssemblySolver,
    CarrierAccelerations,
};
pub use energy::{assembly_input_power, assembly_mechanical_energy};
pub use plant::{AssemblyAnalyticPlant, AssemblyOptions};
