//! Figure 7 with the continuum twin: the displacement magnitude of a
//! network and of the neo-Hookean sheet around the same cells at the same
//! contraction, on one colour scale with the `|u| = 1 um` contour (one
//! circular cell; two cells 50 um apart), and the decay of `|u|` with the
//! distance from a circular cell in both against the linear-elastic law of
//! a contracted hole in an infinite sheet, `|u| = eps r0^2 / r`, and the
//! extent of that region along LA and SA against contraction in both.

use super::curves::{palette, Band, Plot, Series};
use super::paper::{figure, load};
use super::raster::RasterMap;
use super::{Chart, Figure};
use crate::data::{polar, SceneData};
use crate::displacement::DisplacementZone;
use crate::error::AnalysisError;
use crate::file::{FileAnalysis, Source};
use crate::sed::Raster;
use crate::sheet::{displacements, record_map, SheetAnalysis};

/// The sheet's record as map data: nodes, displacements at the last step.
fn sheet_map(
    src: &dyn Source,
    s: &SheetAnalysis,
    centre: [f64; 2],
    half: [f64; 2],
) -> Result<Raster, AnalysisError> {
    let rec = src.record(&s.id, true)?;
    let u = displacements(&rec).pop().unwrap_or_default();
    let mut m = Raster::around(centre, 1.0, half);
    record_map(&rec, &u, &mut m);
    Ok(m)
}

fn max_of(r: &Raster) -> f64 {
    r.values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
}

/// A pair of maps on one scale.
#[allow(clippy::too_many_arguments)]
fn pair(
    out: &mut Vec<Figure>,
    names: [&str; 2],
    what: &str,
    net: (&SceneData, Raster),
    sheet: (&SheetAnalysis, Raster),
) {
    let (data, net_map) = net;
    let (s, sheet_map) = sheet;
    let hi = max_of(&net_map).max(max_of(&sheet_map));
    let last = data.contraction.len() - 1;
    let eps_n = 100.0 * data.contraction[last];
    let eps_s = 100.0 * s.contraction.last().copied().unwrap_or(f64::NAN);
    let map = |title: String, raster: Raster, empty: Option<&str>| RasterMap {
        title,
        raster,
        log: false,
        bar_desc: "|u| (um)".into(),
        cells: data.cells.clone(),
        threshold: Some(1.0),
        threshold_label: "|u| = 1 um".into(),
        range: Some((0.0, hi)),
        empty_label: empty.map(str::to_string),
    };
    out.push(figure(
        names[0],
        Chart::Raster(map(
            format!("Fig. 7: network, {what} at {eps_n:.0} % ({})", data.id),
            {
                let mut m = net_map.filled();
                super::paper::mask_cells(&mut m, &data.cells);
                m
            },
            Some("no data: no fiber within 1 pixel, or the cell"),
        )),
    ));
    out.push(figure(
        names[1],
        Chart::Raster(map(
            format!(
                "Fig. 7: neo-Hookean sheet (mu {:.0} Pa), {what} at {eps_s:.0} %",
                s.mu_pa
            ),
            sheet_map,
            Some("no data: the cell"),
        )),
    ));
}

/// Nodes this close below `r0` (relative) are on the cell surface: `r / r0`
/// of a surface node rounds to just below 1.
const SURFACE_TOL: f64 = 1e-6;

/// Mean `|u|` of the network's nodes in bins of `r0 / 4` from the cell
/// surface outwards (`[1, 1.25) r0`, ...; the first cell's centre), the
/// surface nodes in the first bin, nodes inside the cell left out.
fn network_decay(data: &SceneData) -> Vec<(f64, f64)> {
    let Some(u) = data.displacement.last() else {
        return Vec::new();
    };
    let r0 = data.r0_um;
    let mut sum: Vec<(f64, usize)> = Vec::new();
    for (p, d) in data.nodes.iter().zip(u) {
        let (r, _) = polar(&data.cells[0], *p);
        let x = r / r0;
        if x < 1.0 - SURFACE_TOL {
            continue;
        }
        let b = ((x - 1.0).max(0.0) / 0.25) as usize;
        if sum.len() <= b {
            sum.resize(b + 1, (0.0, 0));
        }
        sum[b].0 += d[0].hypot(d[1]);
        sum[b].1 += 1;
    }
    sum.iter()
        .enumerate()
        .filter(|(_, (_, n))| *n > 0)
        .map(|(b, (s, n))| (1.0 + (b as f64 + 0.5) * 0.25, s / *n as f64))
        .collect()
}

