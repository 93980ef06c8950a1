//! Raster maps (SED maps, Figure 3 g-i; displacement maps, Figure 7): pixel
//! values on a log or linear colour scale with a colour bar, the cells'
//! reference outlines drawn on top.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour_bar, ellipse_outline, err, viridis, FONT};
use crate::sed::Raster;
use fibernet_core::geometry::Ellipse;

/// What a raster map shows.
#[derive(Debug, Clone)]
pub struct RasterMap {
    /// Title.
    pub title: String,
    /// The pixels.
    pub raster: Raster,
    /// Colour scale on log10 of the values (zeros drawn as the lowest colour).
    pub log: bool,
    /// Colour bar description.
    pub bar_desc: String,
    /// Cells to outline.
    pub cells: Vec<Ellipse>,
    /// Values at or above this are drawn in red over the map (e.g. |u| > 1 um), if set.
    pub threshold: Option<f64>,
}

/// Draw a raster map into `area`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &RasterMap,
) -> Result<(), String> {
    let r = &m.raster;
    let tr = |v: f64| {
        if m.log {
            if v > 0.0 {
                v.log10()
            } else {
                f64::NAN
            }
        } else {
            v
        }
    };
    let vals: Vec<f64> = r
        .values
        .iter()
        .map(|&v| tr(v))
        .filter(|v| v.is_finite())
        .collect();
    let (mut lo, mut hi) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if vals.is_empty() {
        (lo, hi) = (0.0, 1.0);
    }
    if m.log {
        // Five decades below the maximum are enough to see the structure.
        lo = lo.max(hi - 5.0);
    }
    if hi <= lo {
        hi = lo + 1.0;
    }
    let (x0, y0) = (r.origin[0], r.origin[1]);
    let (x1, y1) = (x0 + r.nx as f64 * r.pixel, y0 + r.ny as f64 * r.pixel);
    let (main, bar) = area.split_horizontally((area.dim_in_pixel().0 as f64 * 0.84) as u32);
    let mut chart = ChartBuilder::on(&main)
        .caption(&m.title, (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (um)")
        .y_desc("y (um)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(err)?;
    let px = r.pixel;
    chart
        .draw_series(
            (0..r.ny)
                .flat_map(|j| (0..r.nx).map(move |i| (i, j)))
                .map(|(i, j)| {
                    let v = r.values[j * r.nx + i];
                    let t = tr(v);
                    let c = match m.threshold {
                        Some(th) if v >= th => RGBColor(220, 30, 30),
                        _ if t.is_finite() => viridis((t - lo) / (hi - lo)),
                        _ => viridis(0.0),
                    };
                    let (xa, ya) = (x0 + i as f64 * px, y0 + j as f64 * px);
                    Rectangle::new([(xa, ya), (xa + px, ya + px)], c.filled())
                }),
        )
        .map_err(err)?;
    for c in &m.cells {
        let pts = ellipse_outline(c);
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts,
                WHITE.stroke_width(2),
            )))
            .map_err(err)?;
    }
    colour_bar(&bar, lo, hi, &m.bar_desc, 60)?;
    Ok(())
}
