//! The summary that opens the report: at most seven lines, each computed
//! from the claims below it.
//!
//! 1. The tally of verdicts.
//! 2. The qualitative findings, one sentence each, written only when the
//!    numbers show them: no zone around a circular cell; the first-ring SED
//!    higher along SA than along LA (the paper's order reversed); alignment
//!    about equal along LA and SA; the shear knee depending on its
//!    definition; the tracts between two cells 50 um apart (AR 1 and 16),
//!    per seed.
//! 3. How many seeds the ensembles pool, and what that can and cannot
//!    settle.

use super::format::sig;
use super::Claim;
use crate::ensemble::Spread;
use crate::file::FileAnalysis;

/// A finding: its sentence when the claims show it.
type Finding = fn(&[Claim]) -> Option<String>;

fn by_key<'a>(claims: &'a [Claim], key: &str) -> Option<&'a Claim> {
    claims
        .iter()
        .find(|c| c.key == key && !c.this_run.starts_with("not in this run"))
}

/// The paper's value of a claim "about" a number.
fn about(c: &Claim) -> String {
    match c.expect {
        super::Expect::About(v) | super::Expect::Below(v) => sig(v, 2),
        super::Expect::Holds => "-".into(),
    }
}

/// Do the seed ranges of two ensembles overlap?
fn overlap(a: &Spread, b: &Spread) -> bool {
    a.n > 0 && b.n > 0 && a.min <= b.max && b.min <= a.max
}

/// The tally line.
fn tally(claims: &[Claim]) -> String {
    let count = |v: &str| claims.iter().filter(|c| c.verdict == v).count();
    let are = |n: usize| if n == 1 { "is" } else { "are" };
    let (u, m) = (count("undetermined"), count("not in this run"));
    format!(
        "**{} of {} claims agree** with the paper (within 30 % of its value, or as stated, in every seed), \
         {} disagree (in every seed), {u} {} undetermined (some seeds in the 30 % band, some not) \
         and {m} {} not in this run. Nothing was tuned to a number of the paper.",
        count("agrees"),
        claims.len(),
        count("disagrees"),
        are(u),
        are(m)
    )
}

/// No zone around a circular cell in any seed.
fn absent_zone(claims: &[Claim]) -> Option<String> {
    let c = by_key(claims, "zone_ar1")?;
    let sp = c.seeds?;
    (sp.n == 0).then(|| {
        format!(
            "There is no zone of influence around a circular cell: none of {} seeds has a stretching-dominated ring at the surface at 50 % contraction (the paper: ~2.5 r0).",
            sp.n_none
        )
    })
}

/// The first-ring SED is higher along SA than along LA at 25 %.
fn sed_reversal(claims: &[Claim]) -> Option<String> {
    let mut parts = Vec::new();
    for ar in [4, 16] {
        let (Some(la), Some(sa)) = (
            by_key(claims, &format!("sed_ar{ar}_la")),
            by_key(claims, &format!("sed_ar{ar}_sa")),
        ) else {
            continue;
        };
        let (Some(l), Some(s)) = (la.value, sa.value) else {
            continue;
        };
        if s > l {
            // In every seed only when the seeds' ranges do not overlap.
            let every = match (la.seeds, sa.seeds) {
                (Some(a), Some(b)) => b.min > a.max,
                _ => false,
            };
            parts.push(format!(
                "AR {ar}: {} against {} J/m^3, {}; the paper {} against {}",
                sig(s, 2),
                sig(l, 2),
                if every {
                    "in every seed"
                } else {
                    "in the means only (the seed ranges overlap)"
                },
                about(sa),
                about(la)
            ));
        }
    }
    (!parts.is_empty()).then(|| {
        format!(
            "Near elongated cells the paper's order is reversed: at 25 % the first-ring strain energy density is higher along SA than along LA (SA against LA, means over seeds; {}).",
            parts.join("; ")
        )
    })
}

/// Alignment along LA not stronger than along SA (the paper has LA 2.5
/// times SA): about the same when the means lie within a factor 1.25 and
/// the seed ranges overlap, reversed when LA's mean is below 0.8 of SA's.
fn equal_alignment(claims: &[Claim]) -> Option<String> {
    let (la, sa) = (by_key(claims, "ds_la")?, by_key(claims, "ds_sa")?);
    let (l, s) = (la.seeds?, sa.seeds?);
    if !(s.mean > 0.0 && l.mean.is_finite()) {
        return None;
    }
    let values = format!(
        "dS {} along LA and {} along SA, means over seeds; the paper {} and {}",
        sig(l.mean, 2),
        sig(s.mean, 2),
        about(la),
        about(sa)
    );
    if l.mean < 0.8 * s.mean {
        Some(format!(
            "Around an AR 16 cell fibers align more along SA than along LA ({values}): the paper's order reversed."
        ))
    } else if l.mean <= 1.25 * s.mean && overlap(&l, &s) {
        Some(format!(
            "Around an AR 16 cell fibers align about as much along SA as along LA ({values})."
        ))
    } else {
        None
    }
}

