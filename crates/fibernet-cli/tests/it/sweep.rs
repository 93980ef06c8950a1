//! `fibernet sweep`, `merge` and `info` end to end: resume, kill and resume,
//! shards and merge, and bad input that must leave files untouched.

use crate::common;
use common::{fibernet, info, scratch};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use fibernet_store::sweepfile::read_scene_tree;
use fibernet_store::tree::Tree;
use fibernet_store::{attr_str, ResultFile};

const SWEEP: &str = r#"
name = "test-sweep"
seeds = [1, 2]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.2
step = 0.05
[domain]
margin_um = 16.0
margin_per_semi_axis = 0.0
[single_cell]
aspect_ratios = [1.0, 4.0]
[two_cell]
aspect_ratios = [4.0]
separations_um = [30.0]
"#;

fn write_sweep(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn sweep(spec: &Path, out: &Path, extra: &[&str]) -> (i32, String) {
    let mut args = vec![
        "sweep",
        spec.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    fibernet(&args)
}

/// Every scene of a file as trees, without the wall-time attribute.
fn scenes(path: &Path) -> Vec<(String, Tree)> {
    let f = ResultFile::open(path).unwrap();
    f.scene_ids()
        .unwrap()
        .into_iter()
        .map(|id| {
            let mut t = read_scene_tree(path, &id).unwrap();
            t.attrs.retain(|(n, _)| n != "wall_time_s");
            (id, t)
        })
        .collect()
}

fn complete(path: &Path) -> usize {
    let Ok(f) = ResultFile::open(path) else {
        return 0;
    };
    let Ok(ids) = f.scene_ids() else { return 0 };
    ids.iter()
        .filter(|id| {
            f.attrs(&format!("scenes/{id}"))
                .map(|a| attr_str(&a, "status").as_deref() == Some("complete"))
                .unwrap_or(false)
        })
        .count()
}

#[test]
fn sweep_resume_and_info() {
    let dir = scratch("sweep", "resume");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    let out = dir.join("r.h5");
    let (code, err) = sweep(&spec, &out, &["-j", "2"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(complete(&out), 6);
    let before = scenes(&out);
    // Rerun: everything is skipped and nothing changes.
    let (code, err) = fibernet(&["sweep", spec.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("6 skipped"), "{err}");
    assert_eq!(scenes(&out), before);
    // info lists every scene and nothing missing.
    let text = info(&out);
    for id in ["single-ar1-seed1", "single-ar4-seed2", "two-ar4-d30-seed1"] {
        assert!(text.contains(id), "{text}");
    }
    assert!(
        text.contains("6 complete, 0 failed") && text.contains("0 missing"),
        "{text}"
    );
    std::fs::remove_dir_all(dir).ok();
}

/// `--only TEXT` solves just the scenes whose id contains it, smallest
/// first or not; a rerun without it completes the rest.
#[test]
fn only_and_smallest_first_then_the_rest() {
    let dir = scratch("sweep", "only");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    let out = dir.join("r.h5");
    let (code, err) = sweep(&spec, &out, &["--only", "single-ar4", "--smallest-first"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(complete(&out), 2);
    let ids: Vec<String> = scenes(&out).into_iter().map(|(id, _)| id).collect();
    assert!(ids.iter().all(|id| id.contains("single-ar4")), "{ids:?}");
    let (code, err) = sweep(&spec, &out, &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(complete(&out), 6);
    std::fs::remove_dir_all(dir).ok();
}

/// Kill the sweep after its first committed scene: the file opens, keeps
/// that scene, and resuming gives the same scenes as an uninterrupted run.
///
/// The kill follows a file event, not a timer. The scenes run smallest
/// first in a region large enough (45 um margins) that the first commit
/// comes after about 0.1 s while the five scenes after it take about 2 s
/// (measured on 2 cores): the poll, every 5 ms, would have to stall for
/// that long for every scene to commit before the kill.
#[test]
fn kill_and_resume_equals_uninterrupted() {
    let dir = scratch("sweep", "kill");
    let spec = write_sweep(
        &dir,
        "s.toml",
        &SWEEP.replace("margin_um = 16.0", "margin_um = 45.0"),
    );
    let full = dir.join("full.h5");
    assert_eq!(sweep(&spec, &full, &["-j", "1"]).0, 0);
    let out = dir.join("killed.h5");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args([
            "sweep",
            spec.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
            "-j",
            "1",
            "--smallest-first",
        ])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while complete(&out) == 0 {
        assert!(
            t.elapsed() < Duration::from_secs(120),
            "no scene was committed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let after_kill = complete(&out);
    assert!(
        (1..6).contains(&after_kill),
        "killed after every scene committed (the poll stalled for seconds): {after_kill} complete"
    );
    let (code, err) = sweep(&spec, &out, &["-j", "2"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(scenes(&out), scenes(&full));
    std::fs::remove_dir_all(dir).ok();
}

/// Shards 1/2 and 2/2 merged equal the unsharded run; merging different
/// sweeps is refused.
#[test]
fn shards_merge_to_the_whole() {
    let dir = scratch("sweep", "shards");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    let whole = dir.join("whole.h5");
    assert_eq!(sweep(&spec, &whole, &[]).0, 0);
    let (a, b) = (dir.join("a.h5"), dir.join("b.h5"));
    assert_eq!(sweep(&spec, &a, &["--shard", "1/2"]).0, 0);
    assert_eq!(sweep(&spec, &b, &["--shard", "2/2"]).0, 0);
    assert_eq!(complete(&a) + complete(&b), 6);
    let merged = dir.join("merged.h5");
    let (code, err) = fibernet(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(scenes(&merged), scenes(&whole));
    // A different sweep (other seeds) is not merged.
    let other_spec = write_sweep(
        &dir,
        "o.toml",
        &SWEEP.replace("seeds = [1, 2]", "seeds = [3]"),
    );
    let other = dir.join("other.h5");
    assert_eq!(sweep(&other_spec, &other, &["--shard", "1/3"]).0, 0);
    let out = dir.join("bad-merge.h5");
    let (code, err) = fibernet(&[
        "merge",
        a.to_str().unwrap(),
        other.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("different sweeps are not merged"), "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(dir).ok();
}

/// `--slurm` writes a job array and a merge job whose scripts, run by bash as
/// Slurm runs them (the `#SBATCH` lines are comments to bash) with the
/// array's environment, give the file of the sweep run at once.
#[test]
fn slurm_scripts_run_to_the_whole() {
    let dir = scratch("sweep", "slurm");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    let whole = dir.join("whole.h5");
    assert_eq!(sweep(&spec, &whole, &[]).0, 0);
    let out = dir.join("cluster.h5");
    let (code, err) = fibernet(&[
        "sweep",
        spec.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--slurm",
        "--shards",
        "3",
        "--cpus-per-task",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.exists(), "--slurm writes scripts, not the file");
    let scripts = out.with_extension("slurm");
    let shards = std::fs::read_to_string(scripts.join("shards.sbatch")).unwrap();
    assert!(
        shards.contains("#SBATCH --array=1-3") && shards.contains("#SBATCH --cpus-per-task=1"),
        "{shards}"
    );
    let submit = std::fs::read_to_string(scripts.join("submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterok"), "{submit}");
    let bash = |script: &str, task: Option<usize>| {
        let mut c = Command::new("bash");
        c.arg(scripts.join(script)).env("SLURM_CPUS_PER_TASK", "1");
        if let Some(k) = task {
            c.env("SLURM_ARRAY_TASK_ID", k.to_string());
        }
        let o = c.output().unwrap();
        assert!(
            o.status.success(),
            "{script} {task:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    for k in 1..=3 {
        bash("shards.sbatch", Some(k));
        // Each task solved its own third of the 6 scenes, not all of them.
        let shard = scripts.join(format!("shard-{k}.h5"));
        assert_eq!(complete(&shard), 2, "shard {k}");
    }
    assert!(!out.exists(), "the file is the merge's");
    bash("merge.sbatch", None);
    assert_eq!(scenes(&out), scenes(&whole));
    // More shards than scenes: cut to one task per scene.
    let many = dir.join("many.h5");
    let (code, err) = fibernet(&[
        "sweep",
        spec.to_str().unwrap(),
        "-o",
        many.to_str().unwrap(),
        "--slurm",
        "--shards",
        "50",
    ]);
    assert_eq!(code, 0, "{err}");
    let shards =
        std::fs::read_to_string(many.with_extension("slurm").join("shards.sbatch")).unwrap();
    assert!(shards.contains("#SBATCH --array=1-6\n"), "{shards}");
    std::fs::remove_dir_all(dir).ok();
}

/// Bad input: a clear error, exit code 1, and existing files untouched.
#[test]
fn bad_sweep_input() {
    let dir = scratch("sweep", "bad");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    // Result files that are not fibernet sweep files.
    let junk = dir.join("junk.h5");
    std::fs::write(&junk, b"this is not HDF5").unwrap();
    let (code, err) = sweep(&spec, &junk, &[]);
    assert_eq!(code, 1);
    assert!(
        err.contains("not a fibernet result file") && err.contains("cannot be read as HDF5"),
        "{err}"
    );
    assert_eq!(std::fs::read(&junk).unwrap(), b"this is not HDF5");
    let good = dir.join("good.h5");
    assert_eq!(sweep(&spec, &good, &["--shard", "1/3"]).0, 0);
    let bytes = std::fs::read(&good).unwrap();
    let truncated = dir.join("truncated.h5");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let (code, err) = sweep(&spec, &truncated, &[]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("it is truncated"), "{err}");
    assert_eq!(
        std::fs::read(&truncated).unwrap(),
        &bytes[..bytes.len() / 2]
    );
    // Another sweep's file is not overwritten.
    let other = write_sweep(
        &dir,
        "o.toml",
        &SWEEP.replace("seeds = [1, 2]", "seeds = [5]"),
    );
    let (code, err) = sweep(&other, &good, &[]);
    assert_eq!(code, 1);
    assert!(err.contains("not this sweep"), "{err}");
    assert_eq!(std::fs::read(&good).unwrap(), bytes);
    // Bad sweep files and options.
    let cases: Vec<(String, Vec<&str>, &str)> = vec![
        (
            SWEEP.replace("n_el = 2", "n_el = 2\ncolour = 1"),
            vec![],
            "unknown field `colour`",
        ),
        (
            SWEEP.replace("n_el = 2", "n_el = 2\nseed = 3"),
            vec![],
            "network.seed",
        ),
        (
            SWEEP.replace("aspect_ratios = [1.0, 4.0]", "aspect_ratios = []"),
            vec![],
            "single_cell.aspect_ratios: is empty",
        ),
        (
            SWEEP.split("[single_cell]").next().unwrap().to_string(),
            vec![],
            "the grid is empty",
        ),
        (
            SWEEP.replace("seeds = [1, 2]", "seeds = []"),
            vec![],
            "seeds: must list at least one seed",
        ),
        (
            SWEEP.replace("aspect_ratios = [1.0, 4.0]", "aspect_ratios = [0.5]"),
            vec![],
            "cells.aspect_ratio: must be >= 1, got 0.5",
        ),
        (SWEEP.to_string(), vec!["-j", "0"], "-j must be >= 1, got 0"),
        (
            SWEEP.to_string(),
            vec!["--shard", "3/2"],
            "shard must be K/N with 1 <= K <= N, got 3/2",
        ),
    ];
    for (k, (text, extra, expected)) in cases.into_iter().enumerate() {
        let s = write_sweep(&dir, &format!("bad{k}.toml"), &text);
        let out = dir.join(format!("bad{k}.h5"));
        let (code, err) = sweep(&s, &out, &extra);
        assert_eq!(code, 1, "case {k}: {err}");
        assert!(
            err.contains(expected),
            "case {k}: expected `{expected}` in {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "case {k} wrote a file");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// A failed scene's converged steps are pooled and it is named as
/// truncated; a scene with no converged step is named as left out; the
/// phase diagram says how many seeds each cell pools (Newton capped at 10
/// iterations, no step cuts and no fallback: seed 1 fails at its first
/// step, seed 2 at its second).
#[test]
fn failed_scenes_are_truncated_or_left_out_and_named() {
    let dir = scratch("sweep", "truncated");
    let text = r#"
name = "truncated"
seeds = [1, 2]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.3
step = 0.05
[domain]
margin_um = 16.0
margin_per_semi_axis = 0.0
[single_cell]
aspect_ratios = [4.0]
[solver]
fallback = false
# No tangent predictor, shifted indefinite steps, no local solves and no path control (whose
# gradient flow would reach the states Newton does not): the failures this test needs (seed 1 in
# step 1, seed 2 later) come from the first level starting at the undeformed free nodes (later
# ones extrapolated), with at most 10 Newton iterations and no cuts.
stepping = { max_cuts = 0, tangent_predictor = false, path_tolerance = inf }
newton = { max_iterations = 10, indefinite_step = "shift", relax = { enabled = false } }
"#;
    let spec = write_sweep(&dir, "t.toml", text);
    let out = dir.join("t.h5");
    let (code, err) = sweep(&spec, &out, &[]);
    assert_eq!(code, 3, "{err}");
    let (code, err) = fibernet(&["analyze", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("left out single-ar4-seed1: no step converged")
            && err.contains(
                "single-ar4-seed2 (AR 4, seed 2, 1 of 6 steps, last stored load 0.050): truncated"
            ),
        "{err}"
    );
    let f = ResultFile::open(&out).unwrap();
    assert_eq!(
        f.strings("phase_diagrams/scenes/use").unwrap(),
        ["excluded", "truncated"]
    );
    let (pooled, shape) = f.u32s("phase_diagrams/single_cell/seeds_pooled").unwrap();
    assert_eq!((pooled, shape), (vec![1], vec![1, 1]));
    std::fs::remove_dir_all(dir).ok();
}

/// A file another process holds open for writing is refused with a plain
/// message (no library API names), and left as it was.
#[test]
fn a_file_in_use_is_refused_in_plain_words() {
    let dir = scratch("sweep", "locked");
    let spec = write_sweep(&dir, "s.toml", SWEEP);
    let out = dir.join("r.h5");
    assert_eq!(sweep(&spec, &out, &["--shard", "1/3"]).0, 0);
    let bytes = std::fs::read(&out).unwrap();
    let held = fibernet_store::sweepfile::SweepFile::open(&out).unwrap();
    let (code, err) = fibernet(&["analyze", out.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("in use by another process") && !err.contains("::"),
        "{err}"
    );
    let (code, err) = sweep(&spec, &out, &[]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("in use by another process") && !err.contains("::"),
        "{err}"
    );
    drop(held);
    assert_eq!(std::fs::read(&out).unwrap(), bytes);
    std::fs::remove_dir_all(dir).ok();
}

/// `[domain] check_scale`: the twin is solved, compared and left out of the
/// pools; the stored change equals the one recomputed from the twin's own
/// record; the report states the check beside the claims and in its run
/// paragraph.
#[test]
fn the_domain_check_is_stored_compared_and_reported() {
    use fibernet_analysis::analysis::Options;
    use fibernet_analysis::domain_check::{compare, twin_id};
    use fibernet_analysis::file::{analyze_record, KindAnalysis, Use};
    let dir = scratch("sweep", "domain-check");
    let text = r#"
name = "domain-check"
seeds = [1]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.2
step = 0.1
[domain]
margin_um = 25.0
margin_per_semi_axis = 0.0
check_scale = 0.8
[single_cell]
aspect_ratios = [1.0]
[far_field]
mu_pa = 975.0
"#;
    let spec = write_sweep(&dir, "t.toml", text);
    let out = dir.join("out");
    let (code, err) = fibernet(&[
        "reproduce",
        "--sweep",
        spec.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let results = out.join("results.h5");
    let fa = fibernet_store::analysis::read(&results).unwrap();
    let main = "single-ar1-seed1";
    let twin = twin_id(main);
    assert_eq!(fa.scenes.len(), 1, "the twin is not pooled");
    let stored = fa.scenes[0]
        .domain_check
        .clone()
        .expect("a stored domain check");
    let row = fa.table.iter().find(|e| e.id == twin).unwrap();
    assert!(
        matches!(&row.used, Use::Excluded(w) if w.contains(main)),
        "{:?}",
        row.used
    );
    let f = ResultFile::open(&results).unwrap();
    let analysed =
        |id: &str| match analyze_record(&f.record(id, true).unwrap(), &Options::default()).unwrap()
        {
            Some(KindAnalysis::Cell(a)) => *a,
            _ => panic!("a cell analysis"),
        };
    let again = compare(&analysed(main), &analysed(&twin), 0.8);
    assert!((stored.scale - 0.8).abs() < 1e-12, "{}", stored.scale);
    assert_eq!(stored.er_change.len(), 2);
    for (a, b) in stored.er_change.iter().zip(&again.er_change) {
        assert!(a.is_finite() && (a - b).abs() <= 1e-12 * b.abs(), "{a} {b}");
    }
    let (pooled, _) = f.u32s("phase_diagrams/single_cell/seeds_pooled").unwrap();
    assert!(pooled.iter().all(|&n| n == 1), "{pooled:?}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("Domain check: 1 scene was solved again")
            && md.contains("domain and boundary checks"),
        "{md}"
    );
    assert!(
        !md.contains(&format!("{twin} (")),
        "twins are not listed as left out"
    );
    std::fs::remove_dir_all(dir).ok();
}
