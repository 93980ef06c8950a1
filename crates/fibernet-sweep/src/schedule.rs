//! Running a sweep: scenes in parallel on a rayon pool (one thread per
//! scene), one writer (the calling thread) fed by a bounded channel that
//! commits the fields of every converged step as it comes and each finished
//! scene's record after them, resume, and the summary.

use std::path::Path;
use std::sync::mpsc;

use fibernet_core::model::Fields;
use fibernet_core::parallel;
use fibernet_core::record::{SceneRecord, Status};
use fibernet_store::record::{scene_tree, step_fields_tree, FieldLayout, FieldPrecision};
use fibernet_store::sweepfile::{fnv1a_hex, read_identity, SweepFile, SweepIdentity};
use fibernet_store::tree::Tree;
use fibernet_store::write::FileMeta;
use fibernet_store::StoreError;

use crate::error::SweepError;
use crate::plan::{Planned, Shard, SweepSpec};
use crate::progress::Progress;
use crate::runner::{build_failed, run_scene, StepSink};

/// What the scene threads send the writer.
enum Msg<'a> {
    /// The fields of stored step `k` of scene `id`, as their group.
    Step { id: String, k: usize, tree: Tree },
    /// A finished scene (boxed: the channel's slots are the size of the
    /// larger variant).
    Done(Box<(Planned, SceneRecord, crate::progress::SceneProgress<'a>)>),
}

/// A scene thread's sink: each step's fields as a tree, to the writer.
struct ToWriter<'s, 'a> {
    id: String,
    precision: FieldPrecision,
    tx: &'s mpsc::SyncSender<Msg<'a>>,
}

impl StepSink for ToWriter<'_, '_> {
    fn step(&mut self, layout: &FieldLayout, k: usize, fields: Fields) {
        let tree = step_fields_tree(layout, &fields, self.precision);
        drop(fields);
        // The writer, once a write failed, drops every later step (and a
        // closed channel drops this one); the sweep returns that error.
        let _ = self.tx.send(Msg::Step {
            id: self.id.clone(),
            k,
            tree,
        });
    }
}

/// Options of a sweep run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Scenes solved at once (threads).
    pub jobs: usize,
    /// Only this shard of the scenes.
    pub shard: Option<Shard>,
    /// No progress output.
    pub quiet: bool,
    /// Refuse the sweep when a scene's estimated memory exceeds this, GB.
    pub max_memory_gb: f64,
    /// Smallest scenes first (the most scenes in a run that may not finish);
    /// otherwise largest first (the best balance of a run that will).
    pub smallest_first: bool,
    /// Only the scenes whose id contains this text (the rest are left for
    /// a later run); None: all.
    pub only: Option<String>,
    /// Set by the caller to start no further scene (the scenes being solved
    /// finish and are written; a rerun resumes): the Python package sets it
    /// on Ctrl-C. None: run to the end.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Called as each scene's solve ends ([`SceneHook`]); None: nothing.
    pub on_scene: Option<SceneHook>,
}

/// A scene whose solve has just ended, as a [`SceneHook`] sees it.
#[derive(Debug, Clone, Copy)]
pub struct SceneDone<'a> {
    /// The scene's id.
    pub id: &'a str,
    /// Complete or failed.
    pub status: Status,
    /// Converged output steps.
    pub steps: usize,
    /// Output steps of the scene's path.
    pub steps_requested: usize,
    /// The scene's solve, s.
    pub wall_time_s: f64,
    /// Scenes of this run whose solve has ended, this one included: each
    /// value in `1..=to_solve` once; with several workers the hook may see
    /// them out of order, and run on several threads at once.
    pub finished: usize,
    /// Scenes this run solves (selected and not already complete).
    pub to_solve: usize,
}

