//! Figures of the gel rheology: Figure 8 (shear stress against strain per
//! concentration, mean over seeds with the seed spread shaded, on linear
//! and on log-log axes) and Figure 9 (stretching and bending shares of the
//! energy against strain, (a) for one fiber, (b) for a network, with the
//! knee where they cross).

use plotters::style::RGBColor;

use super::curves::{palette, Band, Plot, Series};
use super::{Chart, Figure};
use crate::file::FileAnalysis;
use crate::rheology::RheologyGroup;

fn figure(name: &str, plot: Plot) -> Figure {
    Figure {
        name: name.to_string(),
        chart: Chart::Curves(plot),
    }
}

/// The label of a group: its concentration, with `L / l_c` and `kappa`
/// when several groups share it.
fn label(g: &RheologyGroup, all: &[RheologyGroup]) -> String {
    let same = all
        .iter()
        .filter(|o| o.network.concentration_mg_ml == g.network.concentration_mg_ml)
        .count();
    let base = g.network.label();
    let base = if same > 1 {
        format!(
            "{base}, L/l_c {:.1}, kappa {:.1e}",
            g.network.length_over_spacing(),
            g.network.kappa()
        )
    } else {
        base
    };
    let n = g.ids.len();
    format!("{base} ({n} seed{})", if n == 1 { "" } else { "s" })
}

fn stress_plot(groups: &[RheologyGroup], log: bool) -> Plot {
    let mut series = Vec::new();
    let mut bands = Vec::new();
    for (k, g) in groups.iter().enumerate() {
        let color = palette(k);
        let pct = |i: usize| 100.0 * g.strain[i];
        series.push(Series {
            label: label(g, groups),
            points: (0..g.strain.len())
                .map(|i| (pct(i), g.stress_mean_pa[i]))
                .collect(),
            color,
            dashed: false,
        });
        let band: Vec<(f64, f64, f64)> = (0..g.strain.len())
            .filter(|&i| g.stress_std_pa[i].is_finite())
            .map(|i| {
                let (m, s) = (g.stress_mean_pa[i], g.stress_std_pa[i]);
                (pct(i), m - s, m + s)
            })
            .collect();
        if !band.is_empty() {
            bands.push(Band {
                points: band,
                color,
                label: "mean +- one s.d. over the seeds".into(),
            });
        }
    }
    Plot {
        title: format!(
            "Fig. 8: simple shear{}, mean +- one seed s.d.",
            if log { " (log-log)" } else { "" }
        ),
        x_desc: "shear strain (%)".into(),
        y_desc: "shear stress (Pa)".into(),
        log_x: log,
        log_y: log,
        unit_line: false,
        series,
        bands,
        notes: Vec::new(),
        spans: Vec::new(),
    }
}

/// Stretching and bending share against strain (%), with the knee.
fn shares_plot(title: String, strain: &[f64], shares: &[[f64; 3]], knee: Option<f64>) -> Plot {
    let pts = |i: usize| -> Vec<(f64, f64)> {
        strain
            .iter()
            .zip(shares)
            .map(|(g, s)| (100.0 * g, s[i]))
            .collect()
    };
    let mut series = vec![
        Series {
            label: "stretching".into(),
            points: pts(0),
            color: RGBColor(214, 39, 40),
            dashed: false,
        },
        Series {
            label: "bending".into(),
            points: pts(1),
            color: RGBColor(31, 119, 180),
            dashed: false,
        },
        Series {
            label: "shear".into(),
            points: pts(2),
            color: RGBColor(127, 127, 127),
            dashed: false,
        },
    ];
    if let Some(k) = knee {
        series.push(Series {
            label: format!("knee (E_R = 1) {:.1} %", 100.0 * k),
            points: vec![(100.0 * k, 0.0), (100.0 * k, 1.0)],
            color: RGBColor(0, 0, 0),
            dashed: true,
        });
    }
    Plot {
        title,
        x_desc: "strain (%)".into(),
        y_desc: "share of the strain energy".into(),
        log_x: true,
        log_y: false,
        unit_line: false,
        series,
        bands: Vec::new(),
        notes: Vec::new(),
        spans: Vec::new(),
    }
}

/// `v` at two significant figures ("980", "29000", "0.012").
fn sig2(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    let r = (v / 10f64.powi(e - 1)).round() * 10f64.powi(e - 1);
    super::curves::tick(r)
}

