//! The report of `fibernet reproduce`: every claim of the paper beside the
//! run's number (`fibernet_analysis::report`), with the run's facts, another
//! run's answers where asked (`--beside`) and a study's chapter, written as
//! `report.md`, `report.html` and `claims.json` beside the result file.

use std::path::Path;
use std::time::Instant;

use fibernet_analysis::analysis::Options;
use fibernet_analysis::file::FileAnalysis;
use fibernet_analysis::report;

use crate::error::SweepError;
use crate::plan::SweepSpec;

/// What the report says of the run it reports.
pub struct ReportRun<'a> {
    /// The sweep (or study) that was run.
    pub spec: &'a SweepSpec,
    /// The result file.
    pub results: &'a Path,
    /// The folder the report goes into.
    pub out: &'a Path,
    /// The analysis options.
    pub options: &'a Options,
    /// Another run's `claims.json` to put beside this run's answers.
    pub beside: Option<&'a Path>,
    /// Scenes of the sweep.
    pub scenes: usize,
    /// Scenes that failed in this invocation.
    pub failed_now: usize,
    /// When the invocation began.
    pub started: Instant,
}

fn io(path: &Path, cause: std::io::Error) -> SweepError {
    SweepError::Io {
        path: path.display().to_string(),
        cause,
    }
}

/// Write `report.md`, `report.html` and `claims.json` of the run `r`
/// (analysis `fa`, figures `figures` drawn) into `r.out`; returns the claims.
pub fn write_report(
    r: &ReportRun<'_>,
    fa: &FileAnalysis,
    figures: &[String],
) -> Result<Vec<report::Claim>, SweepError> {
    let (spec, out, results, options) = (r.spec, r.out, r.results, r.options);
    let mut claims = report::claims(fa);
    if let Some(p) = r.beside {
        let text = std::fs::read_to_string(p).map_err(|cause| io(p, cause))?;
        let other: Vec<report::Claim> =
            serde_json::from_str(&text).map_err(|cause| SweepError::Claims {
                path: p.display().to_string(),
                cause,
            })?;
        report::set_beside(&mut claims, &other);
    }
    let facts = report::RunFacts {
        preset: spec.name().to_string(),
        seeds: spec.seeds().to_vec(),
        model: match &spec {
            SweepSpec::Cell(c) => match &c.provenance {
                Some(p) => format!(
                    "{} Provenance: {p}",
                    c.describe_model(options.rings.width_um)
                ),
                None => c.describe_model(options.rings.width_um),
            },
            SweepSpec::Scenes(s) => format!("scenes of kind {}.", s.kind),
            SweepSpec::Study(s) => format!(
                "study {}: model choices varied one at a time around a base cell sweep (phase diagrams from the base point).",
                s.name
            ),
        },
        scenes: r.scenes,
        failed_now: r.failed_now,
        wall_time_s: r.started.elapsed().as_secs_f64(),
        file_bytes: std::fs::metadata(results).map(|m| m.len()).unwrap_or(0),
    };
    let mut preamble = report::preamble(&facts, fa);
    if let SweepSpec::Cell(c) = &spec {
        if c.far_field.is_some() {
            preamble.push(format!(
                "Far field: the boundary check (and its column beside each claim) reads the energy within one fiber \
                 length of the network region's edge, where the continuum takes over; its 2 % rule was made for a \
                 clamped edge. Domain convergence with the far field was measured apart (fibernet BENCHMARKS.md, \
                 domain convergence): for the calibrated network the zones at 50 % did not change and the cell \
                 pressure changed by 2-6 % from 450 to 800 um; for the default network the cell pressure by at \
                 most 2 % and rings 1-3 by at most 7 % from 100 to 180 um. {}",
                match c.domain.check_scale {
                    Some(_) => "In this run every cell scene also has its own domain check (above).",
                    None => "Other networks: not measured; `[domain] check_scale` measures it per scene.",
                }
            ));
        }
    }
    if let Some(p) = r.beside {
        preamble.push(format!(
            "Beside each claim: the answers of another run, read from `{}`{}.",
            p.display(),
            describe_run(p)
        ));
    }
    // A study's chapter (what each model choice does to each claim) goes
    // into the report and into study.md beside it.
    let mut chapter = String::new();
    if let SweepSpec::Study(study) = &spec {
        let variants = study.variants()?;
        let (md, _) =
            crate::chapter::write_chapter(spec, &variants, &study.name, results, out, fa)?;
        preamble.push(
            "Model choices: the study's chapter closes this report (also in `study.md`, with its figures in `figures/`)."
                .to_string(),
        );
        chapter = format!("\n\n{}\n", demote_headings(&md));
    }
    let title = format!("fibernet reproduce: Nair et al., preset {}", spec.name());
    for (name, text) in [
        (
            "report.md",
            report::markdown(&title, &preamble, &claims, fa, figures) + &chapter,
        ),
        (
            "report.html",
            report::html(&title, &preamble, &claims, fa, figures, &chapter, &|name| {
                std::fs::read(out.join("figures").join(format!("{name}.png"))).ok()
            }),
        ),
        (
            "claims.json",
            serde_json::to_string_pretty(&claims).expect("claims serialise"),
        ),
    ] {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|cause| io(&path, cause))?;
    }
    Ok(claims)
}

/// Markdown with every heading one level deeper (`# T` becomes `## T`), to
/// nest a chapter under a section of the report.
fn demote_headings(md: &str) -> String {
    md.lines()
        .map(|l| {
            if l.starts_with('#') {
                format!("#{l}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// What the run whose `claims.json` is `claims` was (from the `sweep.toml`
/// that `reproduce` leaves beside it): `" (preset quick, seeds [1, 2])"`,
/// or nothing when that file is missing or unreadable.
fn describe_run(claims: &Path) -> String {
    let Some(dir) = claims.parent() else {
        return String::new();
    };
    std::fs::read_to_string(dir.join("sweep.toml"))
        .ok()
        .and_then(|t| SweepSpec::from_toml(&t).ok())
        .map(|s| format!(" (preset {}, seeds {:?})", s.name(), s.seeds()))
        .unwrap_or_default()
}
