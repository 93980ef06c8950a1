//! The report: every quantitative claim of the paper beside this run's
//! number and its spread over seeds, with a plain verdict.
//!
//! Verdict rule: a number "agrees" when it lies within 30 % of the paper's
//! value (the paper's values are read off figures and text, often as "~");
//! "none" against a value, or a value against "none", disagrees. Nothing is
//! tuned to match.

use serde::{Deserialize, Serialize};

use crate::analysis::SceneAnalysis;
use crate::ensemble::{spread, zone_ensemble, zone_of, Profile};
use crate::phase::{SingleCellPhase, TwoCellPhase};

/// One claim of the paper and this run's answer.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Claim {
    /// What is claimed.
    pub claim: String,
    /// Where in the paper.
    pub source: String,
    /// The paper's value.
    pub paper: String,
    /// The paper's value as a number (for the verdict), if it has one.
    pub paper_value: Option<f64>,
    /// This run's pooled value (None: "none" or not in this run).
    pub value: Option<f64>,
    /// This run's value as text, with its spread over seeds.
    pub this_run: String,
    /// "agrees", "disagrees" or "not in this run".
    pub verdict: String,
}

fn verdict(paper: Option<f64>, value: Option<f64>, available: bool) -> String {
    if !available {
        return "not in this run".into();
    }
    match (paper, value) {
        (Some(p), Some(v)) if (v - p).abs() <= 0.3 * p.abs() => "agrees".into(),
        (None, None) => "agrees".into(),
        _ => "disagrees".into(),
    }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("none".into(), |x| format!("{x:.digits$}"))
}

fn members(scenes: &[SceneAnalysis], ar: f64) -> Vec<&SceneAnalysis> {
    scenes
        .iter()
        .filter(|s| s.separation_um.is_none() && (s.aspect_ratio - ar).abs() < 1e-9)
        .collect()
}

fn step_near(c: &[f64], eps: f64) -> Option<usize> {
    (0..c.len())
        .min_by(|&a, &b| (c[a] - eps).abs().total_cmp(&(c[b] - eps).abs()))
        .filter(|&k| (c[k] - eps).abs() < 0.0301)
}

fn zone_claim(
    scenes: &[SceneAnalysis],
    ar: f64,
    eps: f64,
    paper: f64,
    what: &str,
    source: &str,
    which: Profile,
) -> Claim {
    let m = members(scenes, ar);
    let k = m.first().and_then(|s| step_near(&s.contraction, eps));
    let (value, text, ok) = match k {
        Some(k) => {
            let (z, sp) = zone_of(&m, k, which);
            let v = z.map(|z| z.r_over_r0);
            (
                v,
                format!(
                    "{} r0 at {:.1} % (seeds: {} with a zone, range {:.2}-{:.2} r0, {} none)",
                    fmt_opt(v, 2),
                    100.0 * m[0].contraction[k],
                    sp.n,
                    sp.min,
                    sp.max,
                    sp.n_none
                ),
                true,
            )
        }
        None => (None, "-".into(), false),
    };
    Claim {
        claim: what.into(),
        source: source.into(),
        paper: format!("~{paper} r0"),
        paper_value: Some(paper),
        value,
        verdict: verdict(Some(paper), value, ok),
        this_run: text,
    }
}

