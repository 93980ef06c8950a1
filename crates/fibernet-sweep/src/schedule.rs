//! Running a sweep: scenes in parallel on a rayon pool (one thread per
//! scene), one writer (the calling thread) fed by a channel that commits each
//! finished scene to the file, resume, and the summary.

use std::path::Path;
use std::sync::mpsc;

use hdf5_pure::AttrValue;

use crate::cell::run_cell_scene;
use crate::error::SweepError;
use crate::grid::{Planned, Shard, SweepSpec};
use crate::progress::Progress;
use crate::scene::SceneResult;
use crate::store::sweepfile::{fnv1a_hex, read_identity, SweepFile, SweepIdentity};
use crate::store::tree::{vstr, Tree};
use crate::store::write::{scene_tree, FileMeta};

/// Options of a sweep run.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Scenes solved at once (threads).
    pub jobs: usize,
    /// Only this shard of the scenes.
    pub shard: Option<Shard>,
    /// No progress output.
    pub quiet: bool,
}

/// What a sweep run did.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// Scenes of the sweep (all shards).
    pub total: usize,
    /// Scenes this run is responsible for (its shard).
    pub selected: usize,
    /// Already complete in the file, skipped.
    pub skipped: usize,
    /// Failed in the file before, removed and redone.
    pub redone: usize,
    /// Completed now.
    pub completed: usize,
    /// Failed now: id and error.
    pub failed: Vec<(String, String)>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// The identity of `spec`.
pub fn identity(spec: &SweepSpec, total: usize) -> SweepIdentity {
    SweepIdentity {
        name: spec.name.clone(),
        config_hash: fnv1a_hex(&spec.canonical_json()),
        total_scenes: total,
    }
}

/// Open `path` for this sweep: create it, or check it holds the same sweep.
/// Nothing is written to a file that fails the check.
pub fn open_for(
    path: &Path,
    spec: &SweepSpec,
    id: &SweepIdentity,
    meta: &FileMeta,
) -> Result<SweepFile, SweepError> {
    if path.exists() {
        let (found, _) = read_identity(path)?;
        if found.config_hash != id.config_hash {
            return Err(SweepError::NotAResultFile {
                path: path.display().to_string(),
                reason: format!(
                    "it holds sweep {:?} (config hash {}), not this sweep {:?} (config hash {}); choose another output or remove it",
                    found.name, found.config_hash, spec.name, id.config_hash
                ),
            });
        }
        SweepFile::open(path)
    } else {
        SweepFile::create(path, meta, id)
    }
}

/// The tree of a scene that could not even be built (no network, for instance).
fn failed_tree(p: &Planned, error: &str) -> Tree {
    let mut t = Tree::default();
    t.attr("kind", vstr("cell"))
        .attr("status", vstr("failed"))
        .attr("error", vstr(error))
        .attr(
            "params",
            vstr(serde_json::to_string(&p.spec).expect("serialises")),
        )
        .attr("steps_requested", AttrValue::I64(p.spec.n_steps() as i64))
        .attr("steps_completed", AttrValue::I64(0))
        .attr("aspect_ratio", AttrValue::F64(p.aspect_ratio))
        .attr("seed", AttrValue::I64(p.seed as i64));
    t
}

/// Run (or resume) the sweep `spec` into `path`.
pub fn run_sweep(
    spec: &SweepSpec,
    path: &Path,
    opts: RunOptions,
    meta: &FileMeta,
) -> Result<Summary, SweepError> {
    let start = std::time::Instant::now();
    let plan = spec.plan()?;
    let id = identity(spec, plan.len());
    let selected = match opts.shard {
        Some(s) => s.select(&plan),
        None => plan.clone(),
    };
    let mut file = open_for(path, spec, &id, meta)?;
    let status = file.statuses()?;
    let mut summary = Summary {
        total: plan.len(),
        selected: selected.len(),
        ..Default::default()
    };
    let mut todo = Vec::new();
    for p in selected {
        match status.get(&p.id).map(String::as_str) {
            Some("complete") => summary.skipped += 1,
            Some(_) => {
                file.remove_scene(&p.id)?;
                summary.redone += 1;
                todo.push(p);
            }
            None => todo.push(p),
        }
    }
    // Largest domains first: the longest scenes start early (better balance).
    todo.sort_by(|a, b| {
        let area = |p: &Planned| p.spec.domain.width_um * p.spec.domain.height_um;
        area(b).total_cmp(&area(a)).then(a.id.cmp(&b.id))
    });
    let progress = Progress::new(todo.len(), opts.quiet);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .map_err(|e| SweepError::Core(fibernet_core::CoreError::invalid("jobs", e.to_string())))?;
    let (tx, rx) = mpsc::channel::<(
        Planned,
        Result<SceneResult, SweepError>,
        crate::progress::SceneProgress,
    )>();
    let mut write_error = None;
    std::thread::scope(|scope| {
        let progress = &progress;
        let todo = &todo;
        scope.spawn(move || {
            // A work queue in `todo` order (largest first): every pool thread
            // takes the next scene when it finishes one.
            let next = std::sync::atomic::AtomicUsize::new(0);
            pool.scope(|s| {
                for _ in 0..opts.jobs {
                    let tx = tx.clone();
                    let next = &next;
                    s.spawn(move |_| loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(p) = todo.get(k) else { break };
                        let sp = progress.start(&p.id, p.spec.n_steps());
                        let eps_max = p.spec.contraction.max;
                        let res = run_cell_scene(&p.id, &p.spec, &mut |r| {
                            sp.step(r.step, r.load_factor * eps_max)
                        });
                        if tx.send((p.clone(), res, sp)).is_err() {
                            break;
                        }
                    });
                }
            });
            drop(tx);
        });
        let mut done = 0;
        for (p, res, sp) in rx {
            done += 1;
            let (tree, line) = match &res {
                Ok(sc) => {
                    let iters: usize = sc.steps.iter().map(|s| s.record.iterations).sum();
                    let line = format!(
                        "{}: {}, {} of {} steps, {} DOFs, {iters} iterations, {:.1} s",
                        p.id,
                        sc.status(),
                        sc.steps.len(),
                        sc.steps_requested,
                        sc.n_free,
                        sc.wall_time_s
                    );
                    if let Some(f) = &sc.failure {
                        summary.failed.push((p.id.clone(), f.to_string()));
                    } else {
                        summary.completed += 1;
                    }
                    (scene_tree(sc, spec.output.field_precision), line)
                }
                Err(e) => {
                    summary.failed.push((p.id.clone(), e.to_string()));
                    (
                        failed_tree(&p, &e.to_string()),
                        format!("{}: failed: {e}", p.id),
                    )
                }
            };
            if write_error.is_none() {
                if let Err(e) = file.add_scene(&p.id, &tree) {
                    write_error = Some(e);
                }
            }
            progress.finish(sp, done, &line);
        }
    });
    progress.close();
    if let Some(e) = write_error {
        return Err(e);
    }
    summary.wall_time_s = start.elapsed().as_secs_f64();
    Ok(summary)
}
