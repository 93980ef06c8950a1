//! Random networks and cell scenes: density, crosslink spacing, rigidity,
//! exact pruning, determinism, objectivity, export, and the physics of a
//! contracting elongated cell.

use crate::common;

use std::collections::HashMap;

use fibernet_core::frame::Frame;
use fibernet_core::geometry::Ellipse;
use fibernet_core::loads::Loads;
use fibernet_core::model::{EnergyModel, FieldModel, FrameModel};
use fibernet_core::network::{graph, mikado};
use fibernet_core::scene::CellScene;
use fibernet_core::scene::CellSceneSpec as SceneSpec;
use fibernet_core::solve::PathResult;
use fibernet_core::CoreError;

fn scene(extra: &str) -> SceneSpec {
    let text =
        common::ar4_scene_toml(0.25, 0.05).replace("seed = 7", &format!("seed = 7\n{extra}"));
    SceneSpec::from_toml(&text).unwrap()
}

fn total_energy(model: &mut FrameModel, res: &PathResult) -> f64 {
    let last = res.steps.last().unwrap();
    model
        .fields(&last.u, last.load_factor)
        .energy
        .iter()
        .map(|e| e.total())
        .sum()
}

/// In a 500 um box the clipped fiber length per area is the requested line
/// density within 2 %, and the mean crosslink spacing along fibers
/// (total length / (2 crossings)) is `pi / (2 rho)` within 5 %.
#[test]
fn density_and_crosslink_spacing() {
    let (w, l, rho) = (500.0, 10.0, 1.0);
    let fibers = mikado::generate(w, w, l, rho, 3);
    let length: f64 = fibers.iter().map(|f| f.length()).sum();
    let measured = length / (w * w);
    println!(
        "line density {measured:.4} (asked {rho}); {} fibers",
        fibers.len()
    );
    assert!((measured / rho - 1.0).abs() < 0.02, "density {measured}");
    let g = graph::build(&fibers, &[], w, w, l, 0.0);
    let spacing = length / (2.0 * g.crossings as f64);
    let expected = std::f64::consts::PI / (2.0 * rho);
    println!("crosslink spacing {spacing:.4} um (expected {expected:.4})");
    assert!((spacing / expected - 1.0).abs() < 0.05, "spacing {spacing}");
}

/// The generator's orientations are uniform (the network is isotropic).
/// For `n` directions uniform in `[0, pi)`, the circular moments
/// `Q_m = <exp(i m theta)>` for `m = 2, 4` have mean 0 and independent real
/// and imaginary parts of variance `1 / (2 n)`, so `2 n (|Q_2|^2 + |Q_4|^2)`
/// is chi-squared with 4 degrees of freedom: it exceeds 40 with probability
/// `e^-20 21 = 4e-8`. `Q_2` measures a preferred direction, `Q_4` a
/// preference for two perpendicular ones (which `Q_2` misses). At the
/// 400 000 fibers of a 2 mm box the bound is `|Q| < 0.007`: drawing
/// `theta = pi u^1.03` instead of `pi u` (`|Q_2| = 0.013`) fails it. The
/// square domain's symmetry (a quarter turn, a mirror) keeps the mean of
/// `Q_2` and `Im Q_4` at 0; dropping the fibers that miss the box biases
/// `Re Q_4` by `-(4 / 15 pi) (L / W) / (1 + 4 L / (pi W)) = -4e-4`, 0.4 of its
/// standard deviation, which raises the probability to 8e-8: no change of
/// the random stream flips this test.
#[test]
fn fiber_orientations_are_uniform() {
    let w = 2000.0;
    let fibers = mikado::generate(w, w, 10.0, 1.0, 5);
    let n = fibers.len() as f64;
    let mut q = [[0.0f64; 2]; 2];
    for f in &fibers {
        let theta = (f.p1[1] - f.p0[1]).atan2(f.p1[0] - f.p0[0]);
        for (k, m) in [2.0, 4.0].into_iter().enumerate() {
            q[k][0] += (m * theta).cos() / n;
            q[k][1] += (m * theta).sin() / n;
        }
    }
    let chi2 = 2.0 * n * q.iter().flatten().map(|x| x * x).sum::<f64>();
    println!(
        "{n} fibers: |Q2| {:.2e}, |Q4| {:.2e}, chi2(4) {chi2:.2}",
        q[0][0].hypot(q[0][1]),
        q[1][0].hypot(q[1][1])
    );
    assert!(n > 3.9e5, "{n} fibers");
    assert!(chi2 < 40.0, "chi2 {chi2} of the moments {q:?}");
}

