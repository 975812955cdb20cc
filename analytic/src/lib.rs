//! The analytic plants: the thesis' coordinate-free Euler–Lagrange equations of a
//! quadrotor on SE(3) (Ch. 2, EL1–EL4) and of a quadrotor with a cable of n links
//! (Ch. 3, Prop. 3.1), integrated on SO(3) × ℝ³ × (S²)ⁿ by a Lie-group Runge–Kutta
//! method of order 4 (RKMK4); and, in [`assembly`], of n quadrotors on cables of nᵢ links
//! carrying one rigid body (Ch. 4, Prop. 4.1) on SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}.
//!
//! The derivations and every difference from the printed thesis are in
//! `docs/derivation-ch3.md` and `docs/derivation-ch4.md`.

pub mod assembly;
mod chain_dense;
mod chain_joint_force;
mod chain_tension;
mod energy;
mod lanes;
mod lie_rk4;
mod manifold_plant;
mod rates;
mod rkmk4;
mod small_angle;
mod sphere;
pub use lie_rk4::LieRk4;
mod plant;
mod vector_field;

pub use chain_dense::accelerations_dense;
pub use chain_tension::TensionSolver;
pub use energy::{input_power, mechanical_energy};
pub use plant::{AnalyticOptions, AnalyticPlant, Solver};
pub use rates::Rates;
pub use slung_models::MassCoefficients;
pub use vector_field::{Accelerations, VectorField};
