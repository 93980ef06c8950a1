//! The report: every quantitative claim of Nair et al. beside this run's
//! number, its spread over seeds and a plain verdict; then which scenes
//! were pooled, which were left out or truncated and why, and each scene's
//! boundary share.
//!
//! Verdict rule ([`verdict`], [`verdict_of_seeds`]): a claim "about" a
//! value agrees when this run's number lies within 30 % of it (the paper's
//! values are read off figures and text, often as "~"); a bound ("below")
//! agrees when the number is under it; a statement ("holds") agrees when it
//! holds here. "none" (no zone, no tract) against a value disagrees. Where
//! the number is an ensemble, the verdict is the seeds': it agrees when
//! every seed's value lies in the band, disagrees when none does (a seed
//! without a value counts as outside), and is "undetermined" when some seeds
//! lie in it and some do not ([`verdict_of_values`]; for an ensemble known
//! by its range alone, when more than two seeds span the band's edge). A claim the run has no
//! data for (a scene kind, an aspect ratio or a contraction it did not run)
//! is "not in this run". Nothing is tuned to match.

mod captions;
mod cells;
pub mod format;
mod preamble;
mod render;
mod rheology;
pub mod study;
mod summary;

pub use cells::claims;
pub use preamble::{preamble, RunFacts};
pub use render::{html, markdown};
pub use summary::summary;

use serde::{Deserialize, Serialize};

use fibernet_core::scene::Kind;

use crate::analysis::SceneAnalysis;
use crate::ensemble::Spread;
use crate::file::{FileAnalysis, Use};

/// What the paper claims about a number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expect {
    /// About this value (within 30 %).
    About(f64),
    /// Below this value.
    Below(f64),
    /// The statement holds (the number is 1 when it holds, 0 when not).
    Holds,
}

/// One claim of the paper and this run's answer.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Claim {
    /// A stable name of the claim for the summary (`zone_ar1`, `sed_ar4_sa`,
    /// ...); empty for claims the summary does not read.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub key: String,
    /// What is claimed.
    pub claim: String,
    /// Where in the paper.
    pub source: String,
    /// The paper's value, as text.
    pub paper: String,
    /// What the paper's value means for the verdict.
    pub expect: Expect,
    /// This run's number (None: "none", or not in this run).
    pub value: Option<f64>,
    /// This run's answer as text, with its spread over seeds.
    pub this_run: String,
    /// "agrees", "disagrees", "undetermined" or "not in this run".
    pub verdict: String,
    /// The per-seed values behind an ensemble number, when the verdict is
    /// the seeds' ([`verdict_of_seeds`]).
    #[serde(default, skip_serializing_if = "Option::is_none", with = "spread_json")]
    pub seeds: Option<Spread>,
    /// Every seed's value behind an ensemble number, in seed order (none:
    /// no zone, onset or tract); the verdict is theirs when given
    /// ([`verdict_of_values`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seed_values: Vec<Option<f64>>,
    /// The scenes behind the number (ids), for the boundary-check marks.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scenes: Vec<String>,
    /// Another run's answer and verdict, shown beside this one (e.g. the
    /// default model's beside a calibrated one); see [`set_beside`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beside: Option<String>,
    /// The load path behind the number: the limit points the solver crossed
    /// in the scenes it pools, up to the step it reads ([`path_at`]).
    #[serde(default)]
    pub path: String,
}

/// `Option<Spread>` in JSON with its NaN (no value, or one seed's standard
/// deviation) as `null`, read back as NaN: `claims.json` round-trips.
mod spread_json {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::ensemble::Spread;

    #[derive(Serialize, Deserialize)]
    struct Json {
        n: usize,
        n_none: usize,
        mean: Option<f64>,
        std: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
    }

    fn some(x: f64) -> Option<f64> {
        x.is_finite().then_some(x)
    }

