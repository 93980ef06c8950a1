//! A sweep whose caller sets `RunOptions::stop` starts no further scene and
//! says how many it left; a rerun without it resumes and completes them.
//! The flag is set before the run, and, without a race, by the
//! `on_scene` hook as the first scene's solve ends.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::schedule::{run_sweep, RunOptions, SceneDone, SceneHook};

const TINY: &str = r#"
name = "tiny"
seeds = [1]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.1
step = 0.05
[domain]
margin_um = 25.0
margin_per_semi_axis = 0.0
[single_cell]
aspect_ratios = [1.0, 4.0]
"#;

fn options(stop: Option<Arc<AtomicBool>>) -> RunOptions {
    RunOptions {
        jobs: 1,
        shard: None,
        quiet: true,
        max_memory_gb: 8.0,
        smallest_first: false,
        only: None,
        stop,
        on_scene: None,
    }
}

#[test]
fn a_stopped_sweep_starts_nothing_more_and_resumes() {
    let dir = std::env::temp_dir().join(format!("fibernet-stop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tiny.h5");
    std::fs::remove_file(&path).ok();
    let spec = SweepSpec::from_toml(TINY).unwrap();
    let meta = FileMeta {
        command: "test".into(),
        config_json: spec.canonical_json(),
    };
    let flag = Arc::new(AtomicBool::new(true));
    let stopped = run_sweep(&spec, &path, options(Some(flag.clone())), &meta).unwrap();
    assert_eq!((stopped.completed, stopped.not_started), (0, 2));
    flag.store(false, Ordering::Relaxed);
    let resumed = run_sweep(&spec, &path, options(Some(flag)), &meta).unwrap();
    assert_eq!(
        (resumed.completed, resumed.skipped, resumed.not_started),
        (2, 0, 0)
    );
    let again = run_sweep(&spec, &path, options(None), &meta).unwrap();
    assert_eq!((again.completed, again.skipped), (0, 2));
    std::fs::remove_dir_all(dir).ok();
}

/// The hook runs as each scene's solve ends, before its worker takes the
/// next: a stop set there after the first of four scenes leaves exactly
/// three unstarted (one worker), whatever the scenes' times. The hook sees
/// the scene's steps and the count so far; the stopped scene is written
/// complete, and a rerun completes the other three, the hook counting them.
#[test]
fn a_stop_set_as_the_first_scene_ends_starts_nothing_more() {
    let dir = std::env::temp_dir().join(format!("fibernet-stop-hook-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("four.h5");
    std::fs::remove_file(&path).ok();
    let spec = SweepSpec::from_toml(&TINY.replace("seeds = [1]", "seeds = [1, 2]")).unwrap();
    let meta = FileMeta {
        command: "test".into(),
        config_json: spec.canonical_json(),
    };
    let flag = Arc::new(AtomicBool::new(false));
    let seen = Arc::new(std::sync::Mutex::new(Vec::new()));
    let hook = |flag: Arc<AtomicBool>, seen: Arc<std::sync::Mutex<Vec<(String, usize, usize)>>>| {
        SceneHook(Arc::new(move |d: &SceneDone<'_>| {
            assert_eq!(d.steps, d.steps_requested, "{}", d.id);
            seen.lock()
                .unwrap()
                .push((d.id.to_string(), d.finished, d.to_solve));
            flag.store(true, Ordering::Relaxed);
        }))
    };
    let mut opts = options(Some(flag.clone()));
    opts.on_scene = Some(hook(flag.clone(), seen.clone()));
    let stopped = run_sweep(&spec, &path, opts, &meta).unwrap();
    assert_eq!((stopped.completed, stopped.not_started), (1, 3));
    let first = seen.lock().unwrap().clone();
    assert_eq!(first.len(), 1);
    assert_eq!((first[0].1, first[0].2), (1, 4));
    let f = fibernet_store::ResultFile::open(&path).unwrap();
    assert_eq!(f.scene_ids().unwrap(), vec![first[0].0.clone()]);
    drop(f);
    // A rerun whose hook stops nothing completes the rest.
    seen.lock().unwrap().clear();
    let mut opts = options(None);
    opts.on_scene = Some(hook(Arc::new(AtomicBool::new(false)), seen.clone()));
    let rest = run_sweep(&spec, &path, opts, &meta).unwrap();
    assert_eq!((rest.completed, rest.skipped), (3, 1));
    let counts: Vec<(usize, usize)> = seen.lock().unwrap().iter().map(|s| (s.1, s.2)).collect();
    assert_eq!(counts, vec![(1, 3), (2, 3), (3, 3)]);
    std::fs::remove_dir_all(dir).ok();
}
