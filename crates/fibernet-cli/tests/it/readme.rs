//! Every TOML example of the README parses and validates as what it shows:
//! a sweep file (it has `seeds`) with its whole plan, or a scene file.

use fibernet_core::scene::SceneSpec;
use fibernet_sweep::plan::SweepSpec;

#[test]
fn every_toml_block_of_the_readme_is_valid() {
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"),
    )
    .unwrap();
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in readme.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l.starts_with("```toml") => current = Some(String::new()),
            (Some(_), l) if l.starts_with("```") => blocks.push(current.take().unwrap()),
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    assert!(blocks.len() >= 4, "found {} TOML blocks", blocks.len());
    for (k, text) in blocks.iter().enumerate() {
        let table: toml::Table =
            toml::from_str(text).unwrap_or_else(|e| panic!("block {k}: {e}\n{text}"));
        if table.contains_key("seeds") {
            let spec =
                SweepSpec::from_toml(text).unwrap_or_else(|e| panic!("block {k}: {e}\n{text}"));
            let plan = spec
                .plan()
                .unwrap_or_else(|e| panic!("block {k}: {e}\n{text}"));
            assert!(!plan.is_empty(), "block {k}");
        } else {
            let spec =
                SceneSpec::from_toml(text).unwrap_or_else(|e| panic!("block {k}: {e}\n{text}"));
            spec.validate()
                .unwrap_or_else(|e| panic!("block {k}: {e}\n{text}"));
        }
    }
}
