//! Figures (PNG and SVG) of the analysis results, in the layout of the thesis' figures III-1 to III-11: curves
//! against cycle number or height (several runs on one plot, linear or log axes), histograms and colour maps of
//! local Φ. Text is drawn with the bundled DejaVu Sans through plotters' `ab_glyph` backend, so no system font
//! library is needed (licence: `assets/fonts/LICENSE-DejaVu.txt`). No LAMMPS counterpart.

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled file is a valid TrueType font; a failure here would only leave text undrawn.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct PlotError {
    pub path: PathBuf,
    pub message: String,
}

fn perr(path: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError { path: path.to_path_buf(), message: e.to_string() }
}

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Curves on shared axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineFigure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    /// Draw markers on the points as well as lines.
    pub markers: bool,
    pub series: Vec<Series>,
    /// Corner of the legend box (upper right unless the data lives there).
    pub legend: LegendAt,
    /// The x values are whole numbers (cycles, snapshots): label only whole numbers, so that two snapshots are
    /// not ticked at 0.1, 0.2, ...
    pub whole_x: bool,
}

/// One number of decimals for a whole linear axis from `lo` to `hi` (about ten ticks), so its labels do not mix
/// "0.6" with "0.65".
fn axis_decimals(lo: f64, hi: f64) -> usize {
    let step = (hi - lo) / 10.0;
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (-step.log10().floor()).clamp(0.0, 12.0) as usize
}

/// The label of a tick at `v`: with `decimals` decimals, or on a whole-number axis the whole numbers only (the
/// ticks between them unlabelled).
fn tick_label(v: f64, decimals: usize, whole: bool) -> String {
    if whole {
        if (v - v.round()).abs() > 1e-9 * v.abs().max(1.0) {
            return String::new();
        }
        // + 0.0 turns -0 into 0.
        return format!("{:.0}", v.round() + 0.0);
    }
    format!("{:.*}", decimals, v)
}

/// Where a figure's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendAt {
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
}

/// Colours in the order the thesis' figures use them (blue, red, green, mauve, coral, ...).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 90, 200),
    RGBColor(210, 30, 30),
    RGBColor(30, 150, 50),
    RGBColor(150, 60, 170),
    RGBColor(255, 127, 80),
    RGBColor(0, 0, 0),
    RGBColor(0, 160, 170),
    RGBColor(140, 100, 40),
];

const SIZE: (u32, u32) = (900, 650);

/// Draws to `path`: SVG if it ends in `.svg`, otherwise PNG.
fn with_backend(
    path: &Path,
    draw: impl Fn(DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
    draw_svg: impl Fn(DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
) -> Result<(), PlotError> {
    register_font();
    let svg = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if svg {
        let root = SVGBackend::new(path, SIZE).into_drawing_area();
        draw_svg(root.clone()).map_err(|e| perr(path, e))?;
        root.present().map_err(|e| perr(path, e))
    } else {
        let root = BitMapBackend::new(path, SIZE).into_drawing_area();
        draw(root.clone()).map_err(|e| perr(path, e))?;
        root.present().map_err(|e| perr(path, e))
    }
}

fn finite_range(v: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite() && (!log || *x > 0.0)) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo > hi {
        return None;
    }
    if log {
        Some((lo / 1.2, hi * 1.2))
    } else if hi == lo {
        Some((lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0)))
    } else {
        let pad = 0.04 * (hi - lo);
        Some((lo - pad, hi + pad))
    }
}

/// Draws a [`LineFigure`].
pub fn draw_lines(fig: &LineFigure, path: &Path) -> Result<(), PlotError> {
    let xs = fig.series.iter().flat_map(|s| s.x.iter().copied());
    let ys = fig.series.iter().flat_map(|s| s.y.iter().copied());
    let (x0, x1) = finite_range(xs, fig.log_x).ok_or_else(|| perr(path, "no finite x values to plot"))?;
    let (y0, y1) = finite_range(ys, fig.log_y).ok_or_else(|| perr(path, "no finite y values to plot"))?;
    let labels = Labels { x: (!fig.log_x).then(|| axis_decimals(x0, x1)), y: (!fig.log_y).then(|| axis_decimals(y0, y1)) };
    macro_rules! go {
        ($root:expr) => {
            match (fig.log_x, fig.log_y) {
                (false, false) => lines_on($root, fig, &labels, x0..x1, y0..y1),
                (true, false) => lines_on($root, fig, &labels, (x0..x1).log_scale(), y0..y1),
                (false, true) => lines_on($root, fig, &labels, x0..x1, (y0..y1).log_scale()),
                (true, true) => lines_on($root, fig, &labels, (x0..x1).log_scale(), (y0..y1).log_scale()),
            }
        };
    }
    with_backend(path, |r| go!(r), |r| go!(r))
}

