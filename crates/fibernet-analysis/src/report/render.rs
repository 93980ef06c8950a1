//! The report rendered to Markdown and to HTML from one list of blocks.

use super::{captions::caption, summary, Claim};
use crate::file::{FileAnalysis, Use};

/// The groups of claims, by the paper's figures: a group's title and the
/// figures (by number) whose claims it holds; claims citing no figure are
/// the rheology's (its footnote and the calibration's modulus).
const GROUPS: [(&str, &[u32]); 6] = [
    ("Strain energy density near the cells (Fig. 3)", &[3]),
    ("Zones of influence (Figs. 4-5)", &[4, 5]),
    ("Two cells (Fig. 6)", &[6]),
    ("Displacement, network and continuum (Fig. 7)", &[7]),
    ("Alignment (Figs. 10-11, App. C)", &[10, 11]),
    (
        "Rheology and the single fiber (Figs. 8-9, App. A-B)",
        &[8, 9],
    ),
];

/// The first figure number a claim's source cites ("Sec. 3.2, Fig. 4a": 4).
fn figure_of(source: &str) -> Option<u32> {
    let i = source.find("Fig. ")? + 5;
    let digits: String = source[i..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect();
    digits.parse().ok()
}

/// The index into [`GROUPS`] of a claim.
fn group_of(c: &Claim) -> usize {
    figure_of(&c.source)
        .and_then(|f| GROUPS.iter().position(|(_, figs)| figs.contains(&f)))
        .unwrap_or(GROUPS.len() - 1)
}

/// The domain-check text for the scenes behind a claim (`None`: none of
/// them has a twin): the largest change of rings 1-3 `E_R` and the scenes
/// above the tolerance.
fn domain_mark(c: &Claim, fa: &FileAnalysis) -> Option<String> {
    let checks: Vec<(&str, f64, bool)> = fa
        .scenes
        .iter()
        .filter(|s| c.scenes.contains(&s.id))
        .filter_map(|s| {
            s.domain_check
                .as_ref()
                .map(|d| (s.id.as_str(), d.largest(), d.passes()))
        })
        .collect();
    if checks.is_empty() {
        return None;
    }
    let worst = checks
        .iter()
        .map(|x| x.1)
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::max);
    let failed: Vec<&str> = checks.iter().filter(|x| !x.2).map(|x| x.0).collect();
    let n = checks.len();
    let largest = if worst.is_finite() {
        format!("largest {} over the whole path", super::format::pct(worst))
    } else {
        "nothing compared".to_string()
    };
    Some(if failed.is_empty() {
        format!(
            "domain: passed ({n} scene{}, {largest})",
            if n == 1 { "" } else { "s" }
        )
    } else {
        format!(
            "domain: {} of {n} above {} somewhere on the path or not compared at every step (!): {}; {largest}",
            failed.len(),
            super::format::pct(crate::domain_check::TOLERANCE),
            failed.join(", ")
        )
    })
}

/// The checks column: the domain check where the scenes have twins, then
/// the boundary check.
fn checks_mark(c: &Claim, fa: &FileAnalysis) -> String {
    match domain_mark(c, fa) {
        Some(d) => format!("{d}; boundary {}", boundary_mark(c, fa)),
        None => boundary_mark(c, fa),
    }
}

/// The boundary-check column: the scenes behind the claim whose energy
/// within one fiber length of the domain edge exceeded 2 %.
fn boundary_mark(c: &Claim, fa: &FileAnalysis) -> String {
    if c.scenes.is_empty() {
        return "-".into();
    }
    let checked = fa
        .table
        .iter()
        .filter(|e| e.boundary_share.is_finite() && c.scenes.contains(&e.id))
        .count();
    if checked == 0 {
        return "n/a (no network edge)".into();
    }
    let warned: Vec<&str> = fa
        .table
        .iter()
        .filter(|e| e.boundary_share > 0.02 && c.scenes.contains(&e.id))
        .map(|e| e.id.as_str())
        .collect();
    if warned.is_empty() {
        let n = checked;
        format!("passed ({n} scene{})", if n == 1 { "" } else { "s" })
    } else {
        format!(
            "{} of {} scenes warned (!): {}",
            warned.len(),
            checked,
            warned.join(", ")
        )
    }
}

