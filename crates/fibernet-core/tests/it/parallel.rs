//! The speed work changes no number: element kernels on several threads,
//! the reuse of an unchanged state's kernels, and the counts of
//! evaluations (`fibernet_core::parallel`, `FrameModel::evaluate`). The
//! path on two threads against one also runs the reuse on both sides, so
//! the reuse is held against fresh models separately.
//!
//! Every comparison here is to the bit (`f64::to_bits`): the sums run in
//! element order whatever the threads, so any difference is a defect, not
//! round-off.

use fibernet_core::model::{EnergyModel, Evaluations, FrameModel};
use fibernet_core::parallel::{with_threads, MIN_ELEMENTS};
use fibernet_core::scene::{CellScene, CellSceneSpec, Scene};

use crate::common::{material, random_frame, Rng};

/// A 100 x 100 random frame (about 25 000 elements: its kernels split into
/// up to 6 parts of at least `MIN_ELEMENTS`), its top row moved by 0.3 um at
/// full load.
fn big_model() -> FrameModel {
    let sec = material(0.125, fibernet_core::params::BeamTheory::Timoshenko).section();
    let (frame, mut loads) = random_frame(100, 100, 1.0, sec, 11);
    for i in 0..100u32 {
        loads.prescribe(99 * 100 + i, 0, 0.3);
    }
    let m = FrameModel::new(frame, loads).unwrap();
    assert!(
        m.frame.n_elements() >= 6 * MIN_ELEMENTS,
        "{} elements",
        m.frame.n_elements()
    );
    m
}

/// A random state of `n` free unknowns, about 0.05 um (rad) each.
fn state(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    (0..n).map(|_| 0.1 * (rng.next() - 0.5)).collect()
}

