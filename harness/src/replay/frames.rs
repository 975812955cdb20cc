//! The frames of a replay, from the traces: every k-th row of the first run's trace
//! (k from the frame budget) with the last row always kept, the values the page draws
//! (positions, attitudes, thrusts, x_d) at those rows for every run, and the largest
//! position difference of each run against the first, with `slung diff`'s semantics
//! ([`crate::trace_diff`]).

use crate::trace_diff::{diff, difference, DiffOptions};
use crate::trace_read::Trace;
use crate::HarnessError;

use super::runs::RunDir;
use super::scene::{PayloadScene, Scene};

/// The frame budget when none is given: at most this many frames per simulated second.
pub const DEFAULT_FPS: f64 = 60.0;

/// The columns of a rigid body's attitude.
const ATTITUDE: [&str; 9] = [
    "R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33",
];

/// The desired position's channels (from `control.csv`: `xd1..3` for a vehicle,
/// `x0d1..3` for an assembly; NaN where the run has none).
pub const DESIRED: [&str; 3] = ["x_d.1", "x_d.2", "x_d.3"];

/// One run's frames.
#[derive(Clone, Debug)]
pub struct RunFrames {
    /// frames × channels values, frame after frame.
    pub values: Vec<f64>,
    /// True when this run was interpolated onto the first run's times.
    pub interpolated: bool,
    /// Per frame, the largest |Δ| of a position column against the first run (empty for
    /// the first run).
    pub diff_now: Vec<f64>,
    /// Per frame, which position column it is (index into `Frames::position_columns`).
    pub diff_column: Vec<usize>,
    /// Over every row of the traces (as `slung diff` compares them): the largest |Δ| of
    /// a position column, that column and the time; `None` for the first run.
    pub diff_max: Option<(f64, String, f64)>,
}

/// The frames of every run.
#[derive(Clone, Debug)]
pub struct Frames {
    /// Frame times, s (rows of the first run's trace).
    pub times: Vec<f64>,
    /// The trace rows the frames are (of the first run).
    pub rows: Vec<usize>,
    /// Every `stride`-th row is a frame.
    pub stride: usize,
    /// The trace's output step, s.
    pub output_step: f64,
    /// The channel names, in the order of each frame's values.
    pub channels: Vec<String>,
    /// Every body position column (`<body>.x .y .z`), for the difference readout.
    pub position_columns: Vec<String>,
    /// Per run, in the order given.
    pub runs: Vec<RunFrames>,
}

/// The channels the page reads, for `scene`.
pub fn channels(scene: &Scene) -> Vec<String> {
    let mut c = Vec::new();
    let xyz = |b: &str, c: &mut Vec<String>| c.extend(["x", "y", "z"].map(|k| format!("{b}.{k}")));
    let rigid = |b: &str, c: &mut Vec<String>| {
        xyz(b, c);
        c.extend(ATTITUDE.map(|k| format!("{b}.{k}")));
    };
    if let PayloadScene::Rigid { name, .. } = &scene.payload {
        rigid(name, &mut c);
    }
    for v in &scene.vehicles {
        rigid(&v.name, &mut c);
        c.push(format!("{}.f", v.name));
        for l in &v.links {
            xyz(&l.name, &mut c);
        }
    }
    c.extend(DESIRED.map(String::from));
    c
}

/// Every body position column of `scene`.
pub fn position_columns(scene: &Scene) -> Vec<String> {
    scene
        .bodies()
        .iter()
        .flat_map(|b| ["x", "y", "z"].map(|k| format!("{b}.{k}")))
        .collect()
}

/// Which trace rows become frames: every `stride`-th, and the last.
pub fn frame_rows(rows: usize, stride: usize) -> Vec<usize> {
    let mut out: Vec<usize> = (0..rows).step_by(stride.max(1)).collect();
    if out.last() != Some(&(rows - 1)) {
        out.push(rows - 1);
    }
    out
}

/// The stride that keeps at most `fps` frames per simulated second of a trace sampled
/// every `output_step`.
pub fn stride(output_step: f64, fps: f64) -> usize {
    let per_second = 1.0 / output_step;
    ((per_second / fps) - 1e-9).ceil().max(1.0) as usize
}

/// Where the channels of one run come from: a trace column, a control column, or
/// nothing (NaN).
enum Source {
    Trace(usize),
    Control(usize),
    Missing,
}

fn sources(run: &RunDir, channels: &[String], assembly: bool) -> Result<Vec<Source>, HarnessError> {
    let desired = if assembly { "x0d" } else { "xd" };
    channels
        .iter()
        .map(|c| {
            if let Some(k) = DESIRED.iter().position(|d| d == c) {
                let name = format!("{desired}{}", k + 1);
                return Ok(run
                    .control
                    .as_ref()
                    .and_then(|t| t.column(&name))
                    .map_or(Source::Missing, Source::Control));
            }
            run.trace.column(c).map(Source::Trace).ok_or_else(|| {
                HarnessError::Other(format!(
                    "{}: no column `{c}`, which the model in {} has",
                    run.trace.path.display(),
                    run.record_path.display()
                ))
            })
        })
        .collect()
}

