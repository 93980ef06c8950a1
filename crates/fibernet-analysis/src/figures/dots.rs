//! Dot plots over categories: one row per variant, its value as a dot and
//! the range of its seeds as a bar, the base value as a vertical line and
//! the paper's as a dashed one (the study's per-quantity figures: how far
//! each model choice moves a number, against its seed spread).

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{legend, Mark};
use super::{err, FONT};

/// One row.
#[derive(Debug, Clone)]
pub struct DotRow {
    /// Category label.
    pub label: String,
    /// The value (None: "none" or not measured; then `note` says which).
    pub value: Option<f64>,
    /// The range of the seeds' values.
    pub range: Option<(f64, f64)>,
    /// Text after the label (e.g. "none", "2 seeds").
    pub note: String,
}

/// What a dot plot shows.
#[derive(Debug, Clone)]
pub struct Dots {
    /// Title.
    pub title: String,
    /// x axis description.
    pub x_desc: String,
    /// Rows, drawn top to bottom.
    pub rows: Vec<DotRow>,
    /// The base value (a vertical line).
    pub base: Option<f64>,
    /// The paper's value (a dashed vertical line).
    pub paper: Option<f64>,
    /// A logarithmic x axis (for ratios such as `E_R`; values <= 0 are not drawn).
    pub log_x: bool,
}

const BASE_COLOUR: RGBColor = RGBColor(90, 90, 90);
const PAPER_COLOUR: RGBColor = RGBColor(214, 39, 40);
const DOT: RGBColor = RGBColor(31, 119, 180);

/// Draw a dot plot into `area`.
pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    d: &Dots,
) -> Result<(), DrawError> {
    // On a log axis every value is drawn at its log10.
    let tf = |x: f64| if d.log_x { x.log10() } else { x };
    let mut xs: Vec<f64> = d
        .rows
        .iter()
        .flat_map(|r| {
            r.value
                .into_iter()
                .chain(r.range.into_iter().flat_map(|(a, b)| [a, b]))
        })
        .chain(d.base)
        .chain(d.paper)
        .map(tf)
        .filter(|x| x.is_finite())
        .collect();
    if xs.is_empty() {
        xs = vec![0.0, 1.0];
    }
    let (mut x0, mut x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if x1 - x0 < 1e-12 {
        x0 -= 0.5;
        x1 += 0.5;
    }
    let pad = 0.06 * (x1 - x0);
    let (x0, x1) = (x0 - pad, x1 + pad);
    let n = d.rows.len().max(1);
    let body = super::layout::titled(area, &d.title)?;
    let (w, _) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally((w as f64 * 0.8) as u32);
    let labels: Vec<String> = d
        .rows
        .iter()
        .map(|r| {
            if r.note.is_empty() {
                r.label.clone()
            } else {
                format!("{} ({})", r.label, r.note)
            }
        })
        .collect();
    // Room for the longest label (about 7.5 px a character at 14 px).
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(10);
    let label_px = ((longest as f64 * 7.5) as u32 + 16).clamp(120, 460);
    let mut chart = ChartBuilder::on(&main)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(label_px)
        .build_cartesian_2d(x0..x1, 0.0..n as f64)
        .map_err(err)?;
    let yl = labels.clone();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc(&d.x_desc)
        .y_labels(2 * n + 1)
        .y_label_formatter(&|y| {
            let k = y - 0.5;
            if (k - k.round()).abs() < 1e-6 && k >= 0.0 && (k as usize) < yl.len() {
                // Row 0 at the top.
                yl[yl.len() - 1 - k.round() as usize].clone()
            } else {
                String::new()
            }
        })
        .x_label_formatter(&|v| {
            if d.log_x {
                super::curves::tick(10f64.powf(*v))
            } else {
                super::curves::tick(*v)
            }
        })
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    let y_of = |k: usize| (n - 1 - k) as f64 + 0.5;
    if let Some(b) = d.base.map(tf).filter(|v| v.is_finite()) {
        chart
            .draw_series(LineSeries::new(
                vec![(b, 0.0), (b, n as f64)],
                BASE_COLOUR.stroke_width(2),
            ))
            .map_err(err)?;
    }
    if let Some(p) = d.paper.map(tf).filter(|v| v.is_finite()) {
        // Dashed: short segments.
        let segs = 40;
        for s in (0..segs).step_by(2) {
            let (a, b) = (
                n as f64 * s as f64 / segs as f64,
                n as f64 * (s + 1) as f64 / segs as f64,
            );
            chart
                .draw_series(LineSeries::new(
                    vec![(p, a), (p, b)],
                    PAPER_COLOUR.stroke_width(2),
                ))
                .map_err(err)?;
        }
    }
    for (k, r) in d.rows.iter().enumerate() {
        let y = y_of(k);
        if let Some((a, b)) = r.range {
            let (a, b) = (tf(a), tf(b));
            if a.is_finite() && b.is_finite() {
                chart
                    .draw_series(LineSeries::new(vec![(a, y), (b, y)], DOT.stroke_width(3)))
                    .map_err(err)?;
            }
        }
        if let Some(v) = r.value.map(tf).filter(|v| v.is_finite()) {
            chart
                .draw_series(std::iter::once(Circle::new((v, y), 6, DOT.filled())))
                .map_err(err)?;
        }
    }
    let mut entries = vec![
        (Mark::Dots(DOT), "pooled value".to_string()),
        (Mark::Line(DOT), "range of the seeds".to_string()),
    ];
    if d.base.is_some() {
        entries.push((Mark::Line(BASE_COLOUR), "base point".into()));
    }
    if d.paper.is_some() {
        entries.push((Mark::Line(PAPER_COLOUR), "paper (dashed)".into()));
    }
    legend(&side, 40, &entries).map(|_| ())
}
