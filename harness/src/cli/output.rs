//! What the commands print. `print!` and `println!` panic when standard output cannot be
//! written — a closed pipe (`slung diff a b | head -3`), a full disk behind a redirection
//! — and the binary must not panic (docs/reliability.md). So the commands print with
//! these macros instead:
//!
//! * [`out!`] and [`outln!`] write to standard output and return the failure as an error:
//!   a closed pipe as [`HarnessError::OutputClosed`], which the binary ends quietly with
//!   status 141, as a shell reports a command stopped by SIGPIPE (the reader has all it
//!   wanted); any other failure as an I/O error naming standard output (status 2).
//! * [`note!`] writes a line to standard error, where a failure has nowhere left to be
//!   reported: it is ignored.
//!
//! Whatever a command had written to files before is already in place when it prints.

use std::fmt::Arguments;
use std::io::{ErrorKind, Write};
use std::path::PathBuf;

use crate::HarnessError;

/// `print!` that returns a failed write as an error.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!($($arg)*))
    };
}

/// `println!` that returns a failed write as an error.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that ignores a failed write.
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// Writes `text` to standard output (locked, so that concurrent lines do not interleave).
pub(crate) fn write_stdout(text: Arguments<'_>) -> Result<(), HarnessError> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_fmt(text)
        .and_then(|()| stdout.flush())
        .map_err(stdout_error)
}

/// Writes `text` to standard error; a failure is ignored (there is nowhere to report it).
pub(crate) fn write_stderr(text: Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(text);
}

/// A failed write to standard output as the error the binary reports.
fn stdout_error(e: std::io::Error) -> HarnessError {
    if e.kind() == ErrorKind::BrokenPipe {
        HarnessError::OutputClosed
    } else {
        HarnessError::Io {
            path: PathBuf::from("<standard output>"),
            what: "cannot write",
            source: e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_pipe_is_its_own_error_and_exits_141() {
        let e = stdout_error(std::io::Error::from(ErrorKind::BrokenPipe));
        assert!(matches!(e, HarnessError::OutputClosed));
        assert_eq!(e.exit_code(), 141);
    }

    #[test]
    fn another_failure_names_standard_output() {
        let e = stdout_error(std::io::Error::from(ErrorKind::StorageFull));
        assert_eq!(e.exit_code(), 2);
        let text = e.to_string();
        assert!(
            text.starts_with("<standard output>: cannot write: "),
            "{text}"
        );
    }
}
