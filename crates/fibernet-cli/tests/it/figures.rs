//! Figures a journal would print, checked on the smoke preset's figures:
//! maps at equal scales (a drawn circle stays round within 2 %), no text
//! over other text (bounding boxes of every SVG text), colour bars over the
//! values shown (never below zero for quantities that cannot be).

use crate::common;
use common::{fibernet, scratch};

use fibernet_analysis::figures::{paper, Chart};
use fibernet_store::ResultFile;

/// A text element of an SVG: its box in pixels and its content.
#[derive(Debug)]
struct TextBox {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    text: String,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

/// Every `<text>` of an SVG written by plotters, with a box from its
/// anchor, font size and length (DejaVu Sans: about 0.6 em per character).
fn text_boxes(svg: &str) -> Vec<TextBox> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        let end = rest[i..].find('>').unwrap() + i;
        let tag = &rest[i..end];
        let close = rest[end..].find("</text>").unwrap() + end;
        let text = rest[end + 1..close].trim().to_string();
        rest = &rest[close..];
        let num = |n: &str| {
            attr(tag, n)
                .and_then(|v| v.parse::<f64>().ok())
                .unwrap_or(0.0)
        };
        let (x, y, size) = (num("x"), num("y"), num("font-size"));
        let width = 0.6 * size * text.chars().count() as f64;
        let (mut x0, mut x1) = match attr(tag, "text-anchor").as_deref() {
            Some("middle") => (x - width / 2.0, x + width / 2.0),
            Some("end") => (x - width, x),
            _ => (x, x + width),
        };
        let (mut y0, mut y1) = match attr(tag, "dy").as_deref() {
            Some("0.76em") => (y, y + size),
            Some("-0.5ex") => (y - size, y),
            _ => (y - size / 2.0, y + size / 2.0),
        };
        if attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(270")) {
            // Rotated about (x, y): the box turns by 90 degrees.
            let (w, h) = (x1 - x0, y1 - y0);
            (x0, x1, y0, y1) = (x - h / 2.0, x + h / 2.0, y - w / 2.0, y + w / 2.0);
        }
        if !text.is_empty() {
            out.push(TextBox {
                x0,
                y0,
                x1,
                y1,
                text,
            });
        }
    }
    out
}

fn overlap(a: &TextBox, b: &TextBox) -> f64 {
    let w = (a.x1.min(b.x1) - a.x0.max(b.x0)).max(0.0);
    let h = (a.y1.min(b.y1) - a.y0.max(b.y0)).max(0.0);
    w * h
}

/// Bounding boxes (width, height) of the polylines with more than 100
/// points (the cell outlines: 121 points each).
fn outlines(svg: &str) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for part in svg.split("<polyline").skip(1) {
        let tag = &part[..part.find('>').unwrap()];
        let Some(points) = attr(tag, "points") else {
            continue;
        };
        let pts: Vec<(f64, f64)> = points
            .split_whitespace()
            .filter_map(|p| {
                let (a, b) = p.split_once(',')?;
                Some((a.parse().ok()?, b.parse().ok()?))
            })
            .collect();
        if pts.len() > 100 {
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for (x, y) in pts {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
            out.push((x1 - x0, y1 - y0));
        }
    }
    out
}

#[test]
fn smoke_figures_are_fit_to_print() {
    let dir = scratch("figures", "smoke");
    let out = dir.join("out");
    let (code, err) = fibernet(&[
        "reproduce",
        "--preset",
        "smoke",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let figs = out.join("figures");
    // Equal scales: the circular cell's outline is round on every map of AR 1.
    for name in [
        "fig3_strain_ar1",
        "fig3_sed_map_ar1",
        "fig7_displacement_ar1",
        "fig7a_network_ar1",
        "fig7b_sheet_ar1",
    ] {
        let svg = std::fs::read_to_string(figs.join(format!("{name}.svg"))).unwrap();
        let o = outlines(&svg);
        assert!(!o.is_empty(), "{name}: no cell outline found");
        for (w, h) in o {
            assert!(
                (w / h - 1.0).abs() < 0.02,
                "{name}: circle drawn {w} x {h} px"
            );
        }
    }
    // No text over other text, in any figure.
    for entry in std::fs::read_dir(&figs).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("svg") {
            continue;
        }
        let svg = std::fs::read_to_string(&p).unwrap();
        let boxes = text_boxes(&svg);
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let (a, b) = (&boxes[i], &boxes[j]);
                let area = ((a.x1 - a.x0) * (a.y1 - a.y0)).min((b.x1 - b.x0) * (b.y1 - b.y0));
                assert!(
                    overlap(a, b) <= 0.1 * area,
                    "{}: {:?} at {:?} overlaps {:?} at {:?}",
                    p.display(),
                    a.text,
                    (a.x0, a.y0),
                    b.text,
                    (b.x0, b.y0)
                );
            }
        }
    }
    // Colour bars over the values shown.
    let results = out.join("results.h5");
    let fa = fibernet_store::analysis::read(&results).unwrap();
    let src = ResultFile::open(&results).unwrap();
    for f in paper::figures(&fa, &fibernet_sweep::analyze::FileSource(&src)).unwrap() {
        match &f.chart {
            Chart::Heatmap(h) => {
                let (lo, hi) = h.colour_range();
                let v: Vec<f64> = h
                    .values
                    .iter()
                    .flatten()
                    .copied()
                    .filter(|x| x.is_finite())
                    .collect();
                if h.nonnegative {
                    assert!(lo >= 0.0, "{}: colour bar from {lo}", f.name);
                }
                if let (Some(min), Some(max)) = (
                    v.iter().copied().reduce(f64::min),
                    v.iter().copied().reduce(f64::max),
                ) {
                    assert!(
                        lo <= min && hi >= max,
                        "{}: [{lo}, {hi}] misses [{min}, {max}]",
                        f.name
                    );
                    if max > min {
                        assert!(
                            lo == min && hi == max,
                            "{}: [{lo}, {hi}] wider than [{min}, {max}]",
                            f.name
                        );
                    }
                }
            }
            Chart::Raster(r) => {
                let (lo, hi) = r.colour_range();
                let shown: Vec<f64> = r
                    .raster
                    .values
                    .iter()
                    .filter(|v| v.is_finite() && (!r.log || **v > 0.0))
                    .map(|&v| if r.log { v.log10() } else { v })
                    .collect();
                let max = shown.iter().copied().fold(f64::MIN, f64::max);
                let min = shown.iter().copied().fold(f64::MAX, f64::min);
                if r.range.is_some() {
                    // A scale shared with the map beside it: it covers this map's values.
                    assert!(
                        hi >= max && lo <= min.max(0.0),
                        "{}: shared [{lo}, {hi}] misses data [{min}, {max}]",
                        f.name
                    );
                } else {
                    assert!(
                        hi == max && lo >= min,
                        "{}: [{lo}, {hi}] vs data [{min}, {max}]",
                        f.name
                    );
                }
                if !r.log {
                    assert!(lo >= 0.0, "{}: |u| bar from {lo}", f.name);
                }
            }
            Chart::Strain(s) => {
                let (lo, hi) = s.colour_range();
                assert!(
                    lo == -hi && hi >= 0.005,
                    "{}: strain bar [{lo}, {hi}]",
                    f.name
                );
            }
            Chart::Curves(_) | Chart::Dots(_) => {}
        }
    }
    std::fs::remove_dir_all(dir).ok();
}
