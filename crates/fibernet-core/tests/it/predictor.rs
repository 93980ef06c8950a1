//! The tangent predictor: `K(u_c) du = -(dR/dlambda) dlambda` from the last
//! converged state (solve/stepping.rs, Newton::predict).
//!
//! The predicted state of the first step is the linear solution; it leaves a
//! residual second order in the load increment, where starting from the
//! undeformed free nodes leaves the whole jump of the prescribed ones; and
//! with or without the predictor the converged state is the same.

use crate::common;

use fibernet_core::model::EnergyModel;
use fibernet_core::scene::{CellScene, CellSceneSpec};
use fibernet_core::solve::{solve_path, Newton, NewtonOptions, PathResult, StepOptions};

fn scene(max: f64, step: f64) -> CellSceneSpec {
    CellSceneSpec::from_toml(&common::ar4_scene_toml(max, step)).unwrap()
}

fn path(spec: &CellSceneSpec, steps: usize, options: StepOptions) -> PathResult {
    let mut s = CellScene::build(spec).unwrap();
    let u0 = vec![0.0; s.model.n_free()];
    let mut newton = Newton::new(NewtonOptions::default());
    let r = solve_path(
        &mut s.model,
        steps,
        &u0,
        &mut newton,
        None,
        &options,
        &mut |_| {},
    );
    assert!(r.complete(), "{:?}", r.failure);
    r
}

/// The predicted state's residual is second order in the load increment:
/// relative to the force scale (itself first order) it halves with the
/// increment (measured ratios 0.50-0.51 from 0.4 % to 0.05 % contraction in
/// one step), while without a predictor the free nodes stay put and the
/// relative residual stays near 0.8 whatever the increment; the predicted
/// one is below a quarter of it (measured at most 0.032 of it, at 0.4 %).
/// The converged states agree within 1e-11 in energy (measured up to
/// 1.0e-13, at 0.05 %).
#[test]
fn tangent_predictor_error_is_second_order_in_the_increment() {
    let none = StepOptions {
        extrapolate: false,
        tangent_predictor: false,
        ..Default::default()
    };
    let tangent = StepOptions {
        extrapolate: false,
        tangent_predictor: true,
        ..Default::default()
    };
    let mut last: Option<f64> = None;
    for max in [0.004, 0.002, 0.001, 0.0005] {
        let spec = scene(max, max);
        let a = path(&spec, 1, none);
        let b = path(&spec, 1, tangent);
        let (ra, rb) = (
            a.steps[0].residual_history[0],
            b.steps[0].residual_history[0],
        );
        println!("contraction {max}: starting residual {ra:.3e} without, {rb:.3e} predicted");
        assert!(ra > 0.5, "without a predictor at {max}: {ra:.3e}");
        assert!(
            rb < 0.25 * ra,
            "predicted at {max}: {rb:.3e} against {ra:.3e}"
        );
        if let Some(prev) = last {
            let ratio = rb / prev;
            assert!(
                (0.45..=0.55).contains(&ratio),
                "halving the increment to {max} scaled the predicted residual by {ratio:.3}"
            );
        }
        last = Some(rb);
        let (x, y) = (a.steps[0].energy, b.steps[0].energy);
        println!("  energies {:.1e} apart", ((x - y) / x).abs());
        assert!(((x - y) / x).abs() < 1e-11, "{max}: {x} vs {y}");
    }
}

/// The quadratic predictor (the tangent one plus the path's curvature fitted
/// through the state before) leaves a start residual third order in the
/// increment: over two equal steps the second step's relative residual
/// falls about fourfold with the increment halved, against twofold for the
/// tangent predictor alone, and it is below the tangent predictor's by at
/// least 20 times at 0.8 %, the bound growing as the increment shrinks
/// (measured 38-270 times); the converged states agree within 1e-11 in
/// energy (measured up to 6.7e-15).
#[test]
fn quadratic_predictor_error_is_third_order_in_the_increment() {
    let tangent = StepOptions {
        quadratic_predictor: false,
        ..Default::default()
    };
    let quadratic = StepOptions {
        quadratic_predictor: true,
        ..Default::default()
    };
    let mut last: Option<(f64, f64)> = None;
    for max in [0.008, 0.004, 0.002, 0.001] {
        let spec = scene(max, max / 2.0);
        let a = path(&spec, 2, tangent);
        let b = path(&spec, 2, quadratic);
        assert_eq!(b.steps[1].counts.quadratic_starts, 1, "{max}");
        let (ra, rb) = (
            a.steps[1].residual_history[0],
            b.steps[1].residual_history[0],
        );
        println!("contraction {max}: second step starts at {ra:.3e} tangent, {rb:.3e} quadratic");
        // Measured 38, 72, 138 and 270 times below the tangent start at
        // 0.8, 0.4, 0.2 and 0.1 % (docs/model.md): the gain grows as the
        // increment shrinks (third order against second); bound 20 times
        // at 0.8 %, growing with it.
        let gain = 20.0 * 0.008 / max;
        assert!(
            rb < ra / gain,
            "{max}: {rb:.3e} against {ra:.3e}, gain below {gain}"
        );
        if let Some((pa, pb)) = last {
            let (qa, qb) = (ra / pa, rb / pb);
            println!("  ratios to the increment before: tangent {qa:.3}, quadratic {qb:.3}");
            assert!((0.4..=0.6).contains(&qa), "tangent ratio {qa:.3} at {max}");
            assert!(
                (0.18..=0.32).contains(&qb),
                "quadratic ratio {qb:.3} at {max}"
            );
        }
        last = Some((ra, rb));
        let de = a
            .steps
            .iter()
            .zip(&b.steps)
            .map(|(x, y)| ((x.energy - y.energy) / x.energy).abs())
            .fold(0.0, f64::max);
        println!("  energies {de:.1e} apart");
        for (x, y) in a.steps.iter().zip(&b.steps) {
            assert!(
                ((x.energy - y.energy) / x.energy).abs() < 1e-11,
                "{max}: {} vs {}",
                x.energy,
                y.energy
            );
        }
    }
}