/// The extent of the connected `|u| > 1 um` region along LA and SA against
/// contraction: the networks of one circular cell (mean over seeds, the
/// seed range shaded) and the sheet.
fn extent_plot(fa: &FileAnalysis, sheet: &SheetAnalysis, out: &mut Vec<Figure>) {
    let nets: Vec<_> = fa
        .scenes
        .iter()
        .filter(|s| s.aspect_ratio == 1.0 && s.separation_um.is_none())
        .filter(|s| !s.displacement_zone.is_empty())
        .collect();
    if nets.is_empty() {
        return;
    }
    let steps = nets.iter().map(|s| s.contraction.len()).min().unwrap_or(0);
    // No region is no data (NaN), never an extent of 0.
    let region = |v: f64| if v > 0.0 { v } else { f64::NAN };
    let mut series = Vec::new();
    let mut bands = Vec::new();
    let mut notes = Vec::new();
    let first_with = |pts: &[(f64, f64)]| pts.iter().find(|p| p.1.is_finite()).map(|p| p.0);
    let axes = [
        (
            "LA",
            (|z: &DisplacementZone| z.connected_la_over_r0) as fn(&DisplacementZone) -> f64,
        ),
        ("SA", |z: &DisplacementZone| z.connected_sa_over_r0),
    ];
    for (k, (axis, pick)) in axes.into_iter().enumerate() {
        let mut mean = Vec::new();
        let mut band = Vec::new();
        for i in 0..steps {
            let v: Vec<f64> = nets
                .iter()
                .map(|s| region(pick(&s.displacement_zone[i])))
                .filter(|v| v.is_finite())
                .collect();
            let x = 100.0 * nets[0].contraction[i];
            if v.is_empty() {
                mean.push((x, f64::NAN));
                continue;
            }
            mean.push((x, v.iter().sum::<f64>() / v.len() as f64));
            if v.len() > 1 {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                band.push((x, lo, hi));
            }
        }
        if let Some(x) = first_with(&mean) {
            notes.push(format!("network {axis}: no region below {x:.0} %"));
        }
        series.push(Series {
            label: format!(
                "network, {axis} (mean of the {} seeds with a region)",
                nets.len()
            ),
            points: mean,
            color: palette(2 * k),
            dashed: false,
        });
        if !band.is_empty() {
            bands.push(Band {
                points: band,
                color: palette(2 * k),
                label: "min-max over the seeds".into(),
            });
        }
    }
    let sheet_pts = |pick: fn(&DisplacementZone) -> f64| -> Vec<(f64, f64)> {
        sheet
            .contraction
            .iter()
            .zip(&sheet.displacement_zone)
            .map(|(&c, z)| (100.0 * c, region(pick(z))))
            .collect()
    };
    let (la, sa) = (sheet_pts(axes[0].1), sheet_pts(axes[1].1));
    let same = la
        .iter()
        .zip(&sa)
        .all(|(a, b)| a.1 == b.1 || (a.1.is_nan() && b.1.is_nan()) || (a.1 - b.1).abs() < 1e-9);
    // A circle's sheet has LA = SA: one curve, so neither hides the other.
    let sheets = if same {
        vec![("neo-Hookean sheet, LA = SA".to_string(), la, 1)]
    } else {
        vec![
            ("neo-Hookean sheet, LA".to_string(), la, 1),
            ("neo-Hookean sheet, SA".to_string(), sa, 3),
        ]
    };
    for (label, pts, colour) in sheets {
        if let Some(x) = first_with(&pts) {
            notes.push(format!("{label}: no region below {x:.0} %"));
        }
        series.push(Series {
            label,
            points: pts,
            color: palette(colour),
            dashed: true,
        });
    }
    out.push(figure(
        "fig7f_displacement_extent",
        Chart::Curves(Plot {
            title: "Fig. 7: extent of the connected |u| > 1 um region, one circular cell".into(),
            x_desc: "contraction (%)".into(),
            y_desc: format!(
                "extent r / r0 from the cell centre (r0 = {} um)",
                super::curves::tick(nets[0].r0_um)
            ),
            log_x: false,
            log_y: false,
            unit_line: false,
            series,
            bands,
            notes,
            spans: Vec::new(),
        }),
    ));
}

