//! `fibernet bench` end to end: the JSON summary of a small scene, `--set`,
//! and its input errors.

use crate::common;
use common::{fibernet, scratch};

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

/// The summary names the scene and its settings, counts what the solver
/// did (4 steps; at least one factorisation and one iteration per step),
/// and its phase times are non-negative and add up to no more than the wall.
#[test]
fn bench_reports_counts_and_a_time_split() {
    let dir = scratch("bench", "summary");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let json = dir.join("b.json");
    let (code, err) = fibernet(&[
        "bench",
        scene.to_str().unwrap(),
        "--set",
        "network.n_el=2",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("factorisations"), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scene"], "bench-ar4");
    assert_eq!(v["settings"][0], "network.n_el=2");
    assert_eq!(v["steps_converged"], 4);
    assert_eq!(v["complete"], true);
    let it = v["newton_iterations"].as_u64().unwrap();
    let fac = v["factorizations"].as_u64().unwrap();
    assert!(it >= 4 && fac >= 4, "{it} iterations, {fac} factorisations");
    let t = &v["time_s"];
    let parts = [
        "generation",
        "assembly",
        "factorization",
        "solve",
        "line_search",
        "local_solves",
        "stepping",
        "fields_and_measures",
        "io",
    ];
    let sum: f64 = parts.iter().map(|k| t[*k].as_f64().unwrap()).sum();
    for k in parts {
        assert!(t[k].as_f64().unwrap() >= 0.0, "{k}");
    }
    let total = t["total"].as_f64().unwrap();
    assert!(sum <= total * 1.001 + 1e-3, "parts {sum} > total {total}");
    assert!(t["factorization"].as_f64().unwrap() > 0.0);
    // The local solves are counted, with their iterations and time.
    let local = &v["local_solves"];
    let (n, li) = (
        local["count"].as_u64().unwrap(),
        local["iterations"].as_u64().unwrap(),
    );
    assert!(li >= n, "{li} local iterations in {n} local solves");
    assert!(n == 0 || t["local_solves"].as_f64().unwrap() > 0.0);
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