/// Energy, gradient and tangent values of `m` at `u` and load factor `lambda`.
fn evaluate(m: &mut FrameModel, u: &[f64], lambda: f64) -> (f64, Vec<f64>, Vec<f64>) {
    m.set_load_factor(lambda);
    let n = m.n_free();
    let (mut g, mut h) = (vec![0.0; n], vec![0.0; m.pattern().row_idx.len()]);
    let e = m.energy(u);
    let ev = m.hessian(u, &mut g, &mut h);
    assert_eq!(
        e.to_bits(),
        ev.energy.to_bits(),
        "energy alone and with the tangent"
    );
    (ev.energy, g, h)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn threads_do_not_change_an_evaluation() {
    let n = big_model().n_free();
    let u = state(n, 3);
    let (e1, g1, h1) = with_threads(1, || evaluate(&mut big_model(), &u, 0.6));
    // A fresh model on each count: the kernels run on that many threads.
    for t in [2, 3, 6] {
        let (e, g, h) = with_threads(t, || evaluate(&mut big_model(), &u, 0.6));
        assert_eq!(e.to_bits(), e1.to_bits(), "energy on {t} threads");
        assert_eq!(bits(&g), bits(&g1), "gradient on {t} threads");
        assert_eq!(bits(&h), bits(&h1), "tangent on {t} threads");
    }
    // The comparison can fail: another state gives other bits.
    let (e2, g2, _) = evaluate(&mut big_model(), &state(n, 4), 0.6);
    assert_ne!(e2.to_bits(), e1.to_bits());
    assert_ne!(bits(&g2), bits(&g1));
}

/// Energy, gradient and tangent values of a fresh model at `u`, `lambda`
/// (nothing to reuse), through the tangent alone.
fn fresh(u: &[f64], lambda: f64) -> (u64, Vec<u64>, Vec<u64>) {
    let mut m = big_model();
    m.set_load_factor(lambda);
    let (mut g, mut h) = (vec![0.0; m.n_free()], vec![0.0; m.pattern().row_idx.len()]);
    let ev = m.hessian(u, &mut g, &mut h);
    (ev.energy.to_bits(), bits(&g), bits(&h))
}

#[test]
fn an_unchanged_state_reuses_its_kernels_and_a_changed_one_does_not() {
    let n = big_model().n_free();
    let (u1, u2) = (state(n, 5), state(n, 6));
    let mut m = big_model();
    m.set_load_factor(0.5);
    let (mut g, mut h) = (vec![0.0; n], vec![0.0; m.pattern().row_idx.len()]);
    let mut tangent_at = |m: &mut FrameModel, u: &[f64]| {
        let ev = m.hessian(u, &mut g, &mut h);
        (ev.energy.to_bits(), bits(&g), bits(&h))
    };
    // A residual, then the tangent at the same point: one kernel pass, and
    // the values of a fresh model.
    let mut r = vec![0.0; n];
    m.gradient(&u1, &mut r);
    let reused = tangent_at(&mut m, &u1);
    assert_eq!(
        m.evaluations().kernels,
        1,
        "the tangent reused the residual's states"
    );
    assert_eq!(reused, fresh(&u1, 0.5));
    // Then an energy at u2 (its own pass) and the tangent at u1 again:
    // computed afresh, not u2's.
    m.energy(&u2);
    let again = tangent_at(&mut m, &u1);
    assert_eq!(m.evaluations().kernels, 3);
    assert_eq!(again, fresh(&u1, 0.5));
    // An energy after the tangent at the same point reuses it.
    let e = m.energy(&u1);
    assert_eq!(m.evaluations().kernels, 3);
    assert_eq!(e.to_bits(), fresh(&u1, 0.5).0);
    // The same free unknowns at another load factor move the prescribed
    // DOFs: computed afresh.
    m.set_load_factor(0.9);
    let moved = tangent_at(&mut m, &u1);
    assert_eq!(m.evaluations().kernels, 4);
    assert_eq!(moved, fresh(&u1, 0.9));
    assert_ne!(moved.0, again.0, "the load factor changes the energy");
    // One unknown moved by 1e-9 (the smallest step a line search makes).
    let mut u3 = u1.clone();
    u3[n / 2] += 1e-9;
    let nudged = tangent_at(&mut m, &u3);
    assert_eq!(m.evaluations().kernels, 5);
    assert_eq!(nudged, fresh(&u3, 0.9));
    assert_ne!(nudged.1, moved.1);
    // The fields after an energy at the same point (their residual reuses
    // the energy's states).
    let mut f = big_model();
    f.set_load_factor(0.9);
    f.energy(&u3);
    let a = f.fields(&u3, 0.9);
    assert_eq!(
        f.evaluations().kernels,
        1,
        "the fields reused the energy's states"
    );
    let b = big_model().fields(&u3, 0.9);
    let split = |v: &[fibernet_core::beam::EnergySplit]| {
        v.iter()
            .flat_map(|s| [s.stretch, s.bend, s.shear])
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(split(&a.energy), split(&b.energy));
    assert_eq!(bits(&a.axial_strain), bits(&b.axial_strain));
}

#[test]
fn evaluations_are_counted_by_kind() {
    let mut m = big_model();
    let u = state(m.n_free(), 7);
    assert_eq!(m.evaluations(), Evaluations::default());
    evaluate(&mut m, &u, 0.5);
    let mut g = vec![0.0; m.n_free()];
    m.gradient(&u, &mut g);
    m.gradient(&u, &mut g);
    // energy(u) then hessian(u) and two gradients at it: one kernel pass,
    // the energy's states reused.
    assert_eq!(
        m.evaluations(),
        Evaluations {
            energy: 1,
            gradient: 2,
            tangent: 1,
            kernels: 1,
        }
    );
}

/// A network scene of the solver tests (in a 100 um box: its kernels split
/// in two) solved along its path on `threads` threads: every step's free
/// unknowns and energy.
fn path_on(threads: usize) -> Vec<(f64, Vec<u64>)> {
    let toml = crate::common::ar4_scene_toml(0.1, 0.05).replace("60.0", "100.0");
    let spec = CellSceneSpec::from_toml(&toml).unwrap();
    let mut scene = CellScene::build(&spec).unwrap();
    assert!(scene.model.frame.n_elements() >= 2 * MIN_ELEMENTS);
    let model = scene.model();
    let res = with_threads(threads, || crate::common::newton_path(model, 2));
    res.steps.iter().map(|s| (s.energy, bits(&s.u))).collect()
}

#[test]
fn a_path_on_two_threads_is_the_path_on_one() {
    let (one, two) = (path_on(1), path_on(2));
    assert_eq!(one.len(), 2);
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        assert_eq!(a.0.to_bits(), b.0.to_bits(), "energy of step {}", k + 1);
        assert!(a.1 == b.1, "state of step {}", k + 1);
    }
}
