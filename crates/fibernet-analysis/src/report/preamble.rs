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
        .filter(|e| e.boundary_share > 0.02)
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
        format!(
            "Results: `results.h5` ({:.1} MB; h5py), `results.xmf` (ParaView), figures in `figures/`.",
            f.file_bytes as f64 / 1e6
        ),
    ];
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
