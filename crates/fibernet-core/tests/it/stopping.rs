//! Stopping and budgets: the residual's round-off floor of short beams, the
//! Euler-Bernoulli networks on which Newton used to stall, FIRE's time
//! budget, and the reuse of a held factor (same path, fewer factorisations).

use crate::common;

use fibernet_core::beam::corotate;
use fibernet_core::model::EnergyModel;
use fibernet_core::params::material::{BeamTheory, Material};
use fibernet_core::scene::{CellScene, CellSceneSpec};
use fibernet_core::solve::{
    solve_path, Fire, FireOptions, IndefiniteStep, LevelFailure, Newton, NewtonOptions, PathResult,
    RelaxOptions, StepOptions,
};

/// The round-off weights bound the linear response of the end forces to a
/// rounding of the chord by `eps (2 dmag + l0)` in any direction, for short
/// and long, Euler-Bernoulli and Timoshenko elements: the response is
/// `K delta` with the exact tangent, and for a 2.5 nm Euler-Bernoulli beam
/// its transverse part exceeds the axial-only weight `EA / l0 2 dmag` many
/// times (so an axial-only floor is too low there): more than 500 times
/// (measured 6 932; about `3 (r_f / l0)^2` = 7 500).
#[test]
fn round_off_weights_bound_the_chord_rounding() {
    let mut transverse_over_axial: f64 = 0.0;
    for beam in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
        let sec = Material {
            young_modulus_pa: 2.0e8,
            poisson_ratio: 0.3,
            radius_um: 0.125,
            beam,
        }
        .section();
        for l0 in [0.0025, 0.05, 2.0] {
            for angle in [0.0f64, 0.7, 2.1] {
                let x2 = [l0 * angle.cos(), l0 * angle.sin()];
                let d = [1e-3, -2e-3, 0.01, 1.3e-3, -1.7e-3, -0.02];
                let st = corotate(&sec, [0.0, 0.0], x2, &d);
                let dmag = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let w = st.round_off(dmag);
                let delta = f64::EPSILON * (2.0 * dmag + l0);
                let k = st.tangent();
                for dir in [[1.0, 0.0], [0.0, 1.0], [0.6, 0.8]] {
                    // The chord x2 - x1 moved by delta along dir: node 2 moves.
                    let mut dd = nalgebra::SVector::<f64, 6>::zeros();
                    dd[3] = delta * dir[0];
                    dd[4] = delta * dir[1];
                    let df = k * dd;
                    for c in 0..6 {
                        let bound = f64::EPSILON * w[(c % 3) / 2];
                        assert!(
                            df[c].abs() <= bound * (1.0 + 1e-9),
                            "{beam:?} l0 {l0} angle {angle} dof {c}: response {:.3e} > bound {bound:.3e}",
                            df[c]
                        );
                    }
                    if beam == BeamTheory::EulerBernoulli && l0 == 0.0025 {
                        let axial = f64::EPSILON * st.stiff[0] * 2.0 * dmag;
                        // (the weight the floor had before: EA / l0 times 2 dmag)
                        for c in [0, 1, 3, 4] {
                            transverse_over_axial = transverse_over_axial.max(df[c].abs() / axial);
                        }
                    }
                }
            }
        }
    }
    println!("short EB element: response / axial-only weight up to {transverse_over_axial:.1}");
    assert!(transverse_over_axial > 500.0, "{transverse_over_axial}");
}

fn eb_scene(width: f64, ar: f64) -> CellScene {
    let text = format!(
        r#"
[domain]
width_um = {width}
height_um = {width}
[network]
concentration_mg_ml = 3.0
seed = 1
n_el = 4
[material]
beam = "euler-bernoulli"
[cells]
aspect_ratio = {ar}
[contraction]
max = 0.25
step = 0.025
"#
    );
    CellScene::build(&CellSceneSpec::from_toml(&text).unwrap()).unwrap()
}

