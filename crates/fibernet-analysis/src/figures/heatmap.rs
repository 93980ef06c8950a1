//! Heat maps over two categorical axes with a colour bar over the values
//! shown (or a fixed physical range shared by the maps compared) and a
//! separate light grey for "none" (NaN, never a colour of the map), e.g. the zone of influence
//! over aspect ratio x contraction (Figure 5) and the critical contraction
//! over aspect ratio x separation (Figure 6e). Each cell may carry a note
//! under its value (how many seeds agree); what "none" means is written in
//! the colour-bar column, clear of the axes. A reference level (a paper's
//! value) may be drawn as a contour through the cell centres.

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{chars_fitting, colour_bar, value_range, wrap};
use super::{err, viridis, FONT, MIN_FONT};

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
    /// A second line per cell `[row][column]` (e.g. "1/2 seeds"), empty for none.
    pub notes: Vec<Vec<String>>,
    /// Colour bar description.
    pub bar_desc: String,
    /// What NaN means.
    pub none_label: String,
    /// Print the value in each cell.
    pub annotate: bool,
    /// The quantity cannot be negative (its colour bar starts at zero or above).
    pub nonnegative: bool,
    /// A level drawn as a contour through the cell centres (linear between
    /// neighbouring cells), with its legend text: a reference value.
    pub contour: Option<(f64, String)>,
    /// Colours stop at this value (larger values take the top colour and
    /// keep their printed number), for maps with a few outliers.
    pub colour_cap: Option<f64>,
    /// A fixed colour range shared by the maps it is compared with (a
    /// physical range: values beyond it take the end colours and keep their
    /// printed number); `None`: the range of the values shown.
    pub range: Option<(f64, f64)>,
    /// The word printed in a cell without a value (and in the key).
    pub none_text: String,
}

/// Colour of "none" (no value): a light grey, far from every viridis colour
/// (whose zero end is dark purple), so no value never reads as zero.
pub const NONE: RGBColor = RGBColor(205, 205, 205);

impl Heatmap {
    /// The colour range: the finite values shown, widened when they are all
    /// equal, never below zero for a non-negative quantity.
    pub fn colour_range(&self) -> (f64, f64) {
        if let Some(r) = self.range {
            return r;
        }
        let cap = self.colour_cap.unwrap_or(f64::INFINITY);
        value_range(
            self.values.iter().flatten().map(|v| v.min(cap)),
            if self.nonnegative {
                0.0
            } else {
                f64::NEG_INFINITY
            },
        )
    }
}

