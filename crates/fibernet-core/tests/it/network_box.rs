//! The `stretch` scene kind (a network box pulled at its top edge), built
//! and solved through the same interfaces as every kind: `SceneSpec` from
//! TOML, `Scene` (model, load path, measures), the solver path.

use fibernet_core::scene::{network_box::MEASURES, Scene, SceneSpec};
use fibernet_core::solve::{solve_path, Newton, NewtonOptions, StepOptions};

const BOX: &str = r#"
kind = "stretch"
name = "box"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
seed = 4
n_el = 2
[strain]
max = 0.02
step = 0.002
"#;

/// Solve a scene: the measures of every step, and the load values.
fn solve(scene: &mut dyn Scene) -> (Vec<f64>, Vec<Vec<f64>>) {
    let steps = scene.n_steps();
    let load = scene.load();
    let mut newton = Newton::new(NewtonOptions::default());
    let model = scene.model();
    let u0 = vec![0.0; model.n_free()];
    let res = solve_path(
        model,
        steps,
        &u0,
        &mut newton,
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    assert!(res.complete(), "{:?}", res.failure);
    let fields: Vec<_> = res
        .steps
        .iter()
        .map(|s| model.state(&s.u, s.load_factor))
        .collect();
    let loads = res.steps.iter().map(|s| load.at(s.load_factor)).collect();
    (loads, fields.iter().map(|f| scene.measure(f)).collect())
}

/// The nominal stress from the top-edge reactions is the derivative of the
/// nominal energy density, `sigma = dW / d eps` (energy = work of the top
/// edge): central differences over 0.2 % strain steps agree within 1 %;
/// the energy shares sum to one. The 1 % is the differences' truncation
/// over the output steps (`h^2 W''' / 6`, set by the curve, the same on
/// every machine): measured 4.8e-3 at worst.
#[test]
fn stress_from_reactions_is_the_energy_derivative() {
    let spec = SceneSpec::from_toml(BOX).unwrap();
    assert_eq!(spec.kind().name(), "stretch");
    let mut scene = spec.build().unwrap();
    assert_eq!(scene.load().name, "strain");
    assert_eq!(scene.measures().len(), MEASURES.len());
    let (eps, m) = solve(scene.as_mut());
    assert!((eps[9] - 0.02).abs() < 1e-15);
    let worst = (1..eps.len() - 1)
        .map(|k| ((m[k + 1][1] - m[k - 1][1]) / (eps[k + 1] - eps[k - 1]) / m[k][0] - 1.0).abs())
        .fold(0.0, f64::max);
    println!("top edge: dW/deps within {worst:.2e} of the stress");
    for k in 1..eps.len() - 1 {
        let dw = (m[k + 1][1] - m[k - 1][1]) / (eps[k + 1] - eps[k - 1]);
        let sigma = m[k][0];
        assert!(sigma > 0.0, "tension at step {k}: {sigma}");
        assert!(
            (dw / sigma - 1.0).abs() < 0.01,
            "step {k}: dW/deps {dw} vs stress {sigma} Pa"
        );
        let shares = m[k][2] + m[k][3] + m[k][4];
        assert!((shares - 1.0).abs() < 1e-12, "shares sum to {shares}");
        assert!((0.0..=1.0).contains(&m[k][5]));
    }
}

/// Pruning is exact for the box load too: with dangling ends kept, the
/// energy density at every step is the same within 1e-11 (measured 4.8e-15).
#[test]
fn pruning_is_exact_for_boxes() {
    let pruned = SceneSpec::from_toml(BOX).unwrap();
    let kept =
        SceneSpec::from_toml(&BOX.replace("n_el = 2", "n_el = 2\nprune_dangling = false")).unwrap();
    let (_, a) = solve(pruned.build().unwrap().as_mut());
    let (_, b) = solve(kept.build().unwrap().as_mut());
    let worst = (0..a.len())
        .map(|k| ((a[k][1] - b[k][1]) / a[k][1]).abs())
        .fold(0.0, f64::max);
    println!("pruned box: energy densities within {worst:.1e}");
    for k in 0..a.len() {
        assert!(
            ((a[k][1] - b[k][1]) / a[k][1]).abs() < 1e-11,
            "step {k}: {} vs {}",
            a[k][1],
            b[k][1]
        );
    }
}

/// A network that does not join the top edge to the bottom is refused with
/// the measured L / l_c; unknown keys and kinds are named.
#[test]
fn bad_boxes_are_refused() {
    let sparse = BOX.replace("concentration_mg_ml = 3.0", "concentration_mg_ml = 0.3");
    let e = SceneSpec::from_toml(&sparse)
        .unwrap()
        .build()
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("below the rigidity threshold") && e.contains("L / l_c"),
        "{e}"
    );
    let e = SceneSpec::from_toml(&BOX.replace("max = 0.02", "max = 0.02\nmin = 0.0"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `min`"), "{e}");
    let e = SceneSpec::from_toml(&BOX.replace("\"stretch\"", "\"squash\""))
        .unwrap_err()
        .to_string();
    assert!(e.contains("kind") && e.contains("squash"), "{e}");
}

/// The typed parameters survive the JSON a result file stores.
#[test]
fn scene_specs_round_trip_through_json() {
    for text in [
        BOX.to_string(),
        BOX.replace("kind = \"stretch\"\n", "").replace(
            "[strain]\nmax = 0.02\nstep = 0.002",
            "[cells]\naspect_ratio = 2.0\n[contraction]\nmax = 0.1\nstep = 0.05",
        ),
    ] {
        let spec = SceneSpec::from_toml(&text).unwrap();
        let json = serde_json::to_string(&spec).unwrap();
        assert!(
            json.contains(&format!("\"kind\":\"{}\"", spec.kind())),
            "{json}"
        );
        let back: SceneSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back, spec);
    }
}

/// The equibiaxial box (`loaded_edge = "all"`, every edge node `p` moved by
/// `eps p`): the mean in-plane stress from the reactions, `sum r.p / (2 W H
/// h_ref)`, is half the derivative of the energy density (`dU / d eps` is
/// the reactions' work) within 1 % (central differences over the 0.2 %
/// output steps, whose truncation the curve sets: measured 2.8e-3 at
/// worst); and the solved energy lies below the energy of the affine field
/// `u = eps p` (interior nodes too, rotations zero), which is admissible,
/// by the minimum principle, while the network relaxes non-affinely (more
/// than 1 % below it; measured 0.107 of it).
#[test]
fn equibiaxial_box_stress_and_the_affine_bound() {
    use fibernet_core::model::EnergyModel;
    use fibernet_core::scene::network_box::{BoxScene, Edge};
    let text = BOX.replace("[domain]", "loaded_edge = \"all\"\n[domain]");
    let spec = SceneSpec::from_toml(&text).unwrap();
    let mut scene = spec.build().unwrap();
    let (eps, m) = solve(scene.as_mut());
    let worst = (1..eps.len() - 1)
        .map(|k| {
            ((m[k + 1][1] - m[k - 1][1]) / (eps[k + 1] - eps[k - 1]) / (2.0 * m[k][0]) - 1.0).abs()
        })
        .fold(0.0, f64::max);
    println!("equibiaxial: dW/deps within {worst:.2e} of 2 sigma_m");
    for k in 1..eps.len() - 1 {
        let dw = (m[k + 1][1] - m[k - 1][1]) / (eps[k + 1] - eps[k - 1]);
        let sigma = m[k][0];
        assert!(sigma > 0.0, "expansion at step {k}: {sigma}");
        assert!(
            (dw / (2.0 * sigma) - 1.0).abs() < 0.01,
            "step {k}: dW/deps {dw} vs 2 sigma_m {} Pa",
            2.0 * sigma
        );
    }
    // The affine bound at the last step.
    let SceneSpec::Stretch(box_spec) = spec else {
        panic!("a stretch scene");
    };
    assert_eq!(box_spec.loaded_edge, Edge::All);
    let mut b = BoxScene::build(&box_spec).unwrap();
    assert!(b.bottom.is_empty() && !b.top.is_empty());
    let e_max = box_spec.strain.max;
    let nodes = b.model.frame.nodes.clone();
    let affine: Vec<f64> = b
        .model
        .dofs
        .free_dofs
        .iter()
        .map(|&d| match d % 3 {
            2 => 0.0,
            c => e_max * nodes[d as usize / 3][c as usize],
        })
        .collect();
    b.model.set_load_factor(1.0);
    let u_affine = b.model.energy(&affine);
    let (w, h, h_ref) = (40.0, 40.0, box_spec.network.h_ref_um);
    let u_solved = m.last().unwrap()[1] * w * h * h_ref;
    println!("solved / affine energy {:.3}", u_solved / u_affine);
    assert!(
        u_solved < 0.99 * u_affine,
        "solved {u_solved} pN um against the affine field's {u_affine}"
    );
    assert!(u_solved > 0.0);
}

/// An equibiaxial box whose fibers span only one pair of edges is refused:
/// in a strip 2 um high and 200 um wide every fiber that crosses it joins
/// bottom to top, and none crosses another inside it, so no path joins
/// left to right; the refusal names the rule. The same strip is a valid
/// uniaxial box (top edge loaded).
#[test]
fn an_equibiaxial_box_spanning_one_way_is_refused() {
    let strip = BOX
        .replace("width_um = 40.0", "width_um = 200.0")
        .replace("height_um = 40.0", "height_um = 2.0");
    let all = strip.replace("[domain]", "loaded_edge = \"all\"\n[domain]");
    let e = SceneSpec::from_toml(&all)
        .unwrap()
        .build()
        .err()
        .expect("refused");
    let msg = e.to_string();
    assert!(msg.contains("both pairs of opposite edges"), "{msg}");
    assert!(SceneSpec::from_toml(&strip).unwrap().build().is_ok());
}

/// A shear box without a `[strain]` table takes 30 output steps graded
/// geometrically from 0.1 % to 50 % (docs/scenes.md): the built scene's
/// load factors times the full strain.
#[test]
fn a_shear_box_without_strain_steps_is_graded_from_0_1_to_50_percent() {
    let spec = SceneSpec::from_toml(
        "kind = \"shear\"\n[domain]\nwidth_um = 100.0\nheight_um = 100.0\n\
         [network]\nconcentration_mg_ml = 3.0\nn_el = 2\n",
    )
    .unwrap();
    assert_eq!(spec.n_steps(), 30);
    let scene = spec.build().unwrap();
    let load = scene.load();
    assert_eq!((load.name, load.full), ("strain", 0.5));
    let strains: Vec<f64> = scene
        .load_factors()
        .unwrap()
        .iter()
        .map(|&f| load.at(f))
        .collect();
    assert_eq!(strains.len(), 30);
    assert!(
        (strains[0] - 0.001).abs() < 1e-15 && strains[29] == 0.5,
        "{strains:?}"
    );
    let ratio = (0.5f64 / 0.001).powf(1.0 / 29.0);
    for w in strains.windows(2) {
        assert!((w[1] / w[0] / ratio - 1.0).abs() < 1e-12, "{strains:?}");
    }
}

/// `loaded_edge = "right"` turns a box's load by 90 degrees: the left edge
/// (x = -W/2) is clamped, the right edge (x = W/2) moves, by `(0, gamma W)`
/// in shear and `(eps W, 0)` in a stretch, its rotations held; the nominal
/// stress from the right edge's reactions is the derivative of the energy
/// density (central differences over the 0.2 % output steps, 1 %; measured
/// 1.7e-4), as for the top edge.
#[test]
fn a_box_loaded_on_its_right_edge_is_held_on_its_left() {
    use fibernet_core::scene::network_box::{BoxLoad, BoxScene};
    for (kind, load, shear) in [
        ("shear", BoxLoad::Shear, true),
        ("stretch", BoxLoad::Stretch, false),
    ] {
        let want = |d: f64| if shear { (0.0, d) } else { (d, 0.0) };
        let text = BOX
            .replace(
                "kind = \"stretch\"",
                &format!("kind = \"{kind}\"\nloaded_edge = \"right\""),
            )
            .replace("width_um = 40.0", "width_um = 100.0")
            .replace("height_um = 40.0", "height_um = 100.0");
        let spec = SceneSpec::from_toml(&text).unwrap();
        let (SceneSpec::Shear(fibernet_core::scene::ShearSceneSpec(b)) | SceneSpec::Stretch(b)) =
            &spec
        else {
            unreachable!()
        };
        let scene = BoxScene::build_with(b, load).unwrap();
        let (w, nodes, p) = (
            100.0,
            &scene.model.frame.nodes,
            &scene.model.loads.prescribed,
        );
        assert!(!scene.bottom.is_empty() && !scene.top.is_empty());
        let (dx, dy) = want(0.02 * w);
        for &i in &scene.bottom {
            assert!(
                nodes[i as usize][0] <= -w / 2.0 + 1e-6,
                "{kind}: held node {i} at {:?}",
                nodes[i as usize]
            );
            for c in 0..3 {
                assert_eq!(
                    p.get(&(3 * i + c)),
                    Some(&0.0),
                    "{kind}: held node {i} dof {c}"
                );
            }
        }
        for &i in &scene.top {
            assert!(
                nodes[i as usize][0] >= w / 2.0 - 1e-6,
                "{kind}: moved node {i} at {:?}",
                nodes[i as usize]
            );
            assert_eq!(
                (p[&(3 * i)], p[&(3 * i + 1)], p[&(3 * i + 2)]),
                (dx, dy, 0.0),
                "{kind}: moved node {i}"
            );
        }
    }
    // The right-loaded shear box's stress is its energy's derivative.
    let text = BOX
        .replace(
            "kind = \"stretch\"",
            "kind = \"shear\"\nloaded_edge = \"right\"",
        )
        .replace("width_um = 40.0", "width_um = 100.0")
        .replace("height_um = 40.0", "height_um = 100.0");
    let mut scene = SceneSpec::from_toml(&text).unwrap().build().unwrap();
    let (gamma, m) = solve(scene.as_mut());
    let worst = (1..gamma.len() - 1)
        .map(|k| {
            let dw = (m[k + 1][1] - m[k - 1][1]) / (gamma[k + 1] - gamma[k - 1]);
            (m[k][0] - dw).abs() / m[k][0].abs()
        })
        .fold(0.0, f64::max);
    println!("right edge: dW/dgamma within {worst:.2e} of the stress");
    for k in 1..gamma.len() - 1 {
        let dw = (m[k + 1][1] - m[k - 1][1]) / (gamma[k + 1] - gamma[k - 1]);
        assert!(
            (m[k][0] - dw).abs() < 0.01 * m[k][0].abs(),
            "step {k}: stress {} Pa, dW/dgamma {dw} Pa",
            m[k][0]
        );
    }
}