/// The binned crossing search finds exactly the crossings of an all-pairs
/// search on a small network.
#[test]
fn binned_crossings_equal_all_pairs() {
    let (w, l) = (40.0, 10.0);
    let fibers = mikado::generate(w, w, l, 1.2, 9);
    let g = graph::build(&fibers, &[], w, w, l, 0.0);
    let mut all = 0;
    for i in 0..fibers.len() {
        for j in i + 1..fibers.len() {
            let (a, b) = (fibers[i], fibers[j]);
            if fibernet_core::geometry::segment_intersection(a.p0, a.p1, b.p0, b.p1).is_some() {
                all += 1;
            }
        }
    }
    assert_eq!(g.crossings, all);
}

/// Below rigidity (L / l_c = 2) nothing joins the cell to the edge: a clear
/// error. Well above (3 mg/ml, L / l_c = 7.1) the scene builds.
#[test]
fn rigidity_threshold() {
    let mut s = scene("");
    let l = s.network.fiber_length_um;
    s.network.concentration_mg_ml = None;
    s.network.line_density_per_um = Some(2.0 * std::f64::consts::PI / (2.0 * l));
    match CellScene::build(&s) {
        Err(CoreError::Invalid { field, rule }) => {
            assert_eq!(field, "network");
            assert!(
                rule.contains("below the rigidity threshold") && rule.contains("L / l_c = 2.00"),
                "{rule}"
            );
        }
        other => panic!("expected the rigidity error, got {:?}", other.map(|_| ())),
    }
    let ok = CellScene::build(&scene("")).unwrap();
    assert!((ok.network.stats.length_over_spacing - 7.1).abs() < 0.05);
    assert!(!ok.fixed_nodes.is_empty() && !ok.cell_nodes.is_empty());
}

/// Pruning dangling ends changes nothing: the total energy agrees with the
/// unpruned network's to 1e-11 relative (measured 2.3e-15), the
/// displacements of every kept node to 1e-9 of the largest (the solver's
/// tolerance).
#[test]
fn pruning_is_exact() {
    let mut pruned = CellScene::build(&scene("")).unwrap();
    let mut full = CellScene::build(&scene("prune_dangling = false")).unwrap();
    assert!(pruned.network.prune.dangling_segments_removed > 0);
    assert!(full.model.frame.n_elements() > pruned.model.frame.n_elements());
    let rp = common::newton_path(&mut pruned.model, 5);
    let rf = common::newton_path(&mut full.model, 5);
    let (ep, ef) = (
        total_energy(&mut pruned.model, &rp),
        total_energy(&mut full.model, &rf),
    );
    println!("pruned: energy {:.1e} apart", ((ep - ef) / ep).abs());
    assert!(((ep - ef) / ep).abs() < 1e-11, "energy {ep} vs {ef}");
    let dp = pruned
        .model
        .fields(&rp.steps.last().unwrap().u, 1.0)
        .displacement;
    let df = full
        .model
        .fields(&rf.steps.last().unwrap().u, 1.0)
        .displacement;
    let key = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let index: HashMap<_, _> = full
        .model
        .frame
        .nodes
        .iter()
        .enumerate()
        .map(|(i, &p)| (key(p), i))
        .collect();
    let umax = dp.iter().map(|d| d[0].hypot(d[1])).fold(0.0, f64::max);
    for (i, &p) in pruned.model.frame.nodes.iter().enumerate() {
        let j = index[&key(p)];
        for k in 0..2 {
            assert!(
                (dp[i][k] - df[j][k]).abs() <= 1e-9 * umax,
                "node {i}: {:?} vs {:?}",
                dp[i],
                df[j]
            );
        }
    }
}

