//! The report's verdicts, what enters the pooled measures and what is left
//! out, on constructed cases.

use fibernet_analysis::analysis::{analyze_scene, Options};
use fibernet_analysis::ensemble::Spread;
use fibernet_analysis::file::{analyze_all, FileAnalysis, Parts, Source, Use};
use fibernet_analysis::interaction::{empty_bins, joined};
use fibernet_analysis::report::{verdict, verdict_of_seeds, verdict_of_values, Expect};
use fibernet_analysis::{AnalysisError, SceneData};
use fibernet_core::geometry::Ellipse;
use fibernet_core::mesh::{ElementType, Mesh};
use fibernet_core::record::{Failure, SceneRecord, Series, StepStats};
use fibernet_core::scene::SceneSpec;

#[test]
fn verdicts_on_constructed_cases() {
    assert_eq!(verdict(Expect::About(10.0), Some(7.0), true), "agrees");
    assert_eq!(verdict(Expect::About(10.0), Some(13.0), true), "agrees");
    assert_eq!(verdict(Expect::About(10.0), Some(6.9), true), "disagrees");
    assert_eq!(verdict(Expect::About(10.0), Some(13.1), true), "disagrees");
    assert_eq!(verdict(Expect::About(2.5), None, true), "disagrees");
    assert_eq!(
        verdict(Expect::About(2.5), Some(2.5), false),
        "not in this run"
    );
    assert_eq!(verdict(Expect::Below(0.025), Some(0.02), true), "agrees");
    assert_eq!(
        verdict(Expect::Below(0.025), Some(0.025), true),
        "disagrees"
    );
    assert_eq!(verdict(Expect::Holds, Some(1.0), true), "agrees");
    assert_eq!(verdict(Expect::Holds, Some(0.0), true), "disagrees");
    assert_eq!(verdict(Expect::Holds, None, false), "not in this run");
}

/// Ensemble verdicts are the seeds': all seeds in the 30 % band agree, none
/// in it disagrees (a seed without a value counts as outside), a range
/// across the band's edge is undetermined, whatever the pooled value says.
#[test]
fn ensemble_verdicts_are_the_seeds() {
    let sp = |n: usize, n_none: usize, min: f64, max: f64| Spread {
        n,
        n_none,
        mean: 0.5 * (min + max),
        std: 0.0,
        min,
        max,
    };
    let about = Expect::About(10.0);
    assert_eq!(
        verdict_of_seeds(about, None, &sp(2, 0, 7.0, 13.0)),
        "agrees"
    );
    assert_eq!(
        verdict_of_seeds(about, Some(10.0), &sp(2, 0, 5.0, 6.9)),
        "disagrees"
    );
    assert_eq!(
        verdict_of_seeds(about, None, &sp(2, 0, 13.1, 20.0)),
        "disagrees"
    );
    // Pooled value in the band, one seed out of it: undetermined.
    assert_eq!(
        verdict_of_seeds(about, Some(10.0), &sp(2, 0, 5.0, 12.0)),
        "undetermined"
    );
    // Two seeds on both sides, neither in the band: exact, disagrees; with
    // a third seed unknown between them, undetermined.
    assert_eq!(
        verdict_of_seeds(about, None, &sp(2, 0, 1.0, 50.0)),
        "disagrees"
    );
    assert_eq!(
        verdict_of_seeds(about, None, &sp(3, 0, 1.0, 50.0)),
        "undetermined"
    );
    // One seed in the band, one without a value.
    assert_eq!(
        verdict_of_seeds(about, None, &sp(1, 1, 9.0, 9.0)),
        "undetermined"
    );
    // Two seeds on both sides of the band, neither in it: both outside.
    assert_eq!(
        verdict_of_seeds(Expect::About(30.0), None, &sp(2, 0, 0.93, 620.0)),
        "disagrees"
    );
    assert_eq!(
        verdict_of_values(Expect::About(30.0), &[Some(0.93), Some(620.0), Some(31.0)]),
        "undetermined"
    );
    assert_eq!(
        verdict_of_values(Expect::About(30.0), &[Some(0.93), Some(620.0), None]),
        "disagrees"
    );
    assert_eq!(
        verdict_of_values(Expect::About(30.0), &[Some(25.0), Some(35.0)]),
        "agrees"
    );
    // One seed far off, one without: both outside.
    assert_eq!(
        verdict_of_seeds(about, None, &sp(1, 1, 75.0, 75.0)),
        "disagrees"
    );
    assert_eq!(
        verdict_of_seeds(about, None, &sp(0, 2, f64::NAN, f64::NAN)),
        "disagrees"
    );
    let below = Expect::Below(0.025);
    assert_eq!(
        verdict_of_seeds(below, None, &sp(2, 0, 0.01, 0.02)),
        "agrees"
    );
    assert_eq!(
        verdict_of_seeds(below, None, &sp(2, 0, 0.02, 0.03)),
        "undetermined"
    );
    assert_eq!(
        verdict_of_seeds(below, None, &sp(2, 0, 0.025, 0.03)),
        "disagrees"
    );
    assert_eq!(
        verdict_of_seeds(Expect::Holds, Some(1.0), &sp(0, 0, 0.0, 0.0)),
        "agrees"
    );
}

