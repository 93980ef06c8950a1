//! One caption per figure of the report: the paper's panel it stands for,
//! what it draws, the contraction or strain, and the seeds behind it (read
//! from the analysis, not assumed).

use crate::file::FileAnalysis;

/// The seeds of the single cells of aspect ratio `ar` ("2 seeds").
fn single_seeds(fa: &FileAnalysis, ar: f64) -> String {
    let n = fa
        .scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && (s.aspect_ratio - ar).abs() < 1e-9)
        .count();
    seeds(n)
}

fn seeds(n: usize) -> String {
    format!("{n} seed{}", if n == 1 { "" } else { "s" })
}

/// The seeds per aspect ratio of the single cells ("AR 1: 2 seeds, AR 16: 2 seeds").
fn all_single_seeds(fa: &FileAnalysis) -> String {
    let ars = super::single_aspect_ratios(&fa.scenes);
    ars.iter()
        .map(|&a| format!("AR {a}: {}", single_seeds(fa, a)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The aspect ratio in a figure name ending `_ar{X}`.
fn ar_of(name: &str) -> Option<f64> {
    name.rsplit_once("_ar").and_then(|(_, a)| a.parse().ok())
}

/// The caption of the figure `name`, or an empty string for a figure this
/// table does not know (the report then shows its name alone).
pub fn caption(name: &str, fa: &FileAnalysis) -> String {
    let pairs = seeds(
        fa.scenes
            .iter()
            .filter(|s| s.separation_um.is_some())
            .count(),
    );
    let shear: usize = fa.rheology.iter().map(|g| g.ids.len()).sum();
    let shear3 = fa
        .rheology
        .iter()
        .find(|g| g.network.concentration_mg_ml == Some(3.0))
        .map_or("no 3 mg/ml ensemble".into(), |g| seeds(g.ids.len()));
    let ar = ar_of(name);
    let one = |what: &str| {
        format!(
            "{what} One network of the {} the AR {} cells pool (the scene is named in the title).",
            ar.map_or("?".into(), |a| single_seeds(fa, a)),
            ar.map_or("?".into(), |a| a.to_string())
        )
    };
    match name {
        "fig3_sed_profiles" => format!(
            "Paper Fig. 3 j-l. Strain energy density of the {} um rings along LA and SA against r / r0 from the cell centre, at the step nearest 25 % contraction; means over the seeds ({}).",
            fa.options.rings.width_um,
            all_single_seeds(fa)
        ),
        "fig5_zone_of_influence" => format!(
            "Paper Fig. 5. Zone of influence along LA (r / r0 of the last stretching-dominated ring adjoining the cell) over aspect ratio and contraction, from rings pooled over the seeds ({}); where a cell has room, the seeds that have a zone under its value.",
            all_single_seeds(fa)
        ),
        "fig5_zone_spread" => format!(
            "Beside paper Fig. 5. Spread (largest minus smallest) of the per-seed zones of Fig. 5 ({}).",
            all_single_seeds(fa)
        ),
        "fig6_strain_two_cells" => format!(
            "Paper Fig. 6 a-d. Fiber strain between two cells at the largest contraction; one network of the pairs run ({pairs} pair scenes in all)."
        ),
        "fig6e_critical_contraction" => format!(
            "Paper Fig. 6e. Critical contraction at which a stretching-dominated tract joins two cells, over aspect ratio and separation: the contraction by which at least half the seeds of each pair formed a tract (the lower median of the seeds' values; none where more than half form none), which cannot fall outside the seeds' values as a pooled strip can ({pairs} pair scenes in all); where a cell has room, how many seeds form a tract and their range under its value."
        ),
        "fig10_orientation" => format!(
            "Paper Fig. 10. Fiber orientation distribution around the most elongated cell run, before and at the largest contraction, and the sector within 5 degrees of the axes that the alignment claims read ({}).",
            single_seeds(fa, super::single_aspect_ratios(&fa.scenes).last().copied().unwrap_or(f64::NAN))
        ),
        "fig11_alignment" => format!(
            "Paper Fig. 11. Alignment dS = S - S_initial along LA and SA against contraction, means over the seeds ({}).",
            all_single_seeds(fa)
        ),
        "fig7a_network_ar1" | "fig7b_sheet_ar1" => format!(
            "Paper Fig. 7a-b. Displacement |u| around a circular cell at the largest contraction in the network (one of {}) and in the neo-Hookean sheet of the networks' G0, with the |u| = 1 um contour.",
            single_seeds(fa, 1.0)
        ),
        "fig7c_network_pair_ar1" | "fig7d_sheet_pair_ar1" => {
            "Paper Fig. 7c-d. Displacement |u| around two circular cells 50 um apart at the largest contraction, in the network (one network) and in the neo-Hookean sheet, with the |u| = 1 um contour.".into()
        }
        "fig7e_displacement_decay" => format!(
            "Paper Fig. 7e. Decay of |u| with r / r0 from the centre of a circular cell at the largest contraction: the networks ({}) and the sheet.",
            single_seeds(fa, 1.0)
        ),
        "fig7f_displacement_extent" => format!(
            "Paper Fig. 7f. Extent (r / r0) of the connected |u| > 1 um region around a circular cell against contraction: the networks ({}, with their range) and the sheet.",
            single_seeds(fa, 1.0)
        ),
        "fig8_shear_stress" | "fig8_shear_stress_loglog" => format!(
            "Paper Fig. 8. Shear stress against strain of square boxes in simple shear at each concentration run ({} boxes in all), {} axes.",
            shear,
            if name.ends_with("loglog") { "logarithmic" } else { "linear" }
        ),
        "fig9a_fiber_energy" => {
            "Paper Fig. 9a. One fiber of the network's length clamped at its base, its top moved sideways: the stretching and bending shares of its energy against strain (the fiber the report's claim reads).".into()
        }
        "fig9a_fiber_force" => {
            "Beside paper Fig. 9a. The same fiber's sideways force against strain, with its small-strain fit, the least-squares bilinear fit of the whole curve (black, the paper's dashed lines; fitted to the stresses themselves, so the large strains weigh most) and the knees.".into()
        }
        "fig9b_network_energy" => format!(
            "Paper Fig. 9b. The 3 mg/ml networks in simple shear: the stretching and bending shares of the energy against strain ({shear3})."
        ),
        "fig9b_network_stress" => format!(
            "Beside paper Fig. 9b. The 3 mg/ml networks' shear stress against strain with the small-strain fit G0 gamma, the least-squares bilinear fit of the whole curve (black, the paper's dashed lines; fitted to the stresses themselves, so the large strains weigh most) and both knees ({shear3})."
        ),
        _ if name.starts_with("fig3_strain_ar") => one(
            "Paper Fig. 3 a-c. Fiber strain around the cell at 25 % contraction.",
        ),
        _ if name.starts_with("fig3_sed_map_ar") => one(
            "Paper Fig. 3 d-i. Strain energy density around the cell at 25 % contraction.",
        ),
        _ if name.starts_with("fig7_displacement_ar") => one(
            "Paper Fig. 7. Displacement |u| around the cell at the largest contraction, with the |u| = 1 um contour; one colour range for every aspect ratio.",
        ),
        _ if name.starts_with("fig4_energy_ratio_ar") => format!(
            "Paper Fig. 4. Ring E_R = E_stretch / E_bend along LA and SA against r / r0 from the cell centre, at the steps nearest 10, 25, 40 and 50 % contraction, rings pooled over {} of AR {}.",
            ar.map_or("?".into(), |a| single_seeds(fa, a)),
            ar.map_or("?".into(), |a| a.to_string())
        ),
        "fig4c_energy_ratio_la" | "fig4d_energy_ratio_sa" => format!(
            "Paper Fig. 4{}. Ring E_R along {} against r / r0 from the cell centre at the step nearest 50 % contraction, one curve per aspect ratio, rings pooled over its seeds (the per-seed range shaded; the line E_R = 1 divides bending from stretching).",
            if name.contains("_la") { "c" } else { "d" },
            if name.contains("_la") { "LA" } else { "SA" }
        ),
        _ if name.starts_with("calibration_") => {
            "This model's calibration map (beside paper Fig. 9b): each point one shear box at its L / l_c and kappa, mapped to 3 mg/ml.".into()
        }
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aspect_ratio_from_the_name() {
        assert_eq!(ar_of("fig3_strain_ar16"), Some(16.0));
        assert_eq!(ar_of("fig4_energy_ratio_ar1"), Some(1.0));
        assert_eq!(ar_of("fig5_zone_of_influence"), None);
    }
}