/// The same seed gives bit-identical networks and energies; another seed differs.
#[test]
fn determinism() {
    let a = CellScene::build(&scene("")).unwrap();
    let b = CellScene::build(&scene("")).unwrap();
    let mut other = scene("");
    other.network.seed = 8;
    let c = CellScene::build(&other).unwrap();
    let bits = |s: &CellScene| {
        s.model
            .frame
            .nodes
            .iter()
            .flat_map(|p| [p[0].to_bits(), p[1].to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.model.frame.elements, b.model.frame.elements);
    assert_ne!(bits(&a), bits(&c));
    let (mut ma, mut mb) = (a.model, b.model);
    let (ra, rb) = (
        common::newton_path(&mut ma, 5),
        common::newton_path(&mut mb, 5),
    );
    assert_eq!(
        total_energy(&mut ma, &ra).to_bits(),
        total_energy(&mut mb, &rb).to_bits()
    );
}

/// Objectivity: the same network and cell rotated by 30 degrees give the
/// same energies at every step (1e-13 relative) and the rotated
/// displacements (1e-10 of the largest translation; measured 4e-12).
#[test]
fn objectivity_under_rotation() {
    let mut s = CellScene::build(&scene("")).unwrap();
    let (sn, cs) = 30f64.to_radians().sin_cos();
    let rot = |p: [f64; 2]| [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1]];
    let frame = &s.model.frame;
    let rotated = Frame {
        nodes: frame.nodes.iter().map(|&p| rot(p)).collect(),
        ..frame.clone()
    };
    let mut loads = Loads::default();
    for (&dof, &v) in &s.model.loads.prescribed {
        loads.prescribed.insert(dof, v);
    }
    // Rotate the prescribed displacement vectors node by node.
    for node in 0..frame.n_nodes() as u32 {
        let (dx, dy) = (3 * node, 3 * node + 1);
        if let (Some(&ux), Some(&uy)) = (
            s.model.loads.prescribed.get(&dx),
            s.model.loads.prescribed.get(&dy),
        ) {
            let r = rot([ux, uy]);
            loads.prescribed.insert(dx, r[0]);
            loads.prescribed.insert(dy, r[1]);
        }
    }
    let mut m2 = FrameModel::new(rotated, loads).unwrap();
    let r1 = common::newton_path(&mut s.model, 5);
    let r2 = common::newton_path(&mut m2, 5);
    assert_eq!(r1.steps.len(), r2.steps.len());
    let (mut worst_e, mut worst_u) = (0.0f64, 0.0f64);
    for (a, b) in r1.steps.iter().zip(&r2.steps) {
        // Energies at every step: an objective model gives the rotated
        // scene the same energy, to round-off of the rotated coordinates
        // (measured 2e-15).
        let (e1, e2) = (a.energy, b.energy);
        worst_e = worst_e.max(((e1 - e2) / e1).abs());
        // Displacements: the rotated scene's translations are the
        // original's turned by 30 degrees, its rotations the same. Both
        // paths stop at a relative residual of 1e-9; the bound is that
        // tolerance's order, so it holds even if round-off sends the two
        // Newton paths through different iterations (measured 4e-12: they
        // take the same ones).
        let u1 = s.model.state(&a.u, a.load_factor).displacement;
        let u2 = m2.state(&b.u, b.load_factor).displacement;
        let scale = u1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for n in 0..u1.len() / 3 {
            let t = rot([u1[3 * n], u1[3 * n + 1]]);
            let d = (t[0] - u2[3 * n])
                .abs()
                .max((t[1] - u2[3 * n + 1]).abs())
                .max((u1[3 * n + 2] - u2[3 * n + 2]).abs());
            worst_u = worst_u.max(d / scale);
        }
    }
    eprintln!("objectivity: energy {worst_e:.2e}, displacement {worst_u:.2e} of the largest");
    assert!(worst_e < 1e-13, "energies differ by {worst_e:.2e}");
    assert!(
        worst_u < 1e-10,
        "displacements differ by {worst_u:.2e} of the largest"
    );
    let (e1, e2) = (total_energy(&mut s.model, &r1), total_energy(&mut m2, &r2));
    assert!(((e1 - e2) / e1).abs() < 1e-13, "{e1} vs {e2}");
}

/// The exported network at 15 % contraction, solved as a plain network
/// problem, has the energies of the scene at that step (1e-8 relative).
#[test]
fn export_reproduces_the_scene() {
    let mut s = CellScene::build(&scene("")).unwrap();
    let res = common::newton_path(&mut s.model, 5);
    let step = &res.steps[2];
    assert!((s.contraction(step.load_factor) - 0.15).abs() < 1e-12);
    let f_scene = s.model.fields(&step.u, step.load_factor);
    let spec = s.to_network_spec(0.15);
    assert_eq!(spec.steps, 3);
    let json = serde_json::to_string(&spec).unwrap();
    let back = fibernet_core::params::NetworkSpec::from_json(&json).unwrap();
    let mut m = back.to_model().unwrap();
    let r = common::newton_path(&mut m, back.steps);
    let f_net = m.fields(&r.steps.last().unwrap().u, 1.0);
    for k in 0..3 {
        let a: f64 = f_scene
            .energy
            .iter()
            .map(|e| [e.stretch, e.bend, e.shear][k])
            .sum();
        let b: f64 = f_net
            .energy
            .iter()
            .map(|e| [e.stretch, e.bend, e.shear][k])
            .sum();
        assert!(((a - b) / a).abs() < 1e-8, "energy part {k}: {a} vs {b}");
    }
}

/// Around a contracting AR 4 cell the strain energy within 5 um of the poles
/// exceeds that within 5 um of the flanks at 25 % contraction (the poles move
/// four times farther), and the total energy grows with every step.
#[test]
fn poles_carry_more_energy_than_flanks() {
    let mut s = CellScene::build(&scene("")).unwrap();
    let res = common::newton_path(&mut s.model, 5);
    let last = res.steps.last().unwrap();
    let f = s.model.fields(&last.u, 1.0);
    let cell: Ellipse = s.cells[0];
    let near = |m: [f64; 2], q: [f64; 2]| (m[0] - q[0]).hypot(m[1] - q[1]) < 5.0;
    let (mut poles, mut flanks) = (0.0, 0.0);
    for (e, &[i, j]) in s.model.frame.elements.iter().enumerate() {
        let (a, b) = (
            s.model.frame.nodes[i as usize],
            s.model.frame.nodes[j as usize],
        );
        let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        let en = f.energy[e].total();
        if near(m, [cell.a, 0.0]) || near(m, [-cell.a, 0.0]) {
            poles += en;
        }
        if near(m, [0.0, cell.b]) || near(m, [0.0, -cell.b]) {
            flanks += en;
        }
    }
    println!("energy within 5 um: poles {poles:.4e}, flanks {flanks:.4e} pN um");
    assert!(poles > flanks, "poles {poles} vs flanks {flanks}");
    let energies: Vec<f64> = res
        .steps
        .iter()
        .map(|st| {
            s.model
                .fields(&st.u, st.load_factor)
                .energy
                .iter()
                .map(|e| e.total())
                .sum()
        })
        .collect();
    for w in energies.windows(2) {
        assert!(w[1] > w[0], "{energies:?}");
    }
}

/// Bad scene input is refused naming the field and the rule.
#[test]
fn scene_validation() {
    let cases: [(&str, &str, &str); 11] = [
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 0.5",
            "cells.aspect_ratio: must be >= 1, got 0.5",
        ),
        (
            "max = 0.25",
            "max = 1.0",
            "contraction.max: must lie in (0, 1), got 1",
        ),
        (
            "step = 0.05",
            "step = 0.03",
            "contraction.step: must divide",
        ),
        (
            "width_um = 60.0",
            "width_um = 30.0",
            "does not fit in the domain",
        ),
        (
            "seed = 7",
            "seed = 7\nn_el = 1",
            "network.n_el: must be >= 2",
        ),
        (
            "seed = 7",
            "seed = 7\nline_density_per_um = 1.0",
            "not both",
        ),
        ("seed = 7", "seed = 7\ncolour = 3", "unknown field `colour`"),
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 4.0\ncount = 2",
            "cells.separation_um: is needed for count = 2",
        ),
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 4.0\n[solver.newton]\nflip_floor = -1.0",
            "solver.newton.flip_floor: must be a finite number >= 0, got -1",
        ),
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 4.0\n[solver.newton.relax]\nshare = 1.5",
            "solver.newton.relax.share: must be in (0, 1], got 1.5",
        ),
        (
            "aspect_ratio = 4.0",
            "aspect_ratio = 4.0\n[solver.newton.relax]\nmax_seeds = 0",
            "solver.newton.relax.max_seeds: must be >= 1, got 0",
        ),
    ];
    let base = common::ar4_scene_toml(0.25, 0.05);
    for (from, to, expected) in cases {
        let text = base.replace(from, to);
        let err = SceneSpec::from_toml(&text).and_then(|s| s.validate().map(|_| s));
        let msg = err.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(
            msg.contains(expected),
            "{to}: expected `{expected}`, got `{msg}`"
        );
    }
}

