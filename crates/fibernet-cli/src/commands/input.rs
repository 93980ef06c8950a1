//! The input of `run` and `bench`: a scene file (TOML, any kind, with
//! optional `--set key=value` changes by dotted path, as a sweep axis would
//! make them) or a network in the JSON format.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use fibernet_core::params::NetworkSpec;
use fibernet_core::scene::SceneSpec;

/// A read input: its path, the scene, its id and the configuration to store.
pub struct Input {
    /// The file read.
    pub path: PathBuf,
    /// The scene.
    pub spec: SceneSpec,
    /// Its id: the scene's `name`, else the file's stem.
    pub id: String,
    /// The scene as JSON, stored with the results.
    pub config_json: String,
}

fn stem(p: &Path, fallback: &str) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| fallback.into())
}

/// Parse `key=value` with the value in TOML syntax (a bare word is a string).
fn parse_set(s: &str) -> Result<(String, toml::Value)> {
    let (k, v) = s
        .split_once('=')
        .with_context(|| format!("--set {s:?}: expected KEY=VALUE"))?;
    let text = format!("v = {}", v.trim());
    let value = match text.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("parsed"),
        Err(_) => toml::Value::String(v.trim().to_string()),
    };
    Ok((k.trim().to_string(), value))
}

/// Read a scene file or a JSON network (exactly one of them), applying `set`
/// to a scene file (refused for a network).
pub fn read(scene: Option<&Path>, network: Option<&Path>, set: &[String]) -> Result<Input> {
    match (scene, network) {
        (Some(path), None) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            if text.trim_start().starts_with('{') {
                bail!(
                    "{} is JSON, not a scene file (TOML): a network in the JSON format is given with --network {}",
                    path.display(),
                    path.display()
                );
            }
            let spec = if set.is_empty() {
                SceneSpec::from_toml(&text).with_context(|| format!("in {}", path.display()))?
            } else {
                let mut table: toml::Table = text
                    .parse()
                    .with_context(|| format!("in {}", path.display()))?;
                for s in set {
                    let (k, v) = parse_set(s)?;
                    fibernet_sweep::axes::set_path(&mut table, &k, v)
                        .map_err(|e| anyhow::anyhow!("--set {s}: {e}"))?;
                }
                SceneSpec::from_toml(&toml::to_string(&table)?)
                    .with_context(|| format!("in {} (with the --set changes)", path.display()))?
            };
            let id = spec
                .name()
                .map(str::to_string)
                .unwrap_or_else(|| stem(path, "scene"));
            let config_json = serde_json::to_string(&spec)?;
            Ok(Input {
                path: path.to_path_buf(),
                spec,
                id,
                config_json,
            })
        }
        (None, Some(path)) => {
            if !set.is_empty() {
                bail!("--set applies to scene files (TOML), not to JSON networks");
            }
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let spec =
                NetworkSpec::from_json(&text).with_context(|| format!("in {}", path.display()))?;
            let config_json = serde_json::to_string(&spec)?;
            Ok(Input {
                path: path.to_path_buf(),
                spec: SceneSpec::Network(Box::new(spec)),
                id: stem(path, "network"),
                config_json,
            })
        }
        _ => bail!("give a scene file (SCENE.toml) or --network FILE.json"),
    }
}