/// Empty strip bins are skipped and counted: one empty bin among stretched
/// ones still joins; more than half empty, or one bending bin, does not.
#[test]
fn empty_strip_bins_are_skipped() {
    let s = (2.0, 1.0, 3);
    let e = (0.0, 0.0, 0);
    let b = (0.5, 1.0, 2);
    assert!(joined(&vec![s, e, s, s]));
    assert_eq!(empty_bins(&vec![s, e, s, s]), 1);
    assert!(!joined(&vec![s, e, e, e]));
    assert!(!joined(&vec![s, b, s, s]));
    assert!(!joined(&vec![e, e]));
}

const CELL: &str = r#"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 7
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.2
step = 0.1
"#;

fn record(id: &str, spec: SceneSpec, saddles: usize, failure: Option<Failure>) -> SceneRecord {
    let steps = if matches!(failure, Some(Failure::Build(_))) {
        0
    } else {
        2
    };
    SceneRecord {
        id: id.into(),
        spec,
        mesh: Mesh {
            nodes: vec![],
            element_type: ElementType::Beam2,
            connectivity: vec![],
        },
        dof_names: vec![],
        energy_parts: vec![],
        prescribed: vec![],
        sets: vec![],
        attrs: vec![],
        steps_requested: 2,
        steps: (0..steps)
            .map(|k| StepStats {
                final_negative_pivots: usize::from(k < saddles),
                ..Default::default()
            })
            .collect(),
        load: Series {
            name: "contraction".into(),
            unit: String::new(),
            doc: String::new(),
            values: (0..steps).map(|k| 0.1 * (k + 1) as f64).collect(),
        },
        measures: vec![],
        fields: vec![],
        limit_points: Vec::new(),
        failure,
        warnings: vec![],
        n_free: 0,
        wall_time_s: 1.0,
    }
}

struct Fake(Vec<SceneRecord>);

impl Source for Fake {
    fn scene_ids(&self) -> Result<Vec<String>, AnalysisError> {
        Ok(self.0.iter().map(|r| r.id.clone()).collect())
    }
    fn record(&self, id: &str, fields: bool) -> Result<SceneRecord, AnalysisError> {
        assert!(!fields, "{id}: a left-out scene's fields are never read");
        Ok(self.0.iter().find(|r| r.id == id).unwrap().clone())
    }
}

