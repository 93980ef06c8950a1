//! `fibernet bench`: one scene solved and timed as a whole process and by
//! phase. Generation (network, pruning, model), the solver's phases
//! (assembly, numeric factorisation, linear and Krylov solves, line search,
//! local solves; the rest of the load stepping is "stepping"), fields and
//! measures, and writing the HDF5 file (as `fibernet run` writes it: the
//! steps by a writer thread beside the solve, whose busy time is reported
//! apart from the wait at the end that the solve does not hide); the solver's counts summed over the
//! steps ([`Counts`]) per load step and per iteration; the process's peak
//! resident memory.

use std::path::Path;
use std::time::Instant;

use fibernet_analysis::rotation::RotationSummary;
use fibernet_core::model::Fields;
use fibernet_core::parallel;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::{Counts, PhaseTimes, StepRecord};
use fibernet_store::record::{FieldLayout, FieldPrecision};
use fibernet_store::sweepfile::SweepFile;
use fibernet_store::write::FileMeta;
use serde_json::json;

use crate::error::SweepError;
use crate::runner::StepSink;
use crate::stream::StepWriter;

/// A benchmarked scene: its record, the JSON summary and two lines for people.
pub struct Bench {
    /// The scene's record (fields included).
    pub record: fibernet_core::record::SceneRecord,
    /// Every number, as JSON.
    pub summary: serde_json::Value,
    /// The counts and the time split, in words.
    pub lines: [String; 2],
}

/// Peak resident memory of this process, MB (Linux `VmHWM`; NaN elsewhere).
fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// The discretisation indicator at the last stored step (`null` for models
/// without beams).
fn local_rotation_summary(summary: Option<RotationSummary>) -> serde_json::Value {
    match summary {
        Some(s) => json!({
            "max_rad": s.max_rad,
            "p99_rad": s.p99_rad,
            "share_above_0.05_rad": s.share_above_005,
            "share_above_0.1_rad": s.share_above_01,
        }),
        None => serde_json::Value::Null,
    }
}

/// The writer's sink, keeping the discretisation indicator of the last
/// step on the way.
struct LastRotation {
    writer: StepWriter,
    last: Option<RotationSummary>,
}

impl StepSink for LastRotation {
    fn step(&mut self, layout: &FieldLayout, k: usize, fields: Fields) {
        self.last = fields
            .element_field(fibernet_core::model::LOCAL_ROTATION)
            .and_then(RotationSummary::of);
        self.writer.step(layout, k, fields);
    }
}

/// What is summed over the converged steps.
#[derive(Default)]
struct Sums {
    counts: Counts,
    time: PhaseTimes,
    last_step_at: f64,
}