/// The decimals of each linear axis's labels (`None`: a log axis, labelled by plotters).
struct Labels {
    x: Option<usize>,
    y: Option<usize>,
}

fn lines_on<DB: DrawingBackend, X, Y>(root: DrawingArea<DB, Shift>, fig: &LineFigure, labels: &Labels, xr: X, yr: Y) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(&fig.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .build_cartesian_2d(xr, yr)
        .map_err(e)?;
    let xf = |v: &f64| match labels.x {
        Some(d) => tick_label(*v, d, fig.whole_x),
        None => format!("{v}"),
    };
    let yf = |v: &f64| match labels.y {
        Some(d) => tick_label(*v, d, false),
        None => format!("{v}"),
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235));
    if labels.x.is_some() {
        mesh.x_label_formatter(&xf);
    }
    if labels.y.is_some() {
        mesh.y_label_formatter(&yf);
    }
    mesh.draw().map_err(e)?;
    for (k, s) in fig.series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s
            .x
            .iter()
            .zip(&s.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!fig.log_x || **x > 0.0) && (!fig.log_y || **y > 0.0))
            .map(|(x, y)| (*x, *y))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
            .map_err(e)?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        if fig.markers {
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled()))).map_err(e)?;
        }
    }
    if fig.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .position(match fig.legend {
                LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
                LegendAt::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
            })
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

/// Histograms of several samples on shared bins, drawn as step outlines (normalised to probability density).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HistogramFigure {
    pub title: String,
    pub x_label: String,
    pub bins: usize,
    /// Bin range; default the samples' range.
    pub range: Option<(f64, f64)>,
    pub samples: Vec<(String, Vec<f64>)>,
}

/// Bin counts normalised to a probability density over `[lo, hi)` in `bins` bins.
pub fn density(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let mut h = vec![0.0; bins];
    let w = (hi - lo) / bins as f64;
    let mut n = 0usize;
    for &v in values.iter().filter(|v| v.is_finite()) {
        n += 1;
        let k = ((v - lo) / w).floor();
        if k >= 0.0 && (k as usize) < bins {
            h[k as usize] += 1.0;
        } else if v == hi {
            h[bins - 1] += 1.0;
        }
    }
    let norm = if n > 0 { 1.0 / (n as f64 * w) } else { 0.0 };
    h.iter().map(|c| c * norm).collect()
}

pub fn draw_histogram(fig: &HistogramFigure, path: &Path) -> Result<(), PlotError> {
    let bins = fig.bins.max(1);
    let (lo, hi) = match fig.range {
        Some(r) => r,
        None => {
            let all = fig.samples.iter().flat_map(|s| s.1.iter().copied());
            let (a, b) = finite_range(all, false).ok_or_else(|| perr(path, "no finite values to histogram"))?;
            (a, b)
        }
    };
    let w = (hi - lo) / bins as f64;
    let series: Vec<Series> = fig
        .samples
        .iter()
        .map(|(label, v)| {
            let d = density(v, lo, hi, bins);
            let (mut x, mut y) = (vec![lo], vec![0.0]);
            for (k, h) in d.iter().enumerate() {
                x.extend([lo + k as f64 * w, lo + (k + 1) as f64 * w]);
                y.extend([*h, *h]);
            }
            x.push(hi);
            y.push(0.0);
            Series { label: label.clone(), x, y }
        })
        .collect();
    let lf = LineFigure {
        title: fig.title.clone(),
        x_label: fig.x_label.clone(),
        y_label: "probability density".into(),
        series,
        ..Default::default()
    };
    draw_lines(&lf, path)
}

/// A colour map of a field on a regular grid (for example local Φ averaged in (x, z) cells).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MapFigure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub nx: usize,
    pub ny: usize,
    /// Row-major from the bottom row, `values[j * nx + i]`; NaN for empty cells (drawn white).
    pub values: Vec<f64>,
    /// Colour scale; default the values' range.
    pub scale: Option<(f64, f64)>,
}

