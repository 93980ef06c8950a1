//! A sweep whose caller sets `RunOptions::stop` starts no further scene and
//! says how many it left; a rerun without it resumes and completes them.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use fibernet_store::write::FileMeta;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::schedule::{run_sweep, RunOptions};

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
