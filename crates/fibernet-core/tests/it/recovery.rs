//! The stepping's recovery paths that succeed (the failures have their own
//! tests in `stopping.rs` and `solver_paths.rs`): a level that converges
//! only after its increment is halved, the increments growing back on the
//! next steps, and a Newton that fails every level rescued by the FIRE
//! fallback. Each ends on the equilibrium of a fine-step Newton path, the
//! problem being path independent (an elastic cantilever bent into a
//! quarter circle, no instability on the way).

use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::BeamTheory;
use fibernet_core::solve::{
    solve_path, Fire, FireOptions, Newton, NewtonOptions, PathResult, StepOptions,
};

use crate::common::{line, material};

/// A 10 um cantilever of 20 elements clamped at its base, its tip moved to
/// (6, 6) um (rotation free): a large deflection.
fn cantilever() -> FrameModel {
    let frame = line(
        20,
        10.0,
        0.0,
        material(0.2, BeamTheory::Timoshenko).section(),
        |_| 0.0,
    );
    let mut loads = Loads::default();
    loads.clamp(0);
    loads.prescribe(20, UX, -4.0).prescribe(20, UY, 6.0);
    FrameModel::new(frame, loads).unwrap()
}

fn path(
    model: &mut FrameModel,
    steps: usize,
    newton: NewtonOptions,
    fire: bool,
    stepping: StepOptions,
) -> PathResult {
    let u0 = vec![0.0; model.n_free()];
    let mut primary = Newton::new(newton);
    let mut fallback = Fire::new(FireOptions::default());
    let res = solve_path(
        model,
        steps,
        &u0,
        &mut primary,
        if fire { Some(&mut fallback) } else { None },
        &stepping,
        &mut |_| {},
    );
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    res
}

/// Largest difference of two states over the largest entry of the first.
fn gap(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The equilibrium at full load by 64 default Newton steps: the reference.
fn fine_equilibrium() -> Vec<f64> {
    let mut m = cantilever();
    let fine = path(
        &mut m,
        64,
        NewtonOptions::default(),
        false,
        StepOptions::default(),
    );
    fine.steps.last().unwrap().u.clone()
}

#[test]
fn a_halved_level_converges_and_the_steps_grow_back() {
    let reference = &fine_equilibrium();
    // Three Newton iterations per level: a quarter of the path in one
    // increment needs more, a smaller one does not.
    let tight = NewtonOptions {
        max_iterations: 3,
        ..NewtonOptions::default()
    };
    let mut m = cantilever();
    let cut = path(&mut m, 4, tight, false, StepOptions::default());
    let first = &cut.steps[0];
    assert!(
        first.counts.cuts > 0,
        "no cut in the first step: {:?}",
        first.counts
    );
    assert!(cut.steps.iter().all(|s| s.method == "newton"));
    let levels: Vec<usize> = cut.steps.iter().map(|s| s.counts.levels).collect();
    // The increments carry over and grow back: the last step needs fewer
    // levels than the first.
    assert!(levels[3] < levels[0], "levels per step {levels:?}");
    let g = gap(reference, &cut.steps[3].u);
    eprintln!("cuts: levels {levels:?}, gap to the fine path {g:.2e}");
    // Both paths stop at a relative residual of 1e-9 on the one
    // equilibrium: the gap is bounded by the solver's tolerance (measured
    // 8e-17: the halved levels reach the fine path's iterates).
    assert!(g < 1e-9, "the halved path ends {g:.2e} from the fine one");
}

#[test]
fn a_newton_failing_every_level_is_rescued_by_fire() {
    let reference = &fine_equilibrium();
    // One iteration per level: Newton fails every level of this path; no
    // cuts and no path control, so a failed level goes to the fallback
    // (with them, the stepping would cut, then follow the gradient flow).
    let failing = NewtonOptions {
        max_iterations: 1,
        ..NewtonOptions::default()
    };
    let direct = StepOptions {
        max_cuts: 0,
        path_tolerance: f64::INFINITY,
        ..StepOptions::default()
    };
    let mut m = cantilever();
    let rescued = path(&mut m, 4, failing, true, direct);
    assert!(
        rescued.steps.iter().all(|s| s.method == "fire"),
        "{:?}",
        rescued.steps.iter().map(|s| s.method).collect::<Vec<_>>()
    );
    let g = gap(reference, &rescued.steps[3].u);
    eprintln!("fire: gap to the fine path {g:.2e}");
    // FIRE stops at the same relative residual, 1e-9 (measured 8e-11).
    assert!(g < 1e-9, "the rescued path ends {g:.2e} from the fine one");
}
