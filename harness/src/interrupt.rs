//! SIGINT and SIGTERM during a run (docs/reliability.md): the first signal asks every
//! running simulation to stop at the start of its next control step, so that the rows
//! written so far are kept (`trace.failed.csv`, `control.failed.csv`) and the hidden
//! partial files are gone; a second signal ends the process at once, with the same
//! exit status (130 for SIGINT, 143 for SIGTERM: 128 + the signal number).
//!
//! Only the `slung` binary installs the handlers ([`install`]); a program that uses the
//! library keeps its own signal handling, and [`pending`] is then always `None`.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};

static PENDING: OnceLock<Arc<AtomicUsize>> = OnceLock::new();

/// Installs the handlers of SIGINT and SIGTERM. Idempotent.
pub fn install() -> std::io::Result<()> {
    if PENDING.get().is_some() {
        return Ok(());
    }
    let pending = Arc::new(AtomicUsize::new(0));
    let seen = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        // The actions run in the order registered: a second signal (`seen` already
        // set) exits at once; the first only records itself.
        signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, seen.clone())?;
        signal_hook::flag::register(signal, seen.clone())?;
        signal_hook::flag::register_usize(signal, pending.clone(), signal as usize)?;
    }
    let _ = PENDING.set(pending);
    Ok(())
}

/// The signal received, if one asked the run to stop.
pub fn pending() -> Option<i32> {
    let s = PENDING.get()?.load(Ordering::Relaxed);
    (s != 0).then_some(s as i32)
}

/// `error`, or the interruption that caused it: a run stopped by a signal may surface
/// through layers that wrap its error (a cross-validation study), and the process must
/// still exit 130 / 143.
pub fn or_interrupted(error: crate::HarnessError) -> crate::HarnessError {
    match (&error, pending()) {
        (crate::HarnessError::Interrupted { .. }, _) | (_, None) => error,
        (_, Some(signal)) => crate::HarnessError::Interrupted { signal, t: None },
    }
}

/// The conventional name of `signal`.
pub fn signal_name(signal: i32) -> &'static str {
    match signal {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}
