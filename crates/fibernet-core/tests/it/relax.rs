//! Nonlinear elimination (solve/relax.rs): the restricted model is the
//! whole energy as a function of the chosen unknowns, and a local solve
//! leaves the whole model's residual zero on them.

use crate::common;

use fibernet_core::loads::{Loads, THETA, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::solve::relax::{grow, relax, seeds, Graph};
use fibernet_core::solve::{LevelStats, NewtonOptions};

/// A random frame with a tie (a pinned crosslink's shared translation), a
/// prescribed rotation and nodal forces, at load factor 0.7.
fn model() -> FrameModel {
    let sec = common::material(0.2, Default::default()).section();
    let (frame, mut loads): (_, Loads) = common::random_frame(6, 5, 2.0, sec, 11);
    // Top row pulled up and sideways; one node's rotation prescribed; two
    // nodes tied in both translations; forces on a free node.
    for i in 0..6 {
        loads.prescribe(24 + i, UY, 0.4);
        loads.prescribe(24 + i, UX, 0.1 * i as f64);
    }
    loads.prescribe(14, THETA, 0.05);
    loads.tie(15, UX, 16).tie(15, UY, 16);
    loads.force(9, UX, 3.0).force(9, THETA, 0.5);
    let mut m = FrameModel::new(frame, loads).unwrap();
    m.set_load_factor(0.7);
    m
}

fn state(m: &FrameModel, seed: u64) -> Vec<f64> {
    let mut rng = common::Rng(seed);
    (0..m.n_free()).map(|_| 0.05 * (rng.next() - 0.5)).collect()
}

/// Energy differences, gradient and Hessian of the restriction equal the
/// whole model's on the chosen unknowns (1e-12 relative), with ties,
/// prescribed DOFs and forces among them.
#[test]
fn restriction_is_the_whole_energy_on_its_unknowns() {
    let mut m = model();
    let u = state(&m, 3);
    let n = m.n_free();
    let mut g = vec![0.0; n];
    m.gradient(&u, &mut g);
    let graph = Graph::new(m.pattern());
    let mut inside = vec![false; n];
    // Seeds: a DOF of the tied master and one of the loaded node, grown once.
    let master = m.dofs.free_of[3 * 16];
    let loaded = m.dofs.free_of[3 * 9 + 2];
    let count = grow(&graph, &[master, loaded], 1, n, &mut inside);
    assert!(count > 6 && count < n, "{count} of {n}");
    let mut r = m.restrict(&u, &inside).expect("a frame restricts");
    assert_eq!(r.free.len(), count);
    assert!(r.free.iter().all(|&f| inside[f as usize]));
    let local: Vec<f64> = r.free.iter().map(|&f| u[f as usize]).collect();
    let mut gl = vec![0.0; local.len()];
    let mut hl = vec![0.0; r.model.pattern().nnz()];
    r.model.hessian(&local, &mut gl, &mut hl);
    let gmax = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (k, &f) in r.free.iter().enumerate() {
        assert!(
            (gl[k] - g[f as usize]).abs() <= 1e-12 * gmax,
            "gradient of unknown {f}: {} vs {}",
            gl[k],
            g[f as usize]
        );
    }
    // Energy differences along a perturbation of the unknowns.
    let mut rng = common::Rng(5);
    let d: Vec<f64> = local.iter().map(|_| 0.01 * (rng.next() - 0.5)).collect();
    let moved: Vec<f64> = local.iter().zip(&d).map(|(a, b)| a + b).collect();
    let mut whole = u.clone();
    for (&f, &v) in r.free.iter().zip(&moved) {
        whole[f as usize] = v;
    }
    let dw = m.energy(&whole) - m.energy(&u);
    let dl = r.model.energy(&moved) - r.model.energy(&local);
    assert!(dw.abs() > 1e-6, "the perturbation must change the energy");
    assert!(
        (dw - dl).abs() <= 1e-10 * m.energy(&u).abs(),
        "{dw} vs {dl}"
    );
    // Hessian: K_local d equals the whole K d on the unknowns.
    let mut h = vec![0.0; m.pattern().nnz()];
    m.hessian(&u, &mut g, &mut h);
    let mut dfull = vec![0.0; n];
    for (&f, &v) in r.free.iter().zip(&d) {
        dfull[f as usize] = v;
    }
    let mut kd = vec![0.0; n];
    m.pattern().sym_mul(&h, &dfull, &mut kd);
    let mut kdl = vec![0.0; local.len()];
    r.model.pattern().sym_mul(&hl, &d, &mut kdl);
    let kmax = kd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (k, &f) in r.free.iter().enumerate() {
        assert!(
            (kdl[k] - kd[f as usize]).abs() <= 1e-12 * kmax,
            "K d at {f}: {} vs {}",
            kdl[k],
            kd[f as usize]
        );
    }
}

/// A local solve lowers the whole energy, by the drop it reports (1e-12 of
/// the energy; measured 0: the restricted energy is the whole one up to a
/// constant), and leaves the whole residual at round-off on its unknowns;
/// outside them nothing moves.
#[test]
fn local_solve_zeroes_the_residual_on_its_unknowns() {
    let mut m = model();
    let mut u = state(&m, 9);
    let n = m.n_free();
    let mut g = vec![0.0; n];
    let ev = m.gradient(&u, &mut g);
    let e0 = ev.energy;
    let seeds = seeds(&g, 0.5, 20).expect("a random state's residual has a largest part");
    let graph = Graph::new(m.pattern());
    let mut inside = vec![false; n];
    grow(&graph, &seeds, 2, n, &mut inside);
    let before = u.clone();
    let mut stats = LevelStats::default();
    let done = relax(
        &m,
        &mut u,
        &inside,
        &NewtonOptions::default(),
        30,
        &mut stats,
    )
    .expect("the energy falls");
    assert!(done.energy_drop > 0.0 && done.iterations > 0);
    assert_eq!(stats.counts.local_solves, 1);
    let ev = m.gradient(&u, &mut g);
    assert!(ev.energy < e0);
    println!(
        "energy drop {:.1e} of e0 off",
        ((e0 - ev.energy) - done.energy_drop).abs() / e0.abs()
    );
    assert!(((e0 - ev.energy) - done.energy_drop).abs() <= 1e-12 * e0.abs());
    for i in 0..n {
        if inside[i] {
            assert!(
                g[i].abs() <= 1e-8 * ev.force_scale,
                "residual {} at unknown {i}",
                g[i]
            );
        } else {
            assert_eq!(u[i], before[i], "unknown {i} outside moved");
        }
    }
}
