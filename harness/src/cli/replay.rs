//! `slung replay DIR [DIR…] --out FILE.html`: a 3-D replay of runs of one model in one
//! self-contained page (docs/replay.md).

use std::path::PathBuf;

use clap::Args;

use crate::replay::{write, ReplayOptions, ReplaySummary, DEFAULT_FPS};
use crate::HarnessError;

/// Arguments of `slung replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// Run directories (`slung run … --out DIR`) of one model; the first is drawn solid
    /// and the others, translucent, are compared with it.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The page to write (one self-contained HTML file).
    #[arg(long, default_value = "out/replay.html")]
    pub out: PathBuf,
    /// At most this many frames per simulated second (every k-th trace row is a frame).
    #[arg(long, default_value_t = DEFAULT_FPS)]
    pub fps: f64,
    /// Interpolate runs sampled at other times linearly onto the first run's times
    /// (without it they are refused).
    #[arg(long)]
    pub interpolate: bool,
}

/// The lines a written replay prints.
pub fn describe(s: &ReplaySummary) -> String {
    let mut out = format!(
        "wrote {} ({:.2} MB): {} frames (every {} trace row{}) of {}",
        s.path.display(),
        s.bytes as f64 / 1e6,
        s.frames,
        s.stride,
        if s.stride == 1 { "" } else { "s" },
        s.labels.join(", ")
    );
    for ((label, d), interpolated) in s.labels[1..]
        .iter()
        .zip(&s.differences)
        .zip(&s.interpolated[1..])
    {
        if let Some((v, c, t)) = d {
            out.push_str(&format!(
                "\n  {label} against {}: largest position difference {v:.6e} m ({c}, t = {t:.4} s){}",
                s.labels[0],
                if *interpolated {
                    ", interpolated onto its times"
                } else {
                    ""
                }
            ));
        }
    }
    out
}

/// Runs it.
pub fn execute(a: ReplayArgs) -> Result<(), HarnessError> {
    let s = write(
        &a.dirs,
        &a.out,
        &ReplayOptions {
            fps: a.fps,
            interpolate: a.interpolate,
        },
    )?;
    note!("{}", describe(&s));
    Ok(())
}
