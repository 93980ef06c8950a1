//! `fibernet reproduce --preset smoke` end to end, `analyze` twice, `plot`.

use crate::common;
use common::{fibernet, scratch};

use std::path::Path;

use fibernet_store::sweepfile::read_group_tree;

/// The sheet analyses stored in a result file.
fn fa_sheets(results: &Path) -> Vec<fibernet_analysis::sheet::SheetAnalysis> {
    fibernet_store::analysis::read(results).unwrap().sheets
}

/// Decode a PNG: (width, height, share of pixels that are not white).
fn png_stats(p: &Path) -> (u32, u32, f64) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let n = px.len() / ch;
    let coloured = px
        .chunks(ch)
        .filter(|c| c.iter().take(3).any(|&v| v < 250))
        .count();
    (info.width, info.height, coloured as f64 / n as f64)
}

const FIGURES: [&str; 27] = [
    "fig3_sed_profiles",
    "fig3_sed_map_ar1",
    "fig3_sed_map_ar4",
    "fig7_displacement_ar1",
    "fig7_displacement_ar4",
    "fig3_strain_ar1",
    "fig3_strain_ar4",
    "fig4_energy_ratio_ar1",
    "fig4_energy_ratio_ar4",
    "fig4c_energy_ratio_la",
    "fig4d_energy_ratio_sa",
    "fig5_zone_of_influence",
    "fig5_zone_spread",
    "fig6_strain_two_cells",
    "fig6e_critical_contraction",
    "fig10_orientation",
    "fig11_alignment",
    "fig8_shear_stress",
    "fig8_shear_stress_loglog",
    "fig9a_fiber_energy",
    "fig9a_fiber_force",
    "fig9b_network_energy",
    "fig9b_network_stress",
    "fig7a_network_ar1",
    "fig7b_sheet_ar1",
    "fig7e_displacement_decay",
    "fig7f_displacement_extent",
];

