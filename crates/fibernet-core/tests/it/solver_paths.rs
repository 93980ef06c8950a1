//! Solver paths: where plain Newton fails, Newton against FIRE, energy
//! against boundary work, and structures that cannot be solved.

use crate::common;

use common::{material, random_frame, run};
use fibernet_core::frame::Frame;
use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::{solve_path, Fire, FireOptions, Newton, NewtonOptions, StepOptions};
use fibernet_core::CoreError;

/// A shallow parabolic arch of span `2a = 10 um`, rise `0.5 um`, 20
/// elements, pinned at both ends (rotations free); node 10 is the apex.
fn arch(loads_at_apex: impl FnOnce(&mut Loads)) -> FrameModel {
    let sec = material(0.05, BeamTheory::Timoshenko).section();
    let (a, h, n) = (5.0, 0.5, 20);
    let nodes = (0..=n)
        .map(|k| {
            let x = -a + 2.0 * a * k as f64 / n as f64;
            [x, h * (1.0 - (x / a).powi(2))]
        })
        .collect();
    let elements = (0..n as u32).map(|k| [k, k + 1]).collect();
    let mut loads = Loads::default();
    for end in [0, n as u32] {
        loads.prescribe(end, UX, 0.0).prescribe(end, UY, 0.0);
    }
    loads_at_apex(&mut loads);
    FrameModel::new(Frame::uniform(nodes, elements, sec), loads).unwrap()
}

