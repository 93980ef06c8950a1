//! How the report writes numbers: at the precision the data support.
//!
//! - Ensemble values (means over seeds, pooled values) take two significant
//!   figures ([`sig`]); three where the standard error of the mean is below
//!   0.5 % of it ([`ensemble_digits`]).
//! - Contractions and strains are percentages everywhere ([`pct`]).
//! - Two words for two different "nones": `"not reached by 55 %"` for a
//!   threshold the contractions (or strains) run never crossed, and
//!   `"from the first step"` for one crossed before the first step measured.

use crate::ensemble::Spread;

/// `x` to `digits` significant figures, without exponent ("14000", "310",
/// "0.012", "4.5"); non-finite values as "-".
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "-".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let e = x.abs().log10().floor() as i32;
    let decimals = digits as i32 - 1 - e;
    if decimals >= 0 {
        let d = decimals as usize;
        // Round first, then print: 9.96 to two figures is "10", not "10.0".
        let r: f64 = format!("{x:.d$}").parse().unwrap_or(x);
        let e2 = r.abs().log10().floor() as i32;
        let d2 = (digits as i32 - 1 - e2).max(0) as usize;
        format!("{r:.d2$}")
    } else {
        let scale = 10f64.powi(-decimals);
        format!("{:.0}", (x / scale).round() * scale)
    }
}

/// Significant figures for an ensemble value: 3 when the standard error of
/// the mean is below 0.5 % of it, else 2.
pub fn ensemble_digits(sp: &Spread) -> usize {
    let se = sp.std / (sp.n as f64).sqrt();
    if sp.n >= 2 && se.is_finite() && se < 0.005 * sp.mean.abs() {
        3
    } else {
        2
    }
}

/// A fraction as a percentage to two significant figures: `0.25` -> "25 %".
pub fn pct(x: f64) -> String {
    format!("{} %", sig(100.0 * x, 2))
}

/// `x` to two significant figures with `unit`, or `none`.
pub(super) fn fmt_opt(v: Option<f64>, unit: &str, none: &str) -> String {
    match v {
        Some(x) if unit.is_empty() => sig(x, 2),
        Some(x) if unit == "%" => pct(x),
        Some(x) => format!("{} {unit}", sig(x, 2)),
        None => none.into(),
    }
}

/// The spread over seeds in words: "2 seeds: 2 with a zone, range
/// 1.5-2.0 r0", "2 seeds: one at 5.0 r0, 1 without" or "2 seeds: none has a
/// zone". With `unit = "%"` the values are fractions shown as percentages.
pub(super) fn fmt_spread(sp: &Spread, unit: &str, what: &str) -> String {
    let total = sp.n + sp.n_none;
    let num = |x: f64| {
        if unit == "%" {
            sig(100.0 * x, 2)
        } else {
            sig(x, 2)
        }
    };
    let unit_sp = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let range = if sp.n == 0 {
        format!("none has {what}")
    } else if sp.n == 1 {
        format!("one at {}{unit_sp}", num(sp.min))
    } else {
        format!(
            "{} with {what}, range {}-{}{unit_sp}",
            sp.n,
            num(sp.min),
            num(sp.max)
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

/// Every seed's value in seed order, "per seed: 5.0 r0, no zone", when
/// there are at most eight; more as [`fmt_spread`] of them.
pub(super) fn per_seed(
    values: &[Option<f64>],
    num: &dyn Fn(f64) -> String,
    none: &str,
    spread_unit: &str,
    what: &str,
) -> String {
    if values.len() > 8 {
        return fmt_spread(&crate::ensemble::spread(values), spread_unit, what);
    }
    let items: Vec<String> = values
        .iter()
        .map(|v| v.map_or(none.to_string(), num))
        .collect();
    let seeds = if values.len() == 1 { "seed" } else { "seeds" };
    format!("{} {seeds}: {}", values.len(), items.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(13535.0, 2), "14000");
        assert_eq!(sig(312.2, 2), "310");
        assert_eq!(sig(275.4, 3), "275");
        assert_eq!(sig(0.01234, 2), "0.012");
        assert_eq!(sig(4.519, 2), "4.5");
        assert_eq!(sig(9.96, 2), "10");
        assert_eq!(sig(0.999, 2), "1.0");
        assert_eq!(sig(-0.0456, 2), "-0.046");
        assert_eq!(sig(0.0, 2), "0");
        assert_eq!(sig(f64::NAN, 2), "-");
        assert_eq!(pct(0.25), "25 %");
        assert_eq!(pct(0.0061), "0.61 %");
    }

    #[test]
    fn third_figure_only_with_a_small_standard_error() {
        let sp = |mean: f64, std: f64, n: usize| Spread {
            n,
            n_none: 0,
            mean,
            std,
            min: mean - std,
            max: mean + std,
        };
        assert_eq!(ensemble_digits(&sp(100.0, 20.0, 2)), 2);
        assert_eq!(ensemble_digits(&sp(100.0, 0.5, 4)), 3);
        assert_eq!(ensemble_digits(&sp(100.0, 0.5, 1)), 2);
    }

    #[test]
    fn seeds_listed_in_order() {
        let num = |x: f64| format!("{} r0", sig(x, 2));
        assert_eq!(
            per_seed(&[Some(5.0), None], &num, "no zone", "r0", "a zone"),
            "2 seeds: 5.0 r0, no zone"
        );
        let many = vec![Some(1.0); 9];
        assert_eq!(
            per_seed(&many, &num, "no zone", "r0", "a zone"),
            "9 seeds: 9 with a zone, range 1.0-1.0 r0"
        );
    }
}
