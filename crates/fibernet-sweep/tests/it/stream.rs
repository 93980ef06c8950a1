//! A file streamed by the writer thread (`fibernet run`, `bench`, the
//! Python package) holds what a file written at once from the record holds:
//! every step's fields, every series, the steps' statistics (timings left
//! out), the mesh and the id sets, to the bit.

use fibernet_core::record::SceneRecord;
use fibernet_core::scene::SceneSpec;
use fibernet_store::file::ResultFile;
use fibernet_store::record::FieldPrecision;
use fibernet_store::write::{write_file, FileMeta};
use fibernet_sweep::runner::run_scene;
use fibernet_sweep::single::run_to_file;

/// A small AR 4 cell scene (40 um box, three steps to 15 %).
fn spec() -> SceneSpec {
    SceneSpec::from_toml(
        r#"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
seed = 3
n_el = 2
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.15
step = 0.05
"#,
    )
    .unwrap()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn read(path: &std::path::Path) -> SceneRecord {
    ResultFile::open(path).unwrap().record("s", true).unwrap()
}

#[test]
fn a_streamed_file_holds_what_a_file_written_at_once_holds() {
    let dir = std::env::temp_dir().join(format!("fibernet-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (streamed, at_once) = (dir.join("streamed.h5"), dir.join("at-once.h5"));
    let meta = FileMeta {
        command: "test".into(),
        config_json: "{}".into(),
    };
    let spec = spec();
    let rec = run_to_file(
        "s",
        &spec,
        &streamed,
        &meta,
        FieldPrecision::F64,
        &mut |_| {},
    )
    .unwrap();
    assert!(rec.fields.is_empty(), "the streamed record keeps no fields");
    let kept = run_scene("s", &spec, &mut |_| {}, None).unwrap();
    write_file(&at_once, &meta, std::slice::from_ref(&kept)).unwrap();
    let (a, b) = (read(&streamed), read(&at_once));
    assert_eq!(a.fields.len(), 3, "three steps");
    assert_eq!(a.fields.len(), b.fields.len());
    for (k, (fa, fb)) in a.fields.iter().zip(&b.fields).enumerate() {
        assert_eq!(bits(&fa.displacement), bits(&fb.displacement), "step {k}");
        assert_eq!(bits(&fa.reaction), bits(&fb.reaction), "step {k}");
        assert_eq!(bits(&fa.energy), bits(&fb.energy), "step {k}");
        assert_eq!(fa.element.len(), fb.element.len());
        for (x, y) in fa.element.iter().zip(&fb.element) {
            assert_eq!((&x.name, bits(&x.values)), (&y.name, bits(&y.values)));
        }
    }
    assert_eq!(bits(&a.load.values), bits(&b.load.values));
    assert_eq!(a.steps.len(), b.steps.len());
    for (x, y) in a.steps.iter().zip(&b.steps) {
        assert_eq!(
            (
                x.load_factor.to_bits(),
                x.energy.to_bits(),
                x.residual.to_bits()
            ),
            (
                y.load_factor.to_bits(),
                y.energy.to_bits(),
                y.residual.to_bits()
            )
        );
        assert_eq!(
            (x.iterations, x.levels, x.cuts),
            (y.iterations, y.levels, y.cuts)
        );
    }
    assert_eq!(a.limit_points.len(), b.limit_points.len());
    assert_eq!(a.sets.len(), b.sets.len());
    for (x, y) in a.sets.iter().zip(&b.sets) {
        assert_eq!((&x.name, &x.values), (&y.name, &y.values));
    }
    assert_eq!(bits(&a.mesh.nodes.concat()), bits(&b.mesh.nodes.concat()));
    assert_eq!(a.mesh.connectivity, b.mesh.connectivity);
    assert_eq!(a.failure.is_some(), b.failure.is_some());
    assert_eq!(a.measures.len(), b.measures.len());
    for (x, y) in a.measures.iter().zip(&b.measures) {
        assert_eq!((&x.name, bits(&x.values)), (&y.name, bits(&y.values)));
    }
    // The steps differ from one to the next: a writer that wrote one step's
    // fields under every step's name would fail above.
    assert_ne!(
        bits(&a.fields[0].displacement),
        bits(&a.fields[2].displacement)
    );
    std::fs::remove_dir_all(&dir).ok();
}
