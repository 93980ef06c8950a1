//! Line plots: E_R profiles with the `E_R = 1` line and the stretching zone
//! shaded (Figure 4), SED profiles (Figure 3 j-l), dS against contraction
//! (Figure 11) and orientation histograms (Figure 10). The legend stands in
//! a column beside the data, never over it; a point without data (NaN)
//! breaks its curve (never drawn as zero); bands (seed spreads) are inside
//! the axes.

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::layout::{legend, Mark};
use super::{err, FONT};

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed (drawn with markers instead of a solid line).
    pub dashed: bool,
}

/// A shaded band between two curves (a spread over seeds).
#[derive(Debug, Clone)]
pub struct Band {
    /// Points `(x, lower, upper)`.
    pub points: Vec<(f64, f64, f64)>,
    /// Colour (drawn light).
    pub color: RGBColor,
    /// What the band spans, for the legend.
    pub label: String,
}

/// What a line plot shows.
#[derive(Debug, Clone)]
pub struct Plot {
    /// Title.
    pub title: String,
    /// x axis description.
    pub x_desc: String,
    /// y axis description.
    pub y_desc: String,
    /// Log-scaled x.
    pub log_x: bool,
    /// Log-scaled y.
    pub log_y: bool,
    /// Draw `y = 1` and shade `y > 1` (the stretching-dominated zone).
    pub unit_line: bool,
    /// Curves.
    pub series: Vec<Series>,
    /// Shaded bands, drawn under the curves.
    pub bands: Vec<Band>,
    /// Lines of text under the legend (e.g. where a curve has no data).
    pub notes: Vec<String>,
    /// Vertical spans `(x0, x1)` shaded light grey with their legend text
    /// (e.g. the sector a claim uses).
    pub spans: Vec<(f64, f64, String)>,
}