/// The limit load of the arch, from displacement control of the apex: the
/// first local maximum of the apex reaction (there the arch buckles
/// asymmetrically and the force drops; past the inversion it rises again
/// as the arch is stretched, which is not the limit).
fn arch_limit_load() -> f64 {
    let mut model = arch(|l| {
        l.prescribe(10, UY, -1.25);
    });
    let res = run(
        &mut model,
        50,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let r: Vec<f64> = res
        .steps
        .iter()
        .map(|s| -model.fields(&s.u, s.load_factor).reaction[10][1])
        .collect();
    let k = (1..r.len())
        .find(|&k| r[k] < r[k - 1])
        .expect("the arch has a limit point");
    r[k - 1]
}

/// Snap-through under force control at 1.5 times the limit load, in 10 steps:
/// plain Newton (Cholesky, full steps, no cuts) fails at the limit point;
/// safeguarded Newton and FIRE both go through it to the same inverted
/// equilibrium: energy within 1e-11 relative (two solves, FIRE's stopped on
/// its residual;
/// measured 8.7e-16), apex within 1e-9 (measured 1.1e-11).
#[test]
fn snap_through_plain_newton_fails_safeguarded_and_fire_agree() {
    let p_lim = arch_limit_load();
    assert!(p_lim > 0.0);
    let p = 1.5 * p_lim;
    let steps = 10;

    let mut plain = arch(|l| {
        l.force(10, UY, -p);
    });
    let u0 = vec![0.0; plain.n_free()];
    let res = solve_path(
        &mut plain,
        steps,
        &u0,
        &mut Newton::new(NewtonOptions::plain()),
        None,
        &StepOptions::no_cuts(),
        &mut |_| {},
    );
    let failure = res
        .failure
        .expect("plain Newton must fail past the limit point");
    println!("plain Newton: {failure}");
    assert!(res.steps.len() < steps);
    // It got to the limit point: the steps it did converge are on the upper branch.
    assert!(failure.load_factor <= 1.0 / 1.5 + 1.0 / steps as f64 + 1e-12);

    let mut safe = arch(|l| {
        l.force(10, UY, -p);
    });
    let res_n = run(
        &mut safe,
        steps,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let last_n = res_n.steps.last().unwrap();
    let apex_n = safe.fields(&last_n.u, 1.0).displacement[10][1];
    assert!(apex_n < -1.0, "Newton did not snap: apex {apex_n}");
    assert_eq!(last_n.final_negative_pivots, 0);

    let mut fire_model = arch(|l| {
        l.force(10, UY, -p);
    });
    let mut fire = Fire::new(FireOptions::default());
    let res_f = run(&mut fire_model, steps, &mut fire, None);
    let last_f = res_f.steps.last().unwrap();
    let apex_f = fire_model.fields(&last_f.u, 1.0).displacement[10][1];
    let (e_n, e_f) = (last_n.energy, last_f.energy);
    println!("apex: Newton {apex_n}, FIRE {apex_f}; energy: Newton {e_n}, FIRE {e_f}");
    assert!(((e_n - e_f) / e_n).abs() < 1e-11, "energies {e_n} vs {e_f}");
    assert!(
        ((apex_n - apex_f) / apex_n).abs() < 1e-9,
        "apex {apex_n} vs {apex_f}"
    );
}

/// Newton and FIRE minimise the same energy: on a small random frame sheared
/// and compressed far into the nonlinear range they agree on the energy to
/// 1e-11 relative (two solves, FIRE's stopped on its residual; measured
/// 1.5e-16) and on every
/// displacement and rotation to 1e-8 of the largest (measured: 2.4e-10).
#[test]
fn newton_and_fire_agree_on_a_random_frame() {
    let sec = material(0.05, BeamTheory::Timoshenko).section();
    let (frame, mut loads) = random_frame(5, 5, 1.0, sec, 21);
    for i in 20..25u32 {
        loads
            .prescribe(i, UX, 0.8)
            .prescribe(i, UY, -0.3)
            .prescribe(i, 2, 0.0);
    }
    let mut m1 = FrameModel::new(frame.clone(), loads.clone()).unwrap();
    let mut m2 = FrameModel::new(frame, loads).unwrap();
    let rn = run(&mut m1, 8, &mut Newton::new(NewtonOptions::default()), None);
    let rf = run(&mut m2, 8, &mut Fire::new(FireOptions::default()), None);
    let (en, ef) = (
        rn.steps.last().unwrap().energy,
        rf.steps.last().unwrap().energy,
    );
    println!(
        "energy Newton {en}, FIRE {ef}; FIRE iterations {}",
        rf.steps.iter().map(|s| s.counts.iterations).sum::<usize>()
    );
    assert!(((en - ef) / en).abs() < 1e-11, "{en} vs {ef}");
    let (un, uf) = (&rn.steps.last().unwrap().u, &rf.steps.last().unwrap().u);
    let scale = un.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = un
        .iter()
        .zip(uf)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!("largest displacement difference {diff:e} of {scale:e}");
    assert!(diff <= 1e-8 * scale, "displacements differ by {diff:e}");
}

/// The strain energy at the end of a large-deformation path equals the work
/// of the reactions along it (trapezoid rule over 200 steps) within 1e-4
/// (measured: 3.6e-6).
#[test]
fn energy_equals_boundary_work() {
    let sec = material(0.05, BeamTheory::Timoshenko).section();
    let (frame, mut loads) = random_frame(4, 4, 1.0, sec, 8);
    for i in 12..16u32 {
        loads.prescribe(i, UX, 0.6).prescribe(i, UY, 0.2);
    }
    loads.force(6, UY, 2.0);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let steps = 200;
    let res = run(
        &mut model,
        steps,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    let prescribed: Vec<(u32, f64)> = model.dofs.prescribed.clone();
    let mut work = 0.0;
    let mut prev_r = vec![0.0; prescribed.len()];
    let mut prev_u = vec![0.0; prescribed.len()];
    let mut prev_fu = 0.0;
    let mut prev_lam = 0.0;
    for s in &res.steps {
        let f = model.fields(&s.u, s.load_factor);
        for (k, &(dof, target)) in prescribed.iter().enumerate() {
            let r = f.reaction[dof as usize / 3][dof as usize % 3];
            let u = s.load_factor * target;
            work += 0.5 * (r + prev_r[k]) * (u - prev_u[k]);
            prev_r[k] = r;
            prev_u[k] = u;
        }
        // Work of the applied force 2 pN * lambda on node 6, uy.
        let fu = f.displacement[6][1];
        work += 0.5 * 2.0 * (s.load_factor + prev_lam) * (fu - prev_fu);
        prev_fu = fu;
        prev_lam = s.load_factor;
    }
    let f = model.fields(&res.steps.last().unwrap().u, 1.0);
    let strain: f64 = f.energy.iter().map(|e| e.total()).sum();
    println!("strain energy {strain}, boundary work {work}");
    assert!(strain > 0.0);
    assert!(
        ((strain - work) / strain).abs() < 1e-4,
        "energy {strain} vs work {work}"
    );
}

/// A frame held at one pinned node can still rotate: reported as floppy,
/// naming the part, before any solve. So is a part with no constraint.
#[test]
fn floppy_structures_are_reported() {
    let sec = material(0.1, BeamTheory::Timoshenko).section();
    let frame = Frame::uniform(
        vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
        vec![[0, 1], [1, 2]],
        sec,
    );
    let mut loads = Loads::default();
    loads.prescribe(0, UX, 0.0).prescribe(0, UY, 0.0);
    match FrameModel::new(frame.clone(), loads) {
        Err(CoreError::Floppy(msg)) => assert!(msg.contains("1 unrestrained"), "{msg}"),
        other => panic!("expected a floppy structure, got {other:?}"),
    }
    // Two pins restrain it.
    let mut loads = Loads::default();
    loads
        .prescribe(0, UX, 0.0)
        .prescribe(0, UY, 0.0)
        .prescribe(2, UY, 0.0);
    assert!(FrameModel::new(frame, loads).is_ok());
    // A second, unconstrained part.
    let frame = Frame::uniform(
        vec![[0.0, 0.0], [1.0, 0.0], [5.0, 0.0], [6.0, 0.0]],
        vec![[0, 1], [2, 3]],
        sec,
    );
    let mut loads = Loads::default();
    loads.clamp(0);
    match FrameModel::new(frame, loads) {
        Err(CoreError::Floppy(msg)) => assert!(
            msg.contains("node 2") && msg.contains("3 unrestrained"),
            "{msg}"
        ),
        other => panic!("expected a floppy structure, got {other:?}"),
    }
}

/// A chain of 70 000 elements of 0.01 um stretched by 0.1 %: its residual
/// cannot be resolved below ~1e-9 relative (rounding of the displacement
/// differences); the round-off floor lets Newton stop there, in a couple of
/// iterations, with the uniform strain to 1e-6.
#[test]
fn long_chain_converges_at_its_round_off_floor() {
    let n = 70_000usize;
    let sec = material(0.05, BeamTheory::EulerBernoulli).section();
    let frame = common::line(n, 0.01 * n as f64, 0.0, sec, |_| 0.0);
    let mut loads = Loads::default();
    loads.clamp(0);
    loads
        .prescribe(n as u32, UX, 0.7)
        .prescribe(n as u32, UY, 0.0)
        .prescribe(n as u32, 2, 0.0);
    let mut model = FrameModel::new(frame, loads).unwrap();
    let res = run(
        &mut model,
        2,
        &mut Newton::new(NewtonOptions::default()),
        None,
    );
    assert!(
        res.steps.iter().all(|s| s.counts.iterations <= 3),
        "{:?}",
        res.steps
            .iter()
            .map(|s| s.counts.iterations)
            .collect::<Vec<_>>()
    );
    let f = model.fields(&res.steps[1].u, 1.0);
    let expected = 0.7 / (0.01 * n as f64);
    assert!(f
        .axial_strain
        .iter()
        .all(|e| (e / expected - 1.0).abs() < 1e-6));
}
