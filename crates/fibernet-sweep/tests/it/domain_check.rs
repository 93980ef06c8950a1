//! The domain check (`[domain] check_scale`, fibernet_analysis::domain_check):
//! the twin a sweep plans is the scene's own network clipped to a smaller
//! region, and the measured change of rings 1-3 `E_R` tells a domain error
//! from a change of network.

use fibernet_analysis::analysis::{Options, SceneAnalysis};
use fibernet_analysis::domain_check::{checked_id, compare, twin_id};
use fibernet_analysis::file::{analyze_record, KindAnalysis};
use fibernet_core::scene::SceneSpec;
use fibernet_sweep::plan::SweepSpec;
use fibernet_sweep::runner::run_scene;

/// A one-cell sweep with a far field (`mu` 975 Pa) around `margin` um of
/// network beyond an AR 1 cell (the smoke preset's margin is 25, the quick
/// preset's 60, both with no far field and a margin growing with the
/// cell), 2 steps to 20 %, and the domain check at `scale`.
fn sweep_in(margin: f64, scale: &str) -> Result<SweepSpec, fibernet_sweep::SweepError> {
    SweepSpec::from_toml(&format!(
        r#"
name = "t"
seeds = [1]
[network]
concentration_mg_ml = 3.0
n_el = 4
[contraction]
max = 0.2
step = 0.1
[domain]
margin_um = {margin}
margin_per_semi_axis = 0.0
check_scale = {scale}
[single_cell]
aspect_ratios = [1.0]
[far_field]
mu_pa = 975.0
"#
    ))
}

fn sweep(scale: &str) -> Result<SweepSpec, fibernet_sweep::SweepError> {
    sweep_in(25.0, scale)
}

fn cell_of(s: &SceneSpec) -> &fibernet_core::scene::CellSceneSpec {
    match s {
        SceneSpec::Cell(c) => c,
        _ => panic!("a cell scene"),
    }
}

#[test]
fn the_twin_is_the_same_network_clipped() {
    let plan = sweep("0.8").unwrap().plan().unwrap();
    assert_eq!(plan.len(), 2);
    let main = plan.iter().find(|p| checked_id(&p.id).is_none()).unwrap();
    let twin = plan.iter().find(|p| p.id == twin_id(&main.id)).unwrap();
    let (m, t) = (cell_of(&main.spec), cell_of(&twin.spec));
    assert_eq!(m.domain.width_um, 60.0);
    assert!((t.domain.width_um - 48.0).abs() < 1e-12 && (t.domain.height_um - 48.0).abs() < 1e-12);
    assert_eq!(t.network.generation_box_um, Some([60.0, 60.0]));
    assert_eq!(
        (t.cells, t.contraction, t.network.seed),
        (m.cells, m.contraction, m.network.seed)
    );
    // Every crossing of the twin away from its edge is one of the scene's,
    // and every one of the scene's inside that band is the twin's.
    let graph = |c: &fibernet_core::scene::CellSceneSpec| {
        fibernet_core::network::generate(&c.domain, &c.network, c.material.radius_um, &[]).0
    };
    let (gm, gt) = (graph(m), graph(t));
    let inner = |p: &[f64; 2]| p[0].abs() < 23.0 && p[1].abs() < 23.0;
    let near = |p: &[f64; 2], g: &fibernet_core::network::Graph| {
        g.nodes
            .iter()
            .any(|q| (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-9)
    };
    let (mt, tm): (Vec<_>, Vec<_>) = (
        gt.nodes.iter().filter(|p| inner(p)).collect(),
        gm.nodes.iter().filter(|p| inner(p)).collect(),
    );
    assert!(mt.len() > 100, "{} inner nodes", mt.len());
    assert_eq!(mt.len(), tm.len());
    assert!(mt.iter().all(|p| near(p, &gm)) && tm.iter().all(|p| near(p, &gt)));
}

#[test]
fn bad_scales_are_refused_by_name() {
    for bad in ["1.0", "0.0", "-0.5", "1.5"] {
        let e = sweep(bad).unwrap().plan().unwrap_err().to_string();
        assert!(
            e.contains("domain.check_scale") && e.contains("(0, 1)"),
            "{bad}: {e}"
        );
    }
    // A twin too small for its cells and margin is named with its scene.
    let e = sweep("0.2").unwrap().plan().unwrap_err().to_string();
    assert!(
        e.contains("domain.check_scale") && e.contains("single-ar1-seed1"),
        "{e}"
    );
}

fn solve(spec: &SceneSpec) -> SceneAnalysis {
    let rec = run_scene("t", spec, &mut |_| {}, None).unwrap();
    assert!(rec.failure.is_none(), "{:?}", rec.failure);
    let Some(KindAnalysis::Cell(a)) = analyze_record(&rec, &Options::default()).unwrap() else {
        panic!("a cell scene has a cell analysis");
    };
    *a
}

/// The scene and its twin of `sweep_in(margin, scale)`, solved and compared.
fn checked(
    margin: f64,
    scale: f64,
) -> (
    SceneAnalysis,
    SceneSpec,
    fibernet_analysis::domain_check::DomainCheck,
) {
    let plan = sweep_in(margin, &scale.to_string())
        .unwrap()
        .plan()
        .unwrap();
    let main = plan.iter().find(|p| checked_id(&p.id).is_none()).unwrap();
    let twin = plan.iter().find(|p| checked_id(&p.id).is_some()).unwrap();
    let a = solve(&main.spec);
    let d = compare(&a, &solve(&twin.spec), scale);
    (a, twin.spec.clone(), d)
}

/// A twin of nearly the whole region moves rings 1-3 `E_R` by far less than
/// another network in the same twin region does: the check measures the
/// domain, not the network (measured: 1.3 % against 7 800 %, the largest
/// changes 6 000 times apart; asserted more than 100 times).
#[test]
fn a_near_twin_changes_little_and_another_network_much() {
    let (a, twin, near) = checked(60.0, 0.95);
    let mut other = cell_of(&twin).clone();
    other.network.seed = 2;
    let far = compare(&a, &solve(&SceneSpec::Cell(other)), 0.95);
    eprintln!(
        "near twin {:?}, other network {:?}",
        near.er_change, far.er_change
    );
    assert!(
        near.er_change.iter().all(|x| x.is_finite()),
        "{:?}",
        near.er_change
    );
    assert!(near.largest() < 0.03, "{:?}", near.er_change);
    assert!(
        far.largest() > 100.0 * near.largest(),
        "{:?}",
        far.er_change
    );
    assert!(near.passes() && !far.passes());
}

/// The change falls with the region: at 0.8, 25 um of network change rings
/// 1-3 by several times what 60 um do, and the larger passes (measured:
/// 11 % and 2.8 %).
#[test]
fn the_change_falls_as_the_region_grows() {
    let small = checked(25.0, 0.8).2;
    let large = checked(60.0, 0.8).2;
    eprintln!("25 um {:?}, 60 um {:?}", small.er_change, large.er_change);
    assert!(
        small.largest() > 2.0 * large.largest(),
        "{} {}",
        small.largest(),
        large.largest()
    );
    assert!(large.passes(), "{:?}", large.er_change);
}
