//! The region of attraction over a 2-D slice (`slung roa`, docs/sweeps.md): a sweep of
//! exactly two grid dimensions run on its plants, drawn per plant as an SVG heat map
//! (converged, shaded by settling time; diverged; failed) with the thesis' proved domain
//! on the same axes ([`domain`]), and a report that lists every case inside the proved
//! domain that did not converge, with its traces: each is a bug or a counter-example.
//!
//! * [`domain`]: the proved domain of the base scenario's controller on the slice;
//! * [`heatmap`]: the SVG.

pub mod domain;
pub mod heatmap;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::atomic_csv::TableFormat;
use crate::plants::PlantKind;
use crate::sweep::file::Values;
use crate::sweep::{self, case_run, cases, table, Base, Sweep, SweepOptions, SweepSummary};
use crate::HarnessError;

/// One case's outcome on one plant, as the map shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// Converged, settling at this time, s.
    Converged {
        /// s.
        settling_time: f64,
    },
    /// Diverged: the run loop stopped it (`stopped`: a non-finite state, or too far from
    /// its start), or an error was over its threshold after the settling time.
    Diverged {
        /// True when the run was stopped.
        stopped: bool,
    },
    /// Failed with an error.
    Failed,
    /// No row (cannot happen after a finished sweep).
    Missing,
}

/// The report's name in the output folder.
pub const REPORT_NAME: &str = "roa.md";

/// The two grid axes of a slice: dimension indices (x, y) and their values.
#[derive(Clone, Debug)]
pub struct Slice {
    /// The sweep's dimension index of each axis.
    pub dims: [usize; 2],
    /// Each axis' grid values.
    pub values: [Vec<f64>; 2],
}

/// The slice of `sweep`: exactly two dimensions, both grids.
pub fn slice(sweep: &Sweep) -> Result<Slice, HarnessError> {
    let err = |m: &str| HarnessError::scenario(&sweep.path, m.to_string());
    if sweep.dimensions.len() != 2 {
        return Err(err(
            "slung roa maps a 2-D slice: give exactly two [[dimension]] tables, both grids \
             (linspace or values)",
        ));
    }
    let grid = |i: usize| match &sweep.dimensions[i].values {
        Values::Grid(v) => Ok(v.clone()),
        _ => Err(err(&format!(
            "dimension[{i}] (key = \"{}\"): slung roa needs grids (linspace or values), \
             not random draws",
            sweep.dimensions[i].key
        ))),
    };
    Ok(Slice {
        dims: [0, 1],
        values: [grid(0)?, grid(1)?],
    })
}

/// A case inside the proved domain that did not converge on a plant.
#[derive(Clone, Debug)]
pub struct Violation {
    /// The case id.
    pub case: String,
    /// Its axis values.
    pub point: (f64, f64),
    /// The plant.
    pub plant: PlantKind,
    /// Its verdict and error message.
    pub verdict: String,
    /// Its message, if any.
    pub error: String,
    /// Where its traces are.
    pub traces: PathBuf,
}

/// What `slung roa` did.
#[derive(Clone, Debug)]
pub struct RoaSummary {
    /// The sweep's summary.
    pub sweep: SweepSummary,
    /// One heat map per plant.
    pub maps: Vec<PathBuf>,
    /// The report.
    pub report: PathBuf,
    /// Whether a proved domain was drawn.
    pub domain_drawn: bool,
    /// Cases inside the proved domain.
    pub inside: usize,
    /// The cases inside it that did not converge.
    pub violations: Vec<Violation>,
}

/// One plant's outcomes on the grid, `cells[i][j]`, and the shortest and the longest
/// settling time of the converged cases, s.
type PlantGrid = (Vec<Vec<Cell>>, (f64, f64));