fn bounds(p: &Plot) -> (f64, f64, f64, f64) {
    let pts: Vec<(f64, f64)> = p
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .chain(
            p.bands
                .iter()
                .flat_map(|b| b.points.iter().flat_map(|&(x, l, h)| [(x, l), (x, h)])),
        )
        .filter(|&(x, y)| visible(p, x, y))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = pts.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    if pts.is_empty() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.1, 10.0);
    }
    // The x axis spans every sample, with data or not (a gap stays visible),
    // and the shaded spans.
    for x in p
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.0))
        .chain(p.spans.iter().flat_map(|s| [s.0, s.1]))
        .filter(|&x| x.is_finite() && (!p.log_x || x > 0.0))
    {
        x0 = x0.min(x);
        x1 = x1.max(x);
    }
    if p.unit_line {
        y0 = y0.min(0.5);
        y1 = y1.max(2.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    let (x0, x1) = if p.log_x {
        (x0 / 1.2, x1 * 1.2)
    } else {
        (x0, x1)
    };
    if p.log_y {
        (x0, x1, y0 / 1.5, y1 * 1.5)
    } else {
        let pad = 0.05 * (y1 - y0);
        (x0, x1, y0 - pad, y1 + pad)
    }
}

/// A tick label: no trailing zeros ("10000", "0.5", "0.001").
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let t = format!("{v:.digits$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A tick label; on a log axis only the 1, 2, 5 of each decade (the
/// others stay unlabelled, so labels never crowd).
fn axis_tick(v: f64, log: bool) -> String {
    if log && v > 0.0 {
        let m = v / 10f64.powf(v.log10().floor());
        if ![1.0, 2.0, 5.0, 10.0]
            .iter()
            .any(|k| (m - k).abs() < 1e-6 * k)
        {
            return String::new();
        }
    }
    tick(v)
}

/// A point that can be drawn on the plot's axes.
fn visible(p: &Plot, x: f64, y: f64) -> bool {
    x.is_finite() && y.is_finite() && (!p.log_y || y > 0.0) && (!p.log_x || x > 0.0)
}

/// Draw a line plot into `area`.
pub fn draw<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    p: &Plot,
) -> Result<(), DrawError> {
    let (x0, x1, y0, y1) = bounds(p);
    let body = super::layout::titled(area, &p.title)?;
    let (w, _) = body.dim_in_pixel();
    let (main, side) = body.split_horizontally((w as f64 * 0.76) as u32);
    let mut cb = ChartBuilder::on(&main);
    cb.margin(20).x_label_area_size(55).y_label_area_size(75);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(&p.x_desc)
                .y_desc(&p.y_desc)
                .x_label_formatter(&|v| axis_tick(*v, p.log_x))
                .y_label_formatter(&|v| axis_tick(*v, p.log_y))
                .label_style((FONT, 17))
                .axis_desc_style((FONT, 18))
                .light_line_style(TRANSPARENT)
                .draw()
                .map_err(err)?;
            if p.unit_line {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, 1.0), (x1, y1)],
                        RGBColor(255, 220, 200).mix(0.5).filled(),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(LineSeries::new(
                        vec![(x0, 1.0), (x1, 1.0)],
                        BLACK.stroke_width(2),
                    ))
                    .map_err(err)?;
            }
            for b in &p.bands {
                let lo = b.points.iter().map(|&(x, l, _)| (x, l));
                let hi = b.points.iter().rev().map(|&(x, _, h)| (x, h));
                let ring: Vec<(f64, f64)> =
                    lo.chain(hi).filter(|&(x, y)| visible(p, x, y)).collect();
                if ring.len() > 2 {
                    chart
                        .draw_series(std::iter::once(Polygon::new(
                            ring,
                            b.color.mix(0.2).filled(),
                        )))
                        .map_err(err)?;
                }
            }
            for &(a, b, _) in &p.spans {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(a.max(x0), y0), (b.min(x1), y1)],
                        SPAN.filled(),
                    )))
                    .map_err(err)?;
            }
            for s in &p.series {
                // A point without data (NaN) breaks the line: no data is never drawn.
                let runs: Vec<Vec<(f64, f64)>> = s
                    .points
                    .split(|&(x, y)| !visible(p, x, y))
                    .filter(|r| !r.is_empty())
                    .map(|r| r.to_vec())
                    .collect();
                let c = s.color;
                for pts in runs {
                    if s.dashed {
                        chart
                            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(1)))
                            .map_err(err)?;
                        chart
                            .draw_series(pts.iter().map(|&q| Circle::new(q, 4, c.filled())))
                            .map_err(err)?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(3)))
                            .map_err(err)?;
                        if pts.len() == 1 {
                            chart
                                .draw_series(pts.iter().map(|&q| Circle::new(q, 4, c.filled())))
                                .map_err(err)?;
                        }
                    }
                }
            }
        }};
    }
    match (p.log_x, p.log_y) {
        (false, false) => body!(cb.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?),
        (false, true) => body!(cb
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(err)?),
        (true, false) => body!(cb
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(err)?),
        (true, true) => body!(cb
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err)?),
    }
    let mut entries: Vec<(Mark, String)> = p
        .series
        .iter()
        .map(|s| {
            (
                if s.dashed {
                    Mark::Dots(s.color)
                } else {
                    Mark::Line(s.color)
                },
                s.label.clone(),
            )
        })
        .collect();
    if p.unit_line {
        entries.push((
            Mark::Fill(RGBColor(255, 220, 200)),
            "E_R > 1: stretching".into(),
        ));
    }
    let mut band_labels: Vec<&str> = p.bands.iter().map(|b| b.label.as_str()).collect();
    band_labels.dedup();
    for l in band_labels {
        entries.push((Mark::Fill(RGBColor(200, 215, 230)), format!("shaded: {l}")));
    }
    for (_, _, label) in &p.spans {
        entries.push((Mark::Fill(SPAN), label.clone()));
    }
    let bottom = legend(&side, 40, &entries)?;
    super::layout::text_lines(&side, bottom + 10, &p.notes).map(|_| ())
}

/// Colour of the shaded spans.
const SPAN: RGBColor = RGBColor(225, 225, 225);

/// Colours for a family of curves.
pub fn palette(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
        RGBColor(140, 86, 75),
        RGBColor(127, 127, 127),
    ];
    C[k % C.len()]
}
