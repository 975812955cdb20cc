//! The region-of-attraction heat map of one plant as SVG (plotters): one cell per case
//! of the 2-D grid, green shaded by settling time when it converged, orange when an error
//! was still over its threshold after the settling time, red when the run was stopped as
//! diverged, grey when it failed, with the proved domain's boundary drawn over it.

use plotters::prelude::*;

use super::domain::AttitudeRegion;
use super::Cell;

/// What the map shows.
pub struct Map<'a> {
    /// Title line.
    pub title: String,
    /// Axis labels (x, y).
    pub labels: [String; 2],
    /// The grid values of each axis, ascending as in the sweep.
    pub axes: [&'a [f64]; 2],
    /// One per grid point, `cells[i][j]` at (axes[0][i], axes[1][j]).
    pub cells: &'a [Vec<Cell>],
    /// The shortest and the longest settling time (the lightest and the darkest
    /// green), s.
    pub settle: (f64, f64),
    /// The proved region, if any.
    pub region: Option<&'a AttitudeRegion>,
}

const WIDTH: u32 = 760;
const HEIGHT: u32 = 620;

/// The cell edges of grid values `v` (midpoints between neighbours, half a spacing
/// beyond the ends).
fn edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        let h = 0.5 * v[0].abs().max(1.0);
        return vec![v[0] - h, v[0] + h];
    }
    let mut e = Vec::with_capacity(v.len() + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for w in v.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = v.len();
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

fn colour(cell: &Cell, (lo, hi): (f64, f64)) -> RGBColor {
    match cell {
        Cell::Converged { settling_time } => {
            // Light green (the fastest) to dark green (the slowest).
            let f = if hi > lo {
                ((settling_time - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let lerp = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
            RGBColor(lerp(199.0, 0.0), lerp(233.0, 90.0), lerp(192.0, 50.0))
        }
        Cell::Diverged { stopped: true } => RGBColor(214, 39, 40),
        Cell::Diverged { stopped: false } => RGBColor(255, 160, 60),
        Cell::Failed => RGBColor(150, 150, 150),
        Cell::Missing => RGBColor(255, 255, 255),
    }
}

/// The map as SVG text.
pub fn svg(map: &Map) -> Result<String, String> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (plot, legend) = root.split_horizontally(WIDTH - 150);
        let ex = edges(map.axes[0]);
        let ey = edges(map.axes[1]);
        let (x0, x1) = (ex[0], ex[ex.len() - 1]);
        let (y0, y1) = (ey[0], ey[ey.len() - 1]);
        let mut chart = ChartBuilder::on(&plot)
            .caption(&map.title, ("sans-serif", 14))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(map.labels[0].as_str())
            .y_desc(map.labels[1].as_str())
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(|e| e.to_string())?;
        let mut rects = Vec::new();
        for (i, column) in map.cells.iter().enumerate() {
            for (j, cell) in column.iter().enumerate() {
                rects.push(Rectangle::new(
                    [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                    colour(cell, map.settle).filled(),
                ));
            }
        }
        chart.draw_series(rects).map_err(|e| e.to_string())?;
        if let Some(r) = map.region {
            let (lo, hi) = if r.attitude_axis == 0 {
                (x0, x1)
            } else {
                (y0, y1)
            };
            let style = ShapeStyle::from(&BLACK).stroke_width(2);
            for line in r.boundary(lo.max(0.0), hi, 400) {
                let clipped: Vec<(f64, f64)> = line
                    .into_iter()
                    .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
                    .collect();
                chart
                    .draw_series(LineSeries::new(clipped, style))
                    .map_err(|e| e.to_string())?;
            }
        }
        let font = ("sans-serif", 12).into_font();
        let entries = [
            (
                Cell::Converged {
                    settling_time: map.settle.0,
                },
                format!("settled at {:.2} s", map.settle.0),
            ),
            (
                Cell::Converged {
                    settling_time: map.settle.1,
                },
                format!("settled at {:.2} s", map.settle.1),
            ),
            (Cell::Diverged { stopped: false }, "not settled".to_string()),
            (
                Cell::Diverged { stopped: true },
                "diverged, stopped".to_string(),
            ),
            (Cell::Failed, "failed".to_string()),
        ];
        for (k, (cell, label)) in entries.iter().enumerate() {
            let y = 60 + 26 * k as i32;
            legend
                .draw(&Rectangle::new(
                    [(8, y), (26, y + 16)],
                    colour(cell, map.settle).filled(),
                ))
                .map_err(|e| e.to_string())?;
            legend
                .draw(&Text::new(label.as_str(), (32, y + 2), font.clone()))
                .map_err(|e| e.to_string())?;
        }
        if map.region.is_some() {
            let y = 60 + 26 * entries.len() as i32;
            legend
                .draw(&PathElement::new(
                    vec![(8, y + 8), (26, y + 8)],
                    ShapeStyle::from(&BLACK).stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
            legend
                .draw(&Text::new("proved domain", (32, y + 2), font.clone()))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::edges;

    #[test]
    fn cell_edges_lie_between_the_grid_values() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(edges(&[2.0]), vec![1.0, 3.0]);
    }
}
