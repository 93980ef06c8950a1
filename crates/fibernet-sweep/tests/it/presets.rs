//! Every sweep preset of `data/sweeps/` parses and plans, with the scene
//! counts docs/guide.md states, and every scene validates.

use fibernet_sweep::plan::SweepSpec;

#[test]
fn every_sweep_preset_plans() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/sweeps");
    let expected = [
        ("smoke.toml", 13),
        ("quick.toml", 23),
        ("paper.toml", 141),
        ("paper-single-cell.toml", 20),
        ("shear.toml", 16),
        ("calibration.toml", 12),
        ("calibrated.toml", 124),
        ("calibrated-far-field.toml", 40),
    ];
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let spec = SweepSpec::from_toml(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let plan = spec.plan().unwrap_or_else(|e| panic!("{name}: {e}"));
        for p in &plan {
            p.spec
                .validate()
                .unwrap_or_else(|e| panic!("{name}: {}: {e}", p.id));
        }
        if let Some(&(_, n)) = expected.iter().find(|(f, _)| *f == name) {
            assert_eq!(plan.len(), n, "{name}");
            seen += 1;
        }
    }
    assert_eq!(seen, expected.len(), "a preset of docs/guide.md is missing");
}

/// Every scene preset of `data/scenes/` parses and validates.
#[test]
fn every_scene_preset_validates() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let spec = fibernet_core::scene::SceneSpec::from_toml(&text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        spec.validate()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        n += 1;
    }
    assert!(n >= 8, "only {n} scene presets");
}

/// Every study of `data/studies/` plans, with its variants.
#[test]
fn every_study_plans() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/studies");
    let expected = [("smoke.toml", 24), ("atlas.toml", 120)];
    for (name, n) in expected {
        let text = std::fs::read_to_string(format!("{dir}/{name}")).unwrap();
        let spec = SweepSpec::from_toml(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let plan = spec.plan().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(plan.len(), n, "{name}");
        assert!(
            plan.iter().all(|p| p.id.contains("--")),
            "{name}: ids carry the variant"
        );
    }
}
