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

mod rheology;
pub mod study;

use serde::{Deserialize, Serialize};

use fibernet_core::scene::Kind;

use crate::analysis::SceneAnalysis;
use crate::ensemble::{pool_rings, spread, zone_ensemble, zone_of, Profile, Spread};
use crate::file::{FileAnalysis, Use};
use crate::orientation::Orientation;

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

/// `x` with `digits` decimals and `unit`, or "none".
fn fmt_opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    match v {
        Some(x) if unit.is_empty() => format!("{x:.digits$}"),
        Some(x) => format!("{x:.digits$} {unit}"),
        None => "none".into(),
    }
}

/// The spread over seeds in words: "2 seeds, 1.50-2.00 r0" or "no seed has one".
fn fmt_spread(sp: &Spread, digits: usize, unit: &str, none: &str) -> String {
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

fn members(scenes: &[SceneAnalysis], ar: f64) -> Vec<&SceneAnalysis> {
    scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && (s.aspect_ratio - ar).abs() < 1e-9)
        .collect()
}

/// The step of `c` within 0.03 of `eps`, if any.
fn step_near(c: &[f64], eps: f64) -> Option<usize> {
    (0..c.len())
        .min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))
        .filter(|&k| (c[k] - eps).abs() < 0.0301)
}

/// The longest contraction list of the members (truncated scenes are shorter).
fn longest(m: &[&SceneAnalysis]) -> Vec<f64> {
    m.iter()
        .max_by_key(|s| s.contraction.len())
        .map(|s| s.contraction.clone())
        .unwrap_or_default()
}

fn zone_claim(scenes: &[SceneAnalysis], ar: f64, eps: f64, c: Claim, which: Profile) -> Claim {
    let m = members(scenes, ar);
    let Some(k) = step_near(&longest(&m), eps) else {
        return c.missing(&format!("no AR {ar} scene at {:.0} %", 100.0 * eps));
    };
    let (z, sp) = zone_of(&m, k, which);
    let v = z.map(|z| z.r_over_r0);
    let text = format!(
        "{} at {:.1} % ({})",
        fmt_opt(v, 2, "r0"),
        100.0 * longest(&m)[k],
        fmt_spread(&sp, 2, "r0", "a zone")
    );
    c.answer(v, text).on_path(path_at(&at_step(&m, k)))
}

/// The claims of the paper, answered by this run.
pub fn claims(fa: &FileAnalysis) -> Vec<Claim> {
    let scenes = &fa.scenes;
    let mut out = vec![
        zone_claim(
            scenes,
            1.0,
            0.5,
            claim(
                "Zone of influence of a circular cell (AR 1) at 50 % contraction, along LA",
                "Sec. 3.2, Fig. 4a",
                "~2.5 r0",
                Expect::About(2.5),
            ),
            Profile::La,
        ),
        zone_claim(
            scenes,
            16.0,
            0.5,
            claim(
                "Zone of influence of a spindle cell (AR 16) at 50 % contraction, along LA",
                "Sec. 3.2, Fig. 4b",
                "~10 r0",
                Expect::About(10.0),
            ),
            Profile::La,
        ),
        zone_claim(
            scenes,
            16.0,
            0.5,
            claim(
                "The same AR 16 zone with rings from the surface in the tip cone (an option of this model)",
                "Sec. 3.2, Fig. 4b",
                "~10 r0",
                Expect::About(10.0),
            ),
            Profile::LaCone,
        ),
    ];
    out.push(onset_claim(scenes));
    out.push(sa_bending_claim(scenes));
    for (ar, paper) in [(16.0, 0.10), (1.0, 0.80)] {
        out.push(critical_claim(fa, ar, paper));
    }
    for la in [true, false] {
        out.push(alignment_claim(scenes, la));
    }
    for la in [true, false] {
        out.push(aligned_fraction_claim(scenes, la));
    }
    out.push(displacement_claim(scenes));
    out.push(two_cell_displacement_claim(scenes));
    for (ar, la, paper) in [
        (1.0, true, 40.0),
        (4.0, true, 300.0),
        (4.0, false, 40.0),
        (16.0, true, 400.0),
        (16.0, false, 30.0),
    ] {
        out.push(sed_claim(scenes, ar, la, paper));
    }
    let sheet_path = path_of_kind(fa, Kind::NeoHookean);
    out.extend(
        continuum_claims(&fa.sheets)
            .into_iter()
            .map(|c| c.on_path(sheet_path.clone())),
    );
    out.extend(rheology::claims(fa));
    out
}

