//! How the cost of one 1 ms analytic step grows with the system (issue 13 item 4;
//! docs/performance.md, "Scaling"): the Ch. 3 vehicle with 1 … 200 links and the Ch. 4
//! box carried by 1 … 16 vehicles on five-link cables, each with point masses (the
//! thesis' model: tension solves) and with the engine's link inertia (the
//! cross-validation reference: joint-force solves). Wall time, the fastest of several
//! repetitions of a fixed number of steps from the same state, all in one run, so the
//! figures are comparable with each other; a least-squares line per series says how far
//! from linear the cost is.
//!
//! `cargo bench -p slung-analytic --bench scaling` prints the table;
//! `… -- --out DIR` also writes DIR/scaling.csv and DIR/scaling.svg (cargo runs a bench
//! in its package's directory: give DIR as an absolute path).

mod models;

use std::path::PathBuf;
use std::time::Instant;

use models::{assembly_plant, hover, vehicle_plant, ENGINE_LINK_INERTIA};
use plotters::prelude::*;
use slung_analytic::assembly::AssemblySolver;
use slung_analytic::Solver;
use slung_plant::{Input, Plant};

/// Repetitions of each measurement; the fastest counts.
const REPEATS: usize = 9;
/// Simulated time per repetition, s (at least 50 steps).
const SPAN: f64 = 2.0;

/// One measured point: the system size and µs per 1 ms step.
#[derive(Clone, Copy, Debug)]
struct Point {
    size: usize,
    micros: f64,
}

/// µs per step of `plant` under `inputs`: the fastest of [`REPEATS`] runs of `steps`
/// steps, each from a fresh copy.
fn time<P: Plant + Clone>(plant: &P, inputs: &[Input], steps: usize) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..REPEATS {
        let mut p = plant.clone();
        let t = Instant::now();
        for _ in 0..steps {
            p.step(inputs, 1e-3).expect("step");
        }
        best = best.min(t.elapsed().as_secs_f64() / steps as f64);
    }
    best * 1e6
}

/// A least-squares line a + b·size through `points`, and the largest relative distance
/// of a point from it.
fn fit(points: &[Point]) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.size as f64, y + p.micros));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        let dx = p.size as f64 - mx;
        (a + dx * (p.micros - my), b + dx * dx)
    });
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let worst = points
        .iter()
        .map(|p| ((intercept + slope * p.size as f64) - p.micros).abs() / p.micros)
        .fold(0.0, f64::max);
    (intercept, slope, worst)
}

struct Series {
    label: &'static str,
    points: Vec<Point>,
}

fn vehicle_series(label: &'static str, inertia: f64) -> Series {
    let sizes = [1usize, 2, 5, 10, 20, 50, 100, 150, 200];
    let points = sizes
        .iter()
        .map(|&n| {
            let p = vehicle_plant(n, inertia, Solver::Recursive);
            let steps = ((SPAN / 1e-3) as usize).max(50);
            Point {
                size: n,
                micros: time(&p, &[hover(n)], steps),
            }
        })
        .collect();
    Series { label, points }
}

fn assembly_series(label: &'static str, inertia: f64) -> Series {
    let sizes = [1usize, 2, 4, 6, 8, 12, 16];
    let points = sizes
        .iter()
        .map(|&n| {
            let (p, u) = assembly_plant(n, 5, inertia, AssemblySolver::Structured);
            let steps = ((SPAN / 1e-3) as usize).max(50);
            Point {
                size: n,
                micros: time(&p, &u, steps),
            }
        })
        .collect();
    Series { label, points }
}

fn panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    series: &[Series],
) -> Result<(), Box<dyn std::error::Error>> {
    let x_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.size))
        .max()
        .unwrap_or(1) as f64;
    let y_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.micros))
        .fold(0.0, f64::max)
        * 1.08;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 15))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..x_max * 1.03, 0.0..y_max)?;
    chart
        .configure_mesh()
        .max_light_lines(1)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .x_desc(x_label)
        .y_desc("µs per 1 ms step")
        .label_style(("sans-serif", 11))
        .draw()?;
    let colours = [RGBColor(31, 119, 180), RGBColor(214, 39, 40)];
    for (s, colour) in series.iter().zip(colours) {
        let (a, b, worst) = fit(&s.points);
        let line_style = ShapeStyle::from(&colour.mix(0.5)).stroke_width(1);
        chart.draw_series(LineSeries::new(
            [(0.0, a), (x_max, a + b * x_max)],
            line_style,
        ))?;
        chart
            .draw_series(
                s.points
                    .iter()
                    .map(|p| Circle::new((p.size as f64, p.micros), 4, colour.filled())),
            )?
            .label(format!(
                "{}: {:.2} + {:.3}·n µs (within {:.0} %)",
                s.label,
                a,
                b,
                100.0 * worst
            ))
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 11))
        .draw()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    let vehicles = [
        vehicle_series("point masses", 0.0),
        vehicle_series("link inertia 1e-7 kg m²", ENGINE_LINK_INERTIA),
    ];
    let assemblies = [
        assembly_series("point masses", 0.0),
        assembly_series("link inertia 1e-7 kg m²", ENGINE_LINK_INERTIA),
    ];
    let mut csv = String::from("system,model,size,us_per_step\n");
    for (system, group) in [
        ("ch3_links", &vehicles),
        ("ch4_vehicles_x5_links", &assemblies),
    ] {
        for s in group.iter() {
            let (a, b, worst) = fit(&s.points);
            println!(
                "{system:<24} {:<26} fit {a:.3} + {b:.4}·n µs, largest deviation {:.1} %",
                s.label,
                100.0 * worst
            );
            for p in &s.points {
                println!(
                    "    n = {:>3}: {:>9.3} µs/step ({:>7.0}× real time)",
                    p.size,
                    p.micros,
                    1e3 / p.micros
                );
                csv.push_str(&format!(
                    "{system},{},{},{:.4}\n",
                    s.label, p.size, p.micros
                ));
            }
        }
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join("scaling.csv"), &csv)?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, (1100, 430)).into_drawing_area();
            root.fill(&WHITE)?;
            let (left, right) = root.split_horizontally(550);
            panel(
                &left,
                "Ch. 3 vehicle: a cable of n links",
                "links n",
                &vehicles,
            )?;
            panel(
                &right,
                "Ch. 4 box: n vehicles on five-link cables",
                "vehicles n",
                &assemblies,
            )?;
            root.present()?;
        }
        std::fs::write(dir.join("scaling.svg"), text)?;
        println!("wrote {}", dir.join("scaling.svg").display());
    }
    Ok(())
}
