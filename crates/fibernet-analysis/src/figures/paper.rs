//! The paper's figures from a file's analysis: which seeds are pooled, which
//! steps are shown, the windows and titles. Maps of single scenes need their
//! fields, read through the [`Source`] (one scene per map group, once).

use super::curves::{palette, Band, Plot, Series};
use super::heatmap::Heatmap;
use super::raster::RasterMap;
use super::strain_map::StrainMap;
use super::{Chart, Figure};
use crate::analysis::SceneAnalysis;
use crate::data::SceneData;
use crate::ensemble::pool_rings;
use crate::error::AnalysisError;
use crate::file::{FileAnalysis, Source};
use crate::rings::{Axis, Ring};
use plotters::style::RGBColor;

/// The single-cell analyses of aspect ratio `ar`.
pub fn members(fa: &FileAnalysis, ar: f64) -> Vec<&SceneAnalysis> {
    fa.scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && s.aspect_ratio == ar)
        .collect()
}

/// Index of the contraction in `c` closest to `eps`.
pub fn step_near(c: &[f64], eps: f64) -> usize {
    (0..c.len())
        .min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))
        .unwrap_or(0)
}

/// Points of one curve.
type Curve = Vec<(f64, f64)>;

/// The fixed colour range of zone maps, r / r0 from the centre (Figure 5).
pub const ZONE_RANGE: (f64, f64) = (0.0, 10.0);
/// The fixed colour range of critical contraction maps, % (Figure 6e).
pub const CRITICAL_RANGE_PCT: (f64, f64) = (0.0, 90.0);

/// The radial axis every profile uses: r / r0 from the cell centre.
fn radial_desc(r0: f64) -> String {
    format!(
        "r / r0 from the cell centre (r0 = {} um)",
        super::curves::tick(r0)
    )
}

/// `(r / r0, E_R)` of the rings with elements (ring midpoints from the centre).
fn er_points(rings: &[Ring], r0: f64) -> Vec<(f64, f64)> {
    rings
        .iter()
        .filter(|r| r.count > 0)
        .map(|r| (0.5 * (r.r_inner + r.r_outer) / r0, r.ratio()))
        .collect()
}

/// The range of the seeds' values at each `x` (the per-seed curves share
/// their `x`); only where at least two seeds have a finite value.
fn seed_band(curves: &[Vec<(f64, f64)>], positive: bool) -> Vec<(f64, f64, f64)> {
    if curves.len() < 2 {
        return Vec::new();
    }
    let n = curves.iter().map(|c| c.len()).max().unwrap_or(0);
    (0..n)
        .filter_map(|i| {
            let v: Vec<(f64, f64)> = curves
                .iter()
                .filter_map(|c| c.get(i).copied())
                .filter(|&(x, y)| x.is_finite() && y.is_finite() && (!positive || y > 0.0))
                .collect();
            if v.len() < 2 {
                return None;
            }
            let lo = v.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let hi = v.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            Some((v[0].0, lo, hi))
        })
        .collect()
}

/// The seeds' range of `curves` as a band drawn in `color`, if two seeds
/// have values somewhere ([`seed_band`]).
pub(crate) fn band_of(curves: &[Vec<(f64, f64)>], color: RGBColor, positive: bool) -> Option<Band> {
    let points = seed_band(curves, positive);
    (!points.is_empty()).then(|| Band {
        points,
        color,
        label: "min-max over the seeds".into(),
    })
}

/// The mean over seeds of curves that share their `x` (NaN where no seed
/// has a finite value; seeds without one are left out of that mean).
fn seed_mean(curves: &[Vec<(f64, f64)>]) -> Vec<(f64, f64)> {
    let n = curves.iter().map(|c| c.len()).max().unwrap_or(0);
    (0..n)
        .filter_map(|i| {
            let pts: Vec<(f64, f64)> = curves.iter().filter_map(|c| c.get(i).copied()).collect();
            let x = pts.first()?.0;
            let v: Vec<f64> = pts.iter().map(|p| p.1).filter(|y| y.is_finite()).collect();
            Some((
                x,
                if v.is_empty() {
                    f64::NAN
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                },
            ))
        })
        .collect()
}

