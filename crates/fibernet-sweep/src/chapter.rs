//! A study's chapter: the atlas of what each model choice does to each
//! headline number (`fibernet_analysis::study::atlas`) stored into `/study`
//! of the result file, its figures, and `study.md` with the coverage of the
//! planned grid. Written by `fibernet study` and by `fibernet reproduce
//! --sweep STUDY.toml`.

use std::path::Path;

use fibernet_analysis::figures::{render, study as study_figures};
use fibernet_analysis::report::study::markdown;
use fibernet_analysis::study::{atlas, VariantRef};
use fibernet_core::record::Status;
use fibernet_store::sweepfile::SweepFile;

use crate::error::SweepError;
use crate::plan::{Planned, SweepSpec};
use crate::study::{Change, Variant};

fn io(path: &Path, cause: std::io::Error) -> SweepError {
    SweepError::Io {
        path: path.display().to_string(),
        cause,
    }
}

/// The study.md section on what of the planned grid the file holds
/// (written by `fibernet_analysis::report::study::coverage`).
fn coverage(plan: &[Planned], results: &Path, exceptions: &[String]) -> Result<String, SweepError> {
    let status = SweepFile::open(results)?.statuses()?;
    let planned: Vec<&str> = plan.iter().map(|p| p.id.as_str()).collect();
    let complete = |id: &str| status.get(id) == Some(&Some(Status::Complete));
    Ok(fibernet_analysis::report::study::coverage(
        &planned, &complete, exceptions,
    ))
}

/// Analyse the study's scenes in `results` (already read into `fa`) and
/// write its chapter: the atlas into `/study` of the file, the figures into
/// `output/figures` and `output/study.md`. Returns the chapter's Markdown
/// and the number of figures. Shared by `fibernet study` and `reproduce
/// --sweep STUDY.toml`.
pub fn write_chapter(
    spec: &SweepSpec,
    variants: &[Variant],
    name: &str,
    results: &Path,
    output: &Path,
    fa: &fibernet_analysis::file::FileAnalysis,
) -> Result<(String, usize), SweepError> {
    let refs: Vec<VariantRef> = variants
        .iter()
        .map(|v| VariantRef {
            label: v.label.clone(),
            axis: v.axis.clone(),
            value: match &v.change {
                Change::Base => "-".into(),
                Change::Model(_, x) | Change::Measure(_, x, _) => x.clone(),
                Change::Point(note) => note.clone(),
            },
            scenes: v.scenes().to_string(),
            rule: v.rule(),
        })
        .collect();
    let a = atlas(name, &fa.scenes, &refs);
    fibernet_store::study::store_atlas(results, &a)?;
    let dir = output.join("figures");
    std::fs::create_dir_all(&dir).map_err(|cause| io(&dir, cause))?;
    let mut files = Vec::new();
    for f in study_figures::figures(&a) {
        let drawn = render(&dir, &f).map_err(|cause| SweepError::Figures {
            dir: dir.display().to_string(),
            cause,
        })?;
        for p in drawn {
            files.push(p.strip_prefix(output).map(|q| q.to_path_buf()).unwrap_or(p));
        }
    }
    let mut md = markdown(&a, &files);
    let cover = coverage(&spec.plan()?, results, &fa.exceptions())?;
    md = match md.find("## Quantities") {
        Some(k) => format!("{}{cover}\n{}", &md[..k], &md[k..]),
        None => format!("{md}\n{cover}"),
    };
    let path = output.join("study.md");
    std::fs::write(&path, &md).map_err(|cause| io(&path, cause))?;
    Ok((md, files.len() / 2))
}
