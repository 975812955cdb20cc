//! Bounded output (docs/reliability.md): before a run writes anything, the most its
//! files can take is estimated — rows × columns × [`MAX_VALUE_BYTES`], an upper bound —
//! and the run is refused when that exceeds the free space of the output's file system
//! or the `--max-output` limit, so that a scenario with an absurd duration neither
//! starts nor fills a disk.

use std::path::Path;

use crate::atomic_csv::MAX_VALUE_BYTES;
use crate::HarnessError;

/// The default `--max-output`: 1 GiB.
pub const DEFAULT_MAX_OUTPUT: &str = "1GiB";
/// [`DEFAULT_MAX_OUTPUT`] in bytes, for runs that have no `--max-output` of their own.
pub const DEFAULT_MAX_OUTPUT_BYTES: u64 = 1 << 30;

/// A `--max-output` value: a size (`1GiB`, `500 MB`, `2e9`… bytes) or `none`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputLimit {
    /// No limit beyond the free space.
    None,
    /// At most this many bytes.
    Bytes(u64),
}

impl std::str::FromStr for OutputLimit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        if t.eq_ignore_ascii_case("none") {
            return Ok(OutputLimit::None);
        }
        t.parse::<bytesize::ByteSize>()
            .map(|b| OutputLimit::Bytes(b.as_u64()))
            .map_err(|e| {
                format!("--max-output {s:?}: {e} (give a size such as 1GiB or 500MB, or none)")
            })
    }
}

/// One file a run will write: its name, its rows and its columns.
#[derive(Clone, Debug)]
pub struct PlannedFile {
    /// The file's path.
    pub path: std::path::PathBuf,
    /// Rows, the header aside.
    pub rows: u64,
    /// Columns.
    pub columns: u64,
}

impl PlannedFile {
    /// The most bytes it can take.
    pub fn bound(&self) -> u64 {
        self.rows
            .saturating_add(1)
            .saturating_mul(self.columns)
            .saturating_mul(MAX_VALUE_BYTES)
    }
}

/// Refuses `files` when their bound exceeds `limit` or the free space where they go
/// (`dir`), with the estimate per file in the message.
pub fn check(dir: &Path, files: &[PlannedFile], limit: OutputLimit) -> Result<(), HarnessError> {
    let total = files
        .iter()
        .fold(0u64, |acc, f| acc.saturating_add(f.bound()));
    let detail = || {
        files
            .iter()
            .map(|f| {
                format!(
                    "{}: {} rows × {} columns ≤ {}",
                    f.path.display(),
                    f.rows,
                    f.columns,
                    human(f.bound())
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    if let OutputLimit::Bytes(max) = limit {
        if total > max {
            return Err(HarnessError::Other(format!(
                "the run's output could take up to {} ({}), more than --max-output {}; \
                 give a larger --max-output (or none), a larger output_step or a shorter \
                 duration",
                human(total),
                detail(),
                human(max)
            )));
        }
    }
    if let Some(free) = free_space(dir) {
        if total > free {
            return Err(HarnessError::Other(format!(
                "the run's output could take up to {} ({}), more than the {} free on the file \
                 system of {}",
                human(total),
                detail(),
                human(free),
                dir.display()
            )));
        }
    }
    Ok(())
}

/// `bytes` as a person reads it (`1.2 GiB`).
pub fn human(bytes: u64) -> String {
    bytesize::ByteSize::b(bytes).display().iec().to_string()
}

/// The bytes an unprivileged writer may still put on the file system of `dir`
/// (`statvfs`: available blocks × fragment size), or `None` when it cannot be told.
pub fn free_space(dir: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let path = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    let mut st = std::mem::MaybeUninit::<libc::statvfs>::uninit();
    // SAFETY: `path` is a valid NUL-terminated string and `st` a buffer of the right
    // type that statvfs fills on success; it is read only then.
    let rc = unsafe { libc::statvfs(path.as_ptr(), st.as_mut_ptr()) };
    if rc != 0 {
        return None;
    }
    // SAFETY: statvfs returned 0, so it initialised `st`.
    let st = unsafe { st.assume_init() };
    // The field types differ between platforms (u32 on some): widen them all.
    #[allow(clippy::unnecessary_cast)]
    Some((st.f_bavail as u64).saturating_mul(st.f_frsize as u64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_parse_with_units_and_none() {
        assert_eq!("none".parse::<OutputLimit>(), Ok(OutputLimit::None));
        assert_eq!(
            "1GiB".parse::<OutputLimit>(),
            Ok(OutputLimit::Bytes(1 << 30))
        );
        assert_eq!(
            "500 MB".parse::<OutputLimit>(),
            Ok(OutputLimit::Bytes(500_000_000))
        );
        assert!("lots".parse::<OutputLimit>().is_err());
    }

    #[test]
    fn a_run_over_the_limit_is_refused_with_its_estimate() {
        let f = PlannedFile {
            path: "trace.csv".into(),
            rows: 100_000,
            columns: 100,
        };
        let e = check(
            Path::new("."),
            std::slice::from_ref(&f),
            OutputLimit::Bytes(1 << 20),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("trace.csv: 100000 rows × 100 columns"), "{e}");
        assert!(e.contains("--max-output"), "{e}");
        check(Path::new("."), &[f], OutputLimit::Bytes(u64::MAX / 2)).unwrap();
    }

    #[test]
    fn free_space_is_known_here() {
        assert!(free_space(Path::new(".")).is_some_and(|b| b > 0));
    }
}