pub(crate) fn figure(name: impl Into<String>, chart: Chart) -> Figure {
    Figure {
        name: name.into(),
        chart,
    }
}

/// Figure 5: the zone of influence and the spread of the per-seed zones.
fn fig5(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let r0 = members(fa, p.aspect_ratios[0])
        .first()
        .map_or(f64::NAN, |s| s.r0_um);
    let xl: Vec<String> = p.aspect_ratios.iter().map(|a| format!("{a}")).collect();
    let yl: Vec<String> = p
        .contraction
        .iter()
        .map(|c| super::curves::tick(100.0 * c))
        .collect();
    let t = |m: &Vec<Vec<f64>>| -> Vec<Vec<f64>> {
        (0..p.contraction.len())
            .map(|k| m.iter().map(|row| row[k]).collect())
            .collect()
    };
    // Under each value: the seeds with a zone of the seeds pooled there.
    let notes: Vec<Vec<String>> = (0..p.contraction.len())
        .map(|k| {
            p.spread_la
                .iter()
                .map(|row| {
                    let s = row[k];
                    format!("{}/{} seeds", s.n, s.n + s.n_none)
                })
                .collect()
        })
        .collect();
    let z = Heatmap {
        title: "Fig. 5: zone of influence along LA (ring energies pooled over seeds)".into(),
        x_labels: xl,
        x_desc: "cell aspect ratio a/b".into(),
        y_labels: yl,
        y_desc: "contraction (%)".into(),
        values: t(&p.zone_la),
        notes,
        bar_desc: format!(
            "zone r / r0 from the centre (r0 = {} um)",
            super::curves::tick(r0)
        ),
        none_label: "E_R < 1 in the first ring at the surface".into(),
        annotate: p.aspect_ratios.len() * p.contraction.len() <= 120,
        nonnegative: true,
        contour: None,
        colour_cap: None,
        range: Some(ZONE_RANGE),
        none_text: "none".into(),
    };
    let spread: Vec<Vec<f64>> = p
        .spread_la
        .iter()
        .map(|row| {
            row.iter()
                .map(|s| if s.n > 1 { s.max - s.min } else { f64::NAN })
                .collect()
        })
        .collect();
    let sz = Heatmap {
        title: "Fig. 5, second panel: spread of the per-seed zones (max - min)".into(),
        values: t(&spread),
        bar_desc: "spread of r / r0 (max - min over seeds)".into(),
        none_label: "fewer than two seeds have a zone".into(),
        none_text: "no spread".into(),
        ..z.clone()
    };
    out.push(figure("fig5_zone_of_influence", Chart::Heatmap(z)));
    out.push(figure("fig5_zone_spread", Chart::Heatmap(sz)));
}

/// The seed bands of the E_R profiles are drawn within this range (a ring
/// with almost no bending has an E_R of 1e9, which would squash the axis);
/// the curves themselves are not clipped.
const ER_BAND: (f64, f64) = (1e-3, 1e3);

/// The min-max band over the seeds' ring profiles `per` (E_R against
/// r / r0, within [`ER_BAND`]).
fn er_band(per: &[Vec<Ring>], r0: f64, color: RGBColor) -> Option<Band> {
    let curves: Vec<Vec<(f64, f64)>> = per
        .iter()
        .map(|r| {
            r.iter()
                .map(|q| {
                    (
                        0.5 * (q.r_inner + q.r_outer) / r0,
                        q.ratio().clamp(ER_BAND.0, ER_BAND.1),
                    )
                })
                .collect()
        })
        .collect();
    band_of(&curves, color, true)
}

