//! The study chapter (`study.md`): the atlas as tables, the seeds each
//! number needs, which axes move which numbers, and for every claim of the
//! paper the variants that reproduce it within 30 % while the background
//! stays bending dominated (the paper's premise), or a plain statement that
//! none does.

use std::fmt::Write;
use std::path::PathBuf;

use crate::study::{Atlas, AtlasRow, Quantity, Value, BASE, QUANTITIES, VARIANT_SEP};

fn cell(v: &Value) -> String {
    if !v.available {
        return "-".into();
    }
    let total = v.seeds.n + v.seeds.n_none;
    let main = match v.pooled {
        Some(x) => format!("{x:.3}"),
        None => "none".into(),
    };
    let range = match v.seeds.n {
        0 => String::new(),
        1 => format!("{:.3}; ", v.seeds.min),
        _ => format!("{:.3}-{:.3}; ", v.seeds.min, v.seeds.max),
    };
    format!("{main} [{range}{}/{total} seeds with one]", v.seeds.n)
}

fn background_ok(r: &AtlasRow) -> Option<bool> {
    let j = QUANTITIES
        .iter()
        .position(|q| *q == Quantity::BackgroundEr)?;
    r.values[j].pooled.map(|b| b < 1.0)
}

/// The chapter as Markdown, embedding `figures` (paths relative to the chapter).
pub fn markdown(a: &Atlas, figures: &[PathBuf]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Study `{}`: the paper's numbers against each model choice\n",
        a.name
    );
    let _ = writeln!(
        s,
        "Every variant changes one model choice of the base point (or reads the base scenes with another zone rule; or is a named point such as a calibrated network) and is solved for its own seeds. Each cell gives the pooled value (ring energies summed over seeds before the ratio; the mean over seeds for dS), then in brackets the range of the per-seed values and how many seeds have a value; \"none\" is no zone, no onset or no tract within the contractions run; \"-\" is a quantity the file has no scenes for (not planned, or not yet solved: see Coverage). Nothing was tuned to the cell claims.\n"
    );
    let _ = writeln!(s, "## Quantities\n");
    for q in QUANTITIES {
        let paper = q
            .paper()
            .map_or("not given".to_string(), |p| format!("{p}"));
        let _ = writeln!(s, "- `{}`: {} (paper: {paper})", q.name(), q.doc());
    }
    let _ = writeln!(s, "\n## The atlas\n");
    let _ = write!(s, "| variant | axis | value |");
    for q in QUANTITIES {
        let _ = write!(s, " `{}` |", q.name());
    }
    let _ = write!(s, "\n|---|---|---|");
    for _ in QUANTITIES {
        let _ = write!(s, "---|");
    }
    s.push('\n');
    for r in &a.rows {
        let _ = write!(
            s,
            "| {} | {} | {} |",
            r.label,
            r.axis,
            r.value.replace('|', "/")
        );
        for v in &r.values {
            let _ = write!(s, " {} |", cell(v));
        }
        s.push('\n');
    }
    let _ = writeln!(s, "\n## Seeds each number needs\n");
    let _ = writeln!(
        s,
        "From the spread of the per-seed values at the base point: the seeds for a standard error `s.d. / sqrt(n)` below 20 % of the mean.\n"
    );
    let _ = writeln!(
        s,
        "| quantity | seeds at the base | seeds needed |\n|---|---|---|"
    );
    let base = a.rows.iter().find(|r| r.label == BASE);
    for (j, q) in QUANTITIES.iter().enumerate() {
        let have = base.map_or(0, |b| b.values[j].seeds.n + b.values[j].seeds.n_none);
        let need = match a.seeds_needed[j] {
            Some(n) => n.to_string(),
            None => "not measurable (fewer than two seeds with a value, or a zero mean)".into(),
        };
        let _ = writeln!(s, "| `{}` | {have} | {need} |", q.name());
    }
    let _ = writeln!(s, "\n## Which choices move which numbers\n");
    let _ = writeln!(
        s,
        "The largest change of each number along each axis, relative to its base value (\"none\" counts as the cell surface for zones and as the largest contraction reached for onsets and critical contractions), largest first.\n"
    );
    let axes: Vec<&str> = a.axes().into_iter().filter(|x| *x != BASE).collect();
    for (j, q) in QUANTITIES.iter().enumerate() {
        let mut ranked: Vec<(&str, f64)> = axes
            .iter()
            .map(|ax| (*ax, a.effect(ax, j)))
            .filter(|(_, e)| e.is_finite())
            .collect();
        ranked.sort_by(|x, y| y.1.total_cmp(&x.1));
        let list = if ranked.is_empty() {
            "no axis moves it measurably (or it is not measurable here)".to_string()
        } else {
            ranked
                .iter()
                .map(|(ax, e)| format!("{ax} {:.0} %", 100.0 * e))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(s, "- `{}`: {list}", q.name());
    }
    let _ = writeln!(s, "\n## Claims of the paper\n");
    let _ = writeln!(
        s,
        "A variant reproduces a claim when its pooled value lies within 30 % of the paper's and its background `E_R` (30 um and more beyond a circular cell at the first step) is below 1, the paper's premise of a bending-dominated gel.\n"
    );
    for (j, q) in QUANTITIES.iter().enumerate() {
        let Some(p) = q.paper() else { continue };
        let hits: Vec<&AtlasRow> = a
            .rows
            .iter()
            .filter(|r| {
                r.values[j]
                    .pooled
                    .is_some_and(|v| (v - p).abs() <= 0.3 * p.abs())
                    && background_ok(r) != Some(false)
            })
            .collect();
        let at_base = base.and_then(|b| b.values[j].pooled);
        let base_text = at_base.map_or("none".into(), |v| format!("{v:.3}"));
        let line = if hits.is_empty() {
            format!(
                "no variant of this study reproduces it (base {base_text}); the choices studied do not reconcile it"
            )
        } else {
            format!(
                "reproduced by {} (base {base_text})",
                hits.iter()
                    .map(|r| match r.values[j].pooled {
                        Some(v) => format!("{} ({v:.3})", r.label),
                        None => r.label.clone(),
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let _ = writeln!(s, "- `{}` (paper {p}): {line}.", q.name());
    }
    let bent: Vec<&str> = a
        .rows
        .iter()
        .filter(|r| background_ok(r) == Some(false))
        .map(|r| r.label.as_str())
        .collect();
    if !bent.is_empty() {
        let _ = writeln!(
            s,
            "\nVariants whose background is already stretching dominated (so they contradict the paper's premise whatever their zones): {}.",
            bent.join(", ")
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    for f in figures
        .iter()
        .filter(|f| f.extension().and_then(|e| e.to_str()) == Some("png"))
    {
        let _ = writeln!(s, "![{}]({})\n", f.display(), f.display());
    }
    s
}

/// The chapter's section on what of the planned grid the file holds:
/// `planned` scene ids, `complete` those complete in the file, the missing
/// ones grouped by variant (`<label>--<scene>`), and `exceptions`, the
/// scenes left out of the pooled measures or truncated, with the reason.
pub fn coverage(
    planned: &[&str],
    complete: &dyn Fn(&str) -> bool,
    exceptions: &[String],
) -> String {
    let missing: Vec<&str> = planned.iter().copied().filter(|id| !complete(id)).collect();
    let mut s = format!(
        "## Coverage\n\n{} of the {} planned scenes are complete in the file; every number below comes from those alone.",
        planned.len() - missing.len(),
        planned.len()
    );
    if missing.is_empty() {
        s.push_str(" None is missing.\n");
    } else {
        s.push_str(&format!(
            " Missing ({}: not yet solved or failed; rerun the study to resume), by variant:\n\n",
            missing.len()
        ));
        let mut groups: std::collections::BTreeMap<&str, Vec<&str>> = Default::default();
        for id in &missing {
            let (label, scene) = id.split_once(VARIANT_SEP).unwrap_or(("", id));
            groups.entry(label).or_default().push(scene);
        }
        for (label, scenes) in groups {
            let _ = writeln!(s, "- `{label}`: {}", scenes.join(", "));
        }
    }
    if !exceptions.is_empty() {
        s.push_str("\nLeft out of the pooled measures or truncated:\n\n");
        for e in exceptions {
            let _ = writeln!(s, "- {e}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::coverage;

    /// Missing scenes are grouped by their variant label, in label order;
    /// a complete grid says none is missing.
    #[test]
    fn coverage_groups_the_missing_by_variant() {
        let planned = [
            "base--single-ar1-seed1",
            "base--single-ar1-seed2",
            "n_el-4--single-ar1-seed1",
        ];
        let done = |id: &str| id == "base--single-ar1-seed1";
        let s = coverage(&planned, &done, &["x (AR 1, ...): excluded".into()]);
        assert!(s.contains("1 of the 3 planned scenes are complete"), "{s}");
        assert!(
            s.contains("- `base`: single-ar1-seed2\n- `n_el-4`: single-ar1-seed1\n"),
            "{s}"
        );
        assert!(
            s.contains(
                "Left out of the pooled measures or truncated:\n\n- x (AR 1, ...): excluded"
            ),
            "{s}"
        );
        let all = coverage(&planned, &|_| true, &[]);
        assert!(
            all.contains("3 of the 3") && all.contains("None is missing."),
            "{all}"
        );
    }
}
