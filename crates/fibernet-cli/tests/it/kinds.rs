//! A second scene kind (`stretch`: a network box pulled at its top edge)
//! through the same commands as cell scenes: `run`, `sweep`, `analyze`,
//! `info`, with nothing kind-specific in the command files.

use crate::common;
use common::{fibernet, field_path, info, quiet, scratch};

use fibernet_store::{attr_str, ResultFile};

const SCENE: &str = r#"
kind = "stretch"
name = "box"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
seed = 2
n_el = 2
[strain]
max = 0.02
step = 0.005
"#;

const SWEEP: &str = r#"
name = "boxes"
kind = "stretch"
seeds = [1, 2]
[scene]
domain = { width_um = 40.0, height_um = 40.0 }
network = { n_el = 2 }
strain = { max = 0.01, step = 0.005 }
[axes]
"network.concentration_mg_ml" = [3.0, 4.0]
"#;

#[test]
fn stretch_scene_runs_sweeps_and_analyses() {
    let dir = scratch("kinds", "stretch");
    let toml = dir.join("box.toml");
    std::fs::write(&toml, SCENE).unwrap();
    let out = dir.join("box.h5");
    let (code, err) = quiet("run", toml.to_str().unwrap(), out.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("box.xmf").exists(), "no XDMF beside the file");
    let f = ResultFile::open(&out).unwrap();
    let a = f.attrs("scenes/box").unwrap();
    assert_eq!(attr_str(&a, "kind").as_deref(), Some("stretch"));
    assert_eq!(attr_str(&a, "load_name").as_deref(), Some("strain"));
    assert_eq!(
        attr_str(&a, "energy_parts").as_deref(),
        Some("stretch, bend, shear")
    );
    let (strain, _) = f.f64s("scenes/box/steps/strain").unwrap();
    assert_eq!(strain.len(), 4);
    let (stress, _) = f.f64s("scenes/box/steps/nominal_stress_pa").unwrap();
    assert!(
        stress.windows(2).all(|w| w[1] > w[0] && w[0] > 0.0),
        "{stress:?}"
    );
    let top = f.u32s("scenes/box/mesh/top_nodes").unwrap().0;
    let (reaction, _) = f.f64s(&field_path("box", 3, "reaction")).unwrap();
    let fy: f64 = top.iter().map(|&i| reaction[3 * i as usize + 1]).sum();
    assert!((fy / (40.0 * 25.0) / stress[3] - 1.0).abs() < 1e-12);

    let sweep = dir.join("boxes.toml");
    std::fs::write(&sweep, SWEEP).unwrap();
    let results = dir.join("boxes.h5");
    let (code, err) = quiet("sweep", sweep.to_str().unwrap(), results.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&results).unwrap();
    let ids = f.scene_ids().unwrap();
    assert_eq!(
        ids,
        [
            "stretch-concentration_mg_ml3-seed1",
            "stretch-concentration_mg_ml3-seed2",
            "stretch-concentration_mg_ml4-seed1",
            "stretch-concentration_mg_ml4-seed2"
        ]
    );
    let (code, err) = fibernet(&["analyze", results.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 cell scenes and 4 network boxes"), "{err}");
    let f = ResultFile::open(&results).unwrap();
    let g = "scenes/stretch-concentration_mg_ml4-seed1/analysis";
    let (s, _) = f.f64s(&format!("{g}/stress_pa")).unwrap();
    let (k, _) = f.f64s(&format!("{g}/tangent_modulus_pa")).unwrap();
    assert_eq!((s.len(), k.len()), (2, 2));
    assert_eq!(
        attr_str(&f.attrs(&format!("{g}/stress_pa")).unwrap(), "units").as_deref(),
        Some("Pa")
    );
    // The denser network is stiffer at the same strain (both seeds).
    for seed in [1, 2] {
        let at = |c: u32| {
            f.f64s(&format!(
                "scenes/stretch-concentration_mg_ml{c}-seed{seed}/steps/nominal_stress_pa"
            ))
            .unwrap()
            .0[1]
        };
        assert!(at(4) > at(3), "seed {seed}: {} vs {}", at(4), at(3));
    }
    let text = info(&results);
    assert!(
        text.contains("4 complete, 0 failed") && text.contains("0 missing"),
        "{text}"
    );
    assert!(text.contains("stretch"), "{text}");
    std::fs::remove_dir_all(dir).ok();
}

const SHEAR_POINTS: &str = r#"
name = "points"
kind = "shear"
seeds = [1, 2]
[scene]
domain = { width_um = 40.0, height_um = 40.0 }
network = { fiber_length_um = 4.0, n_el = 2 }
strain = { max = 0.02, first = 0.002, steps = 4 }
[[points]]
"network.concentration_mg_ml" = 5.0
[[points]]
"network.concentration_mg_ml" = 6.0
"material.radius_um" = 0.1
"#;

/// A shear sweep over zipped points (a calibration map's realisations):
/// one ensemble per network under `/phase_diagrams/rheology`, with its
/// members, `G0` (below the affine bound) and dimensionless numbers; a
/// fiber sweep takes no seeds.
#[test]
fn shear_points_make_one_ensemble_per_network() {
    let dir = scratch("kinds", "shear-points");
    let sweep = dir.join("points.toml");
    std::fs::write(&sweep, SHEAR_POINTS).unwrap();
    let results = dir.join("points.h5");
    let (code, err) = quiet("sweep", sweep.to_str().unwrap(), results.to_str().unwrap());
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&results).unwrap();
    assert_eq!(
        f.scene_ids().unwrap(),
        [
            "shear-concentration_mg_ml5-seed1",
            "shear-concentration_mg_ml5-seed2",
            "shear-radius_um0.1-concentration_mg_ml6-seed1",
            "shear-radius_um0.1-concentration_mg_ml6-seed2",
        ]
    );
    let (code, err) = fibernet(&["analyze", results.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let f = ResultFile::open(&results).unwrap();
    for (g, c, r) in [("g00", 5.0, 0.125), ("g01", 6.0, 0.1)] {
        let a = f.attrs(&format!("phase_diagrams/rheology/{g}")).unwrap();
        let num = |k: &str| a.get(k).and_then(|v| v.as_f64()).unwrap();
        assert_eq!(num("concentration_mg_ml"), c);
        assert_eq!(num("radius_um"), r);
        assert_eq!(a.get("members").and_then(|v| v.as_i64()), Some(2));
        let (g0, affine) = (num("g0_pa"), num("affine_modulus_pa"));
        assert!(g0 > 0.0 && g0 < affine, "{g}: G0 {g0} vs affine {affine}");
        let kappa = num("kappa");
        let lc = num("crosslink_spacing_um");
        assert!((kappa - (r / (2.0 * lc)).powi(2)).abs() < 1e-15);
        assert!((num("length_over_spacing") - 4.0 / lc).abs() < 1e-12);
        let (count, _) = f
            .u32s(&format!("phase_diagrams/rheology/{g}/count"))
            .unwrap();
        assert_eq!(count, [2, 2, 2, 2]);
    }
    let fiber = dir.join("fiber.toml");
    std::fs::write(
        &fiber,
        "name = \"f\"\nkind = \"fiber\"\nseeds = [1]\n[scene]\n",
    )
    .unwrap();
    let (code, err) = fibernet(&[
        "sweep",
        fiber.to_str().unwrap(),
        "-o",
        dir.join("f.h5").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("seeds") && err.contains("no random network"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).ok();
}