fn onset_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "A circular cell stays bending dominated up to this contraction",
        "Sec. 3.2, Fig. 5",
        "~0.35",
        Expect::About(0.35),
    );
    let m = members(scenes, 1.0);
    if m.is_empty() {
        return c.missing("no AR 1 scene");
    }
    let axis = longest(&m);
    let onset = (0..axis.len())
        .find(|&k| zone_ensemble(&m, k, true).0.is_some())
        .map(|k| axis[k]);
    let per: Vec<Option<f64>> = m
        .iter()
        .map(|s| {
            s.zone_la
                .iter()
                .position(|z| z.is_some())
                .map(|k| s.contraction[k])
        })
        .collect();
    let text = format!(
        "first stretching-dominated ring (pooled) at {} up to {:.2} ({})",
        fmt_opt(onset, 3, "contraction"),
        axis.last().copied().unwrap_or(f64::NAN),
        fmt_spread(&spread(&per), 3, "", "an onset")
    );
    c.answer(onset, text)
        .on_path(path_at(&at_step(&m, axis.len().saturating_sub(1))))
}

/// Fig. 4d: along SA the deformation is entirely bending dominated at 50 %:
/// every SA ring of the pooled profile of every aspect ratio has E_R < 1.
fn sa_bending_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "Along SA the deformation is entirely bending dominated at 50 % contraction (every SA ring E_R < 1, every aspect ratio)",
        "Sec. 3.2, Fig. 4d",
        "holds",
        Expect::Holds,
    );
    let mut ars: Vec<f64> = scenes
        .iter()
        .filter(|s| s.separation_um.is_none())
        .map(|s| s.aspect_ratio)
        .collect();
    ars.sort_by(f64::total_cmp);
    ars.dedup();
    let mut parts = Vec::new();
    let mut holds = true;
    let mut used = Vec::new();
    for ar in ars {
        let m = members(scenes, ar);
        let Some(k) = step_near(&longest(&m), 0.5) else {
            continue;
        };
        used.extend(at_step(&m, k));
        let profiles: Vec<_> = m
            .iter()
            .filter(|s| s.sa.len() > k)
            .map(|s| s.sa[k].as_slice())
            .collect();
        let pooled = pool_rings(&profiles);
        let (worst, at) = pooled
            .iter()
            .enumerate()
            .filter(|(_, r)| r.count > 0)
            .map(|(j, r)| (r.ratio(), j))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a });
        holds &= worst < 1.0;
        parts.push(format!(
            "AR {ar}: largest SA ring E_R {worst:.2} (ring {}, {} seeds)",
            at + 1,
            profiles.len()
        ));
    }
    if parts.is_empty() {
        return c.missing("no single-cell scene at 50 %");
    }
    c.answer(
        Some(if holds { 1.0 } else { 0.0 }),
        format!(
            "{}: {}",
            if holds { "holds" } else { "does not hold" },
            parts.join("; ")
        ),
    )
    .on_path(path_at(&used))
}