/// The value of `s` at row `k` of `run`, or interpolated at `t` when `at` is set.
fn value(run: &RunDir, s: &Source, k: usize, at: Option<f64>) -> f64 {
    let pick = |tr: &Trace, j: usize| match at {
        Some(t) => tr.interpolate(j, t),
        None => tr.rows[k][j],
    };
    match s {
        Source::Trace(j) => pick(&run.trace, *j),
        Source::Control(j) => run.control.as_ref().map_or(f64::NAN, |c| pick(c, *j)),
        Source::Missing => f64::NAN,
    }
}

/// The frames of `runs` (all of `scene`'s model, checked by the caller) at a budget of
/// `fps` frames per simulated second. Runs sampled at other times than the first are
/// refused, or with `interpolate` linearly interpolated onto its times (as `slung diff
/// --interpolate`); runs that cover another span are refused.
pub fn frames(
    scene: &Scene,
    runs: &[RunDir],
    fps: f64,
    interpolate: bool,
) -> Result<Frames, HarnessError> {
    let first = &runs[0];
    let times_all = first.trace.times();
    let n = times_all.len();
    if n < 2 {
        return Err(HarnessError::Other(format!(
            "{}: a replay needs at least two rows",
            first.trace.path.display()
        )));
    }
    let output_step = (times_all[n - 1] - times_all[0]) / (n - 1) as f64;
    let stride = stride(output_step, fps);
    let rows = frame_rows(n, stride);
    let times: Vec<f64> = rows.iter().map(|&k| times_all[k]).collect();
    let channels = channels(scene);
    let position_columns = position_columns(scene);
    let assembly = scene.kind == "assembly";
    let first_pos: Vec<usize> = position_columns
        .iter()
        .map(|c| first.trace.column(c).unwrap_or(0))
        .collect();

    let mut out = Vec::with_capacity(runs.len());
    for (r, run) in runs.iter().enumerate() {
        let src = sources(run, &channels, assembly)?;
        let (interpolated, diff_max) = if r == 0 {
            (false, None)
        } else {
            let d = diff(
                &first.trace,
                &run.trace,
                &DiffOptions {
                    atol: 0.0,
                    rtol: 0.0,
                    columns: position_columns.clone(),
                    interpolate,
                },
            )
            .map_err(|e| {
                HarnessError::Other(format!(
                    "{e}\n(a replay draws every run at the first run's frame times: give runs of one time grid, or --interpolate)"
                ))
            })?;
            if let Some(m) = &d.span_mismatch {
                return Err(HarnessError::Other(format!(
                    "{}: the runs cover different spans ({m}); a replay overlays runs of one span only",
                    run.trace.path.display()
                )));
            }
            let mut best: Option<(f64, String, f64)> = None;
            for c in &d.columns {
                if best.as_ref().is_none_or(|b| c.max_abs > b.0) {
                    best = Some((c.max_abs, c.name.clone(), c.t_max));
                }
            }
            (d.interpolated, best)
        };
        let pos: Vec<usize> = position_columns
            .iter()
            .map(|c| run.trace.column(c).unwrap_or(0))
            .collect();
        let mut values = Vec::with_capacity(rows.len() * channels.len());
        let (mut diff_now, mut diff_column) = (Vec::new(), Vec::new());
        for (f, &k) in rows.iter().enumerate() {
            let at = interpolated.then_some(times[f]);
            values.extend(src.iter().map(|s| value(run, s, k, at)));
            if r > 0 {
                let mut best = (0.0, 0);
                for (i, (&ja, &jb)) in first_pos.iter().zip(&pos).enumerate() {
                    let a = first.trace.rows[k][ja];
                    let b = match at {
                        Some(t) => run.trace.interpolate(jb, t),
                        None => run.trace.rows[k][jb],
                    };
                    let d = difference(a, b);
                    if d > best.0 {
                        best = (d, i);
                    }
                }
                diff_now.push(best.0);
                diff_column.push(best.1);
            }
        }
        out.push(RunFrames {
            values,
            interpolated,
            diff_now,
            diff_column,
            diff_max,
        });
    }
    Ok(Frames {
        times,
        rows,
        stride,
        output_step,
        channels,
        position_columns,
        runs: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_budget_keeps_every_kth_row_and_the_last() {
        assert_eq!(stride(0.01, 60.0), 2);
        assert_eq!(stride(0.01, 100.0), 1);
        assert_eq!(stride(0.001, 60.0), 17);
        assert_eq!(stride(0.1, 60.0), 1);
        assert_eq!(frame_rows(7, 3), vec![0, 3, 6]);
        assert_eq!(frame_rows(8, 3), vec![0, 3, 6, 7]);
        assert_eq!(frame_rows(1001, 2).len(), 501);
    }
}