/// Figure 4: E_R profiles for the least and most elongated cells (rings
/// pooled over seeds, the per-seed range shaded).
fn fig4(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let (lo, hi) = (
        p.aspect_ratios[0],
        *p.aspect_ratios.last().expect("non-empty"),
    );
    for ar in if lo == hi { vec![lo] } else { vec![lo, hi] } {
        let m = members(fa, ar);
        let c = &m[0].contraction;
        let r0 = m[0].r0_um;
        let mut series = Vec::new();
        let mut bands = Vec::new();
        let mut steps: Vec<usize> = [0.1, 0.25, 0.4, 0.5]
            .iter()
            .map(|&e| step_near(c, e))
            .collect();
        steps.dedup();
        for (k, &s) in steps.iter().enumerate() {
            for (axis, dashed) in [("LA", false), ("SA", true)] {
                let pick = |x: &SceneAnalysis| -> Vec<Ring> {
                    if dashed {
                        x.sa[s].clone()
                    } else {
                        x.la[s].clone()
                    }
                };
                let per: Vec<Vec<Ring>> = m.iter().map(|x| pick(x)).collect();
                let refs: Vec<&[Ring]> = per.iter().map(|r| r.as_slice()).collect();
                series.push(Series {
                    label: format!("{axis} {:.0} %", 100.0 * c[s]),
                    points: er_points(&pool_rings(&refs), r0),
                    color: palette(k),
                    dashed,
                });
                bands.extend(er_band(&per, r0, palette(k)));
            }
        }
        let plot = Plot {
            title: format!(
                "Fig. 4: E_R = E_stretch / E_bend, AR {ar} ({} seeds pooled)",
                m.len()
            ),
            x_desc: radial_desc(r0),
            y_desc: "E_R".into(),
            log_x: false,
            log_y: true,
            unit_line: true,
            series,
            bands,
            notes: vec![
                "LA: thick lines; SA: thin lines with dots".into(),
                "seed ranges drawn within 0.001-1000".into(),
            ],
            spans: Vec::new(),
        };
        out.push(figure(
            format!("fig4_energy_ratio_ar{ar}"),
            Chart::Curves(plot),
        ));
    }
}

/// Figure 4 c-d: E_R along LA (c) and SA (d) at the step nearest 50 % for
/// every aspect ratio (rings pooled over seeds, the per-seed range shaded).
fn fig4cd(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    for (panel, axis) in [("c", Axis::La), ("d", Axis::Sa)] {
        let (mut series, mut bands) = (Vec::new(), Vec::new());
        let mut r0 = f64::NAN;
        let mut at = Vec::new();
        for (k, &ar) in p.aspect_ratios.iter().enumerate() {
            let all = members(fa, ar);
            let Some(&first) = all.first() else { continue };
            let s = step_near(&first.contraction, 0.5);
            let eps = first.contraction[s];
            // The seeds that reached that step (a truncated one may not).
            let m: Vec<&SceneAnalysis> = all
                .into_iter()
                .filter(|x| x.contraction.get(s).is_some_and(|c| (c - eps).abs() < 1e-9))
                .collect();
            r0 = first.r0_um;
            at.push(eps);
            let per: Vec<Vec<Ring>> = m
                .iter()
                .map(|x| match axis {
                    Axis::La => x.la[s].clone(),
                    Axis::Sa => x.sa[s].clone(),
                })
                .collect();
            let refs: Vec<&[Ring]> = per.iter().map(|r| r.as_slice()).collect();
            series.push(Series {
                label: format!(
                    "AR {ar} ({} seed{})",
                    m.len(),
                    if m.len() == 1 { "" } else { "s" }
                ),
                points: er_points(&pool_rings(&refs), r0),
                color: palette(k),
                dashed: false,
            });
            bands.extend(er_band(&per, r0, palette(k)));
        }
        if series.is_empty() {
            continue;
        }
        let (lo, hi) = at
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let eps = if (hi - lo).abs() < 1e-9 {
            format!("{:.0} %", 100.0 * hi)
        } else {
            format!("{:.0}-{:.0} %", 100.0 * lo, 100.0 * hi)
        };
        let name = match axis {
            Axis::La => "la",
            Axis::Sa => "sa",
        };
        out.push(figure(
            format!("fig4{panel}_energy_ratio_{name}"),
            Chart::Curves(Plot {
                title: format!(
                    "Fig. 4{panel}: E_R along {} at {eps} contraction, every aspect ratio (seeds pooled)",
                    name.to_uppercase()
                ),
                x_desc: radial_desc(r0),
                y_desc: "E_R".into(),
                log_x: false,
                log_y: true,
                unit_line: true,
                series,
                bands,
                notes: vec!["seed ranges drawn within 0.001-1000".into()],
                spans: Vec::new(),
            }),
        ));
    }
}

