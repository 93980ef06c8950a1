//! The `neo_hookean` kind: the cells of a cell scene in a neo-Hookean
//! sheet. Its cell nodes lie on the ellipses and move by `-eps (p - c)`,
//! its edge is clamped, it solves with the scene machinery, two cells get
//! meshed alike, and bad input is named.

use crate::common;

use common::solve_scene;
use fibernet_core::scene::neo_hookean::{NeoHookeanScene, NeoHookeanSceneSpec};
use fibernet_core::scene::SceneSpec;

const SHEET: &str = r#"
kind = "neo_hookean"
name = "sheet"
[domain]
width_um = 60.0
height_um = 60.0
[cells]
aspect_ratio = 4.0
[material]
mu_pa = 975.0
mu_source = "test"
[mesh]
h_far_r0 = 3.0
[contraction]
max = 0.2
step = 0.1
"#;

fn spec(text: &str) -> NeoHookeanSceneSpec {
    match SceneSpec::from_toml(text).unwrap() {
        SceneSpec::NeoHookean(s) => s,
        other => panic!("a {} scene", other.kind()),
    }
}

#[test]
fn the_sheet_follows_its_cells_and_solves() {
    assert!(fibernet_core::scene::Kind::IN_FILES.contains(&fibernet_core::scene::Kind::NeoHookean));
    let s = spec(SHEET);
    let scene = NeoHookeanScene::build(&s).unwrap();
    let cell = scene.cells[0];
    assert!(scene.hole_nodes.len() > 50);
    for &(i, _) in &scene.hole_nodes {
        let p = scene.model.nodes[i as usize];
        assert!((cell.level(p) - 1.0).abs() < 1e-12);
    }
    assert!(
        scene.min_angle_deg >= 25.0 - 1e-9,
        "{}",
        scene.min_angle_deg
    );
    let mut built = SceneSpec::NeoHookean(s.clone()).build().unwrap();
    let (eps, _) = solve_scene(built.as_mut());
    assert_eq!(eps.len(), 2);
    assert!((eps[1] - 0.2).abs() < 1e-12);
    // The fields at the last step: cell nodes at -eps (p - c), edge clamped,
    // energy positive.
    let model = built.model();
    let f = {
        let res = crate::common::newton_path(model, 2);
        // A sheet has no restricted models: no local solves, no time spent on them.
        assert!(!model.can_restrict());
        assert!(res
            .steps
            .iter()
            .all(|s| s.counts.local_solves == 0 && s.time.local_s == 0.0));
        model.state(&res.steps[1].u, 1.0)
    };
    for &(i, _) in &scene.hole_nodes {
        let p = scene.model.nodes[i as usize];
        assert!((f.displacement[2 * i as usize] + 0.2 * p[0]).abs() < 1e-12);
        assert!((f.displacement[2 * i as usize + 1] + 0.2 * p[1]).abs() < 1e-12);
    }
    for &i in &scene.edge_nodes {
        assert_eq!(f.displacement[2 * i as usize], 0.0);
    }
    assert!(f.energy.iter().all(|&e| e >= 0.0) && f.energy.iter().sum::<f64>() > 0.0);
}

#[test]
fn two_cells_in_a_sheet() {
    let text = SHEET
        .replace(
            "aspect_ratio = 4.0",
            "aspect_ratio = 1.0\ncount = 2\nseparation_um = 20.0",
        )
        .replace("width_um = 60.0", "width_um = 80.0");
    let scene = NeoHookeanScene::build(&spec(&text)).unwrap();
    let per = |c: u8| scene.hole_nodes.iter().filter(|h| h.1 == c).count();
    assert!(per(0) > 50 && per(0) == per(1));
}

#[test]
fn sheet_input_is_validated_with_the_field() {
    let err = |t: String| {
        SceneSpec::from_toml(&t)
            .unwrap()
            .validate()
            .unwrap_err()
            .to_string()
    };
    assert!(err(SHEET.replace("mu_pa = 975.0", "mu_pa = -1.0")).contains("material.mu_pa"));
    assert!(err(SHEET.replace("h_far_r0 = 3.0", "h_far_r0 = 0.01")).contains("mesh.h_far_r0"));
    assert!(err(SHEET.replace(
        "aspect_ratio = 4.0",
        "aspect_ratio = 4.0\nclamp_rotation = true"
    ))
    .contains("cells"));
    assert!(
        err(SHEET.replace("aspect_ratio = 4.0", "aspect_ratio = 0.5"))
            .contains("cells.aspect_ratio")
    );
    let e = SceneSpec::from_toml(&SHEET.replace("[mesh]", "[mesh]\nfoo = 1")).unwrap_err();
    assert!(e.to_string().contains("foo"), "{e}");
}