/// `**bold**` pairs as `<b>`; an unpaired `**` stays as it is.
fn bold(t: &str) -> String {
    let parts: Vec<&str> = t.split("**").collect();
    let mut out = String::new();
    for (k, part) in parts.iter().enumerate() {
        if k > 0 {
            let paired = k % 2 == 0 || k + 1 < parts.len();
            out.push_str(match (paired, k % 2) {
                (true, 1) => "<b>",
                (true, _) => "</b>",
                (false, _) => "**",
            });
        }
        out.push_str(part);
    }
    out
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
            out.push_str(&bold(part));
        }
    }
    out
}

/// A block of the report, rendered to Markdown and to HTML from one value.
enum Block {
    Heading(String),
    Subheading(String),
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
    b.push(Block::Heading("Summary".into()));
    b.push(Block::Bullets(summary(claims, fa)));
    b.push(Block::Heading("The run".into()));
    b.extend(preamble.iter().cloned().map(Block::Para));
    b.push(Block::Heading("The paper's claims beside this run".into()));
    b.push(Block::Para(
        "Verdicts: within 30 % of the paper's value (or as stated) in every seed agrees, in none disagrees, \
         seeds on both sides of the band undetermined; a seed without a zone or tract counts as outside. \
         Numbers carry two significant figures (three where the standard error allows); contractions and \
         strains are percentages. \"Not reached by X %\": the threshold was not crossed within the \
         contractions (strains) run; \"from the first step\": crossed before the first step measured."
            .into(),
    ));
    let beside = claims.iter().any(|c| c.beside.is_some());
    let twins = fa.scenes.iter().any(|s| s.domain_check.is_some());
    let mut head: Vec<String> = [
        "claim",
        "paper",
        "this run",
        "verdict",
        "path",
        if twins {
            "domain and boundary checks"
        } else {
            "boundary check"
        },
    ]
    .map(String::from)
    .to_vec();
    if beside {
        head.push("beside: the other run".into());
    }
    head.push("source".into());
    for (g, (group, _)) in GROUPS.iter().enumerate() {
        let rows: Vec<Vec<String>> = claims
            .iter()
            .filter(|c| group_of(c) == g)
            .map(|c| {
                let mut row = vec![
                    c.claim.clone(),
                    c.paper.clone(),
                    c.this_run.clone(),
                    c.verdict.clone(),
                    c.path.clone(),
                    checks_mark(c, fa),
                ];
                if beside {
                    row.push(c.beside.clone().unwrap_or_else(|| "-".into()));
                }
                row.push(c.source.clone());
                row
            })
            .collect();
        if rows.is_empty() {
            continue;
        }
        b.push(Block::Subheading((*group).into()));
        b.push(Block::Table(head.clone(), rows));
    }
    b.push(Block::Heading("Scenes".into()));
    let exceptions = fa.exceptions();
    b.push(Block::Para(format!(
        "{} scenes in the file: {} pooled whole, {} truncated (their converged steps pooled), {} left out{}. \
         Scenes whose accepted state is a saddle are left out{}. Boundary share: the largest share of a scene's \
         strain energy within one fiber length of the domain edge over its steps (above 2 % the domain may be too small). \
         Limit points: the instabilities its path crossed, each by gradient flow (fibernet docs/model.md section 4); the claims' \
         path column counts those behind each number.",
        fa.table.len(),
        fa.table.iter().filter(|e| e.used == Use::Pooled).count(),
        fa.table.iter().filter(|e| e.used == Use::Truncated).count(),
        fa.table.iter().filter(|e| matches!(e.used, Use::Excluded(_))).count(),
        match fa.table.iter().filter(|e| crate::domain_check::is_twin(e)).count() {
            0 => String::new(),
            n => format!(" ({n} of them domain-check twins)"),
        },
        if fa.options.include_saddles { " unless asked (they were included in this analysis)" } else { " by default" }
    )));
    if !exceptions.is_empty() {
        b.push(Block::Bullets(exceptions));
    }
    let mut scene_head: Vec<String> = [
        "scene",
        "kind",
        "AR",
        "seed",
        "steps",
        "last load (contraction or strain)",
        "boundary share",
        "saddle steps",
        "limit points",
        "use",
    ]
    .map(String::from)
    .to_vec();
    if twins {
        scene_head.insert(7, "domain change (rings 1-3, largest)".into());
    }
    let domain_change = |id: &str| -> String {
        if let Some(main) = crate::domain_check::checked_id(id) {
            return format!("domain-check twin of {main}");
        }
        fa.scenes
            .iter()
            .find(|s| s.id == id)
            .and_then(|s| s.domain_check.as_ref())
            .map_or_else(
                || "-".to_string(),
                |d| {
                    let x = d.largest();
                    if !x.is_finite() {
                        "nothing compared (!)".into()
                    } else {
                        format!(
                            "{}{} (median over steps {})",
                            super::format::pct(x),
                            if d.passes() { "" } else { " (!)" },
                            super::format::pct(d.median())
                        )
                    }
                },
            )
    };
    b.push(Block::Table(
        scene_head,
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
                let mut row = vec![
                    e.id.clone(),
                    e.kind.clone(),
                    num(e.aspect_ratio, 0),
                    e.seed.to_string(),
                    format!("{}/{}", e.steps.0, e.steps.1),
                    if e.last_load.is_finite() {
                        super::format::pct(e.last_load)
                    } else {
                        "-".into()
                    },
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
                ];
                if twins {
                    row.insert(7, domain_change(&e.id));
                }
                row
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
            Block::Subheading(h) => {
                s.push_str("### ");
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
            Block::Figure(f) => {
                s.push_str(&format!("![{f}](figures/{f}.png)\n\n"));
                let c = caption(&f, fa);
                if !c.is_empty() {
                    s.push_str(&format!("*{f}.* {c}\n\n"));
                }
            }
        }
    }
    s
}

/// Standard base64 (RFC 4648, with padding) of `bytes`.
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A chapter written in Markdown (a study's, as `study.md` holds it) as
/// HTML: headings one level below the report's, tables, bullets,
/// paragraphs, and images of `figures/<name>.png` embedded from
/// `png(name)` (SVG twins of a PNG are left out; other images are linked).
pub fn chapter_html(md: &str, png: &dyn Fn(&str) -> Option<Vec<u8>>) -> String {
    let mut s = String::new();
    let mut para: Vec<&str> = Vec::new();
    let mut table: Vec<Vec<String>> = Vec::new();
    let mut bullets: Vec<&str> = Vec::new();
    let flush = |s: &mut String,
                 para: &mut Vec<&str>,
                 table: &mut Vec<Vec<String>>,
                 bullets: &mut Vec<&str>| {
        if !para.is_empty() {
            s.push_str(&format!("<p>{}</p>", html_inline(&para.join(" "))));
            para.clear();
        }
        if !bullets.is_empty() {
            s.push_str("<ul>");
            for b in bullets.iter() {
                s.push_str(&format!("<li>{}</li>", html_inline(b)));
            }
            s.push_str("</ul>");
            bullets.clear();
        }
        if !table.is_empty() {
            s.push_str("<table>");
            for (k, row) in table.iter().enumerate() {
                let tag = if k == 0 { "th" } else { "td" };
                s.push_str("<tr>");
                for c in row {
                    s.push_str(&format!("<{tag}>{}</{tag}>", html_inline(c)));
                }
                s.push_str("</tr>");
            }
            s.push_str("</table>");
            table.clear();
        }
    };
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            let cells: Vec<String> = t
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().replace("\\|", "|"))
                .collect();
            let rule = cells
                .iter()
                .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':')));
            if !rule {
                table.push(cells);
            }
            continue;
        }
        if !table.is_empty() {
            flush(&mut s, &mut para, &mut table, &mut bullets);
        }
        if t.is_empty() {
            flush(&mut s, &mut para, &mut table, &mut bullets);
        } else if let Some(rest) = t.strip_prefix("- ") {
            if !para.is_empty() {
                flush(&mut s, &mut para, &mut table, &mut bullets);
            }
            bullets.push(rest);
        } else if t.starts_with('#') {
            flush(&mut s, &mut para, &mut table, &mut bullets);
            let level = t.chars().take_while(|&c| c == '#').count();
            let tag = format!("h{}", level.clamp(2, 6));
            s.push_str(&format!(
                "<{tag}>{}</{tag}>",
                html_inline(t[level..].trim())
            ));
        } else if let Some((alt, path)) = t
            .strip_prefix("![")
            .and_then(|r| r.split_once("]("))
            .and_then(|(alt, r)| r.strip_suffix(')').map(|p| (alt, p)))
        {
            flush(&mut s, &mut para, &mut table, &mut bullets);
            let name = path.trim_start_matches("figures/");
            if let Some(stem) = name.strip_suffix(".png") {
                let src = png(stem).map_or(path.to_string(), |bytes| {
                    format!("data:image/png;base64,{}", base64(&bytes))
                });
                s.push_str(&format!(
                    "<figure><img src=\"{src}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                    alt.replace('&', "&amp;")
                        .replace('"', "&quot;")
                        .replace('<', "&lt;"),
                    html_inline(alt)
                ));
            } else if !name.ends_with(".svg") {
                s.push_str(&format!(
                    "<p><a href=\"{path}\">{}</a></p>",
                    html_inline(alt)
                ));
            }
        } else {
            if !bullets.is_empty() {
                flush(&mut s, &mut para, &mut table, &mut bullets);
            }
            para.push(t);
        }
    }
    flush(&mut s, &mut para, &mut table, &mut bullets);
    s
}

