//! How the report writes numbers: values with their unit or "none", and the
//! spread over seeds in words.

use crate::ensemble::Spread;

/// `x` with `digits` decimals and `unit`, or "none".
pub(super) fn fmt_opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    match v {
        Some(x) if unit.is_empty() => format!("{x:.digits$}"),
        Some(x) => format!("{x:.digits$} {unit}"),
        None => "none".into(),
    }
}

/// The spread over seeds in words: "2 seeds, 1.50-2.00 r0" or "no seed has one".
pub(super) fn fmt_spread(sp: &Spread, digits: usize, unit: &str, none: &str) -> String {
    let total = sp.n + sp.n_none;
    let range = if sp.n == 0 {
        format!("no seed has {none}")
    } else if sp.n == 1 {
        format!("one seed at {}", fmt_opt(Some(sp.min), digits, unit))
    } else {
        format!(
            "{} with {none}, range {}-{}",
            sp.n,
            fmt_opt(Some(sp.min), digits, ""),
            fmt_opt(Some(sp.max), digits, unit)
        )
    };
    let without = if sp.n_none > 0 && sp.n > 0 {
        format!(", {} without", sp.n_none)
    } else {
        String::new()
    };
    let seeds = if total == 1 { "seed" } else { "seeds" };
    format!("{total} {seeds}: {range}{without}")
}

