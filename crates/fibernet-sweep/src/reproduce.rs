//! `reproduce`: a sweep (a preset or a sweep file) run into
//! `<out>/results.h5`, analysed, plotted and reported (`report.md`,
//! `report.html`, `claims.json`, `figures/`), in one call. Rerunning resumes
//! the sweep; analysis, figures and report are redone. The command line's
//! `fibernet reproduce` and the Python package's `fibernet.reproduce` are
//! this function.

use std::path::{Path, PathBuf};
use std::time::Instant;

use fibernet_analysis::analysis::Options;
use fibernet_analysis::report::Claim;
use fibernet_store::write::FileMeta;

use crate::error::SweepError;
use crate::plan::SweepSpec;
use crate::schedule::{run_sweep, RunOptions, Summary};

/// What to reproduce and how.
#[derive(Debug, Clone)]
pub struct Reproduce<'a> {
    /// The sweep file's text (a preset's: [`crate::presets::text`]).
    pub sweep_toml: &'a str,
    /// The output folder; `None`: `reproduce-<sweep name>`.
    pub out: Option<&'a Path>,
    /// Scenes solved at once.
    pub jobs: usize,
    /// Refuse the sweep when a scene's estimated memory exceeds this, GB.
    pub max_memory_gb: f64,
    /// Pool scenes whose accepted state is a saddle at some step.
    pub include_saddles: bool,
    /// Another run's `claims.json` to show beside this run's answers.
    pub beside: Option<&'a Path>,
    /// No per-scene progress from the sweep.
    pub quiet: bool,
    /// The command stored in the result file.
    pub command: String,
    /// Set by the caller to start no further scene ([`RunOptions::stop`]):
    /// the run then ends after the sweep with [`SweepError::Interrupted`]
    /// (also when it was set after the last scene had started).
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Called as each scene's solve ends ([`RunOptions::on_scene`]).
    pub on_scene: Option<crate::schedule::SceneHook>,
}

/// What a reproduce run did.
#[derive(Debug, Clone)]
pub struct Reproduced {
    /// The output folder.
    pub out: PathBuf,
    /// The result file, `<out>/results.h5`.
    pub results: PathBuf,
    /// The sweep run.
    pub summary: Summary,
    /// The claims of the report with their verdicts.
    pub claims: Vec<Claim>,
    /// The figures drawn (names, in `<out>/figures`).
    pub figures: Vec<String>,
    /// Scenes left out of the analysis or failed, one line each.
    pub exceptions: Vec<String>,
    /// Wall time, s.
    pub seconds: f64,
}

/// Run, analyse, plot and report `r`; `log` sees a line at each stage.
pub fn reproduce(r: &Reproduce<'_>, log: &mut dyn FnMut(&str)) -> Result<Reproduced, SweepError> {
    let start = Instant::now();
    let spec = SweepSpec::from_toml(r.sweep_toml)?;
    let out = r
        .out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(format!("reproduce-{}", spec.name())));
    let io = |path: &Path, cause| SweepError::Io {
        path: path.display().to_string(),
        cause,
    };
    std::fs::create_dir_all(&out).map_err(|e| io(&out, e))?;
    let copy = out.join("sweep.toml");
    std::fs::write(&copy, r.sweep_toml).map_err(|e| io(&copy, e))?;
    let results = out.join("results.h5");
    let meta = FileMeta {
        command: r.command.clone(),
        config_json: spec.canonical_json(),
    };
    log(&format!(
        "reproduce ({}): sweep of {} scenes into {}",
        spec.name(),
        spec.plan()?.len(),
        results.display()
    ));
    let summary = run_sweep(
        &spec,
        &results,
        RunOptions {
            jobs: r.jobs,
            shard: None,
            quiet: r.quiet,
            max_memory_gb: r.max_memory_gb,
            smallest_first: false,
            only: None,
            stop: r.stop.clone(),
            on_scene: r.on_scene.clone(),
        },
        &meta,
    )?;
    // A stop set while the last scenes were solving leaves none unstarted,
    // but the caller asked to stop: no analysis, figures or report.
    let stopped = r
        .stop
        .as_ref()
        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed));
    if summary.not_started > 0 || stopped {
        return Err(SweepError::Interrupted {
            done: summary.completed + summary.skipped,
            left: summary.not_started,
        });
    }
    log(&format!(
        "reproduce: {} scenes complete now, {} already, {} failed; analysing",
        summary.completed,
        summary.skipped,
        summary.failed.len()
    ));
    let options = Options {
        include_saddles: r.include_saddles,
        ..Options::default()
    };
    let fa = crate::analyze::analyze_file(&results, &options, &mut |_| {})?;
    let figures = crate::analyze::plot_file(&results, &fa, &out.join("figures"))?;
    let claims = crate::report::write_report(
        &crate::report::ReportRun {
            spec: &spec,
            results: &results,
            out: &out,
            options: &options,
            beside: r.beside,
            scenes: summary.total,
            failed_now: summary.failed.len(),
            started: start,
        },
        &fa,
        &figures,
    )?;
    Ok(Reproduced {
        out,
        results,
        summary,
        claims,
        figures,
        exceptions: fa.exceptions(),
        seconds: start.elapsed().as_secs_f64(),
    })
}
