//! What a plot shows, independent of how it is drawn: figures of stacked panels, each
//! with named series of (t, y) points.

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// Actual values.
    Solid,
    /// Desired / commanded values (the thesis draws them dotted).
    Dashed,
}

/// One line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (t, y); non-finite y break the line.
    pub points: Vec<(f64, f64)>,
    /// Solid or dashed.
    pub stroke: Stroke,
    /// Index into the palette.
    pub color: usize,
}

/// One set of axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Caption above the axes.
    pub title: String,
    /// y-axis description with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// One SVG file.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name (`psi.svg`, …).
    pub file: String,
    /// What it shows, with the thesis panel it corresponds to.
    pub title: String,
    /// Panels stacked top to bottom.
    pub panels: Vec<Panel>,
}

impl Series {
    /// A series from times and values.
    pub fn new(
        label: impl Into<String>,
        t: &[f64],
        y: &[f64],
        stroke: Stroke,
        color: usize,
    ) -> Self {
        Self {
            label: label.into(),
            points: t.iter().copied().zip(y.iter().copied()).collect(),
            stroke,
            color,
        }
    }

    /// True when no value is finite (nothing to draw).
    pub fn is_empty(&self) -> bool {
        !self.points.iter().any(|(_, y)| y.is_finite())
    }
}

impl Panel {
    /// A panel with `series`, dropping those with nothing to draw.
    pub fn new(
        title: impl Into<String>,
        y_label: impl Into<String>,
        series: impl IntoIterator<Item = Series>,
    ) -> Self {
        Self {
            title: title.into(),
            y_label: y_label.into(),
            series: series.into_iter().filter(|s| !s.is_empty()).collect(),
        }
    }
}

impl Figure {
    /// A figure of the `panels` that have something to draw, or none when no panel has:
    /// a run without a figure's columns (an open loop has no `control.csv`) has no file
    /// for it rather than empty axes.
    pub fn new(
        file: impl Into<String>,
        title: impl Into<String>,
        panels: impl IntoIterator<Item = Panel>,
    ) -> Option<Self> {
        let panels: Vec<Panel> = panels
            .into_iter()
            .filter(|p| !p.series.is_empty())
            .collect();
        (!panels.is_empty()).then(|| Self {
            file: file.into(),
            title: title.into(),
            panels,
        })
    }
}
