//! Layout shared by the figures: maps with equal scales on both axes, a
//! legend column beside the data, colour bars over the range shown.

use crate::figures::DrawError;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{err, FONT};

/// Pixels of the label areas and margins of every map.
pub const MAP_X_LABELS: u32 = 45;
/// See [`MAP_X_LABELS`].
pub const MAP_Y_LABELS: u32 = 55;
/// See [`MAP_X_LABELS`].
pub const MAP_MARGIN: u32 = 15;

/// The part of `area` on which a chart with label areas `x_labels`
/// (bottom) and `y_labels` (left) and margin `margin` has a plotting area
/// of the aspect of the data `x x y` (equal scales on both axes), centred.
pub fn equal_aspect<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_labels: u32,
    y_labels: u32,
    margin: u32,
) -> DrawingArea<DB, Shift> {
    let (w, h) = area.dim_in_pixel();
    let pw = w.saturating_sub(2 * margin + y_labels) as f64;
    let ph = h.saturating_sub(2 * margin + x_labels) as f64;
    let aspect = (x.1 - x.0) / (y.1 - y.0);
    if !(aspect.is_finite() && aspect > 0.0 && pw > 0.0 && ph > 0.0) {
        return area.clone();
    }
    if pw / ph > aspect {
        let extra = (pw - ph * aspect).round() as i32;
        area.margin(0, 0, extra / 2, extra - extra / 2)
    } else {
        let extra = (ph - pw / aspect).round() as i32;
        area.margin(extra / 2, extra - extra / 2, 0, 0)
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub enum Mark {
    /// A line.
    Line(RGBColor),
    /// A line with dots.
    Dots(RGBColor),
    /// A filled square.
    Fill(RGBColor),
    /// A line on a black halo.
    Halo(RGBColor),
}

/// Font size of titles, design pixels.
pub const TITLE_FONT: u32 = 18;

/// `title` centred at the top of `area`, wrapped to its width; returns the
/// area below it.
pub fn titled<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
    let (w, _) = area.dim_in_pixel();
    let width = ((w as f64 - 20.0) / (0.6 * TITLE_FONT as f64)) as usize;
    let lines = wrap(title, width.max(20));
    let style =
        (FONT, TITLE_FONT)
            .into_font()
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ));
    let line = TITLE_FONT as i32 + 4;
    for (k, l) in lines.iter().enumerate() {
        area.draw(&Text::new(
            l.clone(),
            (w as i32 / 2, 6 + line * k as i32),
            style.clone(),
        ))
        .map_err(err)?;
    }
    Ok(area.margin(10 + line as u32 * lines.len() as u32, 0, 0, 0))
}

/// Font size of legends and notes, design pixels.
pub const LEGEND_FONT: u32 = 14;
/// Line height of legends and notes, design pixels.
const LINE: i32 = 18;

/// `text` in lines of at most `width` characters, split at spaces.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// Characters of legend text that fit from `x` to the right edge of `area`
/// (DejaVu Sans: about 0.6 em a character).
pub fn chars_fitting<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    x: i32,
) -> usize {
    let (w, _) = area.dim_in_pixel();
    (((w as i32 - x - 4).max(40)) as f64 / (0.6 * LEGEND_FONT as f64)) as usize
}

/// Lines of text in `area` from `top`, wrapped to its width; returns the
/// bottom of the last line.
pub fn text_lines<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    lines: &[String],
) -> Result<i32, DrawError> {
    let width = chars_fitting(area, 5);
    let mut y = top;
    for line in lines.iter().flat_map(|l| wrap(l, width)) {
        area.draw(&Text::new(line, (5, y), (FONT, LEGEND_FONT)))
            .map_err(err)?;
        y += LINE;
    }
    Ok(y)
}

/// A legend as a column of entries in `area` (beside the data, never over
/// it), each label wrapped to the column; returns the bottom of the last entry.
pub fn legend<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    entries: &[(Mark, String)],
) -> Result<i32, DrawError> {
    let width = chars_fitting(area, 36);
    let mut y = top;
    for (mark, label) in entries.iter() {
        match *mark {
            Mark::Line(c) => area
                .draw(&PathElement::new(
                    vec![(5, y + 7), (30, y + 7)],
                    c.stroke_width(3),
                ))
                .map_err(err)?,
            Mark::Dots(c) => {
                area.draw(&PathElement::new(
                    vec![(5, y + 7), (30, y + 7)],
                    c.stroke_width(1),
                ))
                .map_err(err)?;
                area.draw(&Circle::new((17, y + 7), 4, c.filled()))
                    .map_err(err)?;
            }
            Mark::Halo(c) => {
                area.draw(&PathElement::new(
                    vec![(5, y + 7), (30, y + 7)],
                    BLACK.stroke_width(5),
                ))
                .map_err(err)?;
                area.draw(&PathElement::new(
                    vec![(5, y + 7), (30, y + 7)],
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            }
            Mark::Fill(c) => {
                area.draw(&Rectangle::new([(8, y), (26, y + 14)], c.filled()))
                    .map_err(err)?;
                area.draw(&Rectangle::new(
                    [(8, y), (26, y + 14)],
                    BLACK.stroke_width(1),
                ))
                .map_err(err)?;
            }
        }
        let lines = wrap(label, width);
        for (k, line) in lines.iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (36, y + LINE * k as i32),
                (FONT, LEGEND_FONT),
            ))
            .map_err(err)?;
        }
        y += LINE * lines.len() as i32 + 6;
    }
    Ok(y)
}

/// A vertical colour bar of `cmap` over `[lo, hi]` in `area`, with its description.
pub fn colour_bar<DB: DrawingBackend<ErrorType: 'static>>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    desc: &str,
    margin_bottom: u32,
    cmap: &dyn Fn(f64) -> RGBColor,
) -> Result<(), DrawError> {
    let mut cb = ChartBuilder::on(area)
        .margin_top(60)
        .margin_bottom(margin_bottom)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(desc)
        .y_label_formatter(&|v| bar_tick(*v, hi - lo))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    let n = 100;
    for k in 0..n {
        let (a, b) = (
            lo + (hi - lo) * k as f64 / n as f64,
            lo + (hi - lo) * (k + 1) as f64 / n as f64,
        );
        cb.draw_series(std::iter::once(Rectangle::new(
            [(0.0, a), (1.0, b)],
            cmap((k as f64 + 0.5) / n as f64).filled(),
        )))
        .map_err(err)?;
    }
    Ok(())
}

/// A colour-bar tick label at the precision of the bar's span (about ten
/// ticks): distinct ticks never print alike ("0", "0.00005", not "0.0, 0.0").
pub fn bar_tick(v: f64, span: f64) -> String {
    let step = (span / 10.0).abs();
    let digits = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        3
    };
    let t = format!("{v:.digits$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" {
        "0".into()
    } else {
        t
    }
}

/// The range `[lo, hi]` of the finite values, widened to a visible span when
/// they are all equal (by 5 % of their size, and never below `floor`).
pub fn value_range(values: impl Iterator<Item = f64>, floor: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (floor.max(0.0), floor.max(0.0) + 1.0);
    }
    if hi > lo {
        return (lo, hi);
    }
    let d = 0.05 * lo.abs().max(1e-3);
    ((lo - d).max(floor), hi + d)
}