/// Stress (or force) against strain on log-log axes with the stored
/// small-strain fit `G0 gamma` over its steps, extended as a dashed guide,
/// the bilinear fit of the whole curve ([`crate::bilinear`], dashed black
/// as the paper draws it) and the knees: the curve Figure 9's caption
/// describes.
fn stress_strain_plot(
    title: String,
    y_desc: &str,
    strain: &[f64],
    stress: &[f64],
    summary: &crate::rheology::CurveSummary,
    unit: &str,
) -> Plot {
    let curve: Vec<(f64, f64)> = strain
        .iter()
        .zip(stress)
        .map(|(&g, &t)| (100.0 * g, t))
        .collect();
    let gmax = strain.iter().copied().fold(0.0, f64::max);
    let mut series = vec![Series {
        label: "simulated".into(),
        points: curve,
        color: RGBColor(31, 119, 180),
        dashed: false,
    }];
    if summary.g0.is_finite() && summary.g0 > 0.0 {
        let fit: Vec<(f64, f64)> = strain
            .iter()
            .filter(|&&g| g > 0.0 && g <= gmax)
            .map(|&g| (100.0 * g, summary.g0 * g))
            .collect();
        series.push(Series {
            label: format!(
                "G0 gamma, G0 = {} {unit} (fit to {:.1} %)",
                sig2(summary.g0),
                100.0 * summary.g0_fit_max_strain
            ),
            points: fit,
            color: RGBColor(127, 127, 127),
            dashed: true,
        });
    }
    if let Some(b) = summary.bilinear {
        series.push(Series {
            label: format!(
                "bilinear fit: slopes {} and {} {unit}, break at {:.1} %",
                sig2(b.slope_initial),
                sig2(b.slope_late),
                100.0 * b.knee_strain
            ),
            // The samples and the break itself, so the corner is drawn.
            points: {
                let mut g: Vec<f64> = strain.iter().copied().filter(|&g| g > 0.0).collect();
                g.push(b.knee_strain);
                g.sort_by(f64::total_cmp);
                g.iter()
                    .map(|&g| (100.0 * g, b.at(g)))
                    .filter(|p| p.1 > 0.0)
                    .collect()
            },
            color: RGBColor(0, 0, 0),
            dashed: true,
        });
    }
    let lo = stress
        .iter()
        .copied()
        .filter(|v| *v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let hi = stress.iter().copied().fold(0.0, f64::max);
    for (knee, label, color) in [
        (
            summary.knee_energy_strain,
            "energy knee (E_R = 1)",
            RGBColor(214, 39, 40),
        ),
        (
            summary.knee_modulus_strain,
            "tangent modulus 2 G0",
            RGBColor(44, 160, 44),
        ),
    ] {
        if let Some(k) = knee.filter(|k| k.is_finite() && *k > 0.0 && lo.is_finite()) {
            series.push(Series {
                label: format!("{label} {:.1} %", 100.0 * k),
                points: vec![(100.0 * k, lo), (100.0 * k, hi)],
                color,
                dashed: false,
            });
        }
    }
    Plot {
        title,
        x_desc: "strain (%)".into(),
        y_desc: y_desc.into(),
        log_x: true,
        log_y: true,
        unit_line: false,
        series,
        bands: Vec::new(),
        notes: Vec::new(),
        spans: Vec::new(),
    }
}

/// The group Figure 9b shows: 3 mg/ml when present, else the middle one.
pub fn network_group(groups: &[RheologyGroup]) -> Option<&RheologyGroup> {
    groups
        .iter()
        .find(|g| g.network.concentration_mg_ml == Some(3.0))
        .or_else(|| groups.get(groups.len() / 2))
}

/// Figures 8 and 9, when the file has shear ensembles or a fiber.
pub fn figures(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let groups = &fa.rheology;
    if !groups.is_empty() {
        out.push(figure("fig8_shear_stress", stress_plot(groups, false)));
        out.push(figure(
            "fig8_shear_stress_loglog",
            stress_plot(groups, true),
        ));
    }
    // The fiber the report's claim reads: the network's own fiber length
    // (that of the 3 mg/ml shear ensemble), else the longest run.
    let network_l = groups
        .iter()
        .find(|g| g.network.concentration_mg_ml == Some(3.0))
        .or(groups.first())
        .map(|g| g.network.fiber_length_um);
    let fiber = network_l
        .and_then(|l| {
            fa.fibers
                .iter()
                .find(|f| (f.length_um - l).abs() < 1e-9 * l)
        })
        .or_else(|| {
            fa.fibers
                .iter()
                .max_by(|a, b| a.length_um.total_cmp(&b.length_um))
        });
    if let Some(f) = fiber {
        out.push(figure(
            "fig9a_fiber_energy",
            shares_plot(
                format!(
                    "Fig. 9a: one fiber, L = {} um at {} deg, top moved sideways",
                    f.length_um, f.angle_deg
                ),
                &f.strain,
                &f.shares,
                f.summary.knee_energy_strain,
            ),
        ));
        out.push(figure(
            "fig9a_fiber_force",
            stress_strain_plot(
                format!(
                    "Fig. 9a: one fiber, L = {} um at {} deg: sideways force against strain",
                    f.length_um, f.angle_deg
                ),
                "x reaction at the top (pN)",
                &f.strain,
                &f.force_x_pn,
                &f.summary,
                "pN",
            ),
        ));
    }
    if let Some(g) = network_group(groups) {
        out.push(figure(
            "fig9b_network_energy",
            shares_plot(
                format!(
                    "Fig. 9b: network in shear, {} (energy pooled)",
                    label(g, groups)
                ),
                &g.strain,
                &g.shares,
                g.pooled.knee_energy_strain,
            ),
        ));
        out.push(figure(
            "fig9b_network_stress",
            stress_strain_plot(
                format!(
                    "Fig. 9b: network in shear, {}: stress against strain (mean over seeds)",
                    label(g, groups)
                ),
                "shear stress (Pa)",
                &g.strain,
                &g.stress_mean_pa,
                &g.pooled,
                "Pa",
            ),
        ));
    }
}