fn critical_claim(fa: &FileAnalysis, ar: f64, paper: f64) -> Claim {
    let c = claim(
        &format!("Critical contraction for two AR {ar} cells 50 um apart"),
        "Sec. 3.3, Fig. 6e",
        &format!("~{paper}"),
        Expect::About(paper),
    );
    let Some(t) = &fa.two else {
        return c.missing("no two-cell scene");
    };
    let i = t.aspect_ratios.iter().position(|&a| (a - ar).abs() < 1e-9);
    let j = t
        .separations_um
        .iter()
        .position(|&d| (d - 50.0).abs() < 1e-9);
    let (Some(i), Some(j)) = (i, j) else {
        return c.missing(&format!("no AR {ar} pair 50 um apart"));
    };
    let v = Some(t.critical[i][j]).filter(|x| x.is_finite());
    let text = format!(
        "{} up to {:.2} (strip energies pooled bin by bin, so the pool can join before any single seed does; {})",
        fmt_opt(v, 3, ""),
        t.max_contraction[i][j],
        fmt_spread(&t.spread[i][j], 3, "", "a tract")
    );
    // The pairs the two-cell diagram pools (a study's base point only).
    let variants = fa.scenes.iter().any(|s| !crate::study::is_base(&s.id));
    let pairs: Vec<_> = fa
        .scenes
        .iter()
        .filter(|s| {
            (!variants || crate::study::is_base(&s.id))
                && (s.aspect_ratio - ar).abs() < 1e-9
                && s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9)
        })
        .map(|s| (s, s.contraction.len().saturating_sub(1)))
        .collect();
    c.answer(v, text).on_path(path_at(&pairs))
}

/// The AR 16 members at their largest contraction, if it is at least 50 %.
fn spindle_at_large(scenes: &[SceneAnalysis]) -> Result<(Vec<&SceneAnalysis>, usize, f64), String> {
    let m = members(scenes, 16.0);
    let axis = longest(&m);
    match axis.last() {
        None => Err("no AR 16 scene".into()),
        Some(&c) if c < 0.5 => Err(format!("AR 16 scenes reach only {:.0} %", 100.0 * c)),
        Some(&c) => Ok((m, axis.len() - 1, c)),
    }
}

/// The change of an orientation measure of AR 16 from the reference state
/// to its largest contraction (at least 50 %), per seed: `change(initial, final)`
/// of the LA (`la`) or SA sector. The values, their spread and the contraction.
fn spindle_orientation_change(
    scenes: &[SceneAnalysis],
    la: bool,
    change: &dyn Fn(&Orientation, &Orientation) -> f64,
) -> Result<(Option<f64>, Spread, f64, String), String> {
    let (m, k, eps) = spindle_at_large(scenes)?;
    let vals: Vec<Option<f64>> = m
        .iter()
        .filter(|s| s.orientation.len() > k)
        .map(|s| {
            let (li, si) = &s.orientation_initial;
            let (l, x) = &s.orientation[k];
            Some(if la { change(li, l) } else { change(si, x) })
        })
        .collect();
    let sp = spread(&vals);
    Ok((
        (sp.n > 0).then_some(sp.mean),
        sp,
        eps,
        path_at(&at_step(&m, k)),
    ))
}

fn alignment_claim(scenes: &[SceneAnalysis], la: bool) -> Claim {
    let (axis, paper) = if la { ("LA", 0.10) } else { ("SA", 0.04) };
    let c = claim(
        &format!("Alignment dS along {axis} of a spindle cell (AR 16) at its largest contraction (at least 50 %)"),
        "App. C, Fig. 11b",
        &format!("~{paper} (AR 16, very large contraction)"),
        Expect::About(paper),
    );
    match spindle_orientation_change(scenes, la, &|i, f| f.s - i.s) {
        Err(why) => c.missing(&why),
        Ok((v, sp, eps, path)) => {
            let text = format!(
                "{} (mean over seeds) at {:.0} % ({})",
                fmt_opt(v, 3, ""),
                100.0 * eps,
                fmt_spread(&sp, 3, "", "a value")
            );
            c.answer(v, text).on_path(path)
        }
    }
}

