//! Determinism across machines: a small Mikado network generated here
//! against the one committed in `tests/fixtures/mikado-30um-seed1.json`
//! (written once by `FIBERNET_WRITE_FIXTURES=1 cargo test --release -p
//! fibernet-core --test it fixture`). ChaCha8 and the doubles made from it
//! are bit-exact on every machine; the fibers' end points pass through the
//! platform's `sin_cos`, so they are held to 1e-12 um; the graph built from
//! them (node count, segments) must be the same.

use fibernet_core::network::mikado;
use fibernet_core::params::{DomainSpec, NetworkGenSpec};

const FIXTURE: &str = "tests/fixtures/mikado-30um-seed1.json";

/// The fibers, as `[x0, y0, x1, y1]`, and the graph's node count and
/// segments, of the 3 mg/ml network of 10 um fibers in a 30 um box, seed 1.
fn generated() -> serde_json::Value {
    let net: NetworkGenSpec = toml::from_str("concentration_mg_ml = 3.0\nseed = 1").unwrap();
    let radius = 0.125;
    let rho = net.line_density(radius);
    let fibers = mikado::generate_in(30.0, 30.0, [30.0, 30.0], net.fiber_length_um, rho, net.seed);
    let domain = DomainSpec {
        width_um: 30.0,
        height_um: 30.0,
    };
    let (g, _) = fibernet_core::network::generate(&domain, &net, radius, &[]);
    serde_json::json!({
        "fibers": fibers.iter().map(|f| [f.p0[0], f.p0[1], f.p1[0], f.p1[1]]).collect::<Vec<_>>(),
        "nodes": g.nodes.len(),
        "segments": g.segments.iter().map(|s| s.0).collect::<Vec<_>>(),
    })
}

#[test]
fn the_network_of_a_seed_is_the_committed_one() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(FIXTURE);
    let now = generated();
    if std::env::var_os("FIBERNET_WRITE_FIXTURES").is_some() {
        std::fs::write(&path, serde_json::to_string(&now).unwrap() + "\n").unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let fixed: serde_json::Value = serde_json::from_str(&text).unwrap();
    let (a, b) = (
        now["fibers"].as_array().unwrap(),
        fixed["fibers"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len(), "fiber count");
    assert!(a.len() > 50, "{} fibers", a.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for c in 0..4 {
            let (x, y) = (x[c].as_f64().unwrap(), y[c].as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-12,
                "fiber {k} coordinate {c}: {x} against {y}"
            );
        }
    }
    assert_eq!(now["nodes"], fixed["nodes"], "graph nodes");
    assert_eq!(now["segments"], fixed["segments"], "graph segments");
}
