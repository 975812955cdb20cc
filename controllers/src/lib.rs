//! Controllers: pure functions of their parameters, their own state (integrals, adaptive
//! estimates), the measured state and time, acting on any [`Plant`](slung_plant::Plant)
//! through [`Controller`].

mod controller;
mod open_loop;

pub use controller::{ControlError, Controller};
pub use open_loop::{OpenLoopSchedule, ScheduleSegment};
