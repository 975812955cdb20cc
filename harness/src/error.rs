use std::path::PathBuf;

use thiserror::Error;

/// Every failure the harness reports to a user: each names the file, and where it can the
/// key or element, and the problem.
#[derive(Debug, Error)]
pub enum HarnessError {
    /// A file could not be read or written.
    #[error("{path}: {what}: {source}")]
    Io {
        path: PathBuf,
        what: &'static str,
        #[source]
        source: std::io::Error,
    },
    /// A scenario that does not parse or does not make sense.
    #[error("{path}: {message}")]
    Scenario { path: PathBuf, message: String },
    /// A model that cannot be loaded or simulated.
    #[error("{path}: {message}")]
    Model { path: PathBuf, message: String },
    /// A plant that could not be built or stepped.
    #[error("{0}")]
    Plant(#[from] slung_plant::PlantError),
    /// A controller failure.
    #[error("{0}")]
    Control(#[from] slung_controllers::ControlError),
    /// A run stopped by SIGINT or SIGTERM (`crate::interrupt`).
    #[error("interrupted by {}{}", crate::interrupt::signal_name(*signal),
        t.map(|t| format!(" at t = {t} s")).unwrap_or_default())]
    Interrupted {
        /// The signal number.
        signal: i32,
        /// Simulated time reached, s, when one run was stopped.
        t: Option<f64>,
    },
    /// Standard output was a pipe whose reader has gone (`slung diff a b | head`): the
    /// command stops quietly with status 141, as a shell reports one stopped by SIGPIPE
    /// (`cli::output`).
    #[error("standard output was closed")]
    OutputClosed,
    /// Anything else, said plainly.
    #[error("{0}")]
    Other(String),
}

impl HarnessError {
    /// The process exit status for this error: 128 + the signal number for an
    /// interrupted run (130 for SIGINT, 143 for SIGTERM), 141 when standard output was
    /// closed (128 + SIGPIPE), 2 for every other error.
    pub fn exit_code(&self) -> u8 {
        match self {
            HarnessError::Interrupted { signal, .. } => (128 + signal).clamp(0, 255) as u8,
            HarnessError::OutputClosed => 141,
            _ => 2,
        }
    }

    /// A scenario error for `path`.
    pub fn scenario(path: &std::path::Path, message: impl Into<String>) -> Self {
        Self::Scenario {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
