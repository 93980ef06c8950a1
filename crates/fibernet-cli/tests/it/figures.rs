//! Figures a journal would print, checked on the smoke preset's figures:
//! maps at equal scales (a drawn circle stays round within 2 %), no text
//! over other text (bounding boxes of every SVG text) nor off the canvas,
//! every PNG and SVG at least 2000 px wide with text of at least 7 pt when
//! printed 180 mm wide, colour bars over the values shown (never below zero
//! for quantities that cannot be) or the fixed physical range shared by the
//! panels compared (strain +-1 %, zones 0-10 r0, critical contraction
//! 0-90 %, one range over the SED maps), and no data never in the colour of
//! zero (nor drawn as a zero on a curve).

use crate::common;
use common::{fibernet, scratch};

use fibernet_analysis::figures::{heatmap, paper, strain_map, viridis, Chart, RGBColor};
use fibernet_store::ResultFile;

/// A text element of an SVG: its box in pixels and its content.
#[derive(Debug)]
struct TextBox {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    /// Font size, px.
    size: f64,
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
        let text = rest[end + 1..close]
            .trim()
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&#39;", "'")
            .replace("&amp;", "&");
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
                size,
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

/// Width and height of a PNG from its header.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[1..4], b"PNG");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The RGB pixels of a PNG.
fn png_pixels(path: &std::path::Path) -> Vec<[u8; 3]> {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let step = info.color_type.samples();
    buf[..info.buffer_size()]
        .chunks_exact(step)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// Euclidean distance of two colours in RGB.
fn distance(a: RGBColor, b: RGBColor) -> f64 {
    let d = |x: u8, y: u8| (x as f64 - y as f64).powi(2);
    (d(a.0, b.0) + d(a.1, b.1) + d(a.2, b.2)).sqrt()
}

/// The smallest distance of `c` to the colour map over [0, 1].
fn distance_to_viridis(c: RGBColor) -> f64 {
    (0..=200)
        .map(|k| distance(c, viridis(k as f64 / 200.0)))
        .fold(f64::INFINITY, f64::min)
}

/// 7 pt over 180 mm: the smallest font size as a fraction of the width.
const MIN_TEXT_OVER_WIDTH: f64 = (7.0 / 72.0 * 25.4) / 180.0;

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
    // Pixel size of every PNG.
    let mut pngs = 0;
    for entry in std::fs::read_dir(&figs).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) == Some("png") {
            let (w, h) = png_size(&std::fs::read(&p).unwrap());
            assert!(w >= 2000, "{}: {w} x {h} px", p.display());
            pngs += 1;
        }
    }
    assert!(pngs > 10, "only {pngs} PNGs");
    // No text over other text nor off the canvas, and none below 7 pt at
    // 180 mm, in any figure.
    for entry in std::fs::read_dir(&figs).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("svg") {
            continue;
        }
        let svg = std::fs::read_to_string(&p).unwrap();
        let head = &svg[svg.find("<svg").unwrap()..];
        let head = &head[..head.find('>').unwrap()];
        let size = |n: &str| attr(head, n).and_then(|v| v.parse::<f64>().ok()).unwrap();
        let (w, h) = (size("width"), size("height"));
        assert!(w >= 2000.0, "{}: SVG {w} px wide", p.display());
        let boxes = text_boxes(&svg);
        for b in &boxes {
            assert!(
                b.size >= MIN_TEXT_OVER_WIDTH * w,
                "{}: {:?} at {:.1} px in {w} px: {:.1} pt at 180 mm",
                p.display(),
                b.text,
                b.size,
                b.size / w * 180.0 / 25.4 * 72.0
            );
            assert!(
                b.x0 >= -1.0 && b.y0 >= -1.0 && b.x1 <= w + 1.0 && b.y1 <= h + 1.0,
                "{}: {:?} at {:?} runs off the {w} x {h} canvas",
                p.display(),
                b.text,
                (b.x0, b.y0, b.x1, b.y1)
            );
        }
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let (a, b) = (&boxes[i], &boxes[j]);
                let area = ((a.x1 - a.x0) * (a.y1 - a.y0)).min((b.x1 - b.x0) * (b.y1 - b.y0));
                assert!(
                    overlap(a, b) <= 0.01 * area,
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
    let all = paper::figures(&fa, &fibernet_sweep::analyze::FileSource(&src)).unwrap();
    // No data is never the colour of zero, nor any colour of the maps.
    assert!(distance_to_viridis(heatmap::NONE) > 80.0);
    assert!(distance_to_viridis(RGBColor(255, 255, 255)) > 80.0);
    let mut seen = std::collections::BTreeSet::new();
    let mut sed_ranges = Vec::new();
    let mut sed_max = f64::MIN;
    for f in &all {
        seen.insert(f.name.clone());
        // Fixed physical ranges where the panels are compared.
        let fixed = match f.name.as_str() {
            "fig5_zone_of_influence" | "fig5_zone_spread" => Some(paper::ZONE_RANGE),
            "fig6e_critical_contraction" => Some(paper::CRITICAL_RANGE_PCT),
            _ => None,
        };
        match &f.chart {
            Chart::Heatmap(h) if fixed.is_some() => {
                assert_eq!(Some(h.colour_range()), fixed, "{}", f.name);
                if h.values.iter().flatten().any(|v| v.is_nan()) {
                    // Cells without a value are drawn, in their own colour.
                    let px = png_pixels(&figs.join(format!("{}.png", f.name)));
                    let none = heatmap::NONE;
                    let n = px
                        .iter()
                        .filter(|p| **p == [none.0, none.1, none.2])
                        .count();
                    assert!(n > 1000, "{}: {n} pixels of the no-data colour", f.name);
                }
            }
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
                // Only no data is blank: a zero is a colour, away from blank.
                assert!(r.pixel_colour(f64::NAN).is_none(), "{}", f.name);
                let zero = r.pixel_colour(0.0);
                assert!(
                    zero.is_some_and(|c| distance(c, RGBColor(255, 255, 255)) > 80.0),
                    "{}: zero drawn as {zero:?}",
                    f.name
                );
                if f.name.starts_with("fig3_sed_map_") {
                    sed_ranges.push((f.name.clone(), r.colour_range()));
                    sed_max = sed_max.max(max);
                    assert!(r.range.is_some(), "{}: a range of its own", f.name);
                    assert!(
                        lo <= min.max(hi - 5.0),
                        "{}: [{lo}, {hi}] vs data [{min}, {max}]",
                        f.name
                    );
                } else if r.range.is_some() {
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
                // The paper's 1 % threshold on every strain map.
                let (lo, hi) = s.colour_range();
                assert!(
                    lo == -strain_map::STRAIN_RANGE && hi == strain_map::STRAIN_RANGE,
                    "{}: strain bar [{lo}, {hi}]",
                    f.name
                );
            }
            Chart::Curves(p) => {
                // A curve of extents has no zero: no region is no data.
                if f.name == "fig7f_displacement_extent" {
                    for s in &p.series {
                        assert!(
                            s.points.iter().all(|q| q.1 != 0.0),
                            "{}: {} plots no region as 0",
                            f.name,
                            s.label
                        );
                    }
                    assert!(!p.bands.is_empty(), "{}: no seed band", f.name);
                }
                // Decay bins start at the cell surface.
                if f.name == "fig7e_displacement_decay" {
                    for s in &p.series {
                        assert!(
                            s.points.iter().all(|q| q.0 >= 1.0),
                            "{}: {} has a bin inside the cell",
                            f.name,
                            s.label
                        );
                    }
                }
                // Profiles on one radial axis: r / r0 from the centre.
                if f.name.starts_with("fig4_") || f.name == "fig3_sed_profiles" {
                    assert!(
                        p.x_desc.starts_with("r / r0 from the cell centre (r0 = "),
                        "{}: {}",
                        f.name,
                        p.x_desc
                    );
                    assert!(!p.bands.is_empty(), "{}: no seed band", f.name);
                }
            }
            Chart::Dots(_) => {}
        }
    }
    // One SED range over the maps compared, reaching the largest value.
    assert!(sed_ranges.len() > 1, "{sed_ranges:?}");
    for (name, r) in &sed_ranges {
        assert_eq!(*r, sed_ranges[0].1, "{name}");
        assert!(r.1 >= sed_max, "{name}: {r:?} below {sed_max}");
    }
    // A spread needs two seeds: fewer is no data, not a spread of 0.
    if let Some(p) = &fa.single {
        let spread = all.iter().find(|f| f.name == "fig5_zone_spread").unwrap();
        let Chart::Heatmap(h) = &spread.chart else {
            panic!("fig5_zone_spread")
        };
        for (i, row) in p.spread_la.iter().enumerate() {
            for (k, s) in row.iter().enumerate() {
                assert_eq!(
                    h.values[k][i].is_finite(),
                    s.n > 1,
                    "spread at {i}, {k}: {s:?}"
                );
            }
        }
    }
    for name in [
        "fig5_zone_of_influence",
        "fig10_orientation",
        "fig3_sed_map_ar1",
    ] {
        assert!(seen.contains(name), "{name} missing: {seen:?}");
    }
    std::fs::remove_dir_all(dir).ok();
}