/// Figure 3 j-l: SED profiles at 25 % (mean over seeds, their range shaded).
fn fig3_profiles(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let mut series = Vec::new();
    let mut bands = Vec::new();
    let mut r0 = f64::NAN;
    let mut eps = f64::NAN;
    for (k, &ar) in p.aspect_ratios.iter().enumerate() {
        let m = members(fa, ar);
        let s = step_near(&m[0].contraction, 0.25);
        eps = m[0].contraction[s];
        r0 = m[0].r0_um;
        for (axis, dashed) in [("LA", false), ("SA", true)] {
            let curves: Vec<Vec<(f64, f64)>> = m
                .iter()
                .map(|x| {
                    let (rings, sed) = if dashed {
                        (&x.sa[s], &x.sed_sa[s])
                    } else {
                        (&x.la[s], &x.sed_la[s])
                    };
                    rings
                        .iter()
                        .zip(sed)
                        .map(|(q, &v)| (0.5 * (q.r_inner + q.r_outer) / x.r0_um, v))
                        .collect()
                })
                .collect();
            series.push(Series {
                label: format!("AR {ar} {axis}"),
                points: seed_mean(&curves),
                color: palette(k),
                dashed,
            });
            bands.extend(band_of(&curves, palette(k), true));
        }
    }
    let plot = Plot {
        title: format!(
            "Fig. 3 j-l: strain energy density at {:.0} % contraction (mean over seeds)",
            100.0 * eps
        ),
        x_desc: radial_desc(r0),
        y_desc: "SED (J/m^3)".into(),
        log_x: false,
        log_y: true,
        unit_line: false,
        series,
        bands,
        notes: vec!["LA: thick lines; SA: thin lines with dots".into()],
        spans: Vec::new(),
    };
    out.push(figure("fig3_sed_profiles", Chart::Curves(plot)));
}

/// Orientation histogram bin width, degrees.
const HIST_BIN_DEG: f64 = 5.0;

/// Length-weighted histogram (fractions) of the fibers' angle from the
/// sector's axis, folded to [0, 90] degrees in bins of [`HIST_BIN_DEG`],
/// for the LA and SA sectors of `scene` (elements whose reference midpoint
/// lies within `radius` of the centre, as the orientation measure); the
/// first bin is the aligned sector (within 5 degrees of the axis).
fn folded_histograms(scene: &SceneData, disp: Option<&[[f64; 3]]>, radius: f64) -> [Vec<f64>; 2] {
    let nb = (90.0 / HIST_BIN_DEG).round() as usize;
    let mut h = [vec![0.0; nb], vec![0.0; nb]];
    let mut w = [0.0; 2];
    crate::orientation::for_each_element(scene, disp, radius, |k, theta, len| {
        let t = theta.rem_euclid(std::f64::consts::PI);
        let dev = t.min(std::f64::consts::PI - t).to_degrees();
        h[k][((dev / HIST_BIN_DEG) as usize).min(nb - 1)] += len;
        w[k] += len;
    });
    for k in 0..2 {
        for v in h[k].iter_mut() {
            *v = if w[k] > 0.0 { *v / w[k] } else { f64::NAN };
        }
    }
    h
}