/// A Newton path in fixed output steps without path control (the tests
/// here are of Newton's own options, which the path control would steer
/// around: it cuts the increments where the tangent goes indefinite).
fn newton_path(model: &mut dyn EnergyModel, steps: usize, options: NewtonOptions) -> PathResult {
    let u0 = vec![0.0; model.n_free()];
    let mut newton = Newton::new(options);
    solve_path(
        model,
        steps,
        &u0,
        &mut newton,
        None,
        &StepOptions::default().uncontrolled(),
        &mut |_| {},
    )
}

/// Regression networks (issue 13): 2.5 nm Euler-Bernoulli elements around
/// cells of 50 um AR 1, 60 um AR 4 and 100 um AR 1 boxes to 25 % in 10 steps.
/// With a floor from the axial stiffness alone Newton stalled at 5e-7 to
/// 1e-6 relative in the first step (step halving did not help and FIRE ran
/// for over 10 minutes); with every stiffness term in the floor each step
/// converges by Newton alone in a few iterations, at a residual below 1e-9
/// relative or below the floor, and the floor of the accepted states is
/// below 3e-7 of the force scale (measured up to 2.7e-9), so "converged"
/// still means resolved.
#[test]
fn euler_bernoulli_networks_converge_at_their_floor() {
    for (width, ar) in [(50.0, 1.0), (60.0, 4.0), (100.0, 1.0)] {
        let mut s = eb_scene(width, ar);
        let res = newton_path(&mut s.model, 10, NewtonOptions::default());
        if let Some(f) = &res.failure {
            panic!("{width} um AR {ar}: {f}");
        }
        let iterations: usize = res.steps.iter().map(|r| r.counts.iterations).sum();
        let worst_floor = res
            .steps
            .iter()
            .map(|r| r.residual_floor)
            .fold(0.0, f64::max);
        let last = res.steps.last().unwrap();
        println!(
            "{width} um AR {ar}: {iterations} iterations, last residual {:.2e}, floors up to {worst_floor:.2e}",
            last.residual
        );
        assert!(
            iterations <= 80,
            "{width} um AR {ar}: {iterations} iterations"
        );
        for r in &res.steps {
            assert_eq!(r.method, "newton");
            assert!(
                r.residual <= 1e-9_f64.max(r.residual_floor),
                "step {}",
                r.step
            );
            assert!(
                r.residual_floor < 3e-7,
                "step {} floor {}",
                r.step,
                r.residual_floor
            );
        }
    }
}

/// FIRE stops at its time budget with a `time_limit` failure that names the
/// budget, and the load stepping keeps the converged steps before it.
#[test]
fn fire_stops_at_its_time_budget() {
    let mut s = eb_scene(50.0, 1.0);
    let model = &mut s.model;
    let u0 = vec![0.0; model.n_free()];
    // Newton limited to one iteration fails every level; FIRE is the fallback.
    let mut newton = Newton::new(NewtonOptions {
        max_iterations: 1,
        ..Default::default()
    });
    let mut fire = Fire::new(FireOptions {
        max_seconds: 1e-6,
        ..Default::default()
    });
    let res = solve_path(
        model,
        10,
        &u0,
        &mut newton,
        Some(&mut fire),
        &StepOptions {
            max_cuts: 1,
            ..Default::default()
        }
        .uncontrolled(),
        &mut |_| {},
    );
    let f = res
        .failure
        .expect("the budget is far too small to converge");
    let last = f.causes.last().unwrap();
    assert_eq!(last.method, "fire");
    assert_eq!(last.failure, LevelFailure::TimeLimit { seconds: 1e-6 });
    assert_eq!(last.failure.code(), "time_limit");
    assert!(f.to_string().contains("time budget of 0.000001 s"), "{f}");
}