/// A caller's function of each finished scene: progress (the Python
/// package's `on_scene`), or a stop decided per scene. It runs on the
/// scene's worker thread after the solve and before the worker takes its
/// next scene, so setting [`RunOptions::stop`] in it starts no further
/// scene on that worker (with `jobs = 1`, none at all); the hook sets the
/// flag through a clone of the `Arc` it was given in `stop`. The scene's
/// steps are already in the file; its record is written after the hook
/// returns.
#[derive(Clone)]
pub struct SceneHook(pub std::sync::Arc<dyn Fn(&SceneDone<'_>) + Send + Sync>);

impl std::fmt::Debug for SceneHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SceneHook(..)")
    }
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
    /// Failed or interrupted (still `running`) in the file before, removed
    /// and redone.
    pub redone: usize,
    /// Completed now.
    pub completed: usize,
    /// Failed now: id and error.
    pub failed: Vec<(String, String)>,
    /// Scenes left unstarted because the caller set `stop`.
    pub not_started: usize,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// The identity of `spec`.
pub fn identity(spec: &SweepSpec, total: usize) -> SweepIdentity {
    SweepIdentity {
        name: spec.name().to_string(),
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
            return Err(StoreError::NotAResultFile {
                path: path.display().to_string(),
                reason: format!(
                    "it holds sweep {:?} (config hash {}), not this sweep {:?} (config hash {}); choose another output or remove it",
                    found.name, found.config_hash, spec.name(), id.config_hash
                ),
            }
            .into());
        }
        Ok(SweepFile::open(path)?)
    } else {
        Ok(SweepFile::create(path, meta, id)?)
    }
}

