//! A random network box embedded in a far field of its own `G0`, sheared at
//! small strain, looks from outside like a uniform continuum of that
//! modulus.
//!
//! The same network (3 mg/ml, 10 um fibers, a 100 um box, `n_el = 2`, four
//! seeds) is sheared alone (`kind = "shear"`, 0.05 %) for its `G0`, and
//! embedded in a far field whose outer edge (20 box widths) carries the
//! affine simple shear `u = (gamma y, 0)`, `gamma = 0.05 %`. A uniform
//! continuum takes that affine field everywhere (and the linear triangles
//! reproduce it exactly), so the sheet's deviation from it near the network
//! measures how far the network is from a continuum of the sheet's modulus.
//! Its RMS over the sheet nodes between 1.25 and 2.5 half widths from the
//! centre (square rings), for sheet moduli `G0 e^-s`, `G0`, `G0 e^s` with
//! `s` the seeds' relative spread of `G0`, squared, is fitted by a parabola
//! in `ln mu`; its vertex is the network's modulus as the far field sees
//! it, which must lie within 60 % of the box's `G0` for each seed and
//! within 25 % on average.

use super::far_field::{attach, FarFieldSpec};
use super::random_network::{elements, tie_translations};
use super::SceneSpec;
use crate::frame::Frame;
use crate::loads::{Loads, UX, UY};
use crate::model::{FieldModel, FrameModel};
use crate::network::graph::NodeKind;
use crate::network::prune::{self, Restraint};
use crate::solve::{solve_path, Newton, NewtonOptions, StepOptions};

const GAMMA: f64 = 5e-4;

fn shear_toml(seed: u64) -> String {
    format!(
        r#"
kind = "shear"
name = "shear"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 3.0
seed = {seed}
n_el = 2
[strain]
max = {GAMMA}
step = {GAMMA}
"#
    )
}

