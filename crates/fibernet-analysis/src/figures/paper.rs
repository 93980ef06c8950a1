//! The paper's figures from a file's analysis: which seeds are pooled, which
//! steps are shown, the windows and titles. Maps of single scenes need their
//! fields, read through the [`Source`] (one scene per map group, once).

use super::curves::{palette, Plot, Series};
use super::heatmap::Heatmap;
use super::raster::RasterMap;
use super::strain_map::StrainMap;
use super::{Chart, Figure, RGBColor};
use crate::analysis::SceneAnalysis;
use crate::data::SceneData;
use crate::ensemble::pool_rings;
use crate::error::AnalysisError;
use crate::file::{FileAnalysis, Source};
use crate::rings::Ring;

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

fn er_series(rings: &[Ring], label: String, color: RGBColor, dashed: bool) -> Series {
    let s0 = rings.first().map(|r| r.r_inner).unwrap_or(0.0);
    Series {
        label,
        points: rings
            .iter()
            .filter(|r| r.count > 0)
            .map(|r| (0.5 * (r.r_inner + r.r_outer) - s0, r.ratio()))
            .collect(),
        color,
        dashed,
    }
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
    let xl: Vec<String> = p.aspect_ratios.iter().map(|a| format!("{a}")).collect();
    let yl: Vec<String> = p
        .contraction
        .iter()
        .map(|c| format!("{:.1}", 100.0 * c))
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
        bar_desc: "zone r / r0 (from the centre)".into(),
        none_label: "E_R < 1 in the first ring at the surface".into(),
        annotate: p.aspect_ratios.len() * p.contraction.len() <= 120,
        nonnegative: true,
        contour: None,
        colour_cap: None,
    };
    let spread: Vec<Vec<f64>> = p
        .spread_la
        .iter()
        .map(|row| {
            row.iter()
                .map(|s| if s.n > 0 { s.max - s.min } else { f64::NAN })
                .collect()
        })
        .collect();
    let sz = Heatmap {
        title: "Fig. 5, second panel: spread of the per-seed zones (max - min)".into(),
        values: t(&spread),
        bar_desc: "spread of r / r0".into(),
        none_label: "no seed has a zone".into(),
        notes: Vec::new(),
        ..z.clone()
    };
    out.push(figure("fig5_zone_of_influence", Chart::Heatmap(z)));
    out.push(figure("fig5_zone_spread", Chart::Heatmap(sz)));
}

/// Figure 4: E_R profiles for the least and most elongated cells.
fn fig4(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let (lo, hi) = (
        p.aspect_ratios[0],
        *p.aspect_ratios.last().expect("non-empty"),
    );
    for ar in if lo == hi { vec![lo] } else { vec![lo, hi] } {
        let m = members(fa, ar);
        let c = &m[0].contraction;
        let mut series = Vec::new();
        let mut steps: Vec<usize> = [0.1, 0.25, 0.4, 0.5]
            .iter()
            .map(|&e| step_near(c, e))
            .collect();
        steps.dedup();
        for (k, &s) in steps.iter().enumerate() {
            let la: Vec<&[Ring]> = m.iter().map(|x| x.la[s].as_slice()).collect();
            let sa: Vec<&[Ring]> = m.iter().map(|x| x.sa[s].as_slice()).collect();
            series.push(er_series(
                &pool_rings(&la),
                format!("LA {:.0} %", 100.0 * c[s]),
                palette(k),
                false,
            ));
            series.push(er_series(
                &pool_rings(&sa),
                format!("SA {:.0} %", 100.0 * c[s]),
                palette(k),
                true,
            ));
        }
        let plot = Plot {
            title: format!(
                "Fig. 4: E_R = E_stretch / E_bend, AR {ar} ({} seeds pooled)",
                m.len()
            ),
            x_desc: "distance from the cell surface (um)".into(),
            y_desc: "E_R".into(),
            log_x: false,
            log_y: true,
            unit_line: true,
            series,
            bands: Vec::new(),
        };
        out.push(figure(
            format!("fig4_energy_ratio_ar{ar}"),
            Chart::Curves(plot),
        ));
    }
}

/// Figure 3 j-l: SED profiles at 25 % (mean over seeds).
fn fig3_profiles(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let mut series = Vec::new();
    for (k, &ar) in p.aspect_ratios.iter().enumerate() {
        let m = members(fa, ar);
        let s = step_near(&m[0].contraction, 0.25);
        let mean = |v: &dyn Fn(&SceneAnalysis) -> &Vec<Vec<f64>>| -> Vec<(f64, f64)> {
            let rings = &m[0].la[s];
            let n = v(m[0])[s].len();
            (0..n)
                .map(|j| {
                    let y = m
                        .iter()
                        .map(|x| v(x)[s][j])
                        .filter(|y| y.is_finite())
                        .sum::<f64>()
                        / m.len() as f64;
                    (j as f64 * (rings[0].r_outer - rings[0].r_inner) + 1.0, y)
                })
                .collect()
        };
        series.push(Series {
            label: format!("AR {ar} LA"),
            points: mean(&|x| &x.sed_la),
            color: palette(k),
            dashed: false,
        });
        series.push(Series {
            label: format!("AR {ar} SA"),
            points: mean(&|x| &x.sed_sa),
            color: palette(k),
            dashed: true,
        });
    }
    let plot = Plot {
        title: "Fig. 3 j-l: strain energy density at 25 % contraction".into(),
        x_desc: "distance from the cell surface (um)".into(),
        y_desc: "SED (J/m^3)".into(),
        log_x: false,
        log_y: true,
        unit_line: false,
        series,
        bands: Vec::new(),
    };
    out.push(figure("fig3_sed_profiles", Chart::Curves(plot)));
}

