//! Raster maps (SED maps, Figure 3 g-i; displacement maps, Figure 7):
//! pixel values on a log or linear viridis scale with a colour bar over the
//! values shown (or a range shared with the maps it is compared with),
//! pixels without data left white (zero is a colour), an optional threshold
//! drawn as a contour over the field (the field stays visible), the cells'
//! reference outlines on top; equal scales on both axes.

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{
    colour_bar, equal_aspect, legend, Mark, MAP_MARGIN, MAP_X_LABELS, MAP_Y_LABELS,
};
use super::{ellipse_outline, err, viridis, FONT};
use crate::sed::Raster;
use fibernet_core::geometry::Ellipse;

/// What a raster map shows.
#[derive(Debug, Clone)]
pub struct RasterMap {
    /// Title.
    pub title: String,
    /// The pixels (NaN: no data).
    pub raster: Raster,
    /// Colour scale on log10 of the values (zeros take the bottom colour;
    /// only no data is left white).
    pub log: bool,
    /// Colour bar description.
    pub bar_desc: String,
    /// Cells to outline.
    pub cells: Vec<Ellipse>,
    /// Draw the contour of the pixels at or above this value (e.g. |u| = 1 um), if set.
    pub threshold: Option<f64>,
    /// Legend text of the contour.
    pub threshold_label: String,
    /// A fixed colour range (in the scale drawn), so that maps side by side
    /// share one scale; `None`: the range of the values shown.
    pub range: Option<(f64, f64)>,
    /// What a blank pixel means, in the legend (`None`: no entry).
    pub empty_label: Option<String>,
}

/// Contour colour.
const CONTOUR: RGBColor = RGBColor(230, 20, 20);

impl RasterMap {
    fn scaled(&self, v: f64) -> f64 {
        if self.log {
            if v > 0.0 {
                v.log10()
            } else if v.is_nan() {
                f64::NAN
            } else {
                // Zero: drawn at the bottom colour (data, never blank).
                f64::NEG_INFINITY
            }
        } else {
            v
        }
    }

    /// The colour range (in the scale drawn: log10 for log maps) of the
    /// values shown: their minimum and maximum, at most five decades below
    /// the maximum on a log scale.
    pub fn colour_range(&self) -> (f64, f64) {
        if let Some(r) = self.range {
            return r;
        }
        let (lo, hi) = super::layout::value_range(
            self.raster.values.iter().map(|&v| self.scaled(v)),
            f64::NEG_INFINITY,
        );
        if self.log {
            (lo.max(hi - 5.0), hi)
        } else {
            (lo, hi)
        }
    }
}

impl RasterMap {
    /// The colour of a pixel of value `v`, `None` (blank, white) only
    /// without data: a zero on a log scale takes the bottom colour.
    pub fn pixel_colour(&self, v: f64) -> Option<RGBColor> {
        let (lo, hi) = self.colour_range();
        let t = self.scaled(v);
        (!t.is_nan()).then(|| viridis(((t - lo) / (hi - lo)).clamp(0.0, 1.0)))
    }
}

/// Draw a raster map into `area`.
pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    m: &RasterMap,
) -> Result<(), DrawError> {
    let r = &m.raster;
    let (lo, hi) = m.colour_range();
    let body = super::layout::titled(area, &m.title)?;
    let (w, _) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally((w as f64 * 0.8) as u32);
    let (x0, y0) = (r.origin[0], r.origin[1]);
    let (x1, y1) = (x0 + r.nx as f64 * r.pixel, y0 + r.ny as f64 * r.pixel);
    let plot = equal_aspect(
        &main,
        (x0, x1),
        (y0, y1),
        MAP_X_LABELS,
        MAP_Y_LABELS,
        MAP_MARGIN,
    );
    let mut chart = ChartBuilder::on(&plot)
        .margin(MAP_MARGIN)
        .x_label_area_size(MAP_X_LABELS)
        .y_label_area_size(MAP_Y_LABELS)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (um)")
        .y_desc("y (um)")
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| super::curves::tick(*v))
        .y_label_formatter(&|v| super::curves::tick(*v))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(err)?;
    let px = r.pixel;
    let at = |i: usize, j: usize| r.values[j * r.nx + i];
    chart
        .draw_series(
            (0..r.ny)
                .flat_map(|j| (0..r.nx).map(move |i| (i, j)))
                .filter_map(|(i, j)| {
                    let c = m.pixel_colour(at(i, j))?;
                    let (xa, ya) = (x0 + i as f64 * px, y0 + j as f64 * px);
                    Some(Rectangle::new([(xa, ya), (xa + px, ya + px)], c.filled()))
                }),
        )
        .map_err(err)?;
    if let Some(th) = m.threshold {
        // Pixel edges between a pixel at or above the threshold and one with
        // data below it (pixels without data carry no boundary).
        let value = |i: i64, j: i64| {
            if i >= 0 && j >= 0 && (i as usize) < r.nx && (j as usize) < r.ny {
                at(i as usize, j as usize)
            } else {
                f64::NAN
            }
        };
        let above = |i: i64, j: i64| value(i, j) >= th;
        let below = |i: i64, j: i64| value(i, j) < th;
        let mut edges = Vec::new();
        for j in 0..r.ny as i64 {
            for i in 0..r.nx as i64 {
                if !above(i, j) {
                    continue;
                }
                let (xa, ya) = (x0 + i as f64 * px, y0 + j as f64 * px);
                let (xb, yb) = (xa + px, ya + px);
                if below(i - 1, j) {
                    edges.push([(xa, ya), (xa, yb)]);
                }
                if below(i + 1, j) {
                    edges.push([(xb, ya), (xb, yb)]);
                }
                if below(i, j - 1) {
                    edges.push([(xa, ya), (xb, ya)]);
                }
                if below(i, j + 1) {
                    edges.push([(xa, yb), (xb, yb)]);
                }
            }
        }
        chart
            .draw_series(
                edges
                    .into_iter()
                    .map(|e| PathElement::new(e.to_vec(), CONTOUR.stroke_width(2))),
            )
            .map_err(err)?;
    }
    for c in &m.cells {
        // White on a black halo: visible on dark and light pixels.
        for (colour, width) in [(BLACK, 5), (WHITE, 2)] {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    ellipse_outline(c),
                    colour.stroke_width(width),
                )))
                .map_err(err)?;
        }
    }
    let (_, sh) = side.dim_in_pixel();
    let (bar, key) = side.split_vertically((sh as f64 * 0.6) as u32);
    colour_bar(&bar, lo, hi, &m.bar_desc, 20, &viridis)?;
    let mut entries = vec![(Mark::Halo(WHITE), "cell (reference)".to_string())];
    if m.threshold.is_some() {
        entries.push((Mark::Line(CONTOUR), m.threshold_label.clone()));
    }
    if r.values.iter().any(|v| v.is_nan()) && m.empty_label.is_some() {
        entries.push((Mark::Fill(WHITE), m.empty_label.clone().unwrap_or_default()));
    }
    legend(&key, 5, &entries).map(|_| ())
}
