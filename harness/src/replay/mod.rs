//! `slung replay`: a 3-D replay of one or more runs of one model in one self-contained
//! HTML file (docs/replay.md). The scene comes from the model a run recorded
//! ([`scene`], meshes from parry3d in [`meshes`]), the frames from the traces
//! ([`runs`], [`frames`]), and [`page`] puts them with the WebGL viewer
//! (`viewer.js`, `viewer.css`, `template.html` beside this file) into one page.

pub mod frames;
pub mod meshes;
pub mod page;
pub mod runs;
pub mod scene;

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::HarnessError;

pub use frames::DEFAULT_FPS;
pub use runs::RunDir;
pub use scene::Scene;

/// What to replay and how.
#[derive(Clone, Debug)]
pub struct ReplayOptions {
    /// At most this many frames per simulated second.
    pub fps: f64,
    /// Interpolate runs sampled at other times onto the first run's times (otherwise
    /// they are refused).
    pub interpolate: bool,
}

impl ReplayOptions {
    /// Checks the options.
    pub fn check(&self) -> Result<(), HarnessError> {
        if self.fps.is_finite() && self.fps > 0.0 {
            Ok(())
        } else {
            Err(HarnessError::Other(format!(
                "--fps must be a positive number of frames per simulated second, got {}",
                self.fps
            )))
        }
    }
}

impl Default for ReplayOptions {
    fn default() -> Self {
        Self {
            fps: DEFAULT_FPS,
            interpolate: false,
        }
    }
}

/// What a written replay holds.
#[derive(Clone, Debug)]
pub struct ReplaySummary {
    /// The page.
    pub path: PathBuf,
    /// Its size, bytes.
    pub bytes: usize,
    /// Frames.
    pub frames: usize,
    /// Every `stride`-th trace row is a frame.
    pub stride: usize,
    /// The run labels, first (drawn solid) first.
    pub labels: Vec<String>,
    /// Per run after the first: the largest position difference against the first over
    /// every row (m), its column and time (as `slung diff`).
    pub differences: Vec<Option<(f64, String, f64)>>,
    /// Per run: true when it was interpolated onto the first run's times.
    pub interpolated: Vec<bool>,
}

/// The page of a replay of `dirs` (the first is the reference, drawn solid) and what
/// it holds, checked: every directory has a complete, finite trace and a run record,
/// all of one model on one time grid (or interpolated onto the first's).
pub fn build(dirs: &[PathBuf], o: &ReplayOptions) -> Result<(String, ReplaySummary), HarnessError> {
    // The options first: a wrong --fps is refused before any file is read.
    o.check()?;
    let runs = dirs
        .iter()
        .map(|d| RunDir::read(d))
        .collect::<Result<Vec<_>, _>>()?;
    build_from_runs(&runs, o)
}

/// The page of a replay of `runs` (read and checked, the first the reference) and what
/// it holds: the part of [`build`] after the files are read. Any runs give a page or an
/// error, never a panic (fuzzed: docs/reliability.md).
pub fn build_from_runs(
    runs: &[RunDir],
    o: &ReplayOptions,
) -> Result<(String, ReplaySummary), HarnessError> {
    o.check()?;
    let Some(first) = runs.first() else {
        return Err(HarnessError::Other(
            "give at least one run directory (`slung run … --out DIR`)".into(),
        ));
    };
    let scene = Scene::from_run_json(&first.record_path, &first.record)?;
    for r in &runs[1..] {
        runs::check_same_model(first, r)?;
    }
    let frames = frames::frames(&scene, runs, o.fps, o.interpolate)?;
    let data = page::data(&scene, runs, &frames, o.fps);
    let html = page::page(&data);
    let summary = ReplaySummary {
        path: PathBuf::new(),
        bytes: html.len(),
        frames: frames.times.len(),
        stride: frames.stride,
        labels: page::labels(runs),
        differences: frames.runs[1..]
            .iter()
            .map(|f| f.diff_max.clone())
            .collect(),
        interpolated: frames.runs.iter().map(|f| f.interpolated).collect(),
    };
    Ok((html, summary))
}

/// Builds the replay of `dirs` and writes it to `out` through a temporary file in the
/// same directory and a rename: `out` is complete or untouched, and no partial file is
/// left behind.
pub fn write(
    dirs: &[PathBuf],
    out: &Path,
    o: &ReplayOptions,
) -> Result<ReplaySummary, HarnessError> {
    let (html, mut summary) = build(dirs, o)?;
    write_atomic(out, html.as_bytes())?;
    summary.path = out.to_path_buf();
    Ok(summary)
}

/// Writes `bytes` to `path` through `.<name>.partial` beside it and a rename; the
/// temporary is removed when anything fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), HarnessError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| HarnessError::Other(format!("{}: not a file name", path.display())))?;
    let io = |what: &'static str, p: &Path| {
        let p = p.to_path_buf();
        move |source| HarnessError::Io {
            path: p,
            what,
            source,
        }
    };
    std::fs::create_dir_all(&dir).map_err(io("cannot create the directory", &dir))?;
    let tmp = dir.join(format!(".{name}.partial"));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(io("cannot create the file", &tmp))?;
        f.write_all(bytes)
            .map_err(io("cannot write the replay", &tmp))?;
        f.sync_all().map_err(io("cannot write the replay", &tmp))?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(io("cannot move the replay into place", path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