/// Figures 11 (dS against contraction) and 10 (orientation histograms).
fn fig10_11(
    fa: &FileAnalysis,
    src: &dyn Source,
    out: &mut Vec<Figure>,
) -> Result<(), AnalysisError> {
    let Some(p) = &fa.single else { return Ok(()) };
    let mut series = Vec::new();
    let mut bands = Vec::new();
    for (k, &ar) in p.aspect_ratios.iter().enumerate() {
        let m = members(fa, ar);
        if m[0].orientation.is_empty() {
            continue;
        }
        for (axis, dashed) in [("LA", false), ("SA", true)] {
            let curves: Vec<Vec<(f64, f64)>> = m
                .iter()
                .map(|x| {
                    (0..x.contraction.len().min(x.orientation.len()))
                        .map(|s| {
                            let d = if dashed {
                                x.orientation[s].1.s - x.orientation_initial.1.s
                            } else {
                                x.orientation[s].0.s - x.orientation_initial.0.s
                            };
                            (100.0 * x.contraction[s], d)
                        })
                        .collect()
                })
                .collect();
            series.push(Series {
                label: format!("AR {ar} {axis}"),
                points: seed_mean(&curves),
                color: palette(k),
                dashed,
            });
            bands.extend(band_of(&curves, palette(k), false));
        }
    }
    if series.is_empty() {
        return Ok(());
    }
    let plot = Plot {
        title: "Fig. 11: alignment dS = S - S_initial (mean over seeds)".into(),
        x_desc: "contraction (%)".into(),
        y_desc: "dS".into(),
        log_x: false,
        log_y: false,
        unit_line: false,
        series,
        bands,
        notes: vec!["LA: thick lines; SA: thin lines with dots".into()],
        spans: Vec::new(),
    };
    out.push(figure("fig11_alignment", Chart::Curves(plot)));
    // Figure 10: the most elongated cell, every seed, before and at the last step.
    let hi = *p.aspect_ratios.last().expect("non-empty");
    let m = members(fa, hi);
    let reach = m[0].semi_axes_um[0] + fa.options.orientation_reach_um;
    // [sector][before, after]: one curve per seed.
    let mut hists: [[Vec<Curve>; 2]; 2] = Default::default();
    let mut eps = f64::INFINITY;
    for x in &m {
        let data = load(src, &x.id)?;
        let Some(last) = data.displacement.last() else {
            continue;
        };
        eps = eps.min(data.contraction.last().copied().unwrap_or(f64::NAN));
        for (when, disp) in [(0, None), (1, Some(last.as_slice()))] {
            let h = folded_histograms(&data, disp, reach);
            for sector in 0..2 {
                // Drawn as steps: each bin flat from its left to its right edge.
                hists[sector][when].push(
                    h[sector]
                        .iter()
                        .enumerate()
                        .flat_map(|(b, v)| {
                            let x = b as f64 * HIST_BIN_DEG;
                            [(x, 100.0 * v), (x + HIST_BIN_DEG, 100.0 * v)]
                        })
                        .collect(),
                );
            }
        }
    }
    if hists[0][0].is_empty() {
        return Ok(());
    }
    let n = hists[0][0].len();
    let mut series = Vec::new();
    let mut bands = Vec::new();
    let mut notes = Vec::new();
    for (sector, name, colours) in [(0, "LA", (7, 1)), (1, "SA", (6, 0))] {
        for (when, label, colour, dashed) in [
            (0, "before".to_string(), colours.0, true),
            (1, format!("at {:.0} %", 100.0 * eps), colours.1, false),
        ] {
            let curves = &hists[sector][when];
            series.push(Series {
                label: format!("{name} sector, {label}"),
                points: seed_mean(curves),
                color: palette(colour),
                dashed,
            });
            bands.extend(band_of(curves, palette(colour), false));
        }
        // The claim's quantity as the analysis stored it (mean over seeds).
        let mean = |f: &dyn Fn(&SceneAnalysis) -> f64| {
            m.iter().map(|x| f(x)).sum::<f64>() / m.len() as f64
        };
        let before = mean(&|x| {
            if sector == 0 {
                x.orientation_initial.0.aligned_fraction
            } else {
                x.orientation_initial.1.aligned_fraction
            }
        });
        let after = mean(&|x| {
            x.orientation.last().map_or(f64::NAN, |o| {
                if sector == 0 {
                    o.0.aligned_fraction
                } else {
                    o.1.aligned_fraction
                }
            })
        });
        notes.push(format!(
            "{name}, within 5 deg: {:.2} % -> {:.2} % (mean of {n} seeds)",
            100.0 * before,
            100.0 * after
        ));
    }
    let plot = Plot {
        title: format!(
            "Fig. 10: fiber orientation within r <= a + {} um of an AR {hi} cell ({n} seed{})",
            super::curves::tick(fa.options.orientation_reach_um),
            if n == 1 { "" } else { "s" }
        ),
        x_desc: format!(
            "angle from the sector's axis (degrees, {} degree bins)",
            super::curves::tick(HIST_BIN_DEG)
        ),
        y_desc: "length fraction per bin (%)".into(),
        log_x: false,
        log_y: false,
        unit_line: false,
        series,
        bands,
        notes,
        spans: vec![(
            0.0,
            5.0,
            "first bin: within 5 deg of the axis (the claim)".into(),
        )],
    };
    out.push(figure("fig10_orientation", Chart::Curves(plot)));
    Ok(())
}