/// The outcomes of one plant on the grid (see [`PlantGrid`]).
fn cells(
    header: &[String],
    rows: &[Vec<String>],
    plant: PlantKind,
    n: [usize; 2],
) -> Result<PlantGrid, HarnessError> {
    let col = |name: String| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| HarnessError::Other(format!("the outcome table has no column {name}")))
    };
    let verdict = col(format!("{}_verdict", plant.name()))?;
    let settling = col(format!("{}_settling_time", plant.name()))?;
    let error = col(format!("{}_error", plant.name()))?;
    let mut out = vec![vec![Cell::Missing; n[1]]; n[0]];
    let mut settle = (f64::INFINITY, 0.0f64);
    for r in rows {
        let Some(index) = r[0].strip_prefix('c').and_then(|i| i.parse::<usize>().ok()) else {
            continue;
        };
        let (i, j) = (index / n[1], index % n[1]);
        if i >= n[0] {
            continue;
        }
        out[i][j] = match r[verdict].as_str() {
            "converged" => {
                let t: f64 = r[settling].parse().unwrap_or(0.0);
                settle = (settle.0.min(t), settle.1.max(t));
                Cell::Converged { settling_time: t }
            }
            "diverged" => Cell::Diverged {
                stopped: !r[error].is_empty(),
            },
            _ => Cell::Failed,
        };
    }
    if !settle.0.is_finite() {
        settle.0 = 0.0;
    }
    Ok((out, settle))
}

