//! The cross-validation report: Markdown with a table per quantity and SVG plots of the
//! error against time for every rung of the ladder.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::quantities::Kind;
use super::study::Study;
use crate::summary::round;
use crate::HarnessError;

const KINDS: [(Kind, &str); 5] = [
    (Kind::Position, "position"),
    (Kind::Angle, "angle"),
    (Kind::Velocity, "velocity"),
    (Kind::Rate, "rate"),
    (Kind::Input, "input"),
];

/// Writes `DIR/crossval.md` and `DIR/crossval-<kind>.svg`; returns the Markdown path.
pub fn write_report(study: &Study, dir: &Path) -> Result<PathBuf, HarnessError> {
    std::fs::create_dir_all(dir).map_err(|source| HarnessError::Io {
        path: dir.to_path_buf(),
        what: "cannot create the report directory",
        source,
    })?;
    let mut md = String::new();
    let _ = writeln!(md, "# Cross-validation: {}\n", study.scenario);
    let _ = writeln!(
        md,
        "Verdict: **{}**\n",
        if study.pass { "PASS" } else { "FAIL" }
    );
    let _ = writeln!(
        md,
        "| rung | engine substeps | engine step (s) |\n|---|---|---|"
    );
    for (i, (k, h)) in study.ladder.iter().zip(&study.steps).enumerate() {
        let _ = writeln!(md, "| {} | {k} | {} |", i + 1, round(*h));
    }
    let _ = writeln!(
        md,
        "\nHorizon: {} s — {}. Gaps, uncertainties, sensitivities and orders are maxima over the final window [{} s, {} s] ({} of the horizon).\n\nReference sensitivity from: {}.\n",
        round(study.horizon),
        study.horizon_reason,
        round(study.window_start),
        round(study.horizon),
        crate::crossval::HORIZON_WINDOW,
        if study.perturbations.is_empty() {
            "no perturbation applies".to_string()
        } else {
            study.perturbations.join("; ")
        }
    );
    let _ = writeln!(
        md,
        "| quantity | unit | max error over the final window, per rung | max (finest) | RMS (finest) | observed orders (pairs) | order (fit, 3 finest) | extrapolated gap | uncertainty | sensitivity | tolerance | verdict |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for q in &study.quantities {
        let n = q.at_horizon.len();
        let orders: Vec<String> = q
            .orders
            .iter()
            .map(|o| o.map(|p| format!("{p:.2}")).unwrap_or_else(|| "–".into()))
            .collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} ({}) | {}{} |",
            q.name,
            q.kind.unit(),
            q.at_horizon
                .iter()
                .map(|e| round(*e))
                .collect::<Vec<_>>()
                .join(", "),
            round(q.max[n - 1]),
            round(q.rms[n - 1]),
            orders.join(", "),
            q.order
                .map(|p| format!("{p:.2}"))
                .unwrap_or_else(|| "–".into()),
            round(q.gap),
            round(q.uncertainty),
            round(q.sensitivity),
            round(q.tolerance),
            q.tolerance_source,
            if q.pass { "pass" } else { "FAIL" },
            if q.note.is_empty() {
                String::new()
            } else {
                format!(": {}", q.note)
            },
        );
    }
    if !study.outcomes.is_empty() {
        let _ = writeln!(
            md,
            "\n## Closed-loop outcomes\n\nThe outcomes the thesis judges its examples by, on the reference and on each engine rung; the engine's value extrapolated to h → 0 (a settling time is compared at the finest rung, to two output steps).{}\n",
            if study.outcomes.iter().any(|o| !o.judged) {
                " The comparison horizon is shorter than the scenario (or the runs were cut at it), so they are reported, not judged."
            } else {
                ""
            }
        );
        let _ = writeln!(md, "| outcome | unit | reference | engine per rung | extrapolated | uncertainty | tolerance | verdict |");
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
        for o in &study.outcomes {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                o.name,
                o.kind.unit(),
                round(o.reference),
                o.rungs
                    .iter()
                    .map(|v| round(*v))
                    .collect::<Vec<_>>()
                    .join(", "),
                round(o.extrapolated),
                round(o.uncertainty),
                round(o.tolerance),
                match (o.judged, o.pass) {
                    (false, _) => "reported",
                    (true, true) => "pass",
                    (true, false) => "FAIL",
                }
            );
        }
    }
    let _ = writeln!(md, "\n## Error against time\n");
    for (kind, label) in KINDS {
        let file = format!("crossval-{label}.svg");
        if plot_kind(study, kind, label, &dir.join(&file))? {
            let _ = writeln!(md, "![{label} errors]({file})\n");
        }
    }
    let path = dir.join("crossval.md");
    std::fs::write(&path, md).map_err(|source| HarnessError::Io {
        path: path.clone(),
        what: "cannot write the report",
        source,
    })?;
    Ok(path)
}

/// One plot: for each rung, the largest error over the quantities of `kind` against
/// time, log scale. Returns false when there is nothing above round-off to plot.
fn plot_kind(study: &Study, kind: Kind, label: &str, path: &Path) -> Result<bool, HarnessError> {
    let idx: Vec<usize> = study
        .quantities
        .iter()
        .enumerate()
        .filter(|(_, q)| q.kind == kind)
        .map(|(i, _)| i)
        .collect();
    let series: Vec<Vec<(f64, f64)>> = study
        .errors
        .iter()
        .map(|rung| {
            study
                .times
                .iter()
                .enumerate()
                .map(|(k, &t)| (t, idx.iter().map(|&q| rung[q][k]).fold(0.0, f64::max)))
                .collect()
        })
        .collect();
    let ymax = series.iter().flatten().map(|p| p.1).fold(0.0, f64::max);
    if ymax <= 0.0 {
        return Ok(false);
    }
    let ymin = (ymax * 1e-8).max(1e-16);
    let fail =
        |e: String| HarnessError::Other(format!("{}: cannot draw the plot: {e}", path.display()));
    let root = SVGBackend::new(path, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let t_end = study.times.last().copied().unwrap_or(1.0).max(1e-9);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: {label} error vs analytic ({})",
                study.scenario,
                kind.unit()
            ),
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (ymin..ymax * 2.0).log_scale())
        .map_err(|e| fail(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(format!("max {label} error ({})", kind.unit()))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    for (r, s) in series.iter().enumerate() {
        let color = Palette99::pick(r).to_rgba();
        chart
            .draw_series(LineSeries::new(
                s.iter().map(|&(t, e)| (t, e.max(ymin))),
                color.stroke_width(2),
            ))
            .map_err(|e| fail(e.to_string()))?
            .label(format!("engine ×{} substeps", study.ladder[r]))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(true)
}