/// The size estimate made before building (expected fibers, crossings and
/// segments of a Mikado network) is within 5 % of the elements the built
/// scene had before pruning, for three domains and two concentrations
/// (measured -2.5 %, +0.3 % and +0.4 %: the estimate is an expectation,
/// each network one seeded draw, the same on every machine); a
/// scene far above the memory limit is refused before it is built, naming
/// its size.
#[test]
fn size_estimate_before_building() {
    use fibernet_core::scene::KindSpec;
    for (w, c) in [(60.0, 3.0), (100.0, 3.0), (100.0, 5.0)] {
        let text = format!(
            "[domain]\nwidth_um = {w}\nheight_um = {w}\n[network]\nconcentration_mg_ml = {c}\nseed = 3\n[cells]\naspect_ratio = 2.0\n"
        );
        let spec = SceneSpec::from_toml(&text).unwrap();
        let est = spec.estimate().unwrap();
        let s = CellScene::build(&spec).unwrap();
        let before = (s.model.frame.n_elements() + s.network.prune.elements_removed) as f64;
        println!(
            "{w} um, {c} mg/ml: estimate / built {:.4}",
            est.elements / before
        );
        assert!(
            (est.elements / before - 1.0).abs() < 0.05,
            "{w} um, {c} mg/ml: estimate {} vs {before} elements",
            est.elements
        );
    }
    let thin = fibernet_core::scene::SceneSpec::from_toml(
        "[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\n[material]\nradius_um = 0.02\n[cells]\naspect_ratio = 1.0\n",
    )
    .unwrap();
    let e = thin.check_size(8.0).unwrap_err().to_string();
    assert!(
        e.contains("above the limit of 8 GB") && e.contains("--max-memory-gb"),
        "{e}"
    );
    thin.check_size(1e4).unwrap();
}

