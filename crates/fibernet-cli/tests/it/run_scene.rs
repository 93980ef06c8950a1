//! `fibernet run SCENE.toml` and `fibernet export-network` end to end.

use crate::common;
use common::{fibernet, field_path, info, quiet, scratch};

use fibernet_store::{attr_str, ResultFile};

const SCENE: &str = r#"
name = "small-ar4"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 3
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.25
step = 0.05
"#;

fn sums(f: &ResultFile, scene: &str, step: usize) -> [f64; 3] {
    let (e, _) = f.f64s(&field_path(scene, step, "energy")).unwrap();
    let mut out = [0.0; 3];
    for row in e.chunks(3) {
        for k in 0..3 {
            out[k] += row[k];
        }
    }
    out
}

/// The scene runs, writes the cell-scene datasets, and its exported network
/// at 15 % contraction reproduces its energies there through `run --network`
/// (1e-8 relative).
#[test]
fn scene_run_and_export_round_trip() {
    let dir = scratch("scene", "roundtrip");
    let toml = dir.join("small-ar4.toml");
    std::fs::write(&toml, SCENE).unwrap();
    let out = dir.join("scene.h5");
    let (code, err) = quiet("run", toml.to_str().unwrap(), out.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&out).unwrap();
    let g = "scenes/small-ar4";
    let a = f.attrs(g).unwrap();
    assert_eq!(attr_str(&a, "kind").as_deref(), Some("cell"));
    assert_eq!(attr_str(&a, "status").as_deref(), Some("complete"));
    assert!(attr_str(&a, "prune_report")
        .unwrap()
        .contains("dangling_segments_removed"));
    let (contraction, shape) = f.f64s(&format!("{g}/steps/contraction")).unwrap();
    assert_eq!(shape, vec![5]);
    assert!((contraction[2] - 0.15).abs() < 1e-12);
    let (_, eshape) = f.f64s(&field_path("small-ar4", 0, "energy")).unwrap();
    assert_eq!(
        f.u32s(&format!("{g}/mesh/fiber")).unwrap().1,
        vec![eshape[0]]
    );
    assert_eq!(f.groups(&format!("{g}/fields")).unwrap().len(), 5);
    for step in 0..5 {
        assert_eq!(
            f.f64s(&field_path("small-ar4", step, "axial_strain"))
                .unwrap()
                .1,
            vec![eshape[0]]
        );
    }
    for name in ["fixed", "cell_nodes", "cell_of"] {
        assert!(
            !f.u32s(&format!("{g}/mesh/{name}")).unwrap().0.is_empty(),
            "{name}"
        );
    }
    // The boundary check, recomputed here from the stored mesh and energies:
    // the energy share of elements whose midpoint lies within one fiber
    // length (10 um) of the 60 x 60 um edge.
    let (share, _) = f.f64s(&format!("{g}/steps/boundary_energy_share")).unwrap();
    let (nodes, _) = f.f64s(&format!("{g}/mesh/nodes")).unwrap();
    let (elements, _) = f.u32s(&format!("{g}/mesh/elements")).unwrap();
    let in_band: Vec<bool> = elements
        .chunks(2)
        .map(|e| {
            let (i, j) = (e[0] as usize, e[1] as usize);
            let m = [
                (nodes[2 * i] + nodes[2 * j]) / 2.0,
                (nodes[2 * i + 1] + nodes[2 * j + 1]) / 2.0,
            ];
            (30.0 - m[0].abs()).min(30.0 - m[1].abs()) < 10.0
        })
        .collect();
    assert!(in_band.iter().any(|&b| b) && !in_band.iter().all(|&b| b));
    for (k, &stored) in share.iter().enumerate() {
        let (e, _) = f.f64s(&field_path("small-ar4", k, "energy")).unwrap();
        let per: Vec<f64> = e.chunks(3).map(|c| c.iter().sum()).collect();
        let band: f64 = per
            .iter()
            .zip(&in_band)
            .filter(|(_, &b)| b)
            .map(|(x, _)| x)
            .sum();
        let total: f64 = per.iter().sum();
        assert!(
            (band / total - stored).abs() < 1e-12,
            "step {k}: {stored} vs {}",
            band / total
        );
    }
    // The scene warns exactly when a step's share exceeds 2 % (docs/scenes.md).
    let warnings = attr_str(&f.attrs(g).unwrap(), "warnings").unwrap_or_default();
    let largest = share.iter().cloned().fold(0.0, f64::max);
    assert_eq!(
        warnings.contains("boundary check failed"),
        largest > 0.02,
        "largest share {largest}: {warnings}"
    );
    if largest > 0.02 {
        assert!(
            warnings.contains(&format!("{:.1} %", 100.0 * largest)),
            "{warnings}"
        );
    }

    let json = dir.join("net.json");
    let (code, err) = fibernet(&[
        "export-network",
        toml.to_str().unwrap(),
        "--contraction",
        "0.15",
        "-o",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let out2 = dir.join("net.h5");
    let (code, err) = fibernet(&[
        "run",
        "--network",
        json.to_str().unwrap(),
        "-o",
        out2.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let f2 = ResultFile::open(&out2).unwrap();
    let (a, b) = (sums(&f, "small-ar4", 2), sums(&f2, "net", 2));
    for k in 0..3 {
        assert!(
            ((a[k] - b[k]) / a[k]).abs() < 1e-8,
            "energy part {k}: scene {} vs network {}",
            a[k],
            b[k]
        );
    }
    std::fs::remove_dir_all(dir).ok();
}

/// Bad scene files fail with exit code 1 and a message naming the field.
#[test]
fn bad_scenes_are_refused() {
    let dir = scratch("scene", "bad");
    let cases = [
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 0.5",
            "cells.aspect_ratio: must be >= 1, got 0.5",
        ),
        (
            "max = 0.25",
            "max = 1.5",
            "contraction.max: must lie in (0, 1)",
        ),
        (
            "width_um = 60.0",
            "width_um = 20.0",
            "does not fit in the domain",
        ),
        ("seed = 3", "seed = 3\nspeed = 2", "unknown field `speed`"),
        (
            "concentration_mg_ml = 3.0",
            "concentration_mg_ml = 0.3",
            "below the rigidity threshold",
        ),
    ];
    for (from, to, expected) in cases {
        let toml = dir.join("bad.toml");
        std::fs::write(&toml, SCENE.replace(from, to)).unwrap();
        let out = dir.join("bad.h5");
        let (code, err) = fibernet(&["run", toml.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(code, 1, "{to}: {err}");
        assert!(
            err.contains(expected),
            "{to}: expected `{expected}` in {err}"
        );
        assert!(!err.contains("panicked") && !out.exists());
    }
    let (code, err) = fibernet(&[
        "export-network",
        dir.join("bad.toml").to_str().unwrap(),
        "--contraction",
        "1.5",
        "-o",
        "x.json",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--contraction must lie in (0, 1)"), "{err}");
    std::fs::remove_dir_all(dir).ok();
}

/// `fibernet run` of a scene with `network.refine` stores what the first
/// pass found as scene attributes (the mesh is the refined one: more
/// elements than the first pass had) and `fibernet info` reports them.
#[test]
fn refined_scene_is_stored_and_reported() {
    let dir = scratch("scene", "refined");
    let toml = dir.join("small-ar4-refined.toml");
    let text = SCENE
        .replace("name = \"small-ar4\"", "name = \"small-ar4-refined\"")
        .replace(
            "seed = 3",
            "seed = 3\nn_el = 2\nrefine = { above_rad = 0.05, n_el = 8 }",
        );
    std::fs::write(&toml, text).unwrap();
    let out = dir.join("r.h5");
    let (code, err) = quiet("run", toml.to_str().unwrap(), out.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&out).unwrap();
    let a = f.attrs("scenes/small-ar4-refined").unwrap();
    let int = |k: &str| a.get(k).and_then(|v| v.as_i64()).unwrap();
    let refined = int("refined_segments");
    let first = int("first_pass_elements");
    assert!(refined > 0, "nothing refined");
    assert_eq!(int("refine_first_pass_steps"), 2);
    let (elements, shape) = f.u32s("scenes/small-ar4-refined/mesh/elements").unwrap();
    assert_eq!(
        elements.len() / shape[1] as usize,
        (first + 6 * refined) as usize
    );
    let text = info(&out);
    assert!(
        text.contains(&format!(
            "refined by the indicator: {refined} segments above 0.05 rad got 8 elements"
        )),
        "{text}"
    );
    // The indicator columns: the largest rotation at the last step and the
    // share above 0.1 rad, from the stored field.
    let (rot, _) = f
        .f64s(&field_path("small-ar4-refined", 4, "local_rotation"))
        .unwrap();
    let max = rot.iter().copied().fold(0.0, f64::max);
    let share = rot.iter().filter(|&&x| x > 0.1).count() as f64 / rot.len() as f64;
    let row = text
        .lines()
        .find(|l| l.starts_with("small-ar4-refined"))
        .unwrap();
    assert!(text.contains("rot (rad) >0.1 rad"), "{text}");
    assert!(
        row.contains(&format!("{max:.3}")) && row.contains(&format!("{:.2} %", 100.0 * share)),
        "{row}"
    );
    std::fs::remove_dir_all(dir).ok();
}

/// A scene with a far field runs, stores the sheet beside the network (its
/// triangles on nodes after the network's, the network's edge free), is
/// analysed over the network only, and refuses to export as beams alone.
#[test]
fn a_far_field_scene_is_stored_analysed_and_not_exported() {
    let dir = scratch("scene", "far-field");
    let toml = dir.join("far.toml");
    let scene = SCENE
        .replace("small-ar4", "far")
        .replace("60.0", "40.0")
        .replace("max = 0.25", "max = 0.1")
        + "[far_field]\nmu_pa = 975.0\nsize_factor = 6.0\nelement = \"tri3\"\n";
    std::fs::write(&toml, scene).unwrap();
    let out = dir.join("far.h5");
    let (code, err) = quiet("run", toml.to_str().unwrap(), out.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&out).unwrap();
    let g = "scenes/far";
    let a = f.attrs(g).unwrap();
    let network_nodes = a["far_field_network_nodes"].as_i64().unwrap() as u32;
    assert_eq!(
        attr_str(&a, "far_field_element_type").as_deref(),
        Some("tri3")
    );
    let (nodes, shape) = f.f64s(&format!("{g}/mesh/nodes")).unwrap();
    let n_nodes = shape[0] as u32;
    assert!(n_nodes > network_nodes);
    let (tri, tshape) = f.u32s(&format!("{g}/mesh/far_field_elements")).unwrap();
    assert_eq!(tshape, vec![tri.len() as u64 / 3, 3]);
    // ParaView sees the sheet as a second grid on the same nodes.
    let xmf = std::fs::read_to_string(dir.join("far.xmf")).unwrap();
    let (sheet_at, network_at) = (
        xmf.find("<Grid Name=\"far far field\"")
            .expect("a far-field grid"),
        xmf.find("<Grid Name=\"far\" ").expect("the network's grid"),
    );
    assert!(sheet_at < network_at, "the far field's grid comes first");
    let sheet = xmf
        .split("<Grid Name=\"far far field\"")
        .nth(1)
        .and_then(|rest| rest.split("<Grid Name=\"far\" ").next())
        .expect("a far-field grid before the network's");
    assert!(sheet.contains(&format!(
        "TopologyType=\"Triangle\" NumberOfElements=\"{}\"",
        tshape[0]
    )));
    assert!(sheet.contains("Name=\"displacement\"") && !sheet.contains("Name=\"energy\""));
    assert!(tri.iter().any(|&n| n < network_nodes) && tri.iter().all(|&n| n < n_nodes));
    // The beams stay on the network's nodes; the clamped nodes are the
    // sheet's outer edge, 6 x 20 um out (to 1e-9 um, as far_field.rs;
    // measured 0: stored as placed).
    let (beams, _) = f.u32s(&format!("{g}/mesh/elements")).unwrap();
    assert!(beams.iter().all(|&n| n < network_nodes));
    let (fixed, _) = f.u32s(&format!("{g}/mesh/fixed")).unwrap();
    assert!(!fixed.is_empty());
    let off = fixed
        .iter()
        .map(|&n| {
            let (x, y) = (nodes[2 * n as usize], nodes[2 * n as usize + 1]);
            (x.abs().max(y.abs()) - 120.0).abs()
        })
        .fold(0.0, f64::max);
    println!("fixed nodes within {off:.1e} um of the outer square");
    for &n in &fixed {
        let (x, y) = (nodes[2 * n as usize], nodes[2 * n as usize + 1]);
        assert!(
            (x.abs().max(y.abs()) - 120.0).abs() < 1e-9,
            "fixed node at ({x}, {y})"
        );
    }
    let (share, _) = f
        .f64s(&format!("{g}/steps/far_field_energy_share"))
        .unwrap();
    assert!(share.iter().all(|&s| s > 0.0 && s < 1.0), "{share:?}");
    let (code, err) = fibernet(&["analyze", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(info(&out).contains("1 complete, 0 failed"));
    let (code, err) = fibernet(&[
        "export-network",
        toml.to_str().unwrap(),
        "--contraction",
        "0.05",
        "-o",
        dir.join("far.json").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("far_field"), "{err}");
}
