//! The docs against the code: every TOML example of the README and of
//! `docs/*.md` parses and validates as what it shows (a sweep file when it
//! has `seeds`, with its whole plan; else a scene file), and the scene
//! reference `docs/scenes.md` lists exactly the keys the scene types read;
//! every test, section and file the verification page cites exists; the
//! command files stay as small as ARCHITECTURE.md says.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use fibernet_core::scene::SceneSpec;
use fibernet_sweep::plan::SweepSpec;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The ```toml blocks of a Markdown text.
fn toml_blocks(text: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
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
    blocks
}

fn check_block(file: &str, k: usize, text: &str) {
    let table: toml::Table =
        toml::from_str(text).unwrap_or_else(|e| panic!("{file} block {k}: {e}\n{text}"));
    if table.contains_key("seeds") {
        let spec =
            SweepSpec::from_toml(text).unwrap_or_else(|e| panic!("{file} block {k}: {e}\n{text}"));
        let plan = spec
            .plan()
            .unwrap_or_else(|e| panic!("{file} block {k}: {e}\n{text}"));
        assert!(!plan.is_empty(), "{file} block {k}");
    } else {
        let spec =
            SceneSpec::from_toml(text).unwrap_or_else(|e| panic!("{file} block {k}: {e}\n{text}"));
        spec.validate()
            .unwrap_or_else(|e| panic!("{file} block {k}: {e}\n{text}"));
    }
}

#[test]
fn every_toml_block_of_the_readme_and_the_docs_is_valid() {
    let mut files = vec![repo().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut total = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let blocks = toml_blocks(&text);
        if name == "README.md" {
            assert!(blocks.len() >= 4, "README.md: {} TOML blocks", blocks.len());
        }
        for (k, b) in blocks.iter().enumerate() {
            check_block(&name, k, b);
        }
        total += blocks.len();
    }
    assert!(total >= 8, "{total} TOML blocks in all");
}

/// The dotted keys of the first column of the tables of `docs/scenes.md`.
fn documented_keys() -> BTreeSet<String> {
    let text = std::fs::read_to_string(repo().join("docs/scenes.md")).unwrap();
    let mut keys = BTreeSet::new();
    // Only the tables headed `| key |` (the kinds table holds kinds).
    let mut in_keys = false;
    for line in text.lines() {
        if !line.starts_with('|') {
            in_keys = false;
        } else if line.starts_with("| key |") {
            in_keys = true;
        } else if let Some(rest) = line.strip_prefix("| `").filter(|_| in_keys) {
            keys.insert(rest.split('`').next().unwrap().to_string());
        }
    }
    keys
}