/// The adaptive rule (`element_length_um = h`): a segment of length `L` gets
/// one element where `L <= pi r` (it cannot buckle below a strain of 1),
/// else `ceil(L / h)` clamped to `[2, n_el]`; the elements of a segment are
/// equal and end at its ends (lengths summed within 1e-13 of the segment's;
/// measured 3.1e-16). Checked segment by segment on a Mikado network.
#[test]
fn adaptive_elements_follow_the_length_rule() {
    let (w, l) = (60.0, 10.0);
    let fibers = mikado::generate(w, w, l, 1.1, 4);
    let g = graph::build(&fibers, &[], w, w, l, 0.0);
    let mut spec = scene("").network;
    spec.n_el = 4;
    spec.element_length_um = Some(0.5);
    let r = 0.125;
    let d = fibernet_core::network::discretize(
        &g,
        &|_, len| spec.elements_per_segment(len, r),
        fibernet_core::params::scene::Crosslink::Welded,
    );
    let mut count = vec![0usize; g.segments.len()];
    let mut length = vec![0.0f64; g.segments.len()];
    for (e, &[i, j]) in d.elements.iter().enumerate() {
        let s = d.segment[e] as usize;
        count[s] += 1;
        let (a, b) = (d.nodes[i as usize], d.nodes[j as usize]);
        length[s] += ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    }
    let (mut ones, mut total) = (0, 0);
    let mut worst = 0.0f64;
    for (s, &([a, b], _)) in g.segments.iter().enumerate() {
        let (pa, pb) = (g.nodes[a as usize], g.nodes[b as usize]);
        let len = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
        let want = if len <= std::f64::consts::PI * r {
            1
        } else {
            ((len / 0.5).ceil() as usize).clamp(2, 4)
        };
        assert_eq!(count[s], want, "segment {s} of length {len}");
        worst = worst.max((length[s] - len).abs() / len.max(1.0));
        assert!(
            (length[s] - len).abs() < 1e-13 * len.max(1.0),
            "segment {s}"
        );
        ones += usize::from(want == 1);
        total += want;
    }
    println!(
        "{} segments: {ones} with one element, {total} elements (uniform n_el 4: {}); lengths within {worst:.1e}",
        g.segments.len(),
        4 * g.segments.len()
    );
    assert!(ones > 0 && total < 4 * g.segments.len());
}