/// Figure 6e: the critical contraction (%) over aspect ratio x separation.
fn fig6e(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.two else { return };
    let pct = |v: f64| format!("{:.0}", 100.0 * v);
    let notes = p
        .spread
        .iter()
        .zip(&p.seeds_pooled)
        .map(|(row, n)| {
            row.iter()
                .zip(n)
                .map(|(s, n)| match s.n {
                    0 => format!("0/{n} seeds"),
                    1 => format!("1/{n} seeds: {} %", pct(s.min)),
                    _ => format!("{}/{n}: {}-{} %", s.n, pct(s.min), pct(s.max)),
                })
                .collect()
        })
        .collect();
    // The colour: the contraction by which at least half the seeds formed a
    // tract (the lower median of the seeds' values, none counting as beyond
    // every contraction), which cannot fall outside the seeds' own values
    // (a pooled strip can join before any seed does).
    let half = |ar: f64, d: f64| -> f64 {
        let mut v: Vec<f64> = fa
            .scenes
            .iter()
            .filter(|s| {
                crate::study::is_base(&s.id) && s.aspect_ratio == ar && s.separation_um == Some(d)
            })
            .map(|s| s.critical_contraction.unwrap_or(f64::INFINITY))
            .collect();
        v.sort_by(f64::total_cmp);
        match v.get((v.len().max(1) - 1) / 2) {
            Some(x) if x.is_finite() => *x,
            _ => f64::NAN,
        }
    };
    let values: Vec<Vec<f64>> = p
        .aspect_ratios
        .iter()
        .map(|&ar| {
            p.separations_um
                .iter()
                .map(|&d| 100.0 * half(ar, d))
                .collect()
        })
        .collect();
    let z = Heatmap {
        title: "Fig. 6e: critical contraction for two cells to interact (the contraction by which half \
                the seeds formed a tract; the seeds' own values under each)"
            .into(),
        x_labels: p.separations_um.iter().map(|d| format!("{d}")).collect(),
        x_desc: "centre separation (um)".into(),
        y_labels: p.aspect_ratios.iter().map(|a| format!("{a}")).collect(),
        y_desc: "cell aspect ratio a/b".into(),
        values,
        notes,
        bar_desc: "critical contraction (%)".into(),
        none_label: "more than half the seeds form no tract up to the largest contraction reached".into(),
        annotate: true,
        nonnegative: true,
        contour: None,
        colour_cap: None,
        range: Some(CRITICAL_RANGE_PCT),
        none_text: "none".into(),
    };
    out.push(figure("fig6e_critical_contraction", Chart::Heatmap(z)));
}

