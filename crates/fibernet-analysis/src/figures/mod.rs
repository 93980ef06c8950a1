//! Figures with plotters, as PNG and SVG, named after the paper's figures.
//!
//! A figure is a value ([`Figure`]): its name and a [`Chart`] that owns the
//! data it shows and draws itself on any plotters backend, so PNG and SVG
//! come from one description ([`render`]). The paper's figures are built
//! from a file's analysis in [`paper`].
//!
//! Text uses DejaVu Sans embedded in the binary (registered once), so figures
//! render on machines without fonts or fontconfig (plotters' `ttf` feature
//! would link fontconfig and freetype).

pub mod calibration;
pub mod curves;
pub mod dots;
pub mod heatmap;
pub mod layout;
pub mod paper;
pub mod raster;
pub mod rheology;
pub mod scale;
pub mod strain_map;
pub mod study;
pub mod twin;

pub use plotters::style::RGBColor;

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::AnalysisError;

/// Font family name used by all figures.
pub const FONT: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Register the embedded font (idempotent).
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).ok();
        plotters::style::register_font(FONT, FontStyle::Bold, FONT_BYTES).ok();
    });
}

/// The design canvas every figure is laid out on, in design pixels.
pub const SIZE: (u32, u32) = (800, 600);

/// Output pixels per design pixel: PNG and SVG are `SCALE * SIZE`
/// (2400 x 1800 px: 180 mm wide at 339 dpi).
pub const SCALE: f64 = 3.0;

/// The output size of every figure in pixels.
pub fn output_size() -> (u32, u32) {
    (
        (SIZE.0 as f64 * SCALE).round() as u32,
        (SIZE.1 as f64 * SCALE).round() as u32,
    )
}

/// The smallest font size in design pixels. 7 pt at 180 mm width is
/// 7 / 72 in / (180 / 25.4 in) = 1.37 % of the width: 11.0 design pixels
/// of em. A plotters font size is the glyph box, 1.24 em (the SVG backend
/// writes `font-size` = size / 1.24), so 13.6; 14 is 7.2 pt.
pub const MIN_FONT: u32 = 14;

/// Why a backend could not draw: its own error, kept as the cause of
/// [`AnalysisError::Figure`].
pub type DrawError = Box<dyn std::error::Error + Send + Sync>;

/// A backend's drawing error as a [`DrawError`].
pub fn err<E: std::error::Error + Send + Sync + 'static>(e: E) -> DrawError {
    Box::new(e)
}

/// Check that `path` can be written before a backend draws into it (the
/// backends' own I/O errors read as debug text).
fn writable(path: &Path) -> Result<(), AnalysisError> {
    std::fs::File::create(path)
        .map(|_| ())
        .map_err(|cause| AnalysisError::Io {
            path: path.display().to_string(),
            cause,
        })
}

/// What a figure draws.
#[derive(Debug, Clone)]
pub enum Chart {
    /// Line plots.
    Curves(curves::Plot),
    /// A heat map over two categorical axes.
    Heatmap(heatmap::Heatmap),
    /// A raster map of a field.
    Raster(raster::RasterMap),
    /// A fiber strain map.
    Strain(strain_map::StrainMap),
    /// A dot plot over categories.
    Dots(dots::Dots),
}

/// A figure: its file name (without extension) and what it draws.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File name without extension.
    pub name: String,
    /// The chart.
    pub chart: Chart,
}

impl Figure {
    /// Draw the figure on any backend.
    pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawError> {
        match &self.chart {
            Chart::Curves(p) => curves::draw(area, p),
            Chart::Heatmap(h) => heatmap::draw(area, h),
            Chart::Raster(r) => raster::draw(area, r),
            Chart::Strain(m) => strain_map::draw(area, m),
            Chart::Dots(d) => dots::draw(area, d),
        }
    }
}

/// Write `<dir>/<name>.png` and `.svg` of `figure`.
pub fn render(dir: &Path, figure: &Figure) -> Result<Vec<PathBuf>, AnalysisError> {
    register_font();
    let name = &figure.name;
    let fail = |cause: DrawError| AnalysisError::Figure {
        name: name.to_string(),
        cause,
    };
    let p = dir.join(format!("{name}.png"));
    let s = dir.join(format!("{name}.svg"));
    writable(&p)?;
    writable(&s)?;
    {
        let root =
            scale::Scaled::new(BitMapBackend::new(&p, output_size()), SCALE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(err(e)))?;
        figure.draw(&root).map_err(fail)?;
        root.present().map_err(|e| fail(err(e)))?;
    }
    {
        let root =
            scale::Scaled::new(SVGBackend::new(&s, output_size()), SCALE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(err(e)))?;
        figure.draw(&root).map_err(fail)?;
        root.present().map_err(|e| fail(err(e)))?;
    }
    Ok(vec![p, s])
}

/// A colour map from blue (0) through white to red (1).
pub fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    if t < 0.5 {
        let u = t / 0.5;
        RGBColor((255.0 * u) as u8, (255.0 * u) as u8, 255)
    } else {
        let u = (t - 0.5) / 0.5;
        RGBColor(255, (255.0 * (1.0 - u)) as u8, (255.0 * (1.0 - u)) as u8)
    }
}

/// The viridis colour map at `t` in [0, 1].
pub fn viridis(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
    ViridisRGB.get_color(t.clamp(0.0, 1.0) as f32)
}

/// Points of the outline of a cell (121 points, closed).
pub fn ellipse_outline(c: &fibernet_core::geometry::Ellipse) -> Vec<(f64, f64)> {
    let (s, co) = c.angle.sin_cos();
    (0..=120)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 120.0;
            let (x, y) = (c.a * t.cos(), c.b * t.sin());
            (c.centre[0] + co * x - s * y, c.centre[1] + s * x + co * y)
        })
        .collect()
}