/// The twin figures, when the file holds sheets and networks of the same cells.
pub fn figures(
    fa: &FileAnalysis,
    src: &dyn Source,
    out: &mut Vec<Figure>,
) -> Result<(), AnalysisError> {
    let circle = |sep: Option<f64>| {
        move |ar: f64, d: Option<f64>| {
            ar == 1.0
                && match (sep, d) {
                    (None, None) => true,
                    (Some(a), Some(b)) => (a - b).abs() < 1e-9,
                    _ => false,
                }
        }
    };
    for (sep, names, what) in [
        (
            None,
            ["fig7a_network_ar1", "fig7b_sheet_ar1"],
            "one circular cell",
        ),
        (
            Some(50.0),
            ["fig7c_network_pair_ar1", "fig7d_sheet_pair_ar1"],
            "two circular cells 50 um apart",
        ),
    ] {
        let is = circle(sep);
        let (Some(net), Some(sheet)) = (
            fa.scenes
                .iter()
                .find(|s| is(s.aspect_ratio, s.separation_um)),
            fa.sheets
                .iter()
                .find(|s| is(s.aspect_ratio, s.separation_um)),
        ) else {
            continue;
        };
        let data = load(src, &net.id)?;
        if data.displacement.is_empty() {
            continue;
        }
        let a = data.cells[0].a;
        let d = sep.unwrap_or(0.0);
        let half = [d / 2.0 + a + 25.0, a + 25.0];
        let centre = data.cells_centre();
        let last = data.contraction.len() - 1;
        let net_map =
            crate::displacement::magnitude_map(&data, &data.displacement[last], 1.0, half);
        let smap = sheet_map(src, sheet, centre, half)?;
        pair(out, names, what, (&data, net_map), (sheet, smap));
        let sheet = (sheet, ());
        if sep.is_none() {
            extent_plot(fa, sheet.0, out);
            let eps = data.contraction[last];
            let r0 = data.r0_um;
            let law: Vec<(f64, f64)> = (4..=60)
                .map(|k| {
                    let x = k as f64 * 0.25;
                    (x, eps * r0 / x)
                })
                .collect();
            let sheet_pts: Vec<(f64, f64)> = sheet
                .0
                .decay_r_over_r0
                .iter()
                .zip(&sheet.0.decay_u_um)
                .map(|(&x, &u)| (x, u))
                .filter(|&(x, u)| (1.0..=15.0).contains(&x) && u > 0.0)
                .collect();
            let net_pts: Vec<(f64, f64)> = network_decay(&data)
                .into_iter()
                .filter(|&(x, u)| (1.0..=15.0).contains(&x) && u > 0.0)
                .collect();
            out.push(figure(
                "fig7e_displacement_decay",
                Chart::Curves(Plot {
                    title: format!(
                        "Fig. 7: |u| against distance, one circular cell at {:.0} %",
                        100.0 * eps
                    ),
                    x_desc: format!(
                        "r / r0 from the cell centre (r0 = {} um)",
                        super::curves::tick(r0)
                    ),
                    y_desc: "mean |u| (um)".into(),
                    log_x: false,
                    log_y: true,
                    unit_line: false,
                    series: vec![
                        Series {
                            label: format!("network ({})", data.id),
                            points: net_pts,
                            color: palette(0),
                            dashed: false,
                        },
                        Series {
                            label: format!("neo-Hookean sheet, mu {:.0} Pa", sheet.0.mu_pa),
                            points: sheet_pts,
                            color: palette(1),
                            dashed: false,
                        },
                        Series {
                            label: "linear elastic: eps r0^2 / r".into(),
                            points: law,
                            color: palette(2),
                            dashed: true,
                        },
                    ],
                    bands: Vec::new(),
                    notes: Vec::new(),
                    spans: Vec::new(),
                }),
            ));
        }
    }
    Ok(())
}
