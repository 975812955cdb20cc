//! Drawing a [`Figure`] as SVG with plotters.

use std::path::Path;

use plotters::prelude::*;

use super::figure::{Figure, Stroke};

/// At most this many points per drawn line (longer series are decimated by a stride),
/// so a 20 s trace at 1 ms stays a small file.
pub const MAX_POINTS: usize = 700;

const WIDTH: u32 = 720;
const PANEL_HEIGHT: u32 = 220;
const TITLE_HEIGHT: u32 = 36;

fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(31, 119, 180),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(0, 0, 0),
    ];
    P[i % P.len()]
}

/// Contiguous runs of finite points, decimated to about [`MAX_POINTS`] in total.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let stride = points.len().div_ceil(MAX_POINTS).max(1);
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (k, p) in points.iter().enumerate() {
        let keep = k % stride == 0 || k + 1 == points.len();
        if !(p.0.is_finite() && p.1.is_finite()) {
            if !cur.is_empty() {
                runs.push(std::mem::take(&mut cur));
            }
        } else if keep {
            cur.push(*p);
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        0.06 * span
    } else {
        0.1 * lo.abs().max(1e-6)
    };
    Some((lo - pad, hi + pad))
}

/// Writes `fig` to `path`.
pub fn render(fig: &Figure, path: &Path) -> Result<(), String> {
    let panels: Vec<_> = fig.panels.iter().filter(|p| !p.series.is_empty()).collect();
    let n = panels.len().max(1);
    let root =
        SVGBackend::new(path, (WIDTH, TITLE_HEIGHT + PANEL_HEIGHT * n as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, body) = root.split_vertically(TITLE_HEIGHT);
    top.draw_text(
        &fig.title,
        &("sans-serif", 16).into_font().color(&BLACK),
        (10, 10),
    )
    .map_err(|e| e.to_string())?;
    let areas = body.split_evenly((n, 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let (t0, t1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        )
        .unwrap_or((0.0, 1.0));
        let (y0, y1) = range(
            panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        )
        .unwrap_or((-1.0, 1.0));
        let mut builder = ChartBuilder::on(area);
        if panel.title != fig.title {
            builder.caption(&panel.title, ("sans-serif", 13));
        }
        let mut chart = builder
            .margin(6)
            .x_label_area_size(28)
            .y_label_area_size(64)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label.as_str())
            .max_light_lines(1)
            .light_line_style(RGBColor(240, 240, 240))
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(|e| e.to_string())?;
        for s in &panel.series {
            let color = palette(s.color);
            let style = ShapeStyle::from(&color).stroke_width(1);
            for (i, run) in finite_runs(&s.points).into_iter().enumerate() {
                let anno = match s.stroke {
                    Stroke::Solid => chart.draw_series(LineSeries::new(run, style)),
                    Stroke::Dashed => chart.draw_series(DashedLineSeries::new(run, 8, 5, style)),
                }
                .map_err(|e| e.to_string())?;
                if i == 0 {
                    let dashed = s.stroke == Stroke::Dashed;
                    anno.label(s.label.as_str()).legend(move |(x, y)| {
                        let end = if dashed { x + 8 } else { x + 18 };
                        PathElement::new(vec![(x, y), (end, y)], style)
                    });
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 11))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_values_break_the_line_and_long_series_are_decimated() {
        let mut p: Vec<(f64, f64)> = (0..10_000).map(|k| (k as f64, k as f64)).collect();
        p[5000].1 = f64::NAN;
        let runs = finite_runs(&p);
        assert_eq!(runs.len(), 2);
        let total: usize = runs.iter().map(Vec::len).sum();
        assert!(total <= MAX_POINTS + 2, "{total}");
        assert_eq!(runs[1].last(), Some(&(9999.0, 9999.0)));
    }
}
