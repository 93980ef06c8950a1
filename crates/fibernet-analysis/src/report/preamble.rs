//! The paragraphs that open the report: what ran, the model, what was
//! pooled, and where the results are.

use crate::file::FileAnalysis;

/// What a report says of the run that made it.
#[derive(Debug, Clone)]
pub struct RunFacts {
    /// Preset or sweep file name.
    pub preset: String,
    /// Seeds of the sweep.
    pub seeds: Vec<u64>,
    /// The model in one sentence.
    pub model: String,
    /// Scenes of the sweep.
    pub scenes: usize,
    /// Scenes that failed in this invocation.
    pub failed_now: usize,
    /// Wall time of this invocation, s.
    pub wall_time_s: f64,
    /// Size of the result file, bytes.
    pub file_bytes: u64,
}

/// The paragraphs that open the report: what ran, the model, what was
/// pooled, and where the results are.
pub fn preamble(f: &RunFacts, fa: &FileAnalysis) -> Vec<String> {
    let compute: f64 = fa
        .table
        .iter()
        .map(|e| e.wall_time_s)
        .filter(|t| t.is_finite())
        .sum();
    let warned = fa
        .table
        .iter()
        .filter(|e| e.boundary_share > 0.02 && !crate::domain_check::is_twin(e))
        .map(|e| e.id.clone())
        .collect::<Vec<_>>();
    let pooled_seeds = {
        let mut by_ar: Vec<(f64, usize)> = Vec::new();
        for s in fa.scenes.iter().filter(|s| s.separation_um.is_none()) {
            match by_ar.iter_mut().find(|(a, _)| *a == s.aspect_ratio) {
                Some((_, n)) => *n += 1,
                None => by_ar.push((s.aspect_ratio, 1)),
            }
        }
        by_ar.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_ar
            .iter()
            .map(|(a, n)| format!("AR {a}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lines = vec![
        format!(
            "Preset `{}`: {} scenes, seeds {:?}, fibernet {}. This invocation took {:.0} s ({} scenes failed in it); solving every scene in the file took {:.0} s in all.",
            f.preset,
            f.scenes,
            f.seeds,
            env!("CARGO_PKG_VERSION"),
            f.wall_time_s,
            f.failed_now,
            compute
        ),
        format!("Model: {}", f.model),
        format!(
            "Pooled single-cell seeds per aspect ratio: {}. Each number below states the seeds it pools; scenes left out or truncated are listed under Scenes. Boundary check: {} of the scenes hold more than 2 % of their energy within one fiber length of the domain edge{}.",
            if pooled_seeds.is_empty() { "none".into() } else { pooled_seeds },
            warned.len(),
            if warned.is_empty() {
                String::new()
            } else {
                format!(" ({}): their numbers may be affected by the domain size", warned.join(", "))
            }
        ),
    ];
    if let Some(d) = domain_sentence(fa) {
        lines.push(d);
    }
    lines.extend([format!(
        "Results: `results.h5` ({:.1} MB; h5py), `results.xmf` (ParaView), figures in `figures/`.",
        f.file_bytes as f64 / 1e6
    )]);
    if !fa.rheology.is_empty() {
        lines.push(format!(
            "Shear ensembles (simple shear of square boxes, `/phase_diagrams/rheology`, whose `g0_pa` a neo-Hookean sheet reads as its `mu`): {}.",
            fa.rheology
                .iter()
                .map(|g| format!(
                    "{} in {} um boxes, L/l_c {:.1}, kappa {:.1e}, {} seed{}",
                    g.network.label(),
                    g.network.width_um,
                    g.network.length_over_spacing(),
                    g.network.kappa(),
                    g.ids.len(),
                    if g.ids.len() == 1 { "" } else { "s" }
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    lines
}

/// The domain check in one sentence (`None`: no scene has a twin).
fn domain_sentence(fa: &FileAnalysis) -> Option<String> {
    use crate::domain_check::{is_twin, TOLERANCE};
    let checked: Vec<(&str, &crate::domain_check::DomainCheck)> = fa
        .scenes
        .iter()
        .filter_map(|s| s.domain_check.as_ref().map(|d| (s.id.as_str(), d)))
        .collect();
    let twins = fa.table.iter().filter(|e| is_twin(e)).count();
    if checked.is_empty() && twins == 0 {
        return None;
    }
    let mut changes: Vec<f64> = checked
        .iter()
        .map(|c| c.1.largest())
        .filter(|x| x.is_finite())
        .collect();
    changes.sort_by(f64::total_cmp);
    let failed: Vec<&str> = checked
        .iter()
        .filter(|c| c.1.compared() == c.1.er_change.len() && !c.1.passes())
        .map(|c| c.0)
        .collect();
    let partial: Vec<&str> = checked
        .iter()
        .filter(|c| c.1.compared() < c.1.er_change.len())
        .map(|c| c.0)
        .collect();
    let unchecked: Vec<&str> = fa
        .scenes
        .iter()
        .filter(|s| s.domain_check.is_none())
        .map(|s| s.id.as_str())
        .collect();
    let scale = checked.first().map_or(f64::NAN, |c| c.1.scale);
    let grows = if scale.is_finite() && scale > 0.0 {
        format!(
            "clipped to {} of the region per side (so each region is {}x its twin's)",
            super::format::sig(scale, 2),
            super::format::sig(1.0 / scale, 3)
        )
    } else {
        "clipped to a smaller region".to_string()
    };
    let median = match changes.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => changes[n / 2],
        n => 0.5 * (changes[n / 2 - 1] + changes[n / 2]),
    };
    let worst = changes.last().copied().unwrap_or(f64::NAN);
    let passed = checked.iter().filter(|c| c.1.passes()).count();
    let steady = checked
        .iter()
        .filter(|c| c.1.median().is_finite() && c.1.median() <= TOLERANCE)
        .count();
    let mut text = format!(
        "Domain check: {twins} scene{pl} solved again as {its} domain-check twin{pl2}, the same network {grows}; the twins are not pooled. {passed} of {n} compared scenes pass: rings 1-3 E_R (LA and SA; rings with E_R above {free} in both left out) within {t} of the twin's at every step (median of the largest changes {m}, largest {w}); the median change over a scene's steps is within {t} in {steady} of {n}.",
        pl = if twins == 1 { " was" } else { "s were" },
        its = if twins == 1 { "its" } else { "their" },
        pl2 = if twins == 1 { "" } else { "s" },
        n = checked.len(),
        free = crate::domain_check::NEARLY_FREE_OF_BENDING,
        t = super::format::pct(TOLERANCE),
        m = super::format::pct(median),
        w = super::format::pct(worst),
    );
    if !failed.is_empty() {
        text.push_str(&format!(" Above it: {}.", failed.join(", ")));
    }
    if !partial.is_empty() {
        text.push_str(&format!(
            " Compared at only some steps (the twin stopped early, or no ring had a finite ratio): {}.",
            partial.join(", ")
        ));
    }
    if !unchecked.is_empty() {
        text.push_str(&format!(
            " Without a compared twin: {}.",
            unchecked.join(", ")
        ));
    }
    text.push_str(
        " The change is the difference of the twin's and the scene's domain errors, not a bound on the scene's own: if the error falls as L^-p, the scene's own is the change / (1.25^p - 1) at 0.8, about twice the change for p near 1.8 (fibernet docs/model.md, \"Domain check\").",
    );
    Some(text)
}
