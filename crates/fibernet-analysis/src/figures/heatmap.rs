//! Heat maps over two categorical axes with a colour bar and a separate
//! colour for "none" (NaN), e.g. the zone of influence over aspect ratio x
//! contraction (Figure 5) and the critical contraction over aspect ratio x
//! separation (Figure 6e).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour_bar, err, viridis, FONT};

/// What a heat map shows.
#[derive(Debug, Clone)]
pub struct Heatmap {
    /// Title.
    pub title: String,
    /// Column labels (x).
    pub x_labels: Vec<String>,
    /// x axis description.
    pub x_desc: String,
    /// Row labels (y).
    pub y_labels: Vec<String>,
    /// y axis description.
    pub y_desc: String,
    /// Values `[row][column]`; NaN is "none".
    pub values: Vec<Vec<f64>>,
    /// Colour bar description.
    pub bar_desc: String,
    /// What NaN means.
    pub none_label: String,
    /// Print the value in each cell.
    pub annotate: bool,
}

/// Draw a heat map into `area`.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, h: &Heatmap) -> Result<(), String> {
    let (nx, ny) = (h.x_labels.len(), h.y_labels.len());
    let finite: Vec<f64> = h
        .values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (lo, hi) = if finite.is_empty() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    };
    let (main, bar) = area.split_horizontally((area.dim_in_pixel().0 as f64 * 0.82) as u32);
    let mut chart = ChartBuilder::on(&main)
        .caption(&h.title, (FONT, 24))
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(err)?;
    let xl = h.x_labels.clone();
    let yl = h.y_labels.clone();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&h.x_desc)
        .y_desc(&h.y_desc)
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|x| {
            let k = x - 0.5;
            if (k - k.round()).abs() < 1e-6 && k >= 0.0 && (k as usize) < xl.len() {
                xl[k.round() as usize].clone()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| {
            let k = y - 0.5;
            if (k - k.round()).abs() < 1e-6 && k >= 0.0 && (k as usize) < yl.len() {
                yl[k.round() as usize].clone()
            } else {
                String::new()
            }
        })
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .draw()
        .map_err(err)?;
    for (j, row) in h.values.iter().enumerate() {
        for (i, &v) in row.iter().enumerate() {
            let color = if v.is_finite() {
                viridis((v - lo) / (hi - lo))
            } else {
                RGBColor(40, 40, 40)
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(i as f64, j as f64), (i as f64 + 1.0, j as f64 + 1.0)],
                    color.filled(),
                )))
                .map_err(err)?;
            if h.annotate {
                let text = if v.is_finite() {
                    format!("{v:.2}")
                } else {
                    "none".into()
                };
                let c = if v.is_finite() && (v - lo) / (hi - lo) > 0.6 {
                    BLACK
                } else {
                    WHITE
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (i as f64 + 0.3, j as f64 + 0.55),
                        (FONT, 14).into_font().color(&c),
                    )))
                    .map_err(err)?;
            }
        }
    }
    // Colour bar with the "none" swatch below it.
    colour_bar(&bar, lo, hi, &h.bar_desc, 70)?;
    let (w, hgt) = bar.dim_in_pixel();
    bar.draw(&Rectangle::new(
        [(10, hgt as i32 - 55), (30, hgt as i32 - 35)],
        RGBColor(40, 40, 40).filled(),
    ))
    .map_err(err)?;
    bar.draw(&Text::new("none", (35, hgt as i32 - 52), (FONT, 14)))
        .map_err(err)?;
    // What "none" means, under the map.
    let (mw, mh) = main.dim_in_pixel();
    main.draw(&Text::new(
        format!("dark grey: {}", h.none_label),
        (mw as i32 / 2 - 150, mh as i32 - 18),
        (FONT, 14),
    ))
    .map_err(err)?;
    let _ = w;
    Ok(())
}