/// Build, solve and write scene `id` of `spec` (into `output`, or a
/// temporary file removed afterwards), timing each phase; `settings` are
/// the `--set` changes made to it, recorded in the summary.
pub fn bench(
    id: &str,
    spec: &SceneSpec,
    output: Option<&Path>,
    meta: &FileMeta,
    settings: &[String],
) -> Result<Bench, SweepError> {
    let start = Instant::now();
    let mut scene = spec.build()?;
    let t_gen = start.elapsed().as_secs_f64();
    let t_solve = Instant::now();
    let mut sums = Sums::default();
    let mut on_step = |r: &StepRecord| {
        sums.counts += &r.counts;
        sums.time.add(&r.time);
        sums.last_step_at = t_solve.elapsed().as_secs_f64();
    };
    let (out, temporary) = match output {
        Some(o) => (o.to_path_buf(), false),
        None => (
            std::env::temp_dir().join(format!("fibernet-bench-{}.h5", std::process::id())),
            true,
        ),
    };
    // The file is written as `fibernet run` writes it: each step by the
    // writer thread while the next one solves.
    let file = SweepFile::create_plain(&out, meta)?;
    let mut sink = LastRotation {
        writer: StepWriter::start(file, id, FieldPrecision::F64)?,
        last: None,
    };
    let threads = parallel::available();
    let mut rec = parallel::with_threads(threads, || {
        crate::runner::solve(
            id,
            spec,
            scene.as_mut(),
            &mut on_step,
            Some(&mut sink),
            &mut || false,
        )
    });
    let t_total_solve = t_solve.elapsed().as_secs_f64();
    rec.wall_time_s = start.elapsed().as_secs_f64();
    let t_path = sums.last_step_at;
    let t_fields = t_total_solve - t_path;
    let LastRotation { writer, last } = sink;
    let written = writer.finish(&rec).and_then(|(file, write)| {
        drop(file);
        fibernet_store::xdmf::write_beside(&out)?;
        Ok(write)
    });
    if temporary || written.is_err() {
        let _ = std::fs::remove_file(&out);
        let _ = std::fs::remove_file(fibernet_store::xdmf::path_for(&out));
    }
    let write = written?;
    let t_io = write.finish_s;
    let total = start.elapsed().as_secs_f64();
    let steps = rec.steps.len().max(1) as f64;
    let t = sums.time;
    let c = sums.counts;
    let iters = c.iterations.max(1) as f64;
    let stepping = (t_path - t.total()).max(0.0);
    // Time of an iteration in units of one numeric factorisation (None:
    // the run factorised nothing, e.g. no iteration at all).
    let per_fact = (c.factorizations > 0).then(|| t.factorization_s / c.factorizations as f64);
    let iter_cost = per_fact.map(|f| (t.total() / iters) / f);
    let summary = json!({
        "scene": id,
        "kind": spec.kind().name(),
        "settings": settings,
        "free_dofs": rec.n_free,
        "elements": rec.mesh.n_elements(),
        "nodes": rec.mesh.nodes.len(),
        "steps_requested": rec.steps_requested,
        "steps_converged": rec.steps.len(),
        "complete": rec.failure.is_none(),
        "newton_iterations": c.iterations,
        "factorizations": c.factorizations,
        "reused_factor_iterations": c.reused,
        "accepted_on_held_factor": c.held_acceptances,
        "flipped_pivot_steps": c.flipped_steps,
        "chord_steps": c.chord_steps,
        "quadratic_predictor_starts": c.quadratic_starts,
        "evaluations": {
            "energy": c.evaluations.energy,
            "gradient": c.evaluations.gradient,
            "tangent": c.evaluations.tangent,
            "kernel_passes": c.evaluations.kernels,
        },
        "krylov_iterations": c.krylov_iterations,
        "local_solves": {
            "count": c.local_solves,
            "iterations": c.local_iterations,
            "factorizations": c.local_factorizations,
        },
        "levels": c.levels,
        "cuts": c.cuts,
        "limit_points": c.limit_points,
        "flow_steps": c.flow_steps,
        "per_step": {
            "iterations": c.iterations as f64 / steps,
            "factorizations": c.factorizations as f64 / steps,
        },
        "per_iteration": {
            "factorizations": c.factorizations as f64 / iters,
            "cost_in_factorizations": iter_cost,
        },
        "time_s": {
            "generation": t_gen,
            "assembly": t.assembly_s,
            "factorization": t.factorization_s,
            "solve": t.solve_s,
            "line_search": t.line_search_s,
            "local_solves": t.local_s,
            "stepping": stepping,
            "fields_and_measures": t_fields,
            "io": t_io,
            "io_overlapped": write.steps_busy_s,
            "total": total,
            "one_factorization": per_fact,
        },
        "local_rotation": local_rotation_summary(last),
        "peak_rss_mb": peak_rss_mb(),
        "threads": threads,
        "version": env!("CARGO_PKG_VERSION"),
    });
    let counts_line = format!(
        "{} free DOFs, {} elements; {} of {} steps, {} iterations ({:.2} per step), \
         {} factorisations ({:.2} per step, {:.2} per iteration), {} iterations on a held factor \
         ({} Krylov iterations), {} chord steps, {} levels accepted on a held factor, {} quadratic \
         starts; evaluations: {} energy, {} gradient, {} tangent ({} kernel passes); {} local solves ({} iterations, {} small factorisations); {} sub-increments, {} \
         rejected, {} limit points ({} flow steps)",
        rec.n_free,
        rec.mesh.n_elements(),
        rec.steps.len(),
        rec.steps_requested,
        c.iterations,
        c.iterations as f64 / steps,
        c.factorizations,
        c.factorizations as f64 / steps,
        c.factorizations as f64 / iters,
        c.reused,
        c.krylov_iterations,
        c.chord_steps,
        c.held_acceptances,
        c.quadratic_starts,
        c.evaluations.energy,
        c.evaluations.gradient,
        c.evaluations.tangent,
        c.evaluations.kernels,
        c.local_solves,
        c.local_iterations,
        c.local_factorizations,
        c.levels,
        c.cuts,
        c.limit_points,
        c.flow_steps
    );
    let time_line = format!(
        "wall {total:.3} s = generation {t_gen:.3} + assembly {:.3} + factorisation {:.3} \
         + solves {:.3} + line search {:.3} + local solves {:.3} + stepping {stepping:.3} + fields {t_fields:.3} \
         + I/O {t_io:.3} (the writer {:.3} beside the solve); {}; peak memory {:.0} MB",
        t.assembly_s,
        t.factorization_s,
        t.solve_s,
        t.line_search_s,
        t.local_s,
        write.steps_busy_s,
        iter_cost.map_or("no factorisation".to_string(), |c| format!(
            "one iteration = {c:.2} factorisations"
        )),
        peak_rss_mb()
    );
    Ok(Bench {
        record: rec,
        summary,
        lines: [counts_line, time_line],
    })
}