/// The claims of the paper, answered by this run.
pub fn claims(
    scenes: &[SceneAnalysis],
    single: Option<&SingleCellPhase>,
    two: Option<&TwoCellPhase>,
) -> Vec<Claim> {
    let mut out = Vec::new();
    out.push(zone_claim(
        scenes,
        1.0,
        0.5,
        2.5,
        "Zone of influence of a circular cell (AR 1) at 50 % contraction, along LA",
        "Sec. 3.2, Fig. 4a",
        Profile::La,
    ));
    out.push(zone_claim(
        scenes,
        16.0,
        0.5,
        10.0,
        "Zone of influence of a spindle cell (AR 16) at 50 % contraction, along LA",
        "Sec. 3.2, Fig. 4b",
        Profile::La,
    ));
    out.push(zone_claim(
        scenes,
        16.0,
        0.5,
        10.0,
        "The same AR 16 zone with rings from the surface in the tip cone (DESIGN option)",
        "Sec. 3.2, Fig. 4b",
        Profile::LaCone,
    ));
    // Onset of stretching around a circular cell.
    {
        let m = members(scenes, 1.0);
        let (value, text, ok) = if let Some(first) = m.first() {
            let onset = (0..first.contraction.len())
                .find(|&k| zone_ensemble(&m, k, true).0.is_some())
                .map(|k| first.contraction[k]);
            let per: Vec<Option<f64>> = m
                .iter()
                .map(|s| {
                    s.zone_la
                        .iter()
                        .position(|z| z.is_some())
                        .map(|k| s.contraction[k])
                })
                .collect();
            let sp = spread(&per);
            (onset, format!("first stretching-dominated ring at {} contraction (seeds: range {:.3}-{:.3}, {} never)", fmt_opt(onset, 3), sp.min, sp.max, sp.n_none), true)
        } else {
            (None, "-".into(), false)
        };
        out.push(Claim {
            claim: "A circular cell stays bending dominated up to this contraction".into(),
            source: "Sec. 3.2, Fig. 5".into(),
            paper: "~0.35".into(),
            paper_value: Some(0.35),
            value,
            verdict: verdict(Some(0.35), value, ok),
            this_run: text,
        });
    }
    for (ar, paper) in [(16.0, 0.10), (1.0, 0.80)] {
        let (value, text, ok) = match two {
            Some(t) => {
                let i = t.aspect_ratios.iter().position(|&a| (a - ar).abs() < 1e-9);
                let j = t
                    .separations_um
                    .iter()
                    .position(|&d| (d - 50.0).abs() < 1e-9);
                match (i, j) {
                    (Some(i), Some(j)) => {
                        let c = t.critical[i][j];
                        let v = c.is_finite().then_some(c);
                        let s = t.spread[i][j];
                        (
                            v,
                            format!(
                                "{} (seeds: range {:.3}-{:.3}, {} without a tract up to {:.2})",
                                fmt_opt(v, 3),
                                s.min,
                                s.max,
                                s.n_none,
                                t.max_contraction[i][j]
                            ),
                            true,
                        )
                    }
                    _ => (None, "-".into(), false),
                }
            }
            None => (None, "-".into(), false),
        };
        out.push(Claim {
            claim: format!("Critical contraction for two AR {ar} cells 50 um apart"),
            source: "Sec. 3.3, Fig. 6e".into(),
            paper: format!("~{paper}"),
            paper_value: Some(paper),
            value,
            verdict: verdict(Some(paper), value, ok),
            this_run: text,
        });
    }
    // Alignment of a spindle cell: dS at the largest contraction.
    let ars: Vec<f64> = single.map(|p| p.aspect_ratios.clone()).unwrap_or_default();
    let spindle = ars.iter().copied().fold(f64::NAN, f64::max);
    for (la, paper) in [(true, 0.10), (false, 0.04)] {
        let m = members(scenes, spindle);
        let vals: Vec<Option<f64>> = m
            .iter()
            .map(|s| {
                let (li, si) = &s.orientation_initial;
                s.orientation
                    .last()
                    .map(|(l, x)| if la { l.s - li.s } else { x.s - si.s })
            })
            .collect();
        let sp = spread(&vals);
        let ok = !m.is_empty() && sp.n > 0;
        let v = ok.then_some(sp.mean);
        out.push(Claim {
            claim: format!("Alignment dS along {} of the most elongated cell (AR {spindle}) at the largest contraction", if la { "LA" } else { "SA" }),
            source: "App. C, Fig. 11b".into(),
            paper: format!("~{paper} (AR 16, very large contraction)"),
            paper_value: Some(paper),
            value: v,
            verdict: verdict(Some(paper), v, ok),
            this_run: if ok { format!("{:.3} (mean of {} seeds, range {:.3}-{:.3}; at {:.2})", sp.mean, sp.n, sp.min, sp.max, m[0].contraction.last().copied().unwrap_or(f64::NAN)) } else { "-".into() },
        });
    }
    // Displacement zone of a circular cell (Figure 7a: |u| > 1 um out to ~4 r0).
    {
        let m = members(scenes, 1.0);
        let vals: Vec<Option<f64>> = m
            .iter()
            .map(|s| {
                s.displacement_zone
                    .last()
                    .map(|z| z.la_extent_over_r0.max(z.sa_extent_over_r0))
            })
            .collect();
        let sp = spread(&vals);
        let ok = sp.n > 0;
        let v = ok.then_some(sp.mean);
        out.push(Claim {
            claim: "Farthest reach of |u| > 1 um around a circular cell (AR 1), at the largest contraction".into(),
            source: "Sec. 3.4, Fig. 7a".into(),
            paper: "~4 r0".into(),
            paper_value: Some(4.0),
            value: v,
            verdict: verdict(Some(4.0), v, ok),
            this_run: if ok {
                format!(
                    "{:.2} r0 (mean of {} seeds, range {:.2}-{:.2}; equivalent radius of the zone {:.2} r0; at {:.2})",
                    sp.mean,
                    sp.n,
                    sp.min,
                    sp.max,
                    m[0].displacement_zone.last().map_or(f64::NAN, |z| z.equivalent_radius_over_r0),
                    m[0].contraction.last().copied().unwrap_or(f64::NAN)
                )
            } else {
                "-".into()
            },
        });
    }
    // SED at the surface at 25 % contraction.
    for (ar, la, paper) in [
        (1.0, true, 40.0),
        (4.0, true, 300.0),
        (4.0, false, 40.0),
        (16.0, true, 400.0),
        (16.0, false, 30.0),
    ] {
        let m = members(scenes, ar);
        let k = m.first().and_then(|s| step_near(&s.contraction, 0.25));
        let vals: Vec<Option<f64>> = match k {
            Some(k) => m
                .iter()
                .map(|s| (if la { &s.sed_la } else { &s.sed_sa })[k].first().copied())
                .collect(),
            None => Vec::new(),
        };
        let sp = spread(&vals);
        let ok = sp.n > 0;
        let v = ok.then_some(sp.mean);
        out.push(Claim {
            claim: format!(
                "SED in the first ring at the surface along {}, AR {ar}, 25 % contraction",
                if la { "LA" } else { "SA" }
            ),
            source: "Sec. 3.1, Fig. 3 j-l".into(),
            paper: format!("~{paper} J/m^3"),
            paper_value: Some(paper),
            value: v,
            verdict: verdict(Some(paper), v, ok),
            this_run: if ok {
                format!(
                    "{:.1} J/m^3 (mean of {} seeds, range {:.1}-{:.1})",
                    sp.mean, sp.n, sp.min, sp.max
                )
            } else {
                "-".into()
            },
        });
    }
    out
}

