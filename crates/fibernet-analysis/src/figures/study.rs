//! The figures of a study: per headline quantity, its value for every
//! variant with the seeds' range, the base and the paper's value (a dot
//! plot); and a heat map of how much each axis moves each quantity (the
//! tornado of the atlas, relative to the base value).

use super::dots::{DotRow, Dots};
use super::heatmap::Heatmap;
use super::{Chart, Figure};
use crate::study::{Atlas, Quantity, BASE, QUANTITIES};

/// A variant label with long decimals cut to four significant digits for
/// display (`line_density_per_um-0.743571894125335` ->
/// `line_density_per_um-0.7436`).
fn short_label(label: &str) -> String {
    match label.rsplit_once('-') {
        Some((head, num)) if num.len() > 7 => match num.parse::<f64>() {
            Ok(v) if v.is_finite() => format!("{head}-{}", super::curves::tick(v)),
            _ => label.to_string(),
        },
        _ => label.to_string(),
    }
}

/// The atlas's figures.
pub fn figures(a: &Atlas) -> Vec<Figure> {
    let mut out = Vec::new();
    let base = a.rows.iter().find(|r| r.label == BASE);
    for (j, q) in QUANTITIES.iter().enumerate() {
        let rows = a
            .rows
            .iter()
            .map(|r| {
                let v = &r.values[j];
                let n = v.seeds.n + v.seeds.n_none;
                let seeds = format!("{n} seed{}", if n == 1 { "" } else { "s" });
                let note = if !v.available {
                    "no scenes in the file".to_string()
                } else if v.pooled.is_none() {
                    format!("none, {seeds}")
                } else {
                    seeds
                };
                DotRow {
                    label: short_label(&r.label),
                    value: v.pooled,
                    range: (v.seeds.n > 0).then_some((v.seeds.min, v.seeds.max)),
                    note,
                }
            })
            .collect();
        out.push(Figure {
            name: format!("study_{}", q.name()),
            chart: Chart::Dots(Dots {
                title: format!("{}: {}", a.name, q.doc()),
                x_desc: if matches!(q, Quantity::BackgroundEr) {
                    format!("{} (log scale)", q.name())
                } else {
                    q.name().to_string()
                },
                rows,
                base: base.and_then(|b| b.values[j].pooled),
                paper: q.paper(),
                log_x: matches!(q, Quantity::BackgroundEr),
            }),
        });
    }
    let axes: Vec<&str> = a.axes().into_iter().filter(|x| *x != BASE).collect();
    if !axes.is_empty() {
        let values: Vec<Vec<f64>> = axes
            .iter()
            .map(|ax| {
                (0..QUANTITIES.len())
                    .map(|j| 100.0 * a.effect(ax, j))
                    .collect()
            })
            .collect();
        out.push(Figure {
            name: "study_effects".into(),
            chart: Chart::Heatmap(Heatmap {
                title: format!(
                    "{}: largest change of each quantity along each axis",
                    a.name
                ),
                x_labels: QUANTITIES.iter().map(|q| q.short().to_string()).collect(),
                x_desc: "quantity".into(),
                y_labels: axes
                    .iter()
                    .map(|s| s.rsplit('.').next().unwrap_or(s).to_string())
                    .collect(),
                y_desc: "axis".into(),
                values,
                notes: Vec::new(),
                bar_desc: "change from the base value (%, colours capped at 200)".into(),
                none_label: "not measurable on this axis".into(),
                annotate: true,
                nonnegative: true,
                contour: None,
                colour_cap: Some(200.0),
                range: None,
                none_text: "none".into(),
            }),
        });
    }
    out
}