    pub fn serialize<S: Serializer>(v: &Option<Spread>, s: S) -> Result<S::Ok, S::Error> {
        v.map(|sp| Json {
            n: sp.n,
            n_none: sp.n_none,
            mean: some(sp.mean),
            std: some(sp.std),
            min: some(sp.min),
            max: some(sp.max),
        })
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Spread>, D::Error> {
        let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
        Ok(Option::<Json>::deserialize(d)?.map(|j| Spread {
            n: j.n,
            n_none: j.n_none,
            mean: nan(j.mean),
            std: nan(j.std),
            min: nan(j.min),
            max: nan(j.max),
        }))
    }
}

/// Put `other`'s answer (matched by claim text) beside each of `claims`,
/// as "<answer> (<verdict>)", or "-" where `other` lacks the claim.
pub fn set_beside(claims: &mut [Claim], other: &[Claim]) {
    for c in claims {
        c.beside = Some(
            other
                .iter()
                .find(|o| o.claim == c.claim)
                .map_or("-".to_string(), |o| {
                    format!("{} ({})", o.this_run, o.verdict)
                }),
        );
    }
}

/// Is `v` in the band of `expect` (within 30 % of a value, or under a bound)?
fn in_band(expect: Expect, v: f64) -> bool {
    match expect {
        Expect::About(p) => (v - p).abs() <= 0.3 * p.abs(),
        Expect::Below(b) => v < b,
        Expect::Holds => v == 1.0,
    }
}

/// The verdict on every seed's value of an ensemble number: "agrees" when
/// each lies in the band of `expect`, "disagrees" when none does (a seed
/// without a value counts as outside), "undetermined" otherwise.
pub fn verdict_of_values(expect: Expect, values: &[Option<f64>]) -> &'static str {
    let inside = values
        .iter()
        .filter(|v| v.is_some_and(|x| in_band(expect, x)))
        .count();
    if values.is_empty() || inside == 0 {
        "disagrees"
    } else if inside == values.len() {
        "agrees"
    } else {
        "undetermined"
    }
}

/// The verdict on the seeds' values `sp` of an ensemble number against
/// `expect`: "agrees" when every seed lies in the band, "disagrees" when
/// none does (seeds without a value count as outside: no zone, no tract),
/// "undetermined" when the range of the seeds straddles the band's edge.
/// A statement (`Holds`) has no band: it falls back to [`verdict`] on
/// `value`.
pub fn verdict_of_seeds(expect: Expect, value: Option<f64>, sp: &Spread) -> &'static str {
    let (lo, hi) = match expect {
        Expect::About(p) => (p - 0.3 * p.abs(), p + 0.3 * p.abs()),
        // Strictly below b: the band is (-inf, b).
        Expect::Below(b) => (f64::NEG_INFINITY, b),
        Expect::Holds => return verdict(expect, value, true),
    };
    let inside = |v: f64| match expect {
        Expect::Below(b) => v < b,
        _ => (lo..=hi).contains(&v),
    };
    if sp.n == 0 {
        return "disagrees";
    }
    // With at most two values, the smallest and largest are the values.
    if sp.n <= 2 {
        let mut v = vec![Some(sp.min), Some(sp.max)];
        v.truncate(sp.n);
        v.extend(std::iter::repeat_n(None, sp.n_none));
        return verdict_of_values(expect, &v);
    }
    let all_in = sp.n_none == 0 && inside(sp.min) && inside(sp.max);
    let all_out =
        sp.max < lo || (sp.min > hi || (matches!(expect, Expect::Below(_)) && sp.min >= hi));
    if all_in {
        "agrees"
    } else if all_out {
        "disagrees"
    } else {
        "undetermined"
    }
}

/// The verdict on `value` against `expect`; `available`: the run has the
/// data the claim needs.
pub fn verdict(expect: Expect, value: Option<f64>, available: bool) -> &'static str {
    if !available {
        return "not in this run";
    }
    let agrees = match (expect, value) {
        (_, None) => false,
        (Expect::About(p), Some(v)) => (v - p).abs() <= 0.3 * p.abs(),
        (Expect::Below(b), Some(v)) => v < b,
        (Expect::Holds, Some(v)) => v == 1.0,
    };
    if agrees {
        "agrees"
    } else {
        "disagrees"
    }
}

fn claim(claim: &str, source: &str, paper: &str, expect: Expect) -> Claim {
    Claim {
        key: String::new(),
        claim: claim.into(),
        source: source.into(),
        paper: paper.into(),
        expect,
        value: None,
        this_run: "not in this run".into(),
        verdict: verdict(expect, None, false).into(),
        seeds: None,
        seed_values: Vec::new(),
        scenes: Vec::new(),
        beside: None,
        path: "-".into(),
    }
}

impl Claim {
    fn answer(mut self, value: Option<f64>, this_run: String) -> Self {
        self.verdict = verdict(self.expect, value, true).into();
        self.value = value;
        self.this_run = this_run;
        self
    }

    /// The answer of an ensemble: the headline `value`, the seeds' values
    /// `sp` that decide the verdict, and the text.
    fn answer_seeds(mut self, value: Option<f64>, sp: Spread, this_run: String) -> Self {
        self.verdict = verdict_of_seeds(self.expect, value, &sp).into();
        self.value = value;
        self.seeds = Some(sp);
        self.this_run = this_run;
        self
    }

    /// Name the claim for the summary.
    fn keyed(mut self, key: &str) -> Self {
        self.key = key.into();
        self
    }

