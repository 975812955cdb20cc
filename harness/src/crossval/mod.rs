//! Cross-validation of the engine plant against the analytic plant (DESIGN.md §5):
//! both plants on one scenario, the engine at a ladder of step sizes, per-quantity errors
//! against time, the observed order of convergence, the Richardson-extrapolated gap, and
//! a verdict against tolerances given in the scenario or derived from the study itself.
//! The method is documented in `docs/crossval.md`.

mod assembly_subject;
pub mod hover_swing;
mod outcomes;
mod quantities;
mod report;
mod scenario_subject;
mod sensitivity;
mod study;
mod vehicle_subject;

pub use assembly_subject::AssemblySubject;
pub use outcomes::{compare_outcomes, outcomes, OutcomeKind, OutcomeResult, SETTLING_BAND};
pub use quantities::{
    compare, components, quantities, quantity_names, sample, BodyKind, BodySample, Kind, Layout,
    Orientation, Quantity, Sample, Shape,
};
pub use report::write_report;
pub use scenario_subject::samples as study_samples;
pub use sensitivity::{
    assembly_variants, sensitivity, tilt, vehicle_variants, Sensitivity, INERTIA_CHANGE, TILT,
};
pub use study::{
    horizon_tolerance, run_study, study, QuantityResult, Study, StudyOptions, Subject,
    HORIZON_WINDOW,
};
pub use vehicle_subject::VehicleSubject;
