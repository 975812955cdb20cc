//! The slung harness: scenarios in TOML, runs on either plant, traces, and the command
//! line (`slung`), kept thin over these modules.

pub mod atomic_csv;
pub mod cli;
pub mod control;
pub mod crossval;
pub mod error;
pub mod export;
pub mod interrupt;
pub mod output_budget;
pub mod peer;
pub mod plants;
pub mod plot;
pub mod recorded_run;
pub mod replay;
pub mod roa;
pub mod run;
pub mod run_record;
pub mod scenario;
pub mod standalone_plant;
pub mod summary;
pub mod sweep;
pub mod trace;
pub mod trace_diff;
pub mod trace_read;
mod writeback;

pub use error::HarnessError;
pub use scenario::{load as load_scenario, Scenario};