/// The dotted paths of the leaves of `v` (objects are tables; anything
/// else, arrays included, is a value).
fn leaves(v: &serde_json::Value, prefix: &str, out: &mut BTreeSet<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(x, &path, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

/// Every key a scene of the types serialises (the presets of every kind,
/// with their optional tables filled) is in the reference, and every key
/// of the reference is read by some kind: set to a value of the wrong
/// type, it is refused as that key's value, not as an unknown key.
#[test]
fn the_scene_reference_lists_exactly_the_keys_of_the_types() {
    let documented = documented_keys();
    assert!(
        documented.len() > 50,
        "{} keys documented",
        documented.len()
    );
    let presets = [
        "single-cell-ar4.toml",
        "two-cell-ar4-d50.toml",
        "shear-3mg.toml",
        "fiber.toml",
        "neo-hookean-ar1.toml",
        "single-cell-ar4-far-field.toml",
    ];
    let mut serialised = BTreeSet::new();
    let mut bases = Vec::new();
    for p in presets {
        let text = std::fs::read_to_string(repo().join("data/scenes").join(p)).unwrap();
        let spec = SceneSpec::from_toml(&text).unwrap_or_else(|e| panic!("{p}: {e}"));
        leaves(&serde_json::to_value(&spec).unwrap(), "", &mut serialised);
        bases.push(text);
    }
    // Serialised only when given: optional keys and tables.
    let missing: Vec<&String> = serialised
        .iter()
        .filter(|k| !documented.contains(*k))
        .collect();
    assert!(
        missing.is_empty(),
        "keys the scene types read that docs/scenes.md does not list: {missing:?}"
    );
    let is_read = |key: &str| {
        bases.iter().any(|base| {
            // A value no key accepts: a table of an unknown key.
            let mut bad = toml::Table::new();
            bad.insert("x_not_a_key".into(), toml::Value::Integer(1));
            let text = with_key(base, key, toml::Value::Table(bad));
            match SceneSpec::from_toml(&text) {
                Ok(_) => false,
                // Refused for its value (a table where a number or a
                // string goes, or a table with an unknown key inside), not
                // because it, or a table above it, is unknown.
                Err(e) => {
                    let m = e.to_string();
                    !m.contains("unknown field") || m.contains("unknown field `x_not_a_key`")
                }
            }
        })
    };
    for made_up in ["network.not_a_key", "not_a_key", "solver.newton.not_a_key"] {
        assert!(!is_read(made_up), "{made_up} is taken for a key");
    }
    let unknown: Vec<&String> = documented.iter().filter(|k| !is_read(k)).collect();
    assert!(
        unknown.is_empty(),
        "keys of docs/scenes.md that no scene kind reads: {unknown:?}"
    );
}

/// The default column of the reference, where it is a plain value (a
/// number, `true`/`false` or a quoted string), by key.
fn documented_defaults() -> Vec<(String, toml::Value)> {
    let text = std::fs::read_to_string(repo().join("docs/scenes.md")).unwrap();
    let mut out = Vec::new();
    let mut in_keys = false;
    for line in text.lines() {
        if !line.starts_with('|') {
            in_keys = false;
            continue;
        }
        if line.starts_with("| key |") {
            in_keys = true;
            continue;
        }
        let cols: Vec<&str> = line.split('|').map(str::trim).collect();
        if !in_keys || cols.len() < 4 || !cols[1].starts_with('`') {
            continue;
        }
        let key = cols[1].trim_matches('`').to_string();
        let d = cols[3];
        let value = if let Some(s) = d.strip_prefix("`\"").and_then(|x| x.strip_suffix("\"`")) {
            toml::Value::String(s.to_string())
        } else if d == "true" || d == "false" {
            toml::Value::Boolean(d == "true")
        } else if let Ok(i) = d.parse::<i64>() {
            toml::Value::Integer(i)
        } else if let Ok(x) = d.parse::<f64>() {
            toml::Value::Float(x)
        } else {
            continue;
        };
        out.push((key, value));
    }
    out
}

/// `text` with `key` (dotted) set to `value`.
fn with_key(text: &str, key: &str, value: toml::Value) -> String {
    let mut table: toml::Table = toml::from_str(text).unwrap();
    let parts: Vec<&str> = key.split('.').collect();
    let mut t = &mut table;
    for p in &parts[..parts.len() - 1] {
        t = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .unwrap();
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    toml::to_string(&table).unwrap()
}

/// Every plain default of the reference is the types' default: a scene
/// that sets the key to it is the scene that leaves the key out.
#[test]
fn the_scene_reference_gives_the_defaults_of_the_types() {
    let minimal = [
        "[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\n[cells]\naspect_ratio = 1.0\n",
        "[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\nrefine = { above_rad = 0.1 }\n[cells]\naspect_ratio = 1.0\n",
        "kind = \"shear\"\n[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\n",
        "[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\n[cells]\naspect_ratio = 1.0\n[far_field]\nmu_pa = 975.0\n",
        "kind = \"fiber\"\n",
        "kind = \"neo_hookean\"\n[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[cells]\naspect_ratio = 1.0\n[material]\nmu_pa = 100.0\n",
    ];
    let spec = |t: &str| SceneSpec::from_toml(t).map(|s| serde_json::to_value(s).unwrap());
    let defaults = documented_defaults();
    assert!(defaults.len() > 60, "{} plain defaults", defaults.len());
    let mut wrong = Vec::new();
    for (key, value) in &defaults {
        let same = minimal.iter().any(|base| {
            let left_out = spec(base).unwrap_or_else(|e| panic!("{e}\n{base}"));
            spec(&with_key(base, key, value.clone())).is_ok_and(|set| set == left_out)
        });
        if !same {
            wrong.push(format!("{key} = {value}"));
        }
    }
    assert!(
        wrong.is_empty(),
        "defaults of docs/scenes.md that are not the types' defaults:\n{}",
        wrong.join("\n")
    );
    // The check can fail: a value that is not the default changes the scene.
    let base = minimal[0];
    let changed = spec(&with_key(base, "network.n_el", toml::Value::Integer(7))).unwrap();
    assert_ne!(changed, spec(base).unwrap());
}

/// ARCHITECTURE.md: every command file of the CLI is a few library calls,
/// at most 150 lines.
#[test]
fn command_files_are_at_most_150_lines() {
    let dir = repo().join("crates/fibernet-cli/src/commands");
    let mut seen = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "rs") {
            let n = std::fs::read_to_string(&p).unwrap().lines().count();
            assert!(n <= 150, "{}: {n} lines", p.display());
            seen += 1;
        }
    }
    assert!(seen >= 10, "{seen} command files");
}

/// Every Rust and Python file under `dir` (build outputs left out).
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if p.is_dir() {
            if !["target", ".venv", "__pycache__"].contains(&name.as_str()) {
                sources(&p, out);
            }
        } else if name.ends_with(".rs") || name.ends_with(".py") {
            out.push(p);
        }
    }
}

