//! A neo-Hookean sheet's (or a cell scene's far field's) shear modulus from
//! a result file: the
//! small-strain shear modulus `G0` of the shear ensemble at a concentration
//! (`/phase_diagrams/rheology`), with its source recorded in the scene
//! (`material.mu_source`). Two ensembles at that concentration are refused,
//! naming the dotted paths of the scene parameters they differ in.

use std::path::Path;

use fibernet_core::scene::SceneSpec;

use crate::error::SweepError;

/// Set a sheet's `mu` (or a cell scene's `far_field.mu_pa`) to the G0 of the
/// shear ensemble at `concentration` (mg/ml) in the analysed file `from`,
/// with its source.
pub fn set_mu_from(
    spec: &mut SceneSpec,
    from: &Path,
    concentration: f64,
) -> Result<(), SweepError> {
    let refuse = |reason: String| SweepError::MuFrom {
        path: from.display().to_string(),
        reason,
    };
    let takes = match spec {
        SceneSpec::NeoHookean(_) => true,
        SceneSpec::Cell(c) => c.far_field.is_some(),
        _ => false,
    };
    if !takes {
        return Err(SweepError::Core(fibernet_core::CoreError::invalid(
            "kind",
            format!(
                "a modulus from a file applies to neo_hookean scenes and to cell scenes with a [far_field] table, got a {} scene{}",
                spec.kind(),
                if matches!(spec, SceneSpec::Cell(_)) { " without one" } else { "" }
            ),
        )));
    }
    let fa = fibernet_store::analysis::read(from)?;
    let at: Vec<_> = fa
        .rheology
        .iter()
        .filter(|g| {
            g.network
                .concentration_mg_ml
                .is_some_and(|c| (c - concentration).abs() < 1e-9)
        })
        .collect();
    if at.len() > 1 {
        // What the ensembles differ in: the dotted paths whose values differ
        // between their scene parameters.
        let parsed: Vec<serde_json::Value> = at
            .iter()
            .map(|g| serde_json::from_str(&g.network.key).unwrap_or_default())
            .collect();
        let mut paths = Vec::new();
        differing(&parsed, "", &mut paths);
        return Err(refuse(format!(
            "{} shear ensembles at {concentration} mg/ml, which differ in {} ({}); which G0 is meant is ambiguous: give a file with one of them",
            at.len(),
            if paths.is_empty() { "nothing stored".to_string() } else { paths.join(", ") },
            parsed
                .iter()
                .zip(&at)
                .map(|(v, g)| {
                    let vals: Vec<String> = paths
                        .iter()
                        .map(|p| format!("{p} = {}", lookup(v, p)))
                        .collect();
                    format!("{} ({} seed{})", vals.join(", "), g.ids.len(), if g.ids.len() == 1 { "" } else { "s" })
                })
                .collect::<Vec<_>>()
                .join("; ")
        )));
    }
    let g = at.first().copied().ok_or_else(|| {
        refuse(format!(
            "no shear ensemble at {concentration} mg/ml (it has {})",
            fa.rheology
                .iter()
                .map(|g| g.network.label())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let g0 = g.pooled.g0;
    if !(g0.is_finite() && g0 > 0.0) {
        return Err(refuse(format!(
            "the {concentration} mg/ml ensemble has no positive G0 (got {g0})"
        )));
    }
    let source = format!(
        "G0 of the {concentration} mg/ml shear ensemble ({} seeds, mean curve) in {}",
        g.ids.len(),
        from.display()
    );
    match spec {
        SceneSpec::NeoHookean(s) => {
            s.material.mu_pa = Some(g0);
            s.material.mu_source = source;
        }
        SceneSpec::Cell(c) => {
            let f = c.far_field.as_mut().expect("checked above");
            f.mu_pa = Some(g0);
            f.mu_source = source;
        }
        _ => unreachable!("checked above"),
    }
    Ok(())
}

/// The dotted paths below `prefix` at which the JSON values `vs` differ.
fn differing(vs: &[serde_json::Value], prefix: &str, out: &mut Vec<String>) {
    let Some(first) = vs.first() else { return };
    if vs.iter().all(|v| v == first) {
        return;
    }
    match first {
        serde_json::Value::Object(m) if vs.iter().all(|v| v.is_object()) => {
            let mut keys: Vec<&String> = m.keys().collect();
            for v in vs {
                keys.extend(v.as_object().into_iter().flat_map(|o| o.keys()));
            }
            keys.sort();
            keys.dedup();
            for k in keys {
                let sub: Vec<serde_json::Value> = vs
                    .iter()
                    .map(|v| v.get(k.as_str()).cloned().unwrap_or_default())
                    .collect();
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                differing(&sub, &p, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

/// The value at dotted path `p` of `v`, as JSON text.
fn lookup(v: &serde_json::Value, p: &str) -> String {
    p.split('.')
        .try_fold(v, |cur, k| cur.get(k))
        .map_or("-".to_string(), |x| x.to_string())
}