    /// The answer of an ensemble whose every seed's value is known: the
    /// verdict is theirs ([`verdict_of_values`]).
    fn answer_per_seed(
        mut self,
        value: Option<f64>,
        per: Vec<Option<f64>>,
        this_run: String,
    ) -> Self {
        self.verdict = verdict_of_values(self.expect, &per).into();
        self.value = value;
        self.seeds = Some(crate::ensemble::spread(&per));
        self.seed_values = per;
        self.this_run = this_run;
        self
    }

    fn missing(mut self, why: &str) -> Self {
        self.this_run = format!("not in this run: {why}");
        self
    }

    /// Set the path column and the scenes behind the number, unless the
    /// run has no data for the claim.
    fn on_path(mut self, path: impl Into<PathOf>) -> Self {
        let path = path.into();
        if self.this_run.starts_with("not in this run") {
            self.path = "-".into();
        } else {
            self.path = path.text;
            self.scenes = path.ids;
        }
        self
    }
}

/// The limit points crossed by each scene's path up to (and including)
/// its step `k`, in words: "none in 2 seeds", "25 in 2 seeds (12-13 each)";
/// "not recorded" when no scene stored them (files written before the
/// defined path). Each was crossed by gradient flow (docs/model.md
/// section 4), so the number says how many instabilities lie behind a
/// value, not that the value is off.
pub fn path_at(parts: &[(&SceneAnalysis, usize)]) -> PathOf {
    let counts: Vec<usize> = parts
        .iter()
        .filter(|(s, _)| !s.limit_points.is_empty())
        .map(|(s, k)| s.limit_points.iter().take(k + 1).sum())
        .collect();
    PathOf {
        text: crossed_in(&counts),
        ids: parts.iter().map(|(s, _)| s.id.clone()).collect(),
    }
}

/// The path column of a claim (the limit points behind its number) and the
/// scenes it reads.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PathOf {
    /// "none crossed in 2 scenes", "25 limit points crossed in 2 scenes (12-13 each)".
    pub text: String,
    /// Ids of the scenes behind the number.
    pub ids: Vec<String>,
}

impl From<String> for PathOf {
    fn from(text: String) -> Self {
        PathOf {
            text,
            ids: Vec::new(),
        }
    }
}

/// The limit points crossed over the whole stored path of every scene of
/// `kind` in the file (from the scene table).
pub fn path_of_kind(fa: &FileAnalysis, kind: Kind) -> PathOf {
    let used: Vec<_> = fa
        .table
        .iter()
        .filter(|e| e.kind == kind.name() && !matches!(e.used, Use::Excluded(_)) && e.steps.0 > 0)
        .collect();
    PathOf {
        text: crossed_in(&used.iter().map(|e| e.limit_points).collect::<Vec<_>>()),
        ids: used.iter().map(|e| e.id.clone()).collect(),
    }
}

/// The limit points crossed over the whole stored path of the scenes `ids`
/// (from the scene table; ids not in it are skipped).
pub fn path_of_ids(fa: &FileAnalysis, ids: &[String]) -> PathOf {
    let counts: Vec<usize> = fa
        .table
        .iter()
        .filter(|e| ids.contains(&e.id))
        .map(|e| e.limit_points)
        .collect();
    PathOf {
        text: crossed_in(&counts),
        ids: ids.to_vec(),
    }
}

fn crossed_in(counts: &[usize]) -> String {
    let n = counts.len();
    if n == 0 {
        return "not recorded".into();
    }
    let total: usize = counts.iter().sum();
    let scenes = if n == 1 { "scene" } else { "scenes" };
    let (lo, hi) = (
        counts.iter().min().copied().unwrap_or(0),
        counts.iter().max().copied().unwrap_or(0),
    );
    match (total, n) {
        (0, _) => format!("none crossed in {n} {scenes}"),
        (1, _) => format!("1 limit point crossed in {n} {scenes}"),
        (_, 1) => format!("{total} limit points crossed in 1 scene"),
        _ if lo == hi => format!("{total} limit points crossed in {n} {scenes} ({lo} each)"),
        _ => format!("{total} limit points crossed in {n} {scenes} ({lo}-{hi} each)"),
    }
}

/// The aspect ratios of the single-cell scenes, sorted, each once.
fn single_aspect_ratios(scenes: &[SceneAnalysis]) -> Vec<f64> {
    let mut ars: Vec<f64> = scenes
        .iter()
        .filter(|s| s.separation_um.is_none())
        .map(|s| s.aspect_ratio)
        .collect();
    ars.sort_by(f64::total_cmp);
    ars.dedup();
    ars
}

/// Each member that reached step `k`, with `k` (the members a value at
/// step `k` pools).
fn at_step<'a>(m: &[&'a SceneAnalysis], k: usize) -> Vec<(&'a SceneAnalysis, usize)> {
    m.iter()
        .filter(|s| s.contraction.len() > k)
        .map(|&s| (s, k))
        .collect()
}