pub(crate) fn load(src: &dyn Source, id: &str) -> Result<SceneData, AnalysisError> {
    SceneData::from_record(&src.record(id, true)?)
}

/// Maps of single scenes: one seed per single-cell aspect ratio (strain and
/// SED maps at 25 %, displacement at the last step), and the most elongated,
/// closest two-cell pair at its last step.
fn maps(fa: &FileAnalysis, src: &dyn Source, out: &mut Vec<Figure>) -> Result<(), AnalysisError> {
    let mut singles: Vec<&SceneAnalysis> = fa
        .scenes
        .iter()
        .filter(|s| s.separation_um.is_none())
        .collect();
    singles.sort_by(|a, b| {
        a.aspect_ratio
            .total_cmp(&b.aspect_ratio)
            .then(a.seed.cmp(&b.seed))
    });
    singles.dedup_by(|a, b| a.aspect_ratio == b.aspect_ratio);
    for s in singles {
        let data = load(src, &s.id)?;
        let k = step_near(&data.contraction, 0.25);
        let half = [s.semi_axes_um[0] + 25.0, s.semi_axes_um[0].max(15.0) + 20.0];
        let title = format!(
            "Fig. 3: fiber strain, AR {} at {:.0} % contraction ({})",
            s.aspect_ratio,
            100.0 * data.contraction[k],
            s.id
        );
        out.push(figure(
            format!("fig3_strain_ar{}", s.aspect_ratio),
            Chart::Strain(StrainMap::of(&data, k, half, title)),
        ));
        let mut sed = crate::sed::map(&data, &data.energy[k], 1.0, half).filled();
        mask_cells(&mut sed, &data.cells);
        out.push(figure(
            format!("fig3_sed_map_ar{}", s.aspect_ratio),
            Chart::Raster(RasterMap {
                title: format!(
                    "Fig. 3: strain energy density, AR {} at {:.0} % ({})",
                    s.aspect_ratio,
                    100.0 * data.contraction[k],
                    s.id
                ),
                raster: sed,
                log: true,
                bar_desc: "log10 SED (J/m^3)".into(),
                cells: data.cells.clone(),
                threshold: None,
                threshold_label: String::new(),
                range: None,
                empty_label: Some("no data: no fiber within 1 pixel, or the cell".into()),
            }),
        ));
        let last = data.contraction.len() - 1;
        let mut u =
            crate::displacement::magnitude_map(&data, &data.displacement[last], 1.0, half).filled();
        mask_cells(&mut u, &data.cells);
        out.push(figure(
            format!("fig7_displacement_ar{}", s.aspect_ratio),
            Chart::Raster(RasterMap {
                title: format!(
                    "Fig. 7: displacement |u|, AR {} at {:.0} % ({})",
                    s.aspect_ratio,
                    100.0 * data.contraction[last],
                    s.id
                ),
                raster: u,
                log: false,
                bar_desc: "|u| (um)".into(),
                cells: data.cells.clone(),
                threshold: Some(1.0),
                threshold_label: "|u| = 1 um".into(),
                range: None,
                empty_label: Some("no data: no fiber within 1 pixel, or the cell".into()),
            }),
        ));
    }
    share_sed_range(out);
    share_displacement_range(out);
    if let Some(s) = fa
        .scenes
        .iter()
        .filter(|s| s.separation_um.is_some())
        .max_by(|a, b| {
            a.aspect_ratio.total_cmp(&b.aspect_ratio).then(
                b.separation_um
                    .unwrap_or(0.0)
                    .total_cmp(&a.separation_um.unwrap_or(0.0)),
            )
        })
    {
        let data = load(src, &s.id)?;
        let k = data.contraction.len() - 1;
        let d = s.separation_um.unwrap_or(0.0);
        let half = [
            d / 2.0 + s.semi_axes_um[0] + 15.0,
            0.5 * (d / 2.0 + s.semi_axes_um[0] + 15.0),
        ];
        let title = format!(
            "Fig. 6: two AR {} cells {d} um apart at {:.0} % contraction",
            s.aspect_ratio,
            100.0 * data.contraction[k]
        );
        out.push(figure(
            "fig6_strain_two_cells",
            Chart::Strain(StrainMap::of(&data, k, half, title)),
        ));
    }
    Ok(())
}