/// Runs the slice `sweep` as `options` say (resumable; a folder that already holds every
/// row, e.g. merged shards, runs nothing), then draws `roa-<plant>.svg` and writes
/// `roa.md` in `options.out`; the traces of every case inside the proved domain that did
/// not converge go to `counterexamples/<case>/<plant>/`.
pub fn run(sweep: &Sweep, options: &SweepOptions) -> Result<RoaSummary, HarnessError> {
    let slice = slice(sweep)?;
    if options.shard.is_some() {
        return Err(HarnessError::Other(
            "slung roa draws the whole slice: run the shards with `slung sweep --shard`, merge \
             them, then `slung roa SWEEP --out MERGED --resume`"
                .into(),
        ));
    }
    let summary = sweep::run(sweep, options)?;
    let base = Base::load(sweep)?;
    let dims = [
        &sweep.dimensions[slice.dims[0]],
        &sweep.dimensions[slice.dims[1]],
    ];
    let proved = domain::proved_domain(&base, dims);
    let out = &options.out;
    let (header, rows) = table::read_csv(&out.join(table::CSV_NAME))?;
    let n = [slice.values[0].len(), slice.values[1].len()];
    let mut maps = Vec::new();
    let mut violations = Vec::new();
    let mut inside = 0usize;
    let mut report = String::new();
    let name = base.scenario().name().to_string();
    let _ = writeln!(report, "# Region of attraction: {name}\n");
    let _ = writeln!(
        report,
        "Sweep `{}`, scenario `{}`, {} × {} grid: x = `{}`, y = `{}`.\n",
        sweep.path.display(),
        sweep.scenario.display(),
        n[0],
        n[1],
        dims[0].key,
        dims[1].key
    );
    let _ = writeln!(report, "**Proved domain.** {}\n", proved.statement);
    for &plant in &sweep.plants {
        let (grid, settle) = cells(&header, &rows, plant, n)?;
        let map = heatmap::Map {
            title: format!("{name}: region of attraction, {} plant", plant.name()),
            labels: [label(dims[0]), label(dims[1])],
            axes: [&slice.values[0], &slice.values[1]],
            cells: &grid,
            settle,
            region: proved.region.as_ref(),
        };
        let svg = heatmap::svg(&map).map_err(|e| HarnessError::Other(format!("drawing: {e}")))?;
        let path = out.join(format!("roa-{}.svg", plant.name()));
        crate::replay::write_atomic(&path, svg.as_bytes())?;
        maps.push(path);
        let (mut c, mut d, mut f, mut inside_here, mut inside_converged) = (0, 0, 0, 0, 0);
        for (i, column) in grid.iter().enumerate() {
            for (j, cell) in column.iter().enumerate() {
                match cell {
                    Cell::Converged { .. } => c += 1,
                    Cell::Diverged { .. } => d += 1,
                    _ => f += 1,
                }
                let (x, y) = (slice.values[0][i], slice.values[1][j]);
                let Some(region) = &proved.region else {
                    continue;
                };
                if !region.contains(x, y) {
                    continue;
                }
                inside_here += 1;
                if matches!(cell, Cell::Converged { .. }) {
                    inside_converged += 1;
                    continue;
                }
                let id = cases::case_id(i * n[1] + j);
                let row = rows.iter().find(|r| r[0] == id);
                let field = |suffix: &str| {
                    let col = header
                        .iter()
                        .position(|h| *h == format!("{}_{suffix}", plant.name()));
                    row.zip(col).map(|(r, k)| r[k].clone()).unwrap_or_default()
                };
                violations.push(Violation {
                    case: id.clone(),
                    point: (x, y),
                    plant,
                    verdict: field("verdict"),
                    error: field("error"),
                    traces: out.join("counterexamples").join(&id).join(plant.name()),
                });
            }
        }
        inside = inside.max(inside_here);
        let _ = writeln!(
            report,
            "## {} plant\n\n[`roa-{}.svg`](roa-{}.svg): {c} converged, {d} diverged, {f} failed \
             of {}; settling times {} … {} s.",
            plant.name(),
            plant.name(),
            plant.name(),
            n[0] * n[1],
            settle.0,
            settle.1
        );
        if proved.region.is_some() {
            let _ = writeln!(
                report,
                "Inside the proved domain: {inside_here} cases, {inside_converged} converged.\n"
            );
        } else {
            report.push('\n');
        }
    }
    // Traces of every violation, for the reader to look at (`slung plot`).
    // Once per case: `run_case` runs it on every plant.
    let traced: std::collections::BTreeSet<&str> =
        violations.iter().map(|v| v.case.as_str()).collect();
    for id in traced {
        let index: usize = id[1..].parse().unwrap_or(0);
        let case = cases::case(sweep, index).map_err(|m| HarnessError::scenario(&sweep.path, m))?;
        let dir = out.join("counterexamples").join(id);
        case_run::run_case(
            sweep,
            &base,
            &case,
            Some((&dir, options.keep_traces.unwrap_or(TableFormat::Csv))),
        );
    }
    if proved.region.is_some() {
        if violations.is_empty() {
            let _ = writeln!(
                report,
                "## Inside the proved domain\n\nEvery case inside the proved domain converged."
            );
        } else {
            let _ = writeln!(
                report,
                "## Inside the proved domain but not converged\n\nEach is a bug or a \
                 counter-example to the thesis; its traces are in the folder named.\n\n\
                 | case | {} | {} | plant | verdict | error | traces |\n|---|---:|---:|---|---|---|---|",
                dims[0].key, dims[1].key
            );
            for v in &violations {
                let _ = writeln!(
                    report,
                    "| {} | {} | {} | {} | {} | {} | `{}` |",
                    v.case,
                    v.point.0,
                    v.point.1,
                    v.plant.name(),
                    v.verdict,
                    v.error.replace('|', "\\|"),
                    relative(&v.traces, out).display()
                );
            }
        }
    }
    let report_path = out.join(REPORT_NAME);
    crate::replay::write_atomic(&report_path, report.as_bytes())?;
    Ok(RoaSummary {
        sweep: summary,
        maps,
        report: report_path,
        domain_drawn: proved.region.is_some(),
        inside,
        violations,
    })
}

fn label(d: &crate::sweep::file::Dimension) -> String {
    format!("{}: {}", d.key, d.target.label())
}

fn relative<'a>(path: &'a Path, base: &Path) -> &'a Path {
    path.strip_prefix(base).unwrap_or(path)
}
