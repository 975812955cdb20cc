//! Controllers: pure functions of their parameters, their own state (integrals, adaptive
//! estimates), the measured state and time, acting on any [`Plant`](slung_plant::Plant)
//! through [`Controller`].
//!
//! * [`Controller`] is the one interface: the measured [`SystemState`](slung_plant::SystemState)
//!   in, one input per vehicle out, for every kind of system.
//! * [`ControlLaw`] is the pure form, [`Integrated`] the stateful wrapper that implements
//!   [`Controller`] for every law and advances the law's own state in step with the
//!   plant (module [`law`]).
//! * Thesis Ch. 2: [`GeometricController`] (attitude and position flight modes with
//!   adaptive terms, [`FlightPlan`]), built on [`attitude_moment`],
//!   [`translational_command`] and [`attitude_from_thrust`].
//! * Thesis Ch. 3: [`FlexibleCableController`] on the linearisation
//!   [`CableLinearization`] (Prop. 3.2) with [`CableGains`] (printed or LQR).
//! * Thesis Ch. 4: [`PayloadAssemblyController`] (Prop. 4.3) for n vehicles carrying one
//!   rigid body, on the linearisation [`AssemblyLinearization`] (Prop. 4.2, derived from
//!   the Lagrangian) with [`AssemblyGains`] by LQR.
//! * [`OpenLoopSchedule`]: held inputs, one per vehicle, piecewise constant in time.
//! * [`RotorMixer`]: (f, M) ↔ rotor thrusts and per-rotor saturation.
//! * [`gain_design`]: Lyapunov, Riccati/LQR, controllability; [`stability`]: the
//!   conditions of Props. 2.2 and 2.3.
//!
//! The equations as implemented and every deviation from the printed thesis are in
//! `docs/controllers.md`.

pub mod assembly_controller;
pub mod assembly_diagnostics;
pub mod assembly_gains;
pub mod assembly_linearization;
pub mod attitude;
pub mod attitude_command;
pub mod cable;
pub mod cable_gains;
mod controller;
pub mod diagnostics;
pub mod flight_modes;
pub mod gain_design;
mod gains;
pub mod geometric;
pub mod law;
pub mod linearization;
mod mat_vec;
pub mod mixer;
mod open_loop;
pub mod position;
pub mod reference;
mod saturation;
mod scratch;
mod second_order;
pub mod stability;

pub use assembly_controller::{
    AssemblyAttitudeGains, AssemblyControllerState, AssemblyPrediction, PayloadAssemblyController,
    ResidualSample,
};
pub use assembly_diagnostics::{AssemblyDiagnostics, VehicleDiagnostics};
pub use assembly_gains::{
    closed_loop_eigenvalues, controllability, coordinate_name, uncontrollable_modes,
    AssemblyDesign, AssemblyGains, AssemblyIntegral, AssemblyLqrScales, UncontrollableMode,
};
pub use assembly_linearization::{AssemblyLinearization, EquilibriumThrust, PayloadFreeAxis};
pub use attitude::{attitude_moment, AttitudeGains, AttitudeOutput, Feedforward};
pub use attitude_command::{attitude_from_thrust, AttitudeCommand, CommandError, Jet};
pub use cable::{CableAttitudeGains, CableState, FlexibleCableController, PositionIntegral};
pub use cable_gains::{CableGains, LinkBlock, LqrWeights};
pub use controller::{ControlError, Controller};
pub use diagnostics::Diagnostics;
pub use flight_modes::{FlightMode, FlightPlan, Phase, SwitchCondition, ThrustPolicy};
pub use gains::Gain;
pub use geometric::{AdaptiveGains, GeometricController, GeometricState};
pub use law::{measured_as, ControlLaw, Integrated, LawOutput, Measured, StepRecord};
pub use linearization::CableLinearization;
pub use mixer::{RotorMixer, Saturated};
pub use open_loop::{OpenLoopSchedule, ScheduleSegment};
pub use position::{translational_command, AdaptiveLawX, PositionGains, TranslationalCommand};
