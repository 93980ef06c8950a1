//! Heat maps of the calibration map over `L / l_c` x `kappa`: the two
//! knees (with the paper's ~10 % as a contour), `W(10 %)` at 3 mg/ml (with
//! the paper's 50 J/m^3) and the fiber modulus that gives 50 J/m^3.

use super::heatmap::Heatmap;
use super::{Chart, Figure};
use crate::calibration::{CalibrationMap, CalibrationPoint, PAPER_KNEE, PAPER_W10_J_M3};
use crate::file::FileAnalysis;

/// "1 seed", "2 seeds".
fn seeds(n: usize) -> String {
    if n == 1 {
        "1 seed".to_string()
    } else {
        format!("{n} seeds")
    }
}

/// Per point its seeds and, where `why` says, why it has no value.
fn notes(
    m: &CalibrationMap,
    why: impl Fn(&CalibrationPoint) -> Option<&'static str>,
) -> Vec<Vec<String>> {
    m.points
        .iter()
        .map(|row| {
            row.iter()
                .map(|p| {
                    p.as_ref().map_or(String::new(), |p| match why(p) {
                        Some(w) => format!("{}, {w}", seeds(p.seeds)),
                        None => seeds(p.seeds),
                    })
                })
                .collect()
        })
        .collect()
}

fn heatmap(m: &CalibrationMap, title: &str, bar: &str, none: &str) -> Heatmap {
    Heatmap {
        title: title.to_string(),
        x_labels: m
            .length_over_spacing
            .iter()
            .map(|x| format!("{x}"))
            .collect(),
        x_desc: "L / l_c".into(),
        y_labels: m.kappa.iter().map(|k| format!("{k:.1e}")).collect(),
        y_desc: "kappa = (r / (2 l_c))^2".into(),
        values: Vec::new(),
        notes: notes(m, |_| None),
        bar_desc: bar.to_string(),
        none_label: none.to_string(),
        annotate: true,
        nonnegative: true,
        contour: None,
        colour_cap: None,
        range: None,
        none_text: "none".into(),
    }
}

/// The calibration figures, when the file holds a map.
pub fn figures(fa: &FileAnalysis, out: &mut Vec<Figure>) {
    let Some(m) = &fa.calibration else { return };
    let max = m
        .points
        .iter()
        .flatten()
        .flatten()
        .map(|p| p.strain_max)
        .fold(0.0, f64::max);
    let knee = |f: fn(&CalibrationPoint) -> f64, title: &str, energy: bool| {
        Heatmap {
        values: m.values(|p| 100.0 * f(p)),
        notes: notes(m, |p| {
            if f(p).is_finite() {
                None
            } else if energy && p.stretch_from_start {
                Some("stretch from start")
            } else {
                Some("no knee in sweep")
            }
        }),
        contour: Some((
            100.0 * PAPER_KNEE,
            format!("paper: knee ~{:.0} %", 100.0 * PAPER_KNEE),
        )),
        ..heatmap(
            m,
            title,
            "knee strain (%)",
            &format!(
                "no knee up to the sweep's largest strain ({:.0} %), or stretching dominant from its first step (as noted in the cell)",
                100.0 * max
            ),
        )
    }
    };
    let push = |out: &mut Vec<Figure>, name: &str, h: Heatmap| {
        out.push(Figure {
            name: name.to_string(),
            chart: Chart::Heatmap(h),
        })
    };
    push(
        out,
        "calibration_knee_energy",
        knee(
            |p| p.knee_energy,
            "Calibration: energy knee (stretching overtakes bending)",
            true,
        ),
    );
    push(
        out,
        "calibration_knee_modulus",
        knee(
            |p| p.knee_modulus,
            "Calibration: stiffening knee (tangent modulus 2 G0)",
            false,
        ),
    );
    push(
        out,
        "calibration_w10",
        Heatmap {
            values: m.values(|p| p.w10_3mg_j_m3()),
            contour: Some((PAPER_W10_J_M3, format!("paper: {PAPER_W10_J_M3:.0} J/m^3"))),
            ..heatmap(
                m,
                "Calibration: W(10 %) at 3 mg/ml, fiber E as simulated",
                "W(10 %) (J/m^3)",
                "the sweep does not reach 10 %",
            )
        },
    );
    push(
        out,
        "calibration_young_modulus",
        Heatmap {
            values: m.values(|p| p.young_for_paper_w10_pa() / 1e6),
            // The paper's "a few 100 MPa" ends near 1 GPa; colours stop at
            // 2 GPa so that range is readable (larger values keep their numbers).
            contour: Some((1000.0, "1 GPa: the top of a few 100 MPa".into())),
            colour_cap: Some(2000.0),
            range: None,
            none_text: "none".into(),
            ..heatmap(
                m,
                "Calibration: fiber E giving W(10 %) = 50 J/m^3 at 3 mg/ml",
                "E (MPa)",
                "the sweep does not reach 10 %",
            )
        },
    );
}
