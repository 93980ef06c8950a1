//! `fibernet plot`: the paper's figures from a result file, PNG and SVG.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use fibernet_analysis::analysis::SceneAnalysis;
use fibernet_analysis::ensemble::pool_rings;
use fibernet_analysis::figures::curves::{self, palette, Plot, Series};
use fibernet_analysis::figures::heatmap::{self, Heatmap};
use fibernet_analysis::figures::raster::{self, RasterMap};
use fibernet_analysis::figures::{render, strain_map};
use fibernet_analysis::rings::Ring;
use fibernet_sweep::store::read::ResultFile;

use super::analyze::{compute, FileAnalysis};
use super::load::load_scene;

/// Arguments of `fibernet plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// A result file of `run`, `sweep` or `merge`.
    #[arg(value_name = "RESULTS.h5")]
    file: PathBuf,
    /// The folder for the figures.
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
}

fn members(fa: &FileAnalysis, ar: f64) -> Vec<&SceneAnalysis> {
    fa.scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && s.aspect_ratio == ar)
        .collect()
}

fn step_near(c: &[f64], eps: f64) -> usize {
    (0..c.len())
        .min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))
        .unwrap_or(0)
}

fn er_series(
    rings: &[Ring],
    label: String,
    color: fibernet_analysis::figures::RGBColor,
    dashed: bool,
) -> Series {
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

/// Draw every figure the data allow into `dir`; returns the figure names.
pub fn plot_all(file: &Path, fa: &FileAnalysis, dir: &Path) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut names = Vec::new();
    let mut add =
        |name: &str, r: Result<Vec<PathBuf>, fibernet_analysis::AnalysisError>| -> Result<()> {
            r?;
            names.push(name.to_string());
            Ok(())
        };
    if let Some(p) = &fa.single {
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
        let z = Heatmap {
            title: "Fig. 5: zone of influence along LA (pooled over seeds)",
            x_labels: xl.clone(),
            x_desc: "cell aspect ratio a/b",
            y_labels: yl.clone(),
            y_desc: "contraction (%)",
            values: t(&p.zone_la),
            bar_desc: "zone r / r0 (from the centre)",
            none_label: "none (E_R < 1 at the surface)",
            annotate: p.aspect_ratios.len() * p.contraction.len() <= 120,
        };
        add(
            "fig5_zone_of_influence",
            render(
                dir,
                "fig5_zone_of_influence",
                |r| heatmap::draw(r, &z),
                |r| heatmap::draw(r, &z),
            ),
        )?;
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
            title: "Fig. 5, second panel: spread of the per-seed zones (max - min)",
            values: t(&spread),
            bar_desc: "spread of r / r0",
            none_label: "no seed has a zone",
            ..z
        };
        add(
            "fig5_zone_spread",
            render(
                dir,
                "fig5_zone_spread",
                |r| heatmap::draw(r, &sz),
                |r| heatmap::draw(r, &sz),
            ),
        )?;
        // Fig. 4: E_R profiles for the least and most elongated cells.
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
            let title = format!(
                "Fig. 4: E_R = E_stretch / E_bend, AR {ar} ({} seeds pooled)",
                m.len()
            );
            let plot = Plot {
                title: &title,
                x_desc: "distance from the cell surface (um)",
                y_desc: "E_R",
                log_y: true,
                unit_line: true,
                series,
            };
            let name = format!("fig4_energy_ratio_ar{ar}");
            add(
                &name,
                render(
                    dir,
                    &name,
                    |r| curves::draw(r, &plot),
                    |r| curves::draw(r, &plot),
                ),
            )?;
        }
        // Fig. 3 j-l: SED profiles at 25 %.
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
            title: "Fig. 3 j-l: strain energy density at 25 % contraction",
            x_desc: "distance from the cell surface (um)",
            y_desc: "SED (J/m^3)",
            log_y: true,
            unit_line: false,
            series,
        };
        add(
            "fig3_sed_profiles",
            render(
                dir,
                "fig3_sed_profiles",
                |r| curves::draw(r, &plot),
                |r| curves::draw(r, &plot),
            ),
        )?;
        // Fig. 11: dS against contraction; Fig. 10: orientation histograms.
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
        if !series.is_empty() {
            let plot = Plot {
                title: "Fig. 11: alignment dS = S - S_initial (mean over seeds)",
                x_desc: "contraction (%)",
                y_desc: "dS",
                log_y: false,
                unit_line: false,
                series,
            };
            add(
                "fig11_alignment",
                render(
                    dir,
                    "fig11_alignment",
                    |r| curves::draw(r, &plot),
                    |r| curves::draw(r, &plot),
                ),
            )?;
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
                    label: "SA sector, after".into(),
                    points: hist(&last.1.histogram),
                    color: palette(0),
                    dashed: false,
                },
            ];
            let title = format!(
                "Fig. 10: fiber orientation around an AR {hi} cell ({})",
                m[0].id
            );
            let plot = Plot {
                title: &title,
                x_desc: "angle from the sector's axis (degrees)",
                y_desc: "length fraction (%)",
                log_y: false,
                unit_line: false,
                series,
            };
            add(
                "fig10_orientation",
                render(
                    dir,
                    "fig10_orientation",
                    |r| curves::draw(r, &plot),
                    |r| curves::draw(r, &plot),
                ),
            )?;
        }
    }
    if let Some(p) = &fa.two {
        let z = Heatmap {
            title: "Fig. 6e: critical contraction for two cells to interact",
            x_labels: p.separations_um.iter().map(|d| format!("{d}")).collect(),
            x_desc: "centre separation (um)",
            y_labels: p.aspect_ratios.iter().map(|a| format!("{a}")).collect(),
            y_desc: "cell aspect ratio a/b",
            values: p.critical.clone(),
            bar_desc: "critical contraction",
            none_label: "no tract (non-interacting)",
            annotate: true,
        };
        add(
            "fig6e_critical_contraction",
            render(
                dir,
                "fig6e_critical_contraction",
                |r| heatmap::draw(r, &z),
                |r| heatmap::draw(r, &z),
            ),
        )?;
    }
    // Strain maps: one seed per single-cell aspect ratio at 25 %, and the most
    // elongated, closest two-cell pair at its last step.
    let f = ResultFile::open(file)?;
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
        let data = load_scene(&f, &s.id, true)?;
        let k = step_near(&data.contraction, 0.25);
        let half = [s.semi_axes_um[0] + 25.0, s.semi_axes_um[0].max(15.0) + 20.0];
        let title = format!(
            "Fig. 3: fiber strain, AR {} at {:.0} % contraction ({})",
            s.aspect_ratio,
            100.0 * data.contraction[k],
            s.id
        );
        let name = format!("fig3_strain_ar{}", s.aspect_ratio);
        add(
            &name,
            render(
                dir,
                &name,
                |r| strain_map::draw(r, &data, k, half, &title),
                |r| strain_map::draw(r, &data, k, half, &title),
            ),
        )?;
        // SED map (Fig. 3 g-i) and displacement map with the |u| > 1 um zone (Fig. 7).
        let sed = fibernet_analysis::sed::map(&data, &data.energy[k], 1.0, half);
        let title = format!(
            "Fig. 3: strain energy density, AR {} at {:.0} % ({})",
            s.aspect_ratio,
            100.0 * data.contraction[k],
            s.id
        );
        let m = RasterMap {
            title: &title,
            raster: &sed,
            log: true,
            bar_desc: "log10 SED (J/m^3)",
            cells: &data.cells,
            threshold: None,
        };
        let name = format!("fig3_sed_map_ar{}", s.aspect_ratio);
        add(
            &name,
            render(dir, &name, |r| raster::draw(r, &m), |r| raster::draw(r, &m)),
        )?;
        let last = data.contraction.len() - 1;
        let u = fibernet_analysis::displacement::magnitude_map(
            &data,
            &data.displacement[last],
            1.0,
            half,
        );
        let title = format!(
            "Fig. 7: displacement |u|, AR {} at {:.0} % (red: |u| > 1 um)",
            s.aspect_ratio,
            100.0 * data.contraction[last]
        );
        let m = RasterMap {
            title: &title,
            raster: &u,
            log: false,
            bar_desc: "|u| (um)",
            cells: &data.cells,
            threshold: Some(1.0),
        };
        let name = format!("fig7_displacement_ar{}", s.aspect_ratio);
        add(
            &name,
            render(dir, &name, |r| raster::draw(r, &m), |r| raster::draw(r, &m)),
        )?;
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
        let data = load_scene(&f, &s.id, true)?;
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
        add(
            "fig6_strain_two_cells",
            render(
                dir,
                "fig6_strain_two_cells",
                |r| strain_map::draw(r, &data, k, half, &title),
                |r| strain_map::draw(r, &data, k, half, &title),
            ),
        )?;
    }
    Ok(names)
}

/// Run the command.
pub fn run(args: PlotArgs) -> Result<()> {
    let fa = compute(&args.file, true)?;
    let names = plot_all(&args.file, &fa, &args.output)?;
    eprintln!(
        "wrote {} figures (PNG and SVG) to {}: {}",
        names.len(),
        args.output.display(),
        names.join(", ")
    );
    Ok(())
}