/// The report as Markdown.
pub fn markdown(title: &str, preamble: &str, claims: &[Claim], figures: &[String]) -> String {
    let mut s = format!("# {title}\n\n{preamble}\n\n## The paper's claims beside this run\n\n");
    s.push_str("| claim | paper | this run | verdict | source |\n|---|---|---|---|---|\n");
    for c in claims {
        s.push_str(&format!(
            "| {} | {} | {} | **{}** | {} |\n",
            c.claim, c.paper, c.this_run, c.verdict, c.source
        ));
    }
    let dis: Vec<&Claim> = claims.iter().filter(|c| c.verdict == "disagrees").collect();
    s.push_str(&format!(
        "\n{} of {} claims agree (within 30 % of the paper's value), {} disagree, {} are not in this run.\n",
        claims.iter().filter(|c| c.verdict == "agrees").count(),
        claims.len(),
        dis.len(),
        claims.iter().filter(|c| c.verdict == "not in this run").count()
    ));
    if !dis.is_empty() {
        s.push_str("\nWhere this model disagrees with the paper it is reported as it is; no parameter was tuned to a number of the paper.\n");
    }
    s.push_str("\n## Figures\n\n");
    for f in figures {
        s.push_str(&format!("![{f}](figures/{f}.png)\n\n"));
    }
    s
}

/// The report as a self-contained HTML page (figures referenced beside it).
pub fn html(title: &str, preamble: &str, claims: &[Claim], figures: &[String]) -> String {
    let esc = |t: &str| {
        t.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut s = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{t}</title><style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 8px}}.agrees{{color:#070}}.disagrees{{color:#b00}}img{{max-width:100%}}</style></head><body><h1>{t}</h1><p>{p}</p><h2>The paper's claims beside this run</h2><table><tr><th>claim</th><th>paper</th><th>this run</th><th>verdict</th><th>source</th></tr>",
        t = esc(title),
        p = esc(preamble)
    );
    for c in claims {
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\"><b>{}</b></td><td>{}</td></tr>",
            esc(&c.claim),
            esc(&c.paper),
            esc(&c.this_run),
            c.verdict.replace(' ', "-"),
            esc(&c.verdict),
            esc(&c.source)
        ));
    }
    s.push_str("</table><h2>Figures</h2>");
    for f in figures {
        s.push_str(&format!(
            "<h3>{f}</h3><img src=\"figures/{f}.png\" alt=\"{f}\">"
        ));
    }
    s.push_str("</body></html>\n");
    s
}