/// The headings of a Markdown file, without their `#`s (code blocks,
/// whose comments also start with `#`, left out).
fn headings(path: &Path) -> BTreeSet<String> {
    let mut fenced = false;
    let mut out = BTreeSet::new();
    for l in std::fs::read_to_string(path).unwrap().lines() {
        if l.starts_with("```") {
            fenced = !fenced;
        } else if !fenced && l.starts_with('#') {
            out.insert(l.trim_start_matches('#').trim().to_string());
        }
    }
    out
}

/// Whether `text` defines the test `func`: a pytest function `test_...`,
/// or a Rust function under a `#[test]` attribute (doc comments and other
/// attributes between them).
fn defines_test(text: &str, func: &str, python: bool) -> bool {
    if python {
        return func.starts_with("test_") && text.contains(&format!("def {func}("));
    }
    let lines: Vec<&str> = text.lines().collect();
    lines.iter().enumerate().any(|(i, l)| {
        l.trim_start().starts_with(&format!("fn {func}("))
            && lines[..i]
                .iter()
                .rev()
                .map(|l| l.trim())
                .take_while(|l| l.starts_with("#[") || l.starts_with("///") || l.starts_with("//"))
                .any(|l| l == "#[test]")
    })
}

/// docs/verification.md cites tests as `file.rs::function` (Rust) and
/// `file.py::test_name` (pytest), files as `file.rs` or `file.py`, and
/// measurements as `BENCHMARKS.md` § "Heading" (or another Markdown file's):
/// each test is defined in a file of that name, each file exists, each
/// heading is one of that file's headings. A renamed test or section fails
/// this until the page follows.
#[test]
fn every_test_and_section_the_verification_page_cites_exists() {
    let root = repo();
    let page = std::fs::read_to_string(root.join("docs/verification.md")).unwrap();
    let mut files = Vec::new();
    sources(&root.join("crates"), &mut files);
    sources(&root.join("tests"), &mut files);
    sources(&root.join("benches"), &mut files);
    // The files a citation names: by the path it gives (a suffix of the
    // file's path, `core/src/beam.rs` for crates/fibernet-core/src/beam.rs),
    // or by the file name alone.
    let cited = |path: &str| -> Vec<String> {
        files
            .iter()
            .filter(|p| p.to_string_lossy().replace('\\', "/").ends_with(path))
            .filter(|p| {
                let name = path.rsplit('/').next().unwrap();
                p.file_name().unwrap().to_string_lossy() == name
            })
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    };
    let mut tests = 0;
    let mut missing = Vec::new();
    // Code spans inside a cited heading (` § "..."`) are the heading's
    // words, not citations.
    let mut spans = String::new();
    let mut rest = page.as_str();
    while let Some(i) = rest.find(" § \"") {
        spans.push_str(&rest[..i]);
        let after = &rest[i + " § \"".len()..];
        rest = after.split_once('"').map_or("", |(_, r)| r);
    }
    spans.push_str(rest);
    for (k, chunk) in spans.split('`').enumerate() {
        if k % 2 == 0 {
            continue;
        }
        let (file, func) = match chunk.split_once("::") {
            Some((f, g)) => (f, Some(g)),
            None => (chunk, None),
        };
        let name = file.rsplit('/').next().unwrap();
        let is_source = (name.ends_with(".rs") || name.ends_with(".py"))
            && !file.contains(' ')
            && !file.contains('*')
            && name.len() > 3;
        if !is_source {
            continue;
        }
        let texts = cited(file);
        if texts.is_empty() {
            missing.push(format!("no file {file}"));
            continue;
        }
        if let Some(func) = func {
            if !texts
                .iter()
                .any(|t| defines_test(t, func, name.ends_with(".py")))
            {
                missing.push(format!("{file}::{func} (no such test)"));
            }
            tests += 1;
        }
    }
    let mut sections = 0;
    for (doc, rest) in page
        .match_indices(" § \"")
        .map(|(i, _)| {
            let before = &page[..i];
            let doc = before.rsplit('`').nth(1).unwrap_or("").to_string();
            (doc, &page[i + " § \"".len()..])
        })
        .collect::<Vec<_>>()
    {
        let heading = rest.split('"').next().unwrap();
        let path = root.join(&doc);
        if !doc.ends_with(".md") || !path.exists() {
            missing.push(format!("no Markdown file `{doc}` for § \"{heading}\""));
        } else if !headings(&path).contains(heading) {
            missing.push(format!("{doc} § \"{heading}\""));
        }
        sections += 1;
    }
    assert!(missing.is_empty(), "cited but not found: {missing:#?}");
    assert!(
        tests >= 100 && sections >= 10,
        "{tests} tests, {sections} sections cited"
    );
}