/// The same report as a self-contained HTML page: every sentence of the
/// Markdown one, inline code rendered, and each figure embedded as a PNG
/// data URI from `png(name)` (so the page can be mailed alone); a figure
/// whose PNG is not given is linked by its relative path. `chapter`: a
/// chapter in Markdown closing the page (a study's; empty for none).
pub fn html(
    title: &str,
    preamble: &[String],
    claims: &[Claim],
    fa: &FileAnalysis,
    figures: &[String],
    chapter: &str,
    png: &dyn Fn(&str) -> Option<Vec<u8>>,
) -> String {
    let mut s = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{}</title><style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 8px}}.agrees{{color:#070}}.disagrees{{color:#b00}}img{{max-width:100%}}figure{{margin:1em 0}}figcaption{{font-size:90%;color:#333}}code{{background:#f3f3f3}}</style></head><body>",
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
            Block::Subheading(h) => s.push_str(&format!("<h3>{}</h3>", html_inline(&h))),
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
            Block::Figure(f) => {
                let src = png(&f).map_or(format!("figures/{f}.png"), |bytes| {
                    format!("data:image/png;base64,{}", base64(&bytes))
                });
                s.push_str(&format!(
                    "<figure><img src=\"{src}\" alt=\"{f}\"><figcaption><b>{f}.</b> {}</figcaption></figure>",
                    html_inline(&caption(&f, fa))
                ));
            }
        }
    }
    s.push_str(&chapter_html(chapter, png));
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chapter_becomes_html_with_its_png_embedded() {
        let md = "## Atlas\n\nA paragraph\non two lines.\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n- one\n- two\n\n![study_x](figures/study_x.png)\n\n![study_x](figures/study_x.svg)\n";
        let h = chapter_html(md, &|name| (name == "study_x").then(|| b"PNG".to_vec()));
        assert!(h.contains("<h2>Atlas</h2>"), "{h}");
        assert!(h.contains("<p>A paragraph on two lines.</p>"), "{h}");
        assert!(
            h.contains("<tr><th>a</th><th>b</th></tr><tr><td>1</td><td>2</td></tr>"),
            "{h}"
        );
        assert!(!h.contains("---"), "{h}");
        assert!(h.contains("<ul><li>one</li><li>two</li></ul>"), "{h}");
        assert_eq!(h.matches("<img").count(), 1, "{h}");
        assert!(
            h.contains(&format!("data:image/png;base64,{}", base64(b"PNG"))),
            "{h}"
        );
    }

    #[test]
    fn base64_of_rfc4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
        assert_eq!(base64(&[0xff, 0xfe, 0x00]), "//4A");
    }

    #[test]
    fn claims_group_by_the_figure_they_cite() {
        assert_eq!(figure_of("Sec. 3.2, Fig. 4a"), Some(4));
        assert_eq!(figure_of("App. C, Fig. 11b"), Some(11));
        assert_eq!(figure_of("Sec. 3.1, footnote 1"), None);
    }
}
