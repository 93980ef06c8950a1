//! The report rendered to Markdown and to HTML from one list of blocks.

use super::Claim;
use crate::file::{FileAnalysis, Use};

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