/// App. C: "nearly 5 % of the fibers align along LA ... fraction of fibers
/// aligning to SA is less than 2.5 %": the gain in the length fraction
/// within 5 degrees of the axis, from the reference state to the largest
/// contraction, of AR 16.
fn aligned_fraction_claim(scenes: &[SceneAnalysis], la: bool) -> Claim {
    let (axis, paper, expect) = if la {
        ("LA", "~5 %", Expect::About(0.05))
    } else {
        ("SA", "< 2.5 %", Expect::Below(0.025))
    };
    let c = claim(
        &format!("Fibers newly aligned along {axis} (gain of the length fraction within 5 degrees of the axis), AR 16, largest contraction"),
        "App. C, Fig. 10",
        paper,
        expect,
    );
    match spindle_orientation_change(scenes, la, &|i, f| f.aligned_fraction - i.aligned_fraction) {
        Err(why) => c.missing(&why),
        Ok((v, sp, eps, path)) => {
            let text = format!(
                "{} at {:.0} % (mean over seeds; {})",
                v.map_or("none".into(), |x| format!("{:.2} %", 100.0 * x)),
                100.0 * eps,
                fmt_spread(&sp, 4, "", "a value")
            );
            c.answer(v, text).on_path(path)
        }
    }
}

/// Fig. 7a: the connected `|u| > 1 um` region around a circular cell
/// reaches ~4 r0; the farthest single node above 1 um as a second number.
fn displacement_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "Extent of the connected |u| > 1 um region around a circular cell (AR 1) along LA, at the largest contraction",
        "Sec. 3.4, Fig. 7a",
        "~4 r0",
        Expect::About(4.0),
    );
    let m = members(scenes, 1.0);
    let axis = longest(&m);
    let Some(k) = axis.len().checked_sub(1) else {
        return c.missing("no AR 1 scene");
    };
    let pick = |f: &dyn Fn(&crate::displacement::DisplacementZone) -> f64| -> Spread {
        spread(
            &m.iter()
                .filter_map(|s| s.displacement_zone.get(k))
                .map(|z| Some(f(z)))
                .collect::<Vec<_>>(),
        )
    };
    let (la, sa, far) = (
        pick(&|z| z.connected_la_over_r0),
        pick(&|z| z.connected_sa_over_r0),
        pick(&|z| z.la_extent_over_r0.max(z.sa_extent_over_r0)),
    );
    let v = (la.n > 0).then_some(la.mean);
    let text = format!(
        "{} along LA, {:.2} r0 along SA (means over seeds; LA {}); the farthest single node above 1 um at {:.2} r0; at {:.0} %",
        fmt_opt(v, 2, "r0"),
        sa.mean,
        fmt_spread(&la, 2, "r0", "a region"),
        far.mean,
        100.0 * axis[k]
    );
    c.answer(v, text).on_path(path_at(&at_step(&m, k)))
}

/// Fig. 7c: the displacement fields of two cells 50 um apart overlap in
/// the network: the connected `|u| > 1 um` region of one cell reaches the
/// other.
fn two_cell_displacement_claim(scenes: &[SceneAnalysis]) -> Claim {
    let c = claim(
        "The |u| > 1 um regions of two cells 50 um apart join in the network (every pair at its largest contraction)",
        "Sec. 3.4, Fig. 7c",
        "holds",
        Expect::Holds,
    );
    let pairs: Vec<&SceneAnalysis> = scenes
        .iter()
        .filter(|s| s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9))
        .collect();
    if pairs.is_empty() {
        return c.missing("no pair 50 um apart");
    }
    let joined = pairs
        .iter()
        .filter(|s| s.displacement_zone.last().is_some_and(|z| z.joins_cells))
        .count();
    let holds = joined == pairs.len();
    c.answer(
        Some(if holds { 1.0 } else { 0.0 }),
        format!("{joined} of {} pairs join", pairs.len()),
    )
    .on_path(path_at(
        &pairs
            .iter()
            .map(|&s| (s, s.contraction.len().saturating_sub(1)))
            .collect::<Vec<_>>(),
    ))
}

