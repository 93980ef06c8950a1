//! The file codec round trip: a solved scene's record, written and read
//! back, is the same record (bit for bit at f64 precision), for every kind
//! and for a solver failure; files of another layout version are refused
//! with a message that says what to do.

use std::path::PathBuf;

use fibernet_core::params::{NetworkSpec, SolverMethod};
use fibernet_core::record::{Failure, SceneRecord};
use fibernet_core::scene::SceneSpec;
use fibernet_store::tree::{vstr, Tree};
use fibernet_store::write::{write_file, write_tree_file, FileMeta};
use fibernet_store::ResultFile;
use fibernet_sweep::runner::{build_failed, interrupted, run_scene, run_scene_until};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fibernet-codec-{}-{name}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Attributes and id sets come back sorted by name.
fn normalised(mut r: SceneRecord) -> SceneRecord {
    r.attrs.sort_by(|a, b| a.0.cmp(&b.0));
    r.sets.sort_by(|a, b| a.name.cmp(&b.name));
    r.measures.sort_by(|a, b| a.name.cmp(&b.name));
    for f in &mut r.fields {
        f.element.sort_by(|a, b| a.name.cmp(&b.name));
    }
    r
}

fn round_trip(name: &str, records: &[SceneRecord]) {
    let dir = scratch(name);
    let path = dir.join("r.h5");
    let meta = FileMeta {
        command: "test".into(),
        config_json: "{}".into(),
    };
    write_file(&path, &meta, records).unwrap();
    let f = ResultFile::open(&path).unwrap();
    for r in records {
        let back = f.record(&r.id, true).unwrap();
        // Compared as text: `Debug` prints each float's shortest round-trip
        // form, so equal text is equal bits, and NaN (an absent value)
        // equals NaN.
        let (a, b) = (
            format!("{:?}", normalised(back)),
            format!("{:?}", normalised(r.clone())),
        );
        if a != b {
            let at = a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count();
            let from = at.saturating_sub(200);
            panic!(
                "{}: read back differs at byte {at}:\n  read:    ...{}\n  written: ...{}",
                r.id,
                &a[from..(at + 200).min(a.len())],
                &b[from..(at + 200).min(b.len())]
            );
        }
        let head = f.record(&r.id, false).unwrap();
        assert!(head.fields.is_empty() && head.steps.len() == r.steps.len());
    }
    std::fs::remove_dir_all(dir).ok();
}

const CELL: &str = r#"
name = "cell"
[domain]
width_um = 50.0
height_um = 50.0
[network]
concentration_mg_ml = 3.0
seed = 5
n_el = 2
[cells]
aspect_ratio = 2.0
[contraction]
max = 0.1
step = 0.05
"#;

const STRETCH: &str = r#"
kind = "stretch"
name = "stretch"
[domain]
width_um = 30.0
height_um = 30.0
[network]
concentration_mg_ml = 3.0
n_el = 2
[strain]
max = 0.01
step = 0.005
"#;

#[test]
fn records_of_every_kind_round_trip() {
    let mut records = Vec::new();
    for text in [CELL, STRETCH] {
        let spec = SceneSpec::from_toml(text).unwrap();
        let id = spec.name().unwrap().to_string();
        records.push(run_scene(&id, &spec, &mut |_| {}, None).unwrap());
    }
    // A network scene whose solver fails (plain Newton through a snap-through).
    let arch = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/examples/snap-through-arch.json"),
    )
    .unwrap();
    let mut net = NetworkSpec::from_json(&arch).unwrap();
    net.solver.method = SolverMethod::PlainNewton;
    let spec = SceneSpec::Network(Box::new(net));
    let failed = run_scene("arch", &spec, &mut |_| {}, None).unwrap();
    assert!(matches!(failed.failure, Some(Failure::Solve(_))));
    records.push(failed);
    // A scene that could not be built.
    let sparse = SceneSpec::from_toml(&CELL.replace("3.0", "0.3")).unwrap();
    let e = sparse.build().err().unwrap();
    records.push(build_failed("sparse", &sparse, &e));
    round_trip("kinds", &records);
}