/// Check that the existing file `path` holds the sweep `spec` (its
/// configuration hash), as `study --from` needs before reading it:
/// a plain run's file, another sweep's or another study's is refused.
pub fn check_holds(path: &Path, spec: &SweepSpec) -> Result<(), SweepError> {
    let (found, _) = read_identity(path)?;
    let want = fnv1a_hex(&spec.canonical_json());
    if found.config_hash != want {
        return Err(StoreError::NotAResultFile {
            path: path.display().to_string(),
            reason: format!(
                "it holds sweep {:?} (config hash {}), not {:?} (config hash {}): its scenes are not this study's",
                found.name, found.config_hash, spec.name(), want
            ),
        }
        .into());
    }
    Ok(())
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
    let selected: Vec<Planned> = match &opts.only {
        Some(o) => selected
            .into_iter()
            .filter(|p| p.id.contains(o.as_str()))
            .collect(),
        None => selected,
    };
    for p in &selected {
        p.spec.check_size(opts.max_memory_gb).map_err(|e| {
            fibernet_core::CoreError::invalid(format!("scene {}", p.id), e.to_string())
        })?;
    }
    let mut file = open_for(path, spec, &id, meta)?;
    let status = file.statuses()?;
    let mut summary = Summary {
        total: plan.len(),
        selected: selected.len(),
        ..Default::default()
    };
    let mut todo = Vec::new();
    for p in selected {
        match status.get(&p.id) {
            Some(Some(Status::Complete)) => summary.skipped += 1,
            Some(_) => {
                file.remove_scene(&p.id)?;
                summary.redone += 1;
                todo.push(p);
            }
            None => todo.push(p),
        }
    }
    // Largest scenes first: the longest start early (better balance).
    todo.sort_by(|a, b| b.cost.total_cmp(&a.cost).then(a.id.cmp(&b.id)));
    if opts.smallest_first {
        todo.reverse();
    }
    let progress = Progress::new(todo.len(), opts.quiet);
    // No more workers than scenes to solve.
    let jobs = opts.jobs.min(todo.len()).max(1);
    // The cores the scenes leave free go to each scene's element kernels
    // (bit-identical for any count: `fibernet_core::parallel`).
    let kernel_threads = (parallel::available() / jobs).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| SweepError::Core(fibernet_core::CoreError::invalid("jobs", e.to_string())))?;
    // Bounded: a scene whose steps come faster than they are written waits.
    let (tx, rx) = mpsc::sync_channel::<Msg<'_>>(2 * jobs);
    let precision = spec.output().field_precision;
    let mut write_error = None;
    let stop = opts.stop.as_deref();
    let on_scene = opts.on_scene.as_ref();
    let started = std::sync::atomic::AtomicUsize::new(0);
    let finished = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        let progress = &progress;
        let todo = &todo;
        let started = &started;
        let finished = &finished;
        scope.spawn(move || {
            // A work queue in `todo` order (largest first): every pool thread
            // takes the next scene when it finishes one.
            let next = std::sync::atomic::AtomicUsize::new(0);
            pool.scope(|s| {
                for _ in 0..jobs {
                    let tx = tx.clone();
                    let next = &next;
                    let started = &started;
                    s.spawn(move |_| loop {
                        if stop.is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) {
                            break;
                        }
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(p) = todo.get(k) else { break };
                        started.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let sp = progress.start(&p.id, p.spec.n_steps());
                        let load = p.spec.load_path();
                        let mut sink = ToWriter {
                            id: p.id.clone(),
                            precision,
                            tx: &tx,
                        };
                        let res = parallel::with_threads(kernel_threads, || {
                            run_scene(
                                &p.id,
                                &p.spec,
                                &mut |r| {
                                    sp.step(
                                        r.step,
                                        load.name,
                                        load.at(r.load_factor),
                                        r.counts.iterations,
                                    )
                                },
                                Some(&mut sink),
                            )
                        })
                        .unwrap_or_else(|e| build_failed(&p.id, &p.spec, &e));
                        if let Some(hook) = on_scene {
                            (hook.0)(&SceneDone {
                                id: &p.id,
                                status: res.status(),
                                steps: res.steps.len(),
                                steps_requested: res.steps_requested,
                                wall_time_s: res.wall_time_s,
                                finished: finished
                                    .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
                                    + 1,
                                to_solve: todo.len(),
                            });
                        }
                        if tx.send(Msg::Done(Box::new((p.clone(), res, sp)))).is_err() {
                            break;
                        }
                    });
                }
            });
            drop(tx);
        });
        let mut begun = std::collections::BTreeSet::new();
        for msg in rx {
            match msg {
                Msg::Step { id, k, tree } => {
                    if write_error.is_some() {
                        continue;
                    }
                    let res = if begun.insert(id.clone()) {
                        file.begin_scene(&id)
                    } else {
                        Ok(())
                    };
                    if let Err(e) = res.and_then(|_| file.add_step_fields(&id, k, &tree)) {
                        write_error = Some(e);
                    }
                }
                Msg::Done(done) => {
                    let (p, res, sp) = *done;
                    let sc = &res;
                    let line = match &sc.failure {
                        Some(fibernet_core::record::Failure::Build(e)) => {
                            format!("{}: failed: {e}", p.id)
                        }
                        _ => format!(
                            "{}: {}, {} of {} steps, {} DOFs, {} iterations, {:.1} s",
                            p.id,
                            sc.status(),
                            sc.steps.len(),
                            sc.steps_requested,
                            sc.n_free,
                            sc.iterations(),
                            sc.wall_time_s
                        ),
                    };
                    match &sc.failure {
                        Some(f) => summary.failed.push((p.id.clone(), f.to_string())),
                        None => summary.completed += 1,
                    }
                    let tree = scene_tree(sc, precision);
                    if write_error.is_none() {
                        let res = if begun.remove(&p.id) {
                            file.finish_scene(&p.id, &tree)
                        } else {
                            file.add_scene(&p.id, &tree)
                        };
                        if let Err(e) = res {
                            write_error = Some(e);
                        }
                    }
                    progress.finish(sp, &line);
                }
            }
        }
    });
    progress.close();
    if let Some(e) = write_error {
        return Err(e.into());
    }
    drop(file);
    fibernet_store::xdmf::write_beside(path)?;
    summary.not_started = todo.len() - started.into_inner().min(todo.len());
    summary.wall_time_s = start.elapsed().as_secs_f64();
    Ok(summary)
}