/// A cell's value at three significant figures at most ("4.50", "25.0", "312").
pub fn value_text(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// Draw a heat map into `area`.
pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    h: &Heatmap,
) -> Result<(), DrawError> {
    let (nx, ny) = (h.x_labels.len(), h.y_labels.len());
    let (lo, hi) = h.colour_range();
    let body = super::layout::titled(area, &h.title)?;
    let (w, bh) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally((w as f64 * 0.78) as u32);
    let mut chart = ChartBuilder::on(&main)
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(
            (h.y_labels.iter().map(|l| l.len()).max().unwrap_or(4) as u32 * 9 + 40).clamp(70, 240),
        )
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
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    // Text sized to the cells, so values never run into their neighbours.
    let cell_h = ph as f64 / ny.max(1) as f64;
    let cell_w = pw as f64 / nx.max(1) as f64;
    let size = (cell_h * 0.32).min(cell_w / 4.0).min(18.0);
    // Text never below the print minimum: cells too small for it go unannotated.
    let annotate = h.annotate && size >= MIN_FONT as f64;
    let size = size.max(MIN_FONT as f64) as u32;
    for (j, row) in h.values.iter().enumerate() {
        for (i, &v) in row.iter().enumerate() {
            let color = if v.is_finite() {
                viridis(((v - lo) / (hi - lo)).clamp(0.0, 1.0))
            } else {
                NONE
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(i as f64, j as f64), (i as f64 + 1.0, j as f64 + 1.0)],
                    color.filled(),
                )))
                .map_err(err)?;
            if !annotate {
                continue;
            }
            let text = if v.is_finite() {
                value_text(v)
            } else {
                h.none_text.clone()
            };
            let c = if !v.is_finite() || (v - lo) / (hi - lo) > 0.6 {
                BLACK
            } else {
                WHITE
            };
            // A note is drawn only where it fits the cell at the print minimum.
            let note_size = |n: &str| {
                (cell_w * 0.92 / (0.6 * n.chars().count() as f64)).min(size as f64 * 0.85)
            };
            let note = h
                .notes
                .get(j)
                .and_then(|r| r.get(i))
                .filter(|n| !n.is_empty() && note_size(n) >= MIN_FONT as f64);
            let style =
                (FONT, size)
                    .into_font()
                    .color(&c)
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ));
            // Value and note a line apart about the cell's middle.
            let gap = 0.6 * size as f64 / cell_h.max(1.0);
            let y_text = if note.is_some() { 0.5 + gap } else { 0.5 };
            chart
                .draw_series(std::iter::once(Text::new(
                    text,
                    (i as f64 + 0.5, j as f64 + y_text),
                    style.clone(),
                )))
                .map_err(err)?;
            if let Some(n) = note {
                let small = (FONT, note_size(n).max(MIN_FONT as f64))
                    .into_font()
                    .color(&c)
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Center,
                    ));
                chart
                    .draw_series(std::iter::once(Text::new(
                        n.clone(),
                        (i as f64 + 0.5, j as f64 + 0.5 - gap),
                        small,
                    )))
                    .map_err(err)?;
            }
        }
    }
    if let Some((level, _)) = &h.contour {
        for seg in contour_segments(&h.values, *level) {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    seg.to_vec(),
                    WHITE.stroke_width(7),
                )))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    seg.to_vec(),
                    RGBColor(214, 39, 40).stroke_width(4),
                )))
                .map_err(err)?;
        }
    }
    // Colour bar, then the "none" swatch and its meaning below it.
    let (bar, key) = side.split_vertically((bh as f64 * 0.72) as u32);
    colour_bar(&bar, lo, hi, &h.bar_desc, 20, &viridis)?;
    key.draw(&Rectangle::new([(10, 5), (28, 21)], NONE.filled()))
        .map_err(err)?;
    key.draw(&Rectangle::new([(10, 5), (28, 21)], BLACK.stroke_width(1)))
        .map_err(err)?;
    let none_lines: Vec<String> = std::iter::once(format!("{}:", h.none_text))
        .chain(wrap(&h.none_label, chars_fitting(&key, 34)))
        .collect();
    for (k, line) in none_lines.iter().enumerate() {
        key.draw(&Text::new(
            line.clone(),
            (34, 5 + 18 * k as i32),
            (FONT, 14),
        ))
        .map_err(err)?;
    }
    if let Some((_, label)) = &h.contour {
        let y = 15 + 18 * none_lines.len() as i32;
        key.draw(&PathElement::new(
            vec![(8, y + 8), (30, y + 8)],
            RGBColor(214, 39, 40).stroke_width(4),
        ))
        .map_err(err)?;
        for (k, line) in wrap(label, chars_fitting(&key, 34)).iter().enumerate() {
            key.draw(&Text::new(
                line.clone(),
                (34, y + 18 * k as i32),
                (FONT, 14),
            ))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// The segments of the contour `level` of `values[row][column]` sampled at
/// the cell centres `(column + 0.5, row + 0.5)`: marching squares with
/// linear interpolation along the edges of each square of four finite
/// centres (squares with a "none" corner are skipped; a saddle square is
/// split by its mean).
pub fn contour_segments(values: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    let ny = values.len();
    for j in 0..ny.saturating_sub(1) {
        let nx = values[j].len().min(values[j + 1].len());
        for i in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from the lower left.
            let c = [
                (i as f64 + 0.5, j as f64 + 0.5, values[j][i]),
                (i as f64 + 1.5, j as f64 + 0.5, values[j][i + 1]),
                (i as f64 + 1.5, j as f64 + 1.5, values[j + 1][i + 1]),
                (i as f64 + 0.5, j as f64 + 1.5, values[j + 1][i]),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let cross = |a: (f64, f64, f64), b: (f64, f64, f64)| -> Option<(f64, f64)> {
                let (da, db) = (a.2 - level, b.2 - level);
                if (da < 0.0) == (db < 0.0) {
                    return None;
                }
                let t = da / (da - db);
                Some((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)))
            };
            let pts: Vec<(f64, f64)> = (0..4).filter_map(|k| cross(c[k], c[(k + 1) % 4])).collect();
            match pts.len() {
                2 => out.push([pts[0], pts[1]]),
                4 => {
                    // Saddle: join by the side of the centre value.
                    let mean = c.iter().map(|p| p.2).sum::<f64>() / 4.0;
                    if (mean < level) == (c[0].2 < level) {
                        out.push([pts[0], pts[1]]);
                        out.push([pts[2], pts[3]]);
                    } else {
                        out.push([pts[0], pts[3]]);
                        out.push([pts[1], pts[2]]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::contour_segments;

    /// A linear ramp `v = column`: the contour 0.5 is the vertical line
    /// halfway between the first two column centres.
    #[test]
    fn contour_of_a_ramp_is_a_straight_line() {
        let values = vec![vec![0.0, 1.0, 2.0]; 3];
        let segs = contour_segments(&values, 0.5);
        assert_eq!(segs.len(), 2);
        for s in segs {
            for p in s {
                assert!((p.0 - 1.0).abs() < 1e-12, "{p:?}");
            }
        }
        assert!(contour_segments(&values, 5.0).is_empty());
        let mut holes = values.clone();
        holes[1][1] = f64::NAN;
        assert!(contour_segments(&holes, 0.5).is_empty());
    }
}
