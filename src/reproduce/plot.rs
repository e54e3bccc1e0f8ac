//! PNG line charts with plotters' bitmap backend.
//!
//! Text is rasterised by plotters' pure-Rust `ab_glyph` feature from a
//! TrueType file read at run time (DejaVu Sans, Debian's
//! `fonts-dejavu-core`, installed by scripts/setup-main.sh), so neither
//! fontconfig nor freetype is linked. `AFSMC_FONT` names another file.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

/// Registers the font under "sans-serif" once per process.
fn ensure_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let mut candidates: Vec<String> = Vec::new();
        if let Ok(p) = std::env::var("AFSMC_FONT") {
            candidates.push(p);
        }
        candidates.extend(FONT_CANDIDATES.iter().map(|s| s.to_string()));
        for c in &candidates {
            if let Ok(bytes) = std::fs::read(c) {
                // plotters keeps the font for the whole process: leak once.
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return Ok(());
                }
            }
        }
        Err(format!(
            "no TrueType font found for the plots (tried {}); install Debian's fonts-dejavu-core \
             (scripts/setup-main.sh does) or set AFSMC_FONT",
            candidates.join(", ")
        ))
    })
    .clone()
}

/// One curve: label and (x, y) samples.
pub struct Series<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: Vec<f64>,
}

/// A panel of a figure: title, y label, curves.
pub struct Panel<'a> {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 + 1e-9 * hi.abs().max(lo.abs()));
    (lo - pad, hi + pad)
}

/// A tick label with as many decimals as the axis span needs (and no
/// `3.5e-18` for a zero that rounding moved).
fn tick(v: f64, span: f64) -> String {
    let decimals = (2.0 - span.abs().max(1e-300).log10().floor()).clamp(0.0, 12.0) as usize;
    let v = if v.abs() < span * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// Draws `panels` stacked vertically into a PNG at `path`, sharing the x
/// label. Long series are thinned to about 4000 points per curve (the
/// bitmap has fewer pixels than that).
pub fn figure(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<(), String> {
    ensure_font()?;
    let h = 300 * panels.len() as u32 + 60;
    let root = BitMapBackend::new(path, (1000, h)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| err(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        let (x0, x1) = range(p.series.iter().flat_map(|s| s.x.iter().copied()));
        let (y0, y1) = range(p.series.iter().flat_map(|s| s.y.iter().copied()));
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 14))
            .y_label_formatter(&|v| tick(*v, y1 - y0))
            .draw()
            .map_err(|e| err(&e))?;
        for (k, s) in p.series.iter().enumerate() {
            let c = COLOURS[k % COLOURS.len()];
            let stride = (s.x.len() / 4000).max(1);
            let pts = s.x.iter().zip(&s.y).step_by(stride).map(|(&x, &y)| (x, y));
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One panel of a grid of small charts: title, x label and the samples
/// (for [`histograms`], `y` is empty and `x` is binned).
pub struct Small {
    pub title: String,
    pub x_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

fn small_grid(
    path: &Path,
    title: &str,
    panels: &[Small],
    mut draw: impl FnMut(
        &DrawingArea<BitMapBackend, plotters::coord::Shift>,
        &Small,
    ) -> Result<(), String>,
) -> Result<(), String> {
    ensure_font()?;
    let cols = 2usize;
    let rows = panels.len().div_ceil(cols).max(1);
    let root = BitMapBackend::new(path, (1000, 260 * rows as u32 + 50)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(&e))?;
    for (area, p) in root.split_evenly((rows, cols)).iter().zip(panels) {
        draw(area, p)?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Histograms of each panel's `x` (30 bins over its range), two panels a
/// row, into a PNG at `path`. Non-finite samples are left out.
pub fn histograms(path: &Path, title: &str, panels: &[Small]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    small_grid(path, title, panels, |area, p| {
        let xs: Vec<f64> = p.x.iter().copied().filter(|v| v.is_finite()).collect();
        let (x0, x1) = range(xs.iter().copied());
        let bins = 30usize;
        let w = (x1 - x0) / bins as f64;
        let mut counts = vec![0u32; bins];
        for v in &xs {
            let b = (((v - x0) / w) as usize).min(bins - 1);
            counts[b] += 1;
        }
        let top = f64::from(counts.iter().copied().max().unwrap_or(1).max(1)) * 1.05;
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, 0.0..top)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc("runs")
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, x1 - x0))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(|e| err(&e))?;
        let c = COLOURS[0];
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &n)| {
                let a = x0 + k as f64 * w;
                Rectangle::new([(a, 0.0), (a + w, f64::from(n))], c.mix(0.7).filled())
            }))
            .map_err(|e| err(&e))?;
        Ok(())
    })
}

/// Scatter plots of `y` against `x`, two panels a row, into a PNG at `path`.
pub fn scatters(path: &Path, title: &str, panels: &[Small]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    small_grid(path, title, panels, |area, p| {
        let pts: Vec<(f64, f64)> =
            p.x.iter()
                .zip(&p.y)
                .map(|(&x, &y)| (x, y))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
        let (x0, x1) = range(pts.iter().map(|p| p.0));
        let (y0, y1) = range(pts.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .label_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, x1 - x0))
            .y_label_formatter(&|v| tick(*v, y1 - y0))
            .draw()
            .map_err(|e| err(&e))?;
        let c = COLOURS[1];
        chart
            .draw_series(pts.iter().map(|&pt| Circle::new(pt, 2, c.filled())))
            .map_err(|e| err(&e))?;
        Ok(())
    })
}
