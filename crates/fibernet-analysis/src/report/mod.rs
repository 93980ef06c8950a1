//! The report: every quantitative claim of Nair et al. beside this run's
//! number, its spread over seeds and a plain verdict; then which scenes
//! were pooled, which were left out or truncated and why, and each scene's
//! boundary share.
//!
//! Verdict rule ([`verdict`]): a claim "about" a value agrees when this
//! run's number lies within 30 % of it (the paper's values are read off
//! figures and text, often as "~"); a bound ("below") agrees when the
//! number is under it; a statement ("holds") agrees when it holds here.
//! "none" (no zone, no tract) against a value disagrees. A claim the run
//! has no data for (a scene kind, an aspect ratio or a contraction it did
//! not run) is "not in this run". Nothing is tuned to match.

mod cells;
mod format;
mod preamble;
mod render;
mod rheology;
pub mod study;

pub use cells::claims;
pub use preamble::{preamble, RunFacts};
pub use render::{html, markdown};

use serde::{Deserialize, Serialize};

use fibernet_core::scene::Kind;

use crate::analysis::SceneAnalysis;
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
    /// "agrees", "disagrees" or "not in this run".
    pub verdict: String,
    /// Another run's answer and verdict, shown beside this one (e.g. the
    /// default model's beside a calibrated one); see [`set_beside`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beside: Option<String>,
    /// The load path behind the number: the limit points the solver crossed
    /// in the scenes it pools, up to the step it reads ([`path_at`]).
    #[serde(default)]
    pub path: String,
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
        claim: claim.into(),
        source: source.into(),
        paper: paper.into(),
        expect,
        value: None,
        this_run: "not in this run".into(),
        verdict: verdict(expect, None, false).into(),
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

    fn missing(mut self, why: &str) -> Self {
        self.this_run = format!("not in this run: {why}");
        self
    }

    /// Set the path column, unless the run has no data for the claim.
    fn on_path(mut self, path: String) -> Self {
        if self.this_run.starts_with("not in this run") {
            self.path = "-".into();
        } else {
            self.path = path;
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
pub fn path_at(parts: &[(&SceneAnalysis, usize)]) -> String {
    let counts: Vec<usize> = parts
        .iter()
        .filter(|(s, _)| !s.limit_points.is_empty())
        .map(|(s, k)| s.limit_points.iter().take(k + 1).sum())
        .collect();
    crossed_in(&counts)
}

/// The limit points crossed over the whole stored path of every scene of
/// `kind` in the file (from the scene table).
pub fn path_of_kind(fa: &FileAnalysis, kind: Kind) -> String {
    let counts: Vec<usize> = fa
        .table
        .iter()
        .filter(|e| e.kind == kind.name() && !matches!(e.used, Use::Excluded(_)) && e.steps.0 > 0)
        .map(|e| e.limit_points)
        .collect();
    crossed_in(&counts)
}

/// The limit points crossed over the whole stored path of the scenes `ids`
/// (from the scene table; ids not in it are skipped).
pub fn path_of_ids(fa: &FileAnalysis, ids: &[String]) -> String {
    let counts: Vec<usize> = fa
        .table
        .iter()
        .filter(|e| ids.contains(&e.id))
        .map(|e| e.limit_points)
        .collect();
    crossed_in(&counts)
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

/// Each member that reached step `k`, with `k` (the members a value at
/// step `k` pools).
fn at_step<'a>(m: &[&'a SceneAnalysis], k: usize) -> Vec<(&'a SceneAnalysis, usize)> {
    m.iter()
        .filter(|s| s.contraction.len() > k)
        .map(|&s| (s, k))
        .collect()
}