fn sed_claim(scenes: &[SceneAnalysis], ar: f64, la: bool, paper: f64) -> Claim {
    let c = claim(
        &format!(
            "SED in the first ring at the surface along {}, AR {ar}, 25 % contraction",
            if la { "LA" } else { "SA" }
        ),
        "Sec. 3.1, Fig. 3 j-l",
        &format!("~{paper} J/m^3"),
        Expect::About(paper),
    );
    let m = members(scenes, ar);
    let Some(k) = step_near(&longest(&m), 0.25) else {
        return c.missing(&format!("no AR {ar} scene at 25 %"));
    };
    let vals: Vec<Option<f64>> = m
        .iter()
        .filter(|s| s.contraction.len() > k)
        .map(|s| {
            (if la { &s.sed_la } else { &s.sed_sa })[k]
                .first()
                .copied()
                .filter(|x| x.is_finite())
        })
        .collect();
    let sp = spread(&vals);
    let v = (sp.n > 0).then_some(sp.mean);
    // The path error is the preamble's (measured per tolerance in the
    // path-tolerance study); the domain error is not converged.
    let text = format!(
        "{} (mean over seeds; {}); near-cell value, not converged in the domain: rings 1-3 E_R moved up to 35 % in a 25 % larger domain (BENCHMARKS.md); the spread is the seeds'",
        fmt_opt(v, 1, "J/m^3"),
        fmt_spread(&sp, 1, "J/m^3", "a value")
    );
    c.answer(v, text).on_path(path_at(&at_step(&m, k)))
}