/// The smoke preset runs end to end: results, every figure (PNG of the
/// stated size, not blank, and SVG with text), and a report that lists every
/// claim of the paper, each verdict following from its numbers by the 30 %
/// rule and every claim the same when judged again from the analysis
/// stored in `results.h5`; `analyze` run again changes nothing.
#[test]
fn reproduce_smoke_end_to_end() {
    let dir = scratch("repro", "smoke");
    let out = dir.join("out");
    let (code, err) = fibernet(&[
        "reproduce",
        "--preset",
        "smoke",
        "-o",
        out.to_str().unwrap(),
        "-j",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    for name in FIGURES {
        let png = out.join("figures").join(format!("{name}.png"));
        let (w, h, ink) = png_stats(&png);
        assert_eq!((w, h), fibernet_analysis::figures::output_size(), "{name}");
        assert!(
            ink > 0.02,
            "{name}: only {:.1} % of the pixels are drawn",
            100.0 * ink
        );
        let svg = std::fs::read_to_string(out.join("figures").join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.contains("<text") && svg.contains("Fig."),
            "{name}.svg has no title text"
        );
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let claims = claims.as_array().unwrap();
    // Every claim of the paper has a row, covered by this run or not.
    for claim in [
        "Zone of influence of a circular cell (AR 1) at 50 % contraction",
        "Zone of influence of a spindle cell (AR 16) at 50 % contraction",
        "The same AR 16 zone with rings from the surface in the tip cone",
        "A circular cell stays bending dominated up to this contraction",
        "Along SA the deformation is entirely bending dominated",
        "Critical contraction for two AR 16 cells 50 um apart",
        "Critical contraction for two AR 1 cells 50 um apart",
        "Alignment dS along LA",
        "Alignment dS along SA",
        "Fibers newly aligned along LA",
        "Fibers newly aligned along SA",
        "Extent of the connected |u| > 1 um region around a circular cell",
        "The |u| > 1 um regions of two cells 50 um apart join in the network",
        "SED in the first ring at the surface along LA, AR 1, 25 % contraction",
        "SED in the first ring at the surface along LA, AR 4, 25 % contraction",
        "SED in the first ring at the surface along SA, AR 4, 25 % contraction",
        "SED in the first ring at the surface along LA, AR 16, 25 % contraction",
        "SED in the first ring at the surface along SA, AR 16, 25 % contraction",
        "in the neo-Hookean sheet reaches only",
        "Two cells 50 um apart in the neo-Hookean sheet",
        "Knee at 3 mg/ml, energy definition",
        "Knee at 3 mg/ml, stiffening definition",
        "strain energy density of a square sample in simple shear",
        "The gel stiffens with concentration",
        "The knee falls with concentration (energy definition)",
        "The knee falls with concentration (stiffening definition)",
        "One fiber of the network's length, top moved sideways",
    ] {
        let row = claims
            .iter()
            .find(|c| c["claim"].as_str().unwrap().contains(claim))
            .unwrap_or_else(|| panic!("claims.json lacks: {claim}"));
        let verdict = row["verdict"].as_str().unwrap();
        assert!(
            ["agrees", "disagrees", "undetermined", "not in this run"].contains(&verdict),
            "{claim}: {verdict}"
        );
        // The verdict follows from the stored numbers by the 30 % rule: the
        // seeds' range where the claim is an ensemble, else the value.
        if verdict != "not in this run" {
            let parsed: fibernet_analysis::report::Claim =
                serde_json::from_value(row.clone()).unwrap();
            let want = match &parsed.seeds {
                _ if !parsed.seed_values.is_empty() => {
                    fibernet_analysis::report::verdict_of_values(parsed.expect, &parsed.seed_values)
                }
                Some(sp) => {
                    fibernet_analysis::report::verdict_of_seeds(parsed.expect, parsed.value, sp)
                }
                None => fibernet_analysis::report::verdict(parsed.expect, parsed.value, true),
            };
            assert_eq!(verdict, want, "{claim}: {row}");
        }
        assert!(
            md.contains(&claim.replace('|', "\\|")),
            "report.md lacks: {claim}"
        );
        // A number printed as "none" carries no unit, and no range of NaN.
        let text = row["this_run"].as_str().unwrap();
        assert!(
            !text.contains("none r0") && !text.contains("NaN"),
            "{claim}: {text}"
        );
        // Every answered claim names the limit points behind it, read from
        // the scenes' stored path (never "not recorded" in a fresh run).
        let path = row["path"].as_str().unwrap();
        if verdict == "not in this run" {
            assert_eq!(path, "-", "{claim}");
        } else {
            assert!(
                path.starts_with("none crossed in") || path.contains("crossed in"),
                "{claim}: path {path}"
            );
        }
    }
    // The claims follow from the analysis stored in results.h5: read back
    // and judged again, the same claims, numbers and verdicts, in order.
    let fa = fibernet_store::analysis::read(&out.join("results.h5")).unwrap();
    let again = fibernet_analysis::report::claims(&fa);
    assert_eq!(again.len(), claims.len());
    for (mine, row) in again.iter().zip(claims) {
        assert_eq!(mine.claim, row["claim"].as_str().unwrap());
        assert_eq!(
            mine.verdict,
            row["verdict"].as_str().unwrap(),
            "{}",
            mine.claim
        );
        let stored = row["value"].as_f64();
        assert_eq!(
            mine.value.map(f64::to_bits),
            stored.map(f64::to_bits),
            "{}",
            mine.claim
        );
        // A single number's verdict by the 30 % rule, written out here.
        if mine.seeds.is_none() && mine.seed_values.is_empty() && mine.verdict != "not in this run"
        {
            use fibernet_analysis::report::Expect;
            let agrees = match (mine.expect, mine.value) {
                (_, None) => false,
                (Expect::About(p), Some(v)) => (v - p).abs() <= 0.3 * p.abs(),
                (Expect::Below(b), Some(v)) => v < b,
                (Expect::Holds, Some(v)) => v == 1.0,
            };
            let want = if agrees { "agrees" } else { "disagrees" };
            assert_eq!(
                mine.verdict, want,
                "{}: {:?} {:?}",
                mine.claim, mine.expect, mine.value
            );
        }
    }
    for sentence in [
        "Nothing was tuned to a number of the paper",
        "claims agree",
        "scenes in the file",
    ] {
        assert!(md.contains(sentence), "report.md lacks: {sentence}");
    }
    // The summary and its tally open the report (its first 25 lines), and
    // the tally counts the claims of claims.json.
    let head: String = md.lines().take(25).collect::<Vec<_>>().join("\n");
    let count = |v: &str| claims.iter().filter(|c| c["verdict"] == v).count();
    let tally = format!("**{} of {} claims agree**", count("agrees"), claims.len());
    assert!(
        head.contains("## Summary") && head.contains(&tally),
        "{head}"
    );
    assert!(
        head.contains(&format!("{} disagree", count("disagrees"))),
        "{head}"
    );
    // At most seven summary lines (docs/model.md): the tally, five findings
    // at most, what the seeds can settle.
    let summary: Vec<&str> = md
        .split("## Summary")
        .nth(1)
        .unwrap()
        .split("\n## ")
        .next()
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("- "))
        .collect();
    assert!(
        (2..=7).contains(&summary.len()) && summary[0].contains(&tally),
        "{} summary lines: {summary:#?}",
        summary.len()
    );
    // No claim row prints a number with more than three significant figures
    // (years, seeds and ids aside, numbers with a decimal point carry at most
    // three digits).
    for row in claims {
        let text = row["this_run"].as_str().unwrap();
        for word in text.split(|c: char| !(c.is_ascii_digit() || c == '.')) {
            let w = word.trim_matches('.');
            if w.contains('.') {
                let digits = w.trim_start_matches(['0', '.']).replace('.', "");
                assert!(digits.len() <= 3, "{}: {w} in {text}", row["claim"]);
            }
        }
    }
    for f in FIGURES {
        assert!(
            md.contains(&format!("figures/{f}.png")),
            "report.md does not embed {f}"
        );
        // Every figure has a caption naming the paper's panel.
        let at = md
            .find(&format!("*{f}.* "))
            .unwrap_or_else(|| panic!("{f}: no caption"));
        let line = md[at..].lines().next().unwrap();
        assert!(
            line.contains("Fig. ") || line.contains("calibration map"),
            "{line}"
        );
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // Self-contained: every figure embedded, none linked by a relative path.
    assert!(html.contains("<table>") && html.contains("alt=\"fig5_zone_of_influence\""));
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        FIGURES.len(),
        "figures not embedded"
    );
    assert!(
        !html.contains("src=\"figures/"),
        "a figure is linked, not embedded"
    );
    // The HTML carries every sentence of the Markdown, inline code rendered.
    for sentence in [
        "Nothing was tuned to a number of the paper",
        "claims agree",
        "scenes in the file",
        "Model: ",
    ] {
        assert!(html.contains(sentence), "report.html lacks: {sentence}");
    }
    assert!(
        html.contains("<code>results.h5</code>"),
        "inline code not rendered"
    );
    // analyze again: the stored analysis is the same.
    let results = out.join("results.h5");
    let before = (
        read_group_tree(&results, "phase_diagrams").unwrap(),
        read_group_tree(&results, "scenes/single-ar4-seed1/analysis").unwrap(),
    );
    let (code, err) = fibernet(&["analyze", results.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let after = (
        read_group_tree(&results, "phase_diagrams").unwrap(),
        read_group_tree(&results, "scenes/single-ar4-seed1/analysis").unwrap(),
    );
    assert!(
        format!("{:?}", before) == format!("{:?}", after),
        "analyze is not idempotent"
    );
    assert!(after.0.get_group("single_cell").is_some() && after.0.get_group("two_cell").is_some());
    // The smoke preset's shear ensembles (3 and 4 mg/ml) and fiber answer
    // every rheology claim.
    let rheology = after
        .0
        .get_group("rheology")
        .expect("shear ensembles stored");
    assert!(rheology.get_group("g00").is_some() && rheology.get_group("g01").is_some());
    for row in claims.iter().filter(|c| {
        let t = c["claim"].as_str().unwrap();
        (t.contains("mg/ml") || t.contains("One fiber") || t.contains("simple shear"))
            && !t.contains("Calibration")
            && !t.contains("Fiber modulus")
    }) {
        let verdict = row["verdict"].as_str().unwrap();
        assert!(verdict != "not in this run", "{}: {verdict}", row["claim"]);
    }
    // The sheet's decay bins start at the hole: no bin centre inside the cell.
    for sheet in &fa_sheets(&results) {
        let first = sheet.decay_r_over_r0.first().copied().unwrap();
        assert!(first > 1.0, "{}: first decay bin at {first} r0", sheet.id);
    }
    // plot draws from the stored analysis: the same figures, byte for byte.
    let figs = dir.join("plotted");
    let (code, err) = fibernet(&[
        "plot",
        results.to_str().unwrap(),
        "-o",
        figs.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for name in FIGURES {
        let a = std::fs::read(out.join("figures").join(format!("{name}.svg"))).unwrap();
        let b = std::fs::read(figs.join(format!("{name}.svg"))).unwrap();
        assert!(a == b, "{name}.svg differs between reproduce and plot");
    }
    // A sheet takes its mu from the 3 mg/ml shear ensemble of this file
    // (the scene needs no mu_pa of its own): a copy of the stored pooled
    // G0, equal to the bit (measured so).
    let sheet = dir.join("sheet.toml");
    std::fs::write(
        &sheet,
        "kind = \"neo_hookean\"\n[domain]\nwidth_um = 40.0\nheight_um = 40.0\n[cells]\naspect_ratio = 1.0\n\
         [mesh]\nh_hole_r0 = 0.4\nh_far_r0 = 3.0\n[contraction]\nmax = 0.2\nstep = 0.2\n",
    )
    .unwrap();
    let sheet_h5 = dir.join("sheet.h5");
    let (code, err) = fibernet(&[
        "run",
        sheet.to_str().unwrap(),
        "-o",
        sheet_h5.to_str().unwrap(),
        "--mu-from",
        results.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    // The stored analysis says which options it ran with: after
    // `analyze --include-saddles` the file's analysis pooled saddled scenes,
    // after a plain `analyze` it did not (read back, not assumed).
    let results_arg = results.to_str().unwrap();
    let (code, err) = fibernet(&["analyze", results_arg, "--include-saddles"]);
    assert_eq!(code, 0, "{err}");
    let fa = fibernet_store::analysis::read(&results).unwrap();
    assert!(fa.options.include_saddles);
    let (code, err) = fibernet(&["analyze", results_arg]);
    assert_eq!(code, 0, "{err}");
    let fa = fibernet_store::analysis::read(&results).unwrap();
    assert_eq!(fa.options, fibernet_analysis::analysis::Options::default());
    let g0 = {
        let fa = fibernet_store::analysis::read(&results).unwrap();
        fa.rheology
            .iter()
            .find(|g| g.network.concentration_mg_ml == Some(3.0))
            .unwrap()
            .pooled
            .g0
    };
    let f = fibernet_store::ResultFile::open(&sheet_h5).unwrap();
    let a = f.attrs("scenes/sheet").unwrap();
    let mu = a.get("mu_pa").and_then(|v| v.as_f64()).unwrap();
    assert!(g0 > 0.0, "G0 {g0} Pa");
    assert_eq!(mu.to_bits(), g0.to_bits(), "mu {mu} Pa, G0 {g0} Pa");
    // A cell scene's far field takes it too (its table needs no mu_pa),
    // equal to the bit.
    let cell = dir.join("far.toml");
    std::fs::write(
        &cell,
        "[domain]\nwidth_um = 40.0\nheight_um = 40.0\n[network]\nconcentration_mg_ml = 3.0\nseed = 3\n\
         [cells]\naspect_ratio = 1.0\n[contraction]\nmax = 0.05\nstep = 0.05\n\
         [far_field]\nsize_factor = 6.0\n",
    )
    .unwrap();
    let far_h5 = dir.join("far.h5");
    let (code, err) = fibernet(&[
        "run",
        cell.to_str().unwrap(),
        "-o",
        far_h5.to_str().unwrap(),
        "--mu-from",
        results.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let far_attrs = fibernet_store::ResultFile::open(&far_h5)
        .unwrap()
        .attrs("scenes/far")
        .unwrap();
    let mu = far_attrs
        .get("far_field_mu_pa")
        .and_then(|v| v.as_f64())
        .unwrap();
    assert_eq!(
        mu.to_bits(),
        g0.to_bits(),
        "far field mu {mu} Pa, G0 {g0} Pa"
    );
    let source = fibernet_store::attr_str(&far_attrs, "far_field_mu_source").unwrap();
    assert!(source.contains("3 mg/ml shear ensemble"), "{source}");
    // Without the table there is nothing to set.
    let plain = dir.join("plain.toml");
    let text = std::fs::read_to_string(&cell).unwrap();
    std::fs::write(&plain, text.split("[far_field]").next().unwrap()).unwrap();
    let (code, err) = fibernet(&[
        "run",
        plain.to_str().unwrap(),
        "-o",
        dir.join("plain.h5").to_str().unwrap(),
        "--mu-from",
        results.to_str().unwrap(),
        "-q",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("[far_field]"), "{err}");
    let src = fibernet_store::attr_str(&a, "mu_source").unwrap();
    assert!(src.contains("3 mg/ml shear ensemble"), "{src}");
    let (code, err) = fibernet(&[
        "run",
        sheet.to_str().unwrap(),
        "-o",
        sheet_h5.to_str().unwrap(),
        "--mu-from",
        results.to_str().unwrap(),
        "--concentration",
        "7",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no shear ensemble at 7 mg/ml"), "{err}");
    // Rerunning reproduce resumes: nothing is solved again. With --beside,
    // the report names the other run and shows its answers.
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    for f in ["claims.json", "sweep.toml"] {
        std::fs::copy(out.join(f), other.join(f)).unwrap();
    }
    let (code, err) = fibernet(&[
        "reproduce",
        "--preset",
        "smoke",
        "-o",
        out.to_str().unwrap(),
        "--beside",
        other.join("claims.json").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 scenes complete now, 13 already"), "{err}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("Beside each claim: the answers of another run, read from")
            && report.contains("(preset smoke, seeds ["),
        "{report}"
    );
    assert!(report.contains("beside: the other run"), "{report}");
    // A sweep file that is not there is a clear error.
    let (code, err) = fibernet(&[
        "reproduce",
        "--sweep",
        "/nonexistent/sweep.toml",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read /nonexistent/sweep.toml"), "{err}");
    std::fs::remove_dir_all(dir).ok();
}
