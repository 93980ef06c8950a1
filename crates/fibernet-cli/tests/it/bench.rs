//! `fibernet bench` end to end: the JSON summary of a small scene, `--set`,
//! and its input errors.

use crate::common;
use common::{fibernet, field_path, scratch};

use fibernet_store::ResultFile;

const SCENE: &str = r#"
name = "bench-ar4"
[domain]
width_um = 50.0
height_um = 50.0
[network]
concentration_mg_ml = 3.0
seed = 3
n_el = 4
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.2
step = 0.05
"#;

/// The summary names the scene and its settings, and its counts are those
/// of the path it solved: the file `bench` keeps (`-o`) holds the steps of
/// `fibernet run` on the same scene, energies and counts equal, and the
/// summary's totals are that file's per-step series summed. Times are only
/// required to be present and finite (no test asserts on a time).
#[test]
fn bench_reports_the_counts_of_the_path_it_solved() {
    let dir = scratch("bench", "summary");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let json = dir.join("b.json");
    let kept = dir.join("b.h5");
    let (code, err) = fibernet(&[
        "bench",
        scene.to_str().unwrap(),
        "--set",
        "network.n_el=2",
        "--json",
        json.to_str().unwrap(),
        "-o",
        kept.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("factorisations"), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scene"], "bench-ar4");
    assert_eq!(v["settings"][0], "network.n_el=2");
    assert_eq!(v["steps_converged"], 4);
    assert_eq!(v["complete"], true);
    // `run` on the scene with n_el = 2 written in.
    let plain = dir.join("p.toml");
    std::fs::write(&plain, SCENE.replace("n_el = 4", "n_el = 2")).unwrap();
    let ran = dir.join("r.h5");
    let (code, err) = fibernet(&[
        "run",
        plain.to_str().unwrap(),
        "-o",
        ran.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let (b, r) = (
        ResultFile::open(&kept).unwrap(),
        ResultFile::open(&ran).unwrap(),
    );
    let series = |f: &ResultFile, name: &str| -> Vec<u64> {
        let (x, _) = f.u32s(&format!("scenes/bench-ar4/steps/{name}")).unwrap();
        x.into_iter().map(u64::from).collect()
    };
    for name in ["iterations", "factorizations", "local_solves"] {
        assert_eq!(series(&b, name), series(&r, name), "steps/{name}");
    }
    for k in 0..4 {
        let e = |f: &ResultFile| f.f64s(&field_path("bench-ar4", k, "energy")).unwrap().0;
        assert!(e(&b) == e(&r), "step {k}: the energies differ from run's");
    }
    let total = |name: &str| series(&b, name).iter().sum::<u64>();
    assert_eq!(
        v["newton_iterations"].as_u64().unwrap(),
        total("iterations")
    );
    assert_eq!(
        v["factorizations"].as_u64().unwrap(),
        total("factorizations")
    );
    assert_eq!(
        v["local_solves"]["count"].as_u64().unwrap(),
        total("local_solves")
    );
    assert_eq!(
        v["per_step"]["iterations"].as_f64().unwrap(),
        total("iterations") as f64 / 4.0
    );
    // Each local solve takes at least one iteration; a kernel pass serves
    // at least one evaluation (reuse only lowers the count).
    let local = &v["local_solves"];
    assert!(local["iterations"].as_u64().unwrap() >= local["count"].as_u64().unwrap());
    let ev = &v["evaluations"];
    let passes = ev["kernel_passes"].as_u64().unwrap();
    let evaluations: u64 = ["energy", "gradient", "tangent"]
        .iter()
        .map(|k| ev[*k].as_u64().unwrap())
        .sum();
    assert!(
        passes >= 1 && passes <= evaluations,
        "{passes} passes, {evaluations} evaluations"
    );
    let t = &v["time_s"];
    for k in [
        "generation",
        "assembly",
        "factorization",
        "solve",
        "line_search",
        "local_solves",
        "stepping",
        "fields_and_measures",
        "io",
        "io_overlapped",
        "total",
    ] {
        let x = t[k].as_f64().unwrap_or(f64::NAN);
        assert!(x.is_finite() && x >= 0.0, "time_s.{k} = {x}");
    }
    // n_el = 2 took effect: fewer DOFs than the scene's own n_el = 4.
    let (code, _) = fibernet(&[
        "bench",
        scene.to_str().unwrap(),
        "--json",
        dir.join("b2.json").to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let v2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("b2.json")).unwrap()).unwrap();
    assert!(v["free_dofs"].as_u64().unwrap() < v2["free_dofs"].as_u64().unwrap());
    std::fs::remove_dir_all(dir).ok();
}

/// A bad `--set` names the key or the field; `--set` on a JSON network is refused.
#[test]
fn bench_input_errors_are_named() {
    let dir = scratch("bench", "errors");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let (code, err) = fibernet(&["bench", scene.to_str().unwrap(), "--set", "network.n_el"]);
    assert_eq!(code, 1);
    assert!(err.contains("expected KEY=VALUE"), "{err}");
    let (code, err) = fibernet(&["bench", scene.to_str().unwrap(), "--set", "network.n_el=0"]);
    assert_eq!(code, 1);
    assert!(err.contains("n_el"), "{err}");
    let net = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/axial-bar.json"
    );
    let (code, err) = fibernet(&["bench", "--network", net, "--set", "a=1"]);
    assert_eq!(code, 1);
    assert!(err.contains("--set applies to scene files"), "{err}");
    std::fs::remove_dir_all(dir).ok();
}