/// Claims that need scene kinds this report does not run yet.
fn continuum_claims(sheets: &[crate::sheet::SheetAnalysis]) -> Vec<Claim> {
    let single = claim(
        "|u| > 1 um around a circular cell in the neo-Hookean sheet reaches only ~r0",
        "Sec. 3.4, Fig. 7b",
        "~1 r0",
        Expect::About(1.0),
    );
    let circles: Vec<_> = sheets
        .iter()
        .filter(|s| s.aspect_ratio == 1.0 && s.separation_um.is_none())
        .filter(|s| !s.displacement_zone.is_empty())
        .collect();
    let single = if circles.is_empty() {
        single.missing("no neo-Hookean sheet with one circular cell")
    } else {
        let la = spread(
            &circles
                .iter()
                .map(|s| s.displacement_zone.last().map(|z| z.connected_la_over_r0))
                .collect::<Vec<_>>(),
        );
        let sa = spread(
            &circles
                .iter()
                .map(|s| s.displacement_zone.last().map(|z| z.connected_sa_over_r0))
                .collect::<Vec<_>>(),
        );
        let s = circles[0];
        let text = format!(
            "{:.2} r0 along LA, {:.2} r0 along SA at {:.0} % ({} sheet{}; mu = {} Pa: {})",
            la.mean,
            sa.mean,
            100.0 * s.contraction.last().copied().unwrap_or(f64::NAN),
            circles.len(),
            if circles.len() == 1 { "" } else { "s" },
            s.mu_pa,
            if s.mu_source.is_empty() {
                "source not given"
            } else {
                &s.mu_source
            }
        );
        single.answer(Some(la.mean), text)
    };
    let pair = claim(
        "Two cells 50 um apart in the neo-Hookean sheet: the |u| > 1 um regions stay apart",
        "Sec. 3.4, Fig. 7d",
        "holds",
        Expect::Holds,
    );
    let pairs: Vec<_> = sheets
        .iter()
        .filter(|s| s.separation_um.is_some_and(|d| (d - 50.0).abs() < 1e-9))
        .filter_map(|s| s.displacement_zone.last().map(|z| (s, z.joins_cells)))
        .collect();
    let pair = if pairs.is_empty() {
        pair.missing("no neo-Hookean sheet with two cells 50 um apart")
    } else {
        let joined = pairs.iter().filter(|p| p.1).count();
        let text = format!(
            "{joined} of {} pairs join at their largest contraction ({})",
            pairs.len(),
            pairs
                .iter()
                .map(|(s, j)| format!(
                    "AR {}: {}",
                    s.aspect_ratio,
                    if *j { "joined" } else { "apart" }
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        pair.answer(Some(if joined == 0 { 1.0 } else { 0.0 }), text)
    };
    vec![single, pair]
}

/// What a report says of the run that made it.
#[derive(Debug, Clone)]
pub struct RunFacts {
    /// Preset or sweep file name.
    pub preset: String,
    /// Seeds of the sweep.
    pub seeds: Vec<u64>,
    /// The model in one sentence.
    pub model: String,
    /// Scenes of the sweep.
    pub scenes: usize,
    /// Scenes that failed in this invocation.
    pub failed_now: usize,
    /// Wall time of this invocation, s.
    pub wall_time_s: f64,
    /// Size of the result file, bytes.
    pub file_bytes: u64,
}

/// The paragraphs that open the report: what ran, the model, what was
/// pooled, and where the results are.
pub fn preamble(f: &RunFacts, fa: &FileAnalysis) -> Vec<String> {
    let compute: f64 = fa
        .table
        .iter()
        .map(|e| e.wall_time_s)
        .filter(|t| t.is_finite())
        .sum();
    let warned = fa
        .table
        .iter()
        .filter(|e| e.boundary_share > 0.02)
        .map(|e| e.id.clone())
        .collect::<Vec<_>>();
    let pooled_seeds = {
        let mut by_ar: Vec<(f64, usize)> = Vec::new();
        for s in fa.scenes.iter().filter(|s| s.separation_um.is_none()) {
            match by_ar.iter_mut().find(|(a, _)| *a == s.aspect_ratio) {
                Some((_, n)) => *n += 1,
                None => by_ar.push((s.aspect_ratio, 1)),
            }
        }
        by_ar.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_ar
            .iter()
            .map(|(a, n)| format!("AR {a}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lines = vec![
        format!(
            "Preset `{}`: {} scenes, seeds {:?}, fibernet {}. This invocation took {:.0} s ({} scenes failed in it); solving every scene in the file took {:.0} s in all.",
            f.preset,
            f.scenes,
            f.seeds,
            env!("CARGO_PKG_VERSION"),
            f.wall_time_s,
            f.failed_now,
            compute
        ),
        format!("Model: {}", f.model),
        format!(
            "Pooled single-cell seeds per aspect ratio: {}. Each number below states the seeds it pools; scenes left out or truncated are listed under Scenes. Boundary check: {} of the scenes hold more than 2 % of their energy within one fiber length of the domain edge{}.",
            if pooled_seeds.is_empty() { "none".into() } else { pooled_seeds },
            warned.len(),
            if warned.is_empty() {
                String::new()
            } else {
                format!(" ({}): their numbers may be affected by the domain size", warned.join(", "))
            }
        ),
        format!(
            "Results: `results.h5` ({:.1} MB; h5py), `results.xmf` (ParaView), figures in `figures/`.",
            f.file_bytes as f64 / 1e6
        ),
    ];
    if !fa.rheology.is_empty() {
        lines.push(format!(
            "Shear ensembles (simple shear of square boxes, `/phase_diagrams/rheology`, whose `g0_pa` a neo-Hookean sheet reads as its `mu`): {}.",
            fa.rheology
                .iter()
                .map(|g| format!(
                    "{} in {} um boxes, L/l_c {:.1}, kappa {:.1e}, {} seeds",
                    g.network.label(),
                    g.network.width_um,
                    g.network.length_over_spacing(),
                    g.network.kappa(),
                    g.ids.len()
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    lines
}

/// Inline code: text between backticks.
fn html_inline(t: &str) -> String {
    let esc = t
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    let mut out = String::new();
    for (k, part) in esc.split('`').enumerate() {
        if k % 2 == 1 {
            out.push_str("<code>");
            out.push_str(part);
            out.push_str("</code>");
        } else {
            out.push_str(part);
        }
    }
    out
}

/// A block of the report, rendered to Markdown and to HTML from one value.
enum Block {
    Heading(String),
    Para(String),
    Table(Vec<String>, Vec<Vec<String>>),
    Bullets(Vec<String>),
    Figure(String),
}

fn blocks(
    title: &str,
    preamble: &[String],
    claims: &[Claim],
    fa: &FileAnalysis,
    figures: &[String],
) -> Vec<Block> {
    let mut b = vec![Block::Heading(title.to_string())];
    b.extend(preamble.iter().cloned().map(Block::Para));
    b.push(Block::Heading("The paper's claims beside this run".into()));
    let beside = claims.iter().any(|c| c.beside.is_some());
    let mut head: Vec<String> = ["claim", "paper", "this run", "verdict", "path"]
        .map(String::from)
        .to_vec();
    if beside {
        head.push("beside: the other run".into());
    }
    head.push("source".into());
    b.push(Block::Table(
        head,
        claims
            .iter()
            .map(|c| {
                let mut row = vec![
                    c.claim.clone(),
                    c.paper.clone(),
                    c.this_run.clone(),
                    c.verdict.clone(),
                    c.path.clone(),
                ];
                if beside {
                    row.push(c.beside.clone().unwrap_or_else(|| "-".into()));
                }
                row.push(c.source.clone());
                row
            })
            .collect(),
    ));
    let count = |v: &str| claims.iter().filter(|c| c.verdict == v).count();
    b.push(Block::Para(format!(
        "{} of {} claims agree (within 30 % of the paper's value, or as stated), {} disagree, {} are not in this run.",
        count("agrees"),
        claims.len(),
        count("disagrees"),
        count("not in this run")
    )));
    b.push(Block::Para(
        "Where this model disagrees with the paper it is reported as it is; no parameter was tuned to a number of the paper.".into(),
    ));
    b.push(Block::Heading("Scenes".into()));
    let exceptions = fa.exceptions();
    b.push(Block::Para(format!(
        "{} scenes in the file: {} pooled whole, {} truncated (their converged steps pooled), {} left out. \
         Scenes whose accepted state is a saddle are left out{}. Boundary share: the largest share of a scene's \
         strain energy within one fiber length of the domain edge over its steps (above 2 % the domain may be too small). \
         Limit points: the instabilities its path crossed, each by gradient flow (docs/model.md section 4); the claims' \
         path column counts those behind each number.",
        fa.table.len(),
        fa.table.iter().filter(|e| e.used == Use::Pooled).count(),
        fa.table.iter().filter(|e| e.used == Use::Truncated).count(),
        fa.table.iter().filter(|e| matches!(e.used, Use::Excluded(_))).count(),
        if fa.options.include_saddles { " unless asked (they were included in this analysis)" } else { " by default" }
    )));
    if !exceptions.is_empty() {
        b.push(Block::Bullets(exceptions));
    }
    b.push(Block::Table(
        [
            "scene",
            "kind",
            "AR",
            "seed",
            "steps",
            "last load",
            "boundary share",
            "saddle steps",
            "limit points",
            "use",
        ]
        .map(String::from)
        .to_vec(),
        fa.table
            .iter()
            .map(|e| {
                let num = |x: f64, d: usize| {
                    if x.is_finite() {
                        format!("{x:.d$}")
                    } else {
                        "-".into()
                    }
                };
                vec![
                    e.id.clone(),
                    e.kind.clone(),
                    num(e.aspect_ratio, 0),
                    e.seed.to_string(),
                    format!("{}/{}", e.steps.0, e.steps.1),
                    num(e.last_load, 3),
                    if e.boundary_share.is_finite() {
                        format!(
                            "{:.1} %{}",
                            100.0 * e.boundary_share,
                            if e.boundary_share > 0.02 { " (!)" } else { "" }
                        )
                    } else {
                        "-".into()
                    },
                    e.saddle_steps.to_string(),
                    e.limit_points.to_string(),
                    e.used.label().into(),
                ]
            })
            .collect(),
    ));
    b.push(Block::Heading("Figures".into()));
    b.extend(figures.iter().cloned().map(Block::Figure));
    b
}

/// The report as Markdown: the preamble paragraphs, the claims, the summary
/// of verdicts, the scenes (pooled, truncated, left out, boundary shares)
/// and the figures.
pub fn markdown(
    title: &str,
    preamble: &[String],
    claims: &[Claim],
    fa: &FileAnalysis,
    figures: &[String],
) -> String {
    let cell = |t: &str| t.replace('|', "\\|");
    let mut s = String::new();
    for (k, block) in blocks(title, preamble, claims, fa, figures)
        .into_iter()
        .enumerate()
    {
        match block {
            Block::Heading(h) => {
                s.push_str(if k == 0 { "# " } else { "## " });
                s.push_str(&h);
                s.push_str("\n\n");
            }
            Block::Para(p) => {
                s.push_str(&p);
                s.push_str("\n\n");
            }
            Block::Table(head, rows) => {
                s.push_str(&format!("| {} |\n", head.join(" | ")));
                s.push_str(&format!("|{}\n", "---|".repeat(head.len())));
                for r in rows {
                    let r: Vec<String> = r.iter().map(|c| cell(c)).collect();
                    s.push_str(&format!("| {} |\n", r.join(" | ")));
                }
                s.push('\n');
            }
            Block::Bullets(items) => {
                for i in items {
                    s.push_str(&format!("- {i}\n"));
                }
                s.push('\n');
            }
            Block::Figure(f) => s.push_str(&format!("![{f}](figures/{f}.png)\n\n")),
        }
    }
    s
}

/// The same report as a self-contained HTML page (figures referenced beside
/// it): every sentence of the Markdown one, inline code rendered.
pub fn html(
    title: &str,
    preamble: &[String],
    claims: &[Claim],
    fa: &FileAnalysis,
    figures: &[String],
) -> String {
    let mut s = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{}</title><style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 8px}}.agrees{{color:#070}}.disagrees{{color:#b00}}img{{max-width:100%}}code{{background:#f3f3f3}}</style></head><body>",
        html_inline(title)
    );
    for (k, block) in blocks(title, preamble, claims, fa, figures)
        .into_iter()
        .enumerate()
    {
        match block {
            Block::Heading(h) => {
                let tag = if k == 0 { "h1" } else { "h2" };
                s.push_str(&format!("<{tag}>{}</{tag}>", html_inline(&h)));
            }
            Block::Para(p) => s.push_str(&format!("<p>{}</p>", html_inline(&p))),
            Block::Table(head, rows) => {
                s.push_str("<table><tr>");
                for h in &head {
                    s.push_str(&format!("<th>{}</th>", html_inline(h)));
                }
                s.push_str("</tr>");
                let verdict_col = head.iter().position(|h| h == "verdict");
                for r in rows {
                    s.push_str("<tr>");
                    for (j, c) in r.iter().enumerate() {
                        if Some(j) == verdict_col {
                            s.push_str(&format!(
                                "<td class=\"{}\"><b>{}</b></td>",
                                c.replace(' ', "-"),
                                html_inline(c)
                            ));
                        } else {
                            s.push_str(&format!("<td>{}</td>", html_inline(c)));
                        }
                    }
                    s.push_str("</tr>");
                }
                s.push_str("</table>");
            }
            Block::Bullets(items) => {
                s.push_str("<ul>");
                for i in items {
                    s.push_str(&format!("<li>{}</li>", html_inline(&i)));
                }
                s.push_str("</ul>");
            }
            Block::Figure(f) => s.push_str(&format!(
                "<h3>{f}</h3><img src=\"figures/{f}.png\" alt=\"{f}\">"
            )),
        }
    }
    s.push_str("</body></html>\n");
    s
}