/// A path stopped by its caller after two converged steps keeps those
/// two, bit for bit as the uninterrupted path's first two, ends with the
/// cause `interrupted`, and comes back so from the file.
#[test]
fn a_stopped_path_keeps_its_converged_steps() {
    let spec = SceneSpec::from_toml(&text_of_cell()).unwrap();
    let whole = run_scene("cell", &spec, &mut |_| {}, None).unwrap();
    assert_eq!(whole.steps.len(), 4, "{:?}", whole.failure);
    assert!(whole.failure.is_none() && !interrupted(&whole));
    let seen = std::cell::Cell::new(0);
    let stopped = run_scene_until(
        "cell",
        &spec,
        &mut |_| seen.set(seen.get() + 1),
        None,
        &mut || seen.get() == 2,
    )
    .unwrap();
    assert_eq!(stopped.steps.len(), 2);
    assert!(interrupted(&stopped), "{:?}", stopped.failure);
    for (a, b) in stopped.steps.iter().zip(&whole.steps) {
        assert_eq!(a.energy.to_bits(), b.energy.to_bits());
    }
    assert_eq!(stopped.fields[1].displacement, whole.fields[1].displacement);
    let Some(Failure::Solve(f)) = &stopped.failure else {
        panic!("{:?}", stopped.failure)
    };
    // Stopped before step 3 of 4 (load factor 0.75), after 0.5.
    assert_eq!((f.step, f.steps), (3, 4));
    assert_eq!((f.load_factor, f.converged_load_factor), (0.75, 0.5));
    let text = stopped.failure.as_ref().unwrap().to_string();
    assert!(
        text.starts_with("interrupted by the caller before step 3 of 4"),
        "{text}"
    );
    // With refinement, a stop in the first pass keeps no step: those were
    // the unrefined scene's, at the first pass's own steps.
    let refined = SceneSpec::from_toml(&text_with_refine(&text_of_cell())).unwrap();
    let seen = std::cell::Cell::new(0);
    let first = run_scene_until(
        "refined",
        &refined,
        &mut |_| seen.set(seen.get() + 1),
        None,
        &mut || seen.get() == 1,
    )
    .unwrap();
    assert!(first.steps.is_empty() && first.fields.is_empty() && interrupted(&first));
    assert_eq!(first.steps_requested, 4);
    let Some(Failure::Solve(f)) = &first.failure else {
        panic!("{:?}", first.failure)
    };
    assert_eq!(
        (f.step, f.load_factor, f.converged_load_factor),
        (1, 0.25, 0.0)
    );
    assert!(first.warnings.iter().any(|w| w.contains("first pass")));
    round_trip("stopped", &[stopped, first]);
}

fn text_of_cell() -> String {
    CELL.replace("max = 0.1", "max = 0.2")
}

fn text_with_refine(cell: &str) -> String {
    cell.replace(
        "n_el = 2",
        "n_el = 2\nrefine = { above_rad = 0.05, n_el = 4, first_pass_steps = 3 }",
    )
}

#[test]
fn layouts_2_and_3_open_and_others_are_refused() {
    let dir = scratch("version");
    let path = dir.join("old.h5");
    let mut t = Tree::default();
    t.attr("format", vstr("fibernet"))
        .attr("format_version", hdf5_pure::AttrValue::I64(1))
        .attr("fibernet_version", vstr("0.1.0"));
    t.group("scenes");
    write_tree_file(&path, &t).unwrap();
    let e = ResultFile::open(&path).err().unwrap().to_string();
    assert!(
        e.contains("layout version 1")
            && e.contains("reads versions 2 to 3")
            && e.contains("rerun"),
        "{e}"
    );
    // Layout 2 opens (its sheets' JSON analysis is read by the store's
    // `analysis::sheet` unit test); a newer layout than this build's is refused.
    let newest = fibernet_store::FORMAT_VERSION;
    for (version, opens) in [(2, true), (newest, true), (newest + 1, false)] {
        let mut t = Tree::default();
        t.attr("format", vstr("fibernet"))
            .attr("format_version", hdf5_pure::AttrValue::I64(version))
            .attr("fibernet_version", vstr("0.1.0"));
        t.group("scenes");
        write_tree_file(&path, &t).unwrap();
        match ResultFile::open(&path) {
            Ok(f) => {
                assert!(opens, "layout {version} opened");
                assert!(f.scene_ids().unwrap().is_empty());
            }
            Err(e) => {
                let e = e.to_string();
                assert!(!opens, "layout {version}: {e}");
                assert!(e.contains(&format!("layout version {version}")), "{e}");
            }
        }
    }
    std::fs::remove_dir_all(dir).ok();
}
