//! `DIR/control.csv`: one row of controller diagnostics per trace row of a closed-loop
//! run (same times as `trace.csv`), written like the trace through a temporary file that
//! is renamed into place only when the run completes (docs/trace-format.md).

/// The control-trace writer is the shared atomic CSV writer.
pub use crate::atomic_csv::AtomicCsv as ControlTraceWriter;