/// The shear knee depends on its definition.
fn knee(claims: &[Claim]) -> Option<String> {
    let (e, m) = (
        by_key(claims, "knee_energy")?,
        by_key(claims, "knee_stiffening")?,
    );
    if e.verdict == m.verdict {
        return None;
    }
    // The row's own words: "31 %", "not reached by 50 %", "from the first step".
    let word = |c: &Claim| {
        c.value.map_or_else(
            || {
                c.this_run
                    .split(" (mean curve)")
                    .next()
                    .unwrap_or("none")
                    .to_string()
            },
            |v| format!("{} %", sig(v, 2)),
        )
    };
    Some(format!(
        "The shear knee at 3 mg/ml depends on its definition: {} where total stretching overtakes bending ({}), {} where the tangent modulus reaches 2 G0 ({}), against the paper's ~10 %.",
        word(e),
        e.verdict,
        word(m),
        m.verdict
    ))
}

/// The tracts between two cells 50 um apart (AR 1 and 16), per seed.
fn pairs(claims: &[Claim]) -> Option<String> {
    let parts: Vec<String> = [("critical_ar1", "AR 1"), ("critical_ar16", "AR 16")]
        .iter()
        .filter_map(|(key, ar)| {
            let c = by_key(claims, key)?;
            if c.seed_values.is_empty() {
                return None;
            }
            let per: Vec<String> = c
                .seed_values
                .iter()
                .map(|v| v.map_or_else(|| "none".to_string(), super::format::pct))
                .collect();
            Some(format!(
                "{ar} {} (the paper ~{} %)",
                per.join(", "),
                sig(100.0 * about_value(c)?, 2)
            ))
        })
        .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "Tracts between two cells 50 um apart, per seed (the contraction at which a stretching-dominated one forms; none: not within the contractions run): {}.",
            parts.join("; ")
        )
    })
}

/// The paper's number of a claim "about" or "below" a value.
fn about_value(c: &Claim) -> Option<f64> {
    match c.expect {
        super::Expect::About(v) | super::Expect::Below(v) => Some(v),
        super::Expect::Holds => None,
    }
}

/// What the seeds can settle.
fn seed_line(fa: &FileAnalysis) -> String {
    let mut counts: Vec<usize> = Vec::new();
    let ars = super::single_aspect_ratios(&fa.scenes);
    for ar in &ars {
        counts.push(
            fa.scenes
                .iter()
                .filter(|s| s.separation_um.is_none() && s.aspect_ratio == *ar)
                .count(),
        );
    }
    let (lo, hi) = (
        counts.iter().min().copied().unwrap_or(0),
        counts.iter().max().copied().unwrap_or(0),
    );
    let n = if lo == hi {
        format!("{lo}")
    } else {
        format!("{lo}-{hi}")
    };
    let domain = match fa.scenes.iter().find_map(|s| s.domain_check.as_ref()) {
        Some(d) if d.scale > 0.0 && d.scale < 1.0 => format!(
            "the domain check beside each claim: the change when the network region grows {}",
            super::format::pct(1.0 / d.scale - 1.0)
        ),
        Some(_) => "the domain check beside each claim".to_string(),
        None => "the boundary check beside each claim".to_string(),
    };
    format!(
        "Each cell ensemble pools {n} random networks (seeds). That settles a verdict only where every seed falls on the same side of the 30 % band; it cannot resolve differences smaller than the seed spread, which the claims table gives per seed or as ranges. Near-cell numbers also carry the domain's error ({domain})."
    )
}

/// The summary lines, from the claims and the analysis: at most seven (the
/// tally, one line per finding of five, what the seeds can settle).
pub fn summary(claims: &[Claim], fa: &FileAnalysis) -> Vec<String> {
    let mut lines = vec![tally(claims)];
    let findings: [Finding; 5] = [absent_zone, sed_reversal, equal_alignment, knee, pairs];
    lines.extend(findings.iter().filter_map(|f| f(claims)));
    if !fa.scenes.is_empty() {
        lines.push(seed_line(fa));
    }
    lines
}