/// Figures 11 (dS against contraction) and 10 (orientation histograms).
fn fig10_11(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.single else { return };
    let mut series = Vec::new();
    for (k, &ar) in p.aspect_ratios.iter().enumerate() {
        let m = members(fa, ar);
        if m[0].orientation.is_empty() {
            continue;
        }
        let pts = |la: bool| -> Vec<(f64, f64)> {
            (0..m[0].contraction.len())
                .map(|s| {
                    let d: f64 = m
                        .iter()
                        .map(|x| {
                            if la {
                                x.orientation[s].0.s - x.orientation_initial.0.s
                            } else {
                                x.orientation[s].1.s - x.orientation_initial.1.s
                            }
                        })
                        .sum::<f64>()
                        / m.len() as f64;
                    (100.0 * m[0].contraction[s], d)
                })
                .collect()
        };
        series.push(Series {
            label: format!("AR {ar} LA"),
            points: pts(true),
            color: palette(k),
            dashed: false,
        });
        series.push(Series {
            label: format!("AR {ar} SA"),
            points: pts(false),
            color: palette(k),
            dashed: true,
        });
    }
    if series.is_empty() {
        return;
    }
    let plot = Plot {
        title: "Fig. 11: alignment dS = S - S_initial (mean over seeds)".into(),
        x_desc: "contraction (%)".into(),
        y_desc: "dS".into(),
        log_x: false,
        log_y: false,
        unit_line: false,
        series,
        bands: Vec::new(),
    };
    out.push(figure("fig11_alignment", Chart::Curves(plot)));
    let hi = *p.aspect_ratios.last().expect("non-empty");
    let m = members(fa, hi);
    let hist = |h: &[f64]| -> Vec<(f64, f64)> {
        h.iter()
            .enumerate()
            .map(|(k, v)| (10.0 * k as f64 + 5.0, 100.0 * v))
            .collect()
    };
    let last = m[0].orientation.last().expect("steps");
    let series = vec![
        Series {
            label: "LA sector, before".into(),
            points: hist(&m[0].orientation_initial.0.histogram),
            color: palette(7),
            dashed: true,
        },
        Series {
            label: format!(
                "LA sector, at {:.0} %",
                100.0 * m[0].contraction.last().copied().unwrap_or(0.0)
            ),
            points: hist(&last.0.histogram),
            color: palette(1),
            dashed: false,
        },
        Series {
            label: "SA sector, before".into(),
            points: hist(&m[0].orientation_initial.1.histogram),
            color: palette(6),
            dashed: true,
        },
        Series {
            label: format!(
                "SA sector, at {:.0} %",
                100.0 * m[0].contraction.last().copied().unwrap_or(0.0)
            ),
            points: hist(&last.1.histogram),
            color: palette(0),
            dashed: false,
        },
    ];
    let plot = Plot {
        title: format!(
            "Fig. 10: fiber orientation around an AR {hi} cell ({})",
            m[0].id
        ),
        x_desc: "angle from the sector's axis (degrees)".into(),
        y_desc: "length fraction (%)".into(),
        log_x: false,
        log_y: false,
        unit_line: false,
        series,
        bands: Vec::new(),
    };
    out.push(figure("fig10_orientation", Chart::Curves(plot)));
}

/// Figure 6e: the critical contraction over aspect ratio x separation.
fn fig6e(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(p) = &fa.two else { return };
    let notes = p
        .spread
        .iter()
        .zip(&p.seeds_pooled)
        .map(|(row, n)| {
            row.iter()
                .zip(n)
                .map(|(s, n)| format!("{}/{n} seeds", s.n))
                .collect()
        })
        .collect();
    let z = Heatmap {
        title: "Fig. 6e: critical contraction for two cells to interact (strips pooled over seeds)"
            .into(),
        x_labels: p.separations_um.iter().map(|d| format!("{d}")).collect(),
        x_desc: "centre separation (um)".into(),
        y_labels: p.aspect_ratios.iter().map(|a| format!("{a}")).collect(),
        y_desc: "cell aspect ratio a/b".into(),
        values: p.critical.clone(),
        notes,
        bar_desc: "critical contraction".into(),
        none_label: "no tract up to the largest contraction reached".into(),
        annotate: true,
        nonnegative: true,
        contour: None,
        colour_cap: None,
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
        let sed = crate::sed::map(&data, &data.energy[k], 1.0, half).filled();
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
                empty_label: Some("no fibers within 1 pixel".into()),
            }),
        ));
        let last = data.contraction.len() - 1;
        let u =
            crate::displacement::magnitude_map(&data, &data.displacement[last], 1.0, half).filled();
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
                empty_label: Some("no fibers within 1 pixel".into()),
            }),
        ));
    }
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

/// Every figure the analysis allows, in the order the report lists them.
pub fn figures(fa: &FileAnalysis, src: &dyn Source) -> Result<Vec<Figure>, AnalysisError> {
    let mut out = Vec::new();
    fig5(fa, &mut out);
    fig4(fa, &mut out);
    fig3_profiles(fa, &mut out);
    fig10_11(fa, &mut out);
    fig6e(fa, &mut out);
    maps(fa, src, &mut out)?;
    super::rheology::figures(fa, &mut out);
    super::calibration::figures(fa, &mut out);
    super::twin::figures(fa, src, &mut out)?;
    Ok(out)
}