/// Element convergence at 25 % contraction: the total strain energy with
/// `n_el` = 4, 8, 16, 32 falls monotonically (a coarser beam is stiffer
/// under prescribed motion) at an observed order `log2(d_k / d_k+1)` of
/// successive differences near 2 (measured 1.81 and 2.01: the corotational
/// beam's second order); the Richardson limit from the last three gives
/// each its error. Adaptive elements (h = 0.5 um, at most 4) have fewer
/// DOFs than uniform `n_el = 4` and an error no larger than 1.5 times its.
#[test]
fn elements_converge_at_second_order_and_adaptive_ones_keep_the_energy() {
    let energy_and_dofs = |extra: &str| {
        let mut s = CellScene::build(&scene(extra)).unwrap();
        let res = common::newton_path(&mut s.model, 5);
        (total_energy(&mut s.model, &res), s.model.n_free())
    };
    let runs: Vec<(f64, usize)> = [4, 8, 16, 32]
        .iter()
        .map(|n| energy_and_dofs(&format!("n_el = {n}")))
        .collect();
    let e: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let d: Vec<f64> = e.windows(2).map(|w| w[0] - w[1]).collect();
    assert!(d.iter().all(|&x| x > 0.0), "energies {e:?} not falling");
    let p: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("energies n_el 4-32 {e:?}; observed orders {p:?}");
    assert!(
        (1.5..=2.5).contains(&p[0]) && (1.6..=2.4).contains(&p[1]),
        "orders {p:?}"
    );
    let limit = e[3] - d[2] / (2f64.powf(p[1]) - 1.0);
    let err = |x: f64| ((x - limit) / limit).abs();
    let (e4, d4) = runs[0];
    let (ea, da) = energy_and_dofs("n_el = 4\nelement_length_um = 0.5");
    println!(
        "limit {limit:.6e}: n_el 4 {:.2e} ({d4} DOFs), adaptive {:.2e} ({da} DOFs)",
        err(e4),
        err(ea)
    );
    assert!(da < d4, "{da} >= {d4}");
    assert!(
        err(ea) <= 1.5 * err(e4),
        "adaptive {} against n_el 4 {}",
        err(ea),
        err(e4)
    );
}