/// Scenes that could not be built, whose accepted state is a saddle, or
/// that are given networks are left out and named with why.
#[test]
fn left_out_scenes_are_named() {
    let cell = SceneSpec::from_toml(CELL).unwrap();
    let traction = SceneSpec::from_toml(&CELL.replace(
        "[contraction]",
        "boundary = \"traction\"\npressure_pa = 10.0\n[contraction]",
    ))
    .unwrap();
    traction.validate().unwrap();
    let net = fibernet_core::params::NetworkSpec::from_json(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../data/examples/axial-bar.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let src = Fake(vec![
        record(
            "broken",
            cell.clone(),
            0,
            Some(Failure::Build("below rigidity".into())),
        ),
        record("saddle", cell, 1, None),
        record("net", SceneSpec::Network(Box::new(net)), 0, None),
        record("traction", traction, 0, None),
    ]);
    let fa = analyze_all(&src, &Options::default(), &mut |_| {}).unwrap();
    assert!(fa.scenes.is_empty() && fa.single.is_none());
    assert_eq!(fa.table.len(), 4);
    assert!(fa.table.iter().all(|e| matches!(e.used, Use::Excluded(_))));
    let lines = fa.exceptions();
    assert!(lines[0].contains("broken (AR 4, seed 7, 0 of 2 steps, no stored step): excluded: could not be built: below rigidity"), "{}", lines[0]);
    assert!(
        lines[1].contains("saddle") && lines[1].contains("a saddle"),
        "{}",
        lines[1]
    );
    assert!(lines[2].contains("given network"), "{}", lines[2]);
    assert!(
        lines[3].contains("traction cell") && lines[3].contains("measured"),
        "{}",
        lines[3]
    );
}

/// Another run's answers go beside this run's, matched by the claim's text.
#[test]
fn another_runs_answers_go_beside() {
    let fa = analyze_all(&Fake(vec![]), &Options::default(), &mut |_| {}).unwrap();
    let mut claims = fibernet_analysis::report::claims(&fa);
    let mut other = claims.clone();
    other[0].this_run = "2.1 r0 (2 seeds)".into();
    other[0].verdict = "agrees".into();
    other.remove(1);
    fibernet_analysis::report::set_beside(&mut claims, &other);
    assert_eq!(
        claims[0].beside.as_deref(),
        Some("2.1 r0 (2 seeds) (agrees)")
    );
    assert_eq!(claims[1].beside.as_deref(), Some("-"));
    let md = fibernet_analysis::report::markdown("t", &[], &claims, &fa, &[]);
    assert!(md.contains("beside: the other run") && md.contains("2.1 r0 (2 seeds) (agrees)"));
}

/// Scene "a": a circular cell of radius 4 um and one element just outside
/// it (no steps yet).
fn one_element_cell() -> SceneData {
    SceneData {
        id: "a".into(),
        aspect_ratio: 1.0,
        r0_um: 4.0,
        h_ref_um: 25.0,
        domain_um: [100.0, 100.0],
        cells: vec![Ellipse {
            centre: [0.0, 0.0],
            a: 4.0,
            b: 4.0,
            angle: 0.0,
        }],
        nodes: vec![[4.9, 0.0], [5.1, 0.0]],
        elements: vec![[0, 1]],
        ..Default::default()
    }
}

/// A truncated scene takes part in the steps it reached: the phase diagram
/// keeps the longest contraction axis and says how many seeds each cell pools.
#[test]
fn truncated_scenes_pool_the_steps_they_reached() {
    let mut s = one_element_cell();
    s.contraction = vec![0.1, 0.2];
    s.energy = vec![vec![[2.0, 1.0, 0.0]], vec![[3.0, 1.0, 0.0]]];
    let mut t = s.clone();
    t.id = "b".into();
    t.seed = 2;
    t.contraction.truncate(1);
    t.energy.truncate(1);
    let o = Options::default();
    let parts = Parts {
        scenes: vec![analyze_scene(&s, &o), analyze_scene(&t, &o)],
        ..Parts::default()
    };
    let fa = FileAnalysis::assemble(o, parts, vec![]);
    let p = fa.single.unwrap();
    assert_eq!(p.contraction, vec![0.1, 0.2]);
    assert_eq!(p.seeds_pooled, vec![vec![2, 1]]);
    assert_eq!(p.spread_la[0][1].n + p.spread_la[0][1].n_none, 1);
    assert!(p.zone_la[0][1].is_finite());
}

/// Each claim's path column counts the limit points its scenes crossed up
/// to the step it reads: a zone at 50 % counts steps to 50 %, a first-ring
/// SED at 25 % only the first step; scenes that stored none say so.
#[test]
fn claims_count_the_limit_points_behind_their_step() {
    let mut s = one_element_cell();
    s.contraction = vec![0.25, 0.5, 0.55];
    s.energy = vec![vec![[2.0, 1.0, 0.0]]; 3];
    let mut t = s.clone();
    t.id = "b".into();
    t.seed = 2;
    let o = Options::default();
    let (mut a, mut b) = (analyze_scene(&s, &o), analyze_scene(&t, &o));
    a.limit_points = vec![1, 2, 4];
    b.limit_points = vec![0, 1, 0];
    let claim_path = |scenes: Vec<_>, what: &str| {
        let parts = Parts {
            scenes,
            ..Parts::default()
        };
        let fa = FileAnalysis::assemble(o, parts, vec![]);
        fibernet_analysis::report::claims(&fa)
            .into_iter()
            .find(|c| c.claim.starts_with(what))
            .unwrap()
            .path
    };
    let zone = "Zone of influence of a circular cell";
    let sed = "SED in the first ring at the surface along LA, AR 1,";
    let both = vec![a.clone(), b.clone()];
    assert_eq!(
        claim_path(both.clone(), zone),
        "4 limit points crossed in 2 scenes (1-3 each)"
    );
    assert_eq!(
        claim_path(both.clone(), sed),
        "1 limit point crossed in 2 scenes"
    );
    // The onset reads the whole path: 7 and 1.
    assert_eq!(
        claim_path(both, "A circular cell stays bending dominated"),
        "8 limit points crossed in 2 scenes (1-7 each)"
    );
    b.limit_points = vec![0, 0, 0];
    assert_eq!(claim_path(vec![b.clone()], zone), "none crossed in 1 scene");
    b.limit_points.clear();
    assert_eq!(claim_path(vec![b], zone), "not recorded");
    // A claim the run has no data for has no path.
    assert_eq!(claim_path(vec![a], "Zone of influence of a spindle"), "-");
}