/// Pixels whose centre lies inside a cell hold no data (the network ends
/// at the cell surface; a value there is interpolation across the hole).
pub fn mask_cells(r: &mut crate::sed::Raster, cells: &[fibernet_core::geometry::Ellipse]) {
    for j in 0..r.ny {
        for i in 0..r.nx {
            let p = [
                r.origin[0] + (i as f64 + 0.5) * r.pixel,
                r.origin[1] + (j as f64 + 0.5) * r.pixel,
            ];
            let inside = cells.iter().any(|c| {
                let q = c.local(p);
                (q[0] / c.a).powi(2) + (q[1] / c.b).powi(2) < 1.0
            });
            if inside {
                r.values[j * r.nx + i] = f64::NAN;
            }
        }
    }
}

/// One colour range for the single-cell displacement maps (Figure 7): 0 to
/// the largest |u| over all of them, so the aspect ratios compare.
fn share_displacement_range(out: &mut [Figure]) {
    const PREFIX: &str = "fig7_displacement_ar";
    let hi = out
        .iter()
        .filter(|f| f.name.starts_with(PREFIX))
        .filter_map(|f| match &f.chart {
            Chart::Raster(r) => Some(
                r.raster
                    .values
                    .iter()
                    .copied()
                    .filter(|v| v.is_finite())
                    .fold(0.0, f64::max),
            ),
            _ => None,
        })
        .fold(0.0, f64::max);
    if hi > 0.0 {
        for f in out.iter_mut() {
            if let (true, Chart::Raster(r)) = (f.name.starts_with(PREFIX), &mut f.chart) {
                r.range = Some((0.0, hi));
            }
        }
    }
}

/// One colour range for every SED map (Figure 3 g-i), so the panels
/// compare: log10 from the largest value over all of them down at most
/// five decades, to the smallest positive value shown.
fn share_sed_range(out: &mut [Figure]) {
    let maps = || {
        out.iter()
            .filter(|f| f.name.starts_with("fig3_sed_map_"))
            .filter_map(|f| match &f.chart {
                Chart::Raster(r) => Some(r),
                _ => None,
            })
    };
    let (lo, hi) = super::layout::value_range(
        maps().flat_map(|r| {
            r.raster
                .values
                .iter()
                .filter(|v| **v > 0.0)
                .map(|v| v.log10())
                .collect::<Vec<_>>()
        }),
        f64::NEG_INFINITY,
    );
    let range = (lo.max(hi - 5.0), hi);
    for f in out.iter_mut() {
        if let (true, Chart::Raster(r)) = (f.name.starts_with("fig3_sed_map_"), &mut f.chart) {
            r.range = Some(range);
        }
    }
}

/// Every figure the analysis allows, in the order the report lists them.
pub fn figures(fa: &FileAnalysis, src: &dyn Source) -> Result<Vec<Figure>, AnalysisError> {
    let mut out = Vec::new();
    fig5(fa, &mut out);
    fig4(fa, &mut out);
    fig4cd(fa, &mut out);
    fig3_profiles(fa, &mut out);
    fig10_11(fa, src, &mut out)?;
    fig6e(fa, &mut out);
    maps(fa, src, &mut out)?;
    super::rheology::figures(fa, &mut out);
    super::calibration::figures(fa, &mut out);
    super::twin::figures(fa, src, &mut out)?;
    Ok(out)
}
