//! PNG figures (the validation report, `sphdem plot`, the colour bars of
//! `sphdem render`): plotters' bitmap backend with the
//! DejaVu Sans font embedded in the binary (assets/fonts, Bitstream Vera
//! licence), so text renders without system fonts.

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
pub(crate) const FAMILY: &str = "sans-serif";

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    Points,
    /// Larger open squares: experimental or tabulated reference points.
    Squares,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub style: Style,
    /// Index into the palette (0 is black, for references).
    pub color: usize,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        style: Style,
        color: usize,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            style,
            color,
            points,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Legend {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}

#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub legend: Legend,
    /// Axis ranges; `None` fits the data with a 5 % margin.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// A second panel drawn under this one, in the same PNG.
    pub below: Option<Box<Figure>>,
}

impl Figure {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            legend: Legend::UpperLeft,
            x_range: None,
            y_range: None,
            below: None,
        }
    }
}

impl Figure {
    /// Amplitude spectra (Hz, amplitude), one line each, with a dashed
    /// black vertical line at each marked frequency (label, Hz) as tall as
    /// the highest amplitude: the sloshing modes under a cavity's spectrum.
    pub fn spectra(
        title: impl Into<String>,
        y_label: impl Into<String>,
        spectra: Vec<(String, Vec<(f64, f64)>)>,
        marks: &[(String, f64)],
    ) -> Self {
        let mut fig = Figure::new(title, "frequency (Hz)", y_label);
        fig.legend = Legend::UpperRight;
        let top = spectra
            .iter()
            .flat_map(|s| s.1.iter().map(|p| p.1))
            .fold(0.0, f64::max);
        for (label, f) in marks {
            fig.series.push(Series::new(
                label.clone(),
                Style::Dashed,
                0,
                vec![(*f, 0.0), (*f, top)],
            ));
        }
        for (k, (label, points)) in spectra.into_iter().enumerate() {
            fig.series
                .push(Series::new(label, Style::Line, k + 1, points));
        }
        fig
    }
}

const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

pub(crate) fn register() -> Result<(), String> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        result = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font cannot be read".to_string());
    });
    result
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// Draws `fig` into a 960 x 640 PNG at `path`, or 960 x 600 per panel
/// with panels below it (each `below` of the one above).
pub fn render(fig: &Figure, path: &Path) -> Result<(), String> {
    register()?;
    let e = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let panels: Vec<&Figure> = std::iter::successors(Some(fig), |f| f.below.as_deref()).collect();
    let height = if panels.len() == 1 {
        640
    } else {
        600 * panels.len() as u32
    };
    let root = BitMapBackend::new(path, (960, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    for (panel, area) in panels.iter().zip(root.split_evenly((panels.len(), 1))) {
        draw(panel, &area, path)?;
    }
    root.present().map_err(|x| e(&x))?;
    Ok(())
}

fn draw(
    fig: &Figure,
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    path: &Path,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let all = || {
        fig.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(finite)
    };
    let (x0, x1) = fig.x_range.unwrap_or_else(|| range(all().map(|p| p.0)));
    let (y0, y1) = fig.y_range.unwrap_or_else(|| range(all().map(|p| p.1)));
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, (FAMILY, 26))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(95)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(&fig.x_label)
        .y_desc(&fig.y_label)
        .label_style((FAMILY, 17))
        .axis_desc_style((FAMILY, 20))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|x| e(&x))?;
    for s in &fig.series {
        let c = color(s.color);
        let pts: Vec<(f64, f64)> = s.points.iter().filter(finite).cloned().collect();
        match s.style {
            Style::Line => {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(|x| e(&x))?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))
                    });
            }
            Style::Dashed => {
                chart
                    .draw_series(DashedLineSeries::new(pts, 8, 6, c.stroke_width(2)))
                    .map_err(|x| e(&x))?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 10, y)], c.stroke_width(2))
                    });
            }
            Style::Points => {
                chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, c.filled())))
                    .map_err(|x| e(&x))?
                    .label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + 12, y), 4, c.filled()));
            }
            Style::Squares => {
                chart
                    .draw_series(pts.into_iter().map(|p| {
                        EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], c.stroke_width(2))
                    }))
                    .map_err(|x| e(&x))?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x + 7, y - 5), (x + 17, y + 5)], c.stroke_width(2))
                    });
            }
        }
    }
    let position = match fig.legend {
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
    };
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FAMILY, 17))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;
    Ok(())
}
