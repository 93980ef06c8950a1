//! `fibernet study` on the CI-sized study: the atlas written to the file and
//! read back, its rows, and properties of the measure variants that must
//! hold whatever the numbers (they read the same scenes as the base).

use crate::common;
use common::{fibernet, scratch};

use fibernet_analysis::study::{Quantity, QUANTITIES};

fn q(which: Quantity) -> usize {
    QUANTITIES.iter().position(|x| *x == which).unwrap()
}

#[test]
fn smoke_study_writes_an_atlas_that_reads_back() {
    let dir = scratch("study", "smoke");
    let out = dir.join("out");
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/studies/smoke.toml");
    let (code, err) = fibernet(&["study", study, "-o", out.to_str().unwrap(), "-q"]);
    assert_eq!(code, 0, "{err}");
    let a = fibernet_store::study::read_atlas(&out.join("results.h5")).unwrap();
    let labels: Vec<&str> = a.rows.iter().map(|r| r.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "base",
            "crosslinks-pinned",
            "fiber_length_um-20.0",
            "n_el-4",
            "er_measure-mean",
            "threshold-2",
            "zone_end-last_above",
            "dense"
        ]
    );
    let row = |l: &str| a.rows.iter().find(|r| r.label == l).unwrap();
    let base = row("base");
    // The base pools its two seeds, the variants their one.
    let z16 = q(Quantity::Ar16Zone50);
    assert_eq!(base.values[z16].seeds.n + base.values[z16].seeds.n_none, 2);
    assert_eq!(
        row("n_el-4").values[z16].seeds.n + row("n_el-4").values[z16].seeds.n_none,
        1
    );
    // Measure variants read the base scenes: dS does not depend on the zone rule.
    for l in ["er_measure-mean", "threshold-2", "zone_end-last_above"] {
        for which in [Quantity::DsLaAr16, Quantity::DsSaAr16] {
            assert_eq!(
                row(l).values[q(which)].pooled,
                base.values[q(which)].pooled,
                "{l}"
            );
        }
    }
    // A higher threshold cannot lengthen a zone; ending at the last ring
    // above it cannot shorten one.
    let zone = |l: &str, which| row(l).values[q(which)].numeric();
    for which in [Quantity::Ar1Zone50, Quantity::Ar16Zone50] {
        assert!(zone("threshold-2", which) <= zone("base", which));
        assert!(zone("zone_end-last_above", which) >= zone("base", which));
    }
    assert_eq!(a.seeds_needed.len(), QUANTITIES.len());
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    // The coverage section says that the whole grid is there.
    assert!(md.contains("## Coverage"), "{md}");
    assert!(md.contains("None is missing."), "{md}");
    for l in labels {
        assert!(
            md.contains(&format!("| {l} |")),
            "study.md lacks the row {l}"
        );
    }
    for name in QUANTITIES.iter().map(|x| x.name()) {
        assert!(out
            .join("figures")
            .join(format!("study_{name}.png"))
            .exists());
    }
    assert!(out.join("figures/study_effects.png").exists());
    // The phase diagrams of a study file pool its base point only.
    let fa = fibernet_store::analysis::read(&out.join("results.h5")).unwrap();
    let p = fa.single.unwrap();
    assert!(p.seeds.iter().all(|&n| n == 2), "{:?}", p.seeds);
    // reproduce with the study (resuming the same file: nothing to solve)
    // puts the chapter into its report, headings one level down.
    let (code, err) = fibernet(&["reproduce", "--sweep", study, "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("Model choices: the study's chapter"),
        "{report}"
    );
    assert!(report.contains("\n## Study `smoke-study`"), "{report}");
    assert!(report.contains("\n### Coverage"), "{report}");
    assert!(report.contains("None is missing."), "{report}");
    // A sweep file is not a study.
    let sweep = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/sweeps/smoke.toml");
    let (code, err) = fibernet(&["study", sweep, "-o", dir.join("x").to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("kind = \"study\""), "{err}");
    // `--from` this study's file with another study configuration is
    // refused by the configuration hash, and the file is left alone.
    let results = out.join("results.h5");
    let before = std::fs::read(&results).unwrap();
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(study)
            .unwrap()
            .replace("threshold = [2.0]", "threshold = [3.0]"),
    )
    .unwrap();
    let (code, err) = fibernet(&[
        "study",
        other.to_str().unwrap(),
        "--from",
        results.to_str().unwrap(),
        "-o",
        dir.join("y").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("config hash"), "{err}");
    assert_eq!(std::fs::read(&results).unwrap(), before);
    // The same study `--from` its own file reads it (nothing solved).
    let (code, err) = fibernet(&[
        "study",
        study,
        "--from",
        results.to_str().unwrap(),
        "-o",
        dir.join("z").to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("z/study.md").exists());
    std::fs::remove_dir_all(dir).ok();
}