/// Solve `model` to full load in one Newton step: its free displacements.
fn solve(model: &mut dyn FieldModel) -> Vec<f64> {
    let u0 = vec![0.0; model.n_free()];
    let res = solve_path(
        model,
        1,
        &u0,
        &mut Newton::new(NewtonOptions::default()),
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    assert!(res.failure.is_none(), "{:?}", res.failure);
    res.steps.into_iter().next().expect("one step").u
}

/// The box's small-strain shear modulus, Pa.
fn g0(seed: u64) -> f64 {
    let spec = SceneSpec::from_toml(&shear_toml(seed)).unwrap();
    let mut scene = spec.build().unwrap();
    let u = solve(scene.model());
    let state = scene.model().state(&u, 1.0);
    scene.measure(&state)[0] / GAMMA
}

/// The RMS deviation of the sheet from the affine shear near the network
/// of `seed` embedded in a sheet of modulus `mu_pa`, over `gamma a`.
fn deviation(seed: u64, mu_pa: f64) -> f64 {
    let SceneSpec::Shear(s) = SceneSpec::from_toml(&shear_toml(seed)).unwrap() else {
        unreachable!()
    };
    let spec = &s.0;
    let net = &spec.network;
    let radius = spec.material.radius_um;
    let (mut g, _) = crate::network::generate(&spec.domain, net, radius, &[]);
    // Every edge node is shared with the sheet: kept clusters touch it.
    for k in g.kind.iter_mut() {
        if *k == NodeKind::Boundary {
            *k = NodeKind::Cell(0);
        }
    }
    prune::prune(
        &mut g,
        net.prune_dangling,
        Restraint::PositionAndRotation,
        net.n_el,
    );
    let d = elements(&g, net, radius, None);
    let edge: Vec<u32> = (0..d.kind.len() as u32)
        .filter(|&i| d.kind[i as usize] == NodeKind::Cell(0))
        .collect();
    let mut loads = Loads::default();
    tie_translations(&mut loads, &d.ties);
    let ff: FarFieldSpec = toml::from_str(&format!("mu_pa = {mu_pa}")).unwrap();
    let a = spec.domain.width_um / 2.0;
    let mut nodes = d.nodes;
    let (sheet, built) = attach(&ff, net.h_ref_um, &mut nodes, &edge, [a, a], &mut loads).unwrap();
    for &n in &built.outer_nodes {
        let y = nodes[n as usize][1];
        loads.prescribe(n, UX, GAMMA * y).prescribe(n, UY, 0.0);
    }
    let frame = Frame::uniform(nodes.clone(), d.elements, spec.material.section());
    let mut model = FrameModel::with_sheet(frame, loads, sheet).unwrap();
    let free = solve(&mut model);
    let u = model.state(&free, 1.0).displacement;
    let (mut sum, mut count) = (0.0, 0usize);
    for (i, p) in nodes.iter().enumerate().skip(built.network_nodes) {
        let r = p[0].abs().max(p[1].abs());
        if !(1.25 * a..=2.5 * a).contains(&r) {
            continue;
        }
        let (dx, dy) = (u[3 * i] - GAMMA * p[1], u[3 * i + 1]);
        sum += dx * dx + dy * dy;
        count += 1;
    }
    assert!(count > 30, "{count} sheet nodes in the probe rings");
    (sum / count as f64).sqrt() / (GAMMA * a)
}

/// The modulus that a far field sees in the embedded network of `seed`:
/// the vertex of the parabola in `ln mu` through the squared deviations at
/// `g0 e^-s`, `g0`, `g0 e^s` (the deviation of an inclusion goes as
/// `(G - mu) / (G + mu)`, symmetric in `ln(mu / G)`, so the vertex is not
/// biased by the spacing), Pa, and the three deviations.
fn seen_modulus(seed: u64, g0: f64, s: f64) -> (f64, [f64; 3]) {
    let mu = [-s, 0.0, s].map(|x| g0 * x.exp());
    let d = mu.map(|m| deviation(seed, m));
    let y = d.map(|x| x * x);
    let curvature = (y[0] - 2.0 * y[1] + y[2]) / (s * s);
    assert!(
        curvature > 0.0,
        "seed {seed}: deviation {d:?} at mu {mu:?} Pa has no minimum"
    );
    let ln_vertex = -(y[2] - y[0]) / (2.0 * s) / curvature;
    (g0 * ln_vertex.exp(), d)
}

/// Per seed within 60 % of its box's `G0` (measured at most 35 %, inside
/// the seeds' 42 % spread of `G0`, the issue's criterion; a fixed bound, so
/// that another random stream does not fail it by one seed), and over the
/// seeds within 25 % on average (measured 12 %: the box's free side edges
/// soften it, the bias the far field's `mu = G0` carries). A sheet twice as
/// thick, a wrong coupling, moves the average to about -44 %.
#[test]
fn an_embedded_network_looks_like_a_continuum_of_its_own_g0() {
    let g: Vec<f64> = (1..=4).map(g0).collect();
    let mean = g.iter().sum::<f64>() / 4.0;
    let spread = (g.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0).sqrt() / mean;
    assert!(spread > 0.05, "G0 of seeds 1-4: {g:?} Pa, spread {spread}");
    let mut cs = Vec::new();
    for (seed, &g0) in (1..=4).zip(&g) {
        let (seen, d) = seen_modulus(seed, g0, spread);
        let c = seen / g0 - 1.0;
        eprintln!(
            "seed {seed}: box G0 {g0:.1} Pa, the far field sees {seen:.1} Pa ({c:+.3}); \
             deviations {d:.4?} at G0 e^(-+{spread:.3})"
        );
        cs.push((seed, c, seen, g0, d));
    }
    for &(seed, c, seen, g0, d) in &cs {
        assert!(
            c.abs() <= 0.6,
            "seed {seed}: the embedded network acts as {seen:.1} Pa, {c:+.3} of its box G0 {g0:.1} Pa, \
             beyond 60 % (the seeds' spread is {spread:.3}); deviations {d:?}"
        );
    }
    let cs: Vec<f64> = cs.iter().map(|x| x.1).collect();
    let mean_c = cs.iter().sum::<f64>() / cs.len() as f64;
    assert!(
        mean_c.abs() <= 0.25,
        "the far field sees {mean_c:+.3} of G0 on average: {cs:?}"
    );
}