/// Blue -> white -> red scale for t in [0, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64, s: f64| (a + (b - a) * s).round() as u8;
    if t < 0.5 {
        let s = t / 0.5;
        RGBColor(lerp(40.0, 245.0, s), lerp(70.0, 245.0, s), lerp(180.0, 245.0, s))
    } else {
        let s = (t - 0.5) / 0.5;
        RGBColor(lerp(245.0, 190.0, s), lerp(245.0, 30.0, s), lerp(245.0, 30.0, s))
    }
}

pub fn draw_map(fig: &MapFigure, path: &Path) -> Result<(), PlotError> {
    if fig.nx == 0 || fig.ny == 0 || fig.values.len() != fig.nx * fig.ny {
        return Err(perr(path, "map grid and values do not match"));
    }
    let (v0, v1) = match fig.scale {
        Some(s) => s,
        None => finite_range(fig.values.iter().copied(), false).ok_or_else(|| perr(path, "no finite values to map"))?,
    };
    macro_rules! go {
        ($root:expr) => {
            map_on($root, fig, v0, v1)
        };
    }
    with_backend(path, |r| go!(r), |r| go!(r))
}

fn map_on<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &MapFigure, v0: f64, v1: f64) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (main, bar) = root.split_horizontally(SIZE.0 - 130);
    let mut chart = ChartBuilder::on(&main)
        .caption(&fig.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(65)
        .build_cartesian_2d(fig.x.0..fig.x.1, fig.y.0..fig.y.1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(e)?;
    let (dx, dy) = ((fig.x.1 - fig.x.0) / fig.nx as f64, (fig.y.1 - fig.y.0) / fig.ny as f64);
    let span = if v1 > v0 { v1 - v0 } else { 1.0 };
    chart
        .draw_series((0..fig.ny).flat_map(|j| (0..fig.nx).map(move |i| (i, j))).filter_map(|(i, j)| {
            let v = fig.values[j * fig.nx + i];
            v.is_finite().then(|| {
                let (x, y) = (fig.x.0 + i as f64 * dx, fig.y.0 + j as f64 * dy);
                Rectangle::new([(x, y), (x + dx, y + dy)], diverging((v - v0) / span).filled())
            })
        }))
        .map_err(e)?;
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(45)
        .margin_bottom(65)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, v0..v0 + span)
        .map_err(e)?;
    cb.configure_mesh().disable_mesh().disable_x_axis().label_style(("sans-serif", 14)).draw().map_err(e)?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let (a, b) = (v0 + span * k as f64 / steps as f64, v0 + span * (k + 1) as f64 / steps as f64);
        Rectangle::new([(0.0, a), (1.0, b)], diverging(k as f64 / (steps - 1) as f64).filled())
    }))
    .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_share_their_decimals_and_whole_axes_label_whole_numbers() {
        let d = axis_decimals(0.6, 0.7);
        assert_eq!((tick_label(0.6, d, false), tick_label(0.65, d, false)), ("0.60".to_string(), "0.65".to_string()));
        assert_eq!(axis_decimals(-0.04, 1.04), 1);
        // Two snapshots, 0 and 1: only they are labelled.
        assert_eq!(tick_label(0.1, 1, true), "");
        assert_eq!(tick_label(1.0, 1, true), "1");
        assert_eq!(tick_label(-0.0, 1, true), "0");
        assert_eq!(axis_decimals(0.0, 2000.0), 0);
    }

    #[test]
    fn density_integrates_to_one() {
        let v: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.618).fract()).collect();
        let d = density(&v, 0.0, 1.0, 20);
        let total: f64 = d.iter().sum::<f64>() * 0.05;
        assert!((total - 1.0).abs() < 1e-12);
    }

    #[test]
    fn draws_png_and_svg_with_the_bundled_font() {
        let dir = tempfile::tempdir().unwrap();
        let fig = LineFigure {
            title: "Φ(z)".into(),
            x_label: "z/d".into(),
            y_label: "Φ".into(),
            log_x: true,
            series: vec![Series { label: "initial".into(), x: vec![1.0, 10.0, 100.0], y: vec![0.6, 0.62, 0.64] }],
            ..Default::default()
        };
        let png = dir.path().join("a.png");
        let svg = dir.path().join("a.svg");
        draw_lines(&fig, &png).unwrap();
        draw_lines(&fig, &svg).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg") && text.contains("initial"));
    }
}
