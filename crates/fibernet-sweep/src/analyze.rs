//! Analysing a result file: every scene's records read from the file
//! (`fibernet-store`), measured by `fibernet-analysis`, and the analysis
//! stored back in the same file. The store only encodes and decodes; the
//! running of the measures over a file lives here, beside the runner.

use std::path::Path;

use fibernet_analysis::analysis::Options;
use fibernet_analysis::figures::{paper, render};
use fibernet_analysis::file::{analyze_all, FileAnalysis, Source};
use fibernet_analysis::AnalysisError;
use fibernet_core::record::SceneRecord;
use fibernet_store::file::ResultFile;
use fibernet_store::StoreError;

use crate::error::SweepError;

/// An open result file as the analysis's source of scene records (the
/// figures read their fields through it).
pub struct FileSource<'a>(pub &'a ResultFile);

impl Source for FileSource<'_> {
    fn scene_ids(&self) -> Result<Vec<String>, AnalysisError> {
        self.0
            .scene_ids()
            .map_err(|e| AnalysisError::Source(Box::new(e)))
    }
    fn record(&self, id: &str, fields: bool) -> Result<SceneRecord, AnalysisError> {
        self.0
            .record(id, fields)
            .map_err(|e| AnalysisError::Source(Box::new(e)))
    }
}

/// Analyse every scene of the file at `path` with options `o` and store
/// the analysis in it; `progress` sees every scene analysed.
pub fn analyze_file(
    path: &Path,
    o: &Options,
    progress: &mut dyn FnMut(&str),
) -> Result<FileAnalysis, SweepError> {
    let fa = {
        let f = ResultFile::open(path)?;
        analyze_all(&FileSource(&f), o, progress).map_err(|cause| match cause {
            // The file's own error, not a measure's: as the store gave it.
            AnalysisError::Source(e) => match e.downcast::<StoreError>() {
                Ok(e) => SweepError::Store(*e),
                Err(e) => SweepError::Analysis {
                    path: path.display().to_string(),
                    cause: AnalysisError::Source(e),
                },
            },
            cause => SweepError::Analysis {
                path: path.display().to_string(),
                cause,
            },
        })?
    };
    fibernet_store::analysis::store(path, &fa)?;
    Ok(fa)
}

/// Draw every figure the analysis `fa` of the file at `path` allows into
/// `dir` (PNG and SVG); returns the figure names.
pub fn plot_file(path: &Path, fa: &FileAnalysis, dir: &Path) -> Result<Vec<String>, SweepError> {
    std::fs::create_dir_all(dir).map_err(|cause| SweepError::Io {
        path: dir.display().to_string(),
        cause,
    })?;
    let f = ResultFile::open(path)?;
    let analysis = |cause| SweepError::Figures {
        dir: dir.display().to_string(),
        cause,
    };
    let figures = paper::figures(fa, &FileSource(&f)).map_err(analysis)?;
    for fig in &figures {
        render(dir, fig).map_err(analysis)?;
    }
    Ok(figures.into_iter().map(|f| f.name).collect())
}