/// Reusing a held factor (Krylov steps preconditioned with it, accepting
/// a converged iterate on the factor of the iterate before, or chord steps
/// with the factor of an iterate at most 1e-3 relative residual before
/// convergence, then accepting on it) and stepping on
/// an indefinite tangent with its flipped-pivot factor instead of shifted
/// ones follow the same load path as factoring every iterate and shifting.
/// Every step's energy within 1e-12 relative (measured up to 5.5e-15), the
/// displacements within 1e-8 of the largest (the solver's tolerance's scale,
/// since a chord-accepted state may keep part of it; measured up to 9.1e-12, the
/// chord steps; 5e-15 for the others) and the same inertia at the accepted
/// states, on a Timoshenko AR 4 scene to 40 % that passes instabilities,
/// with fewer factorisations.
#[test]
fn held_factors_follow_the_same_path() {
    let spec = CellSceneSpec::from_toml(&common::ar4_scene_toml(0.4, 0.05)).unwrap();
    let run = |options: NewtonOptions| {
        let mut s = CellScene::build(&spec).unwrap();
        let r = newton_path(&mut s.model, 8, options);
        assert!(r.complete(), "{:?}", r.failure);
        r
    };
    let base = NewtonOptions {
        reuse_factor: false,
        inertia_residual: 0.0,
        chord_steps: 0,
        indefinite_step: IndefiniteStep::Shift,
        relax: RelaxOptions {
            enabled: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let full = run(base);
    let factorizations =
        |r: &PathResult| -> usize { r.steps.iter().map(|s| s.counts.factorizations).sum() };
    let passed: usize = full.steps.iter().map(|s| s.negative_pivots).max().unwrap();
    println!(
        "baseline: {} factorisations, up to {passed} negative pivots",
        factorizations(&full)
    );
    assert!(
        passed > 0,
        "the scene must pass an instability for the test to mean anything"
    );
    for (name, options) in [
        (
            "reuse",
            NewtonOptions {
                reuse_factor: true,
                ..base
            },
        ),
        (
            "held acceptance",
            NewtonOptions {
                inertia_residual: 1e-6,
                ..base
            },
        ),
        (
            "chord steps",
            NewtonOptions {
                inertia_residual: 1e-3,
                chord_steps: 2,
                ..base
            },
        ),
        (
            "flipped pivots",
            NewtonOptions {
                indefinite_step: IndefiniteStep::Flip,
                ..base
            },
        ),
        (
            "local solves",
            NewtonOptions {
                relax: RelaxOptions::default(),
                ..base
            },
        ),
    ] {
        let other = run(options);
        let reused: usize = other.steps.iter().map(|s| s.counts.reused).sum();
        let held: usize = other.steps.iter().map(|s| s.counts.held_acceptances).sum();
        let chords: usize = other.steps.iter().map(|s| s.counts.chord_steps).sum();
        println!(
            "{name}: {} factorisations, {reused} Krylov steps, {chords} chord steps, {held} levels accepted on a held factor",
            factorizations(&other)
        );
        if options.chord_steps > 0 {
            assert!(chords > 0, "{name}: no chord step");
        }
        assert!(factorizations(&other) < factorizations(&full), "{name}");
        let local: usize = other.steps.iter().map(|s| s.counts.local_solves).sum();
        if options.relax.enabled {
            println!("{name}: {local} local solves");
            assert!(local > 0, "{name}: no local solve");
        }
        if options.inertia_residual > 0.0 {
            assert!(held > 0, "{name}: no level was accepted on a held factor");
        }
        let flipped: usize = other.steps.iter().map(|s| s.counts.flipped_steps).sum();
        if options.indefinite_step == IndefiniteStep::Flip {
            println!("{name}: {flipped} steps on a flipped-pivot factor");
            assert!(flipped > 0, "{name}: no step on a flipped-pivot factor");
        }
        let (mut de, mut du) = (0.0f64, 0.0f64);
        for (x, y) in full.steps.iter().zip(&other.steps) {
            let d = ((x.energy - y.energy) / x.energy).abs();
            de = de.max(d);
            assert!(
                d < 1e-12,
                "{name} step {}: {} vs {}",
                x.step,
                x.energy,
                y.energy
            );
            let umax = x.u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff =
                x.u.iter()
                    .zip(&y.u)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            du = du.max(diff / umax);
            assert!(
                diff <= 1e-8 * umax,
                "{name} step {}: {diff} of {umax}",
                x.step
            );
            assert_eq!(x.final_negative_pivots, y.final_negative_pivots, "{name}");
        }
        println!("{name}: energies within {de:.1e}, displacements within {du:.1e} of the largest");
    }
}
