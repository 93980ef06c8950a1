//! One quasi-static path whatever the output steps (solve/stepping.rs): the
//! same scene solved with `S` and with `2 S` output steps reaches the same
//! states at their common contractions, in energy and in rings 1-3 `E_R`
//! along LA, to bounds 100 times what each case measured (`Limits`): the CI
//! tests 1e-11 in energy (measured up to 1.1e-14) and 1e-6 in rings (measured up to 1.9e-10:
//! ring energies are linear in the states, which Newton leaves within its
//! 1e-9 tolerance, and the largest difference came from two paths that
//! crossed different numbers of limit points; 1e-6 still fails the 3.8e-5
//! of the uncontrolled path this test exists to catch).
//!
//! Between output steps a network beside a contracting cell passes limit
//! points (fibers snapping); without path control, which stable state
//! Newton lands on after a coarse step depends on the step (the stepping
//! before it: the AR 16 cell of `data/scenes/` 5.7e-4 apart in energy at
//! 55 %, docs/model.md). Every test here must cross limit points. The CI
//! tests use small domains (25 um of network around the cells; too small
//! for results, as in the smoke preset); the quick preset's own cells and
//! pairs are the ignored tests, run with `cargo test --release -p
//! fibernet-sweep --test it path_independence -- --ignored` (BENCHMARKS.md).

use fibernet_analysis::analysis::{Options, SceneAnalysis};
use fibernet_analysis::file::{analyze_record, KindAnalysis};
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::SceneSpec;
use fibernet_sweep::runner::run_scene;

/// A cell scene: `count` cells of aspect ratio `ar` (pairs 50 um apart),
/// seed `seed`, contracting to `max` in `steps` equal steps, in a domain
/// sized as the presets size it: `margin + per_axis a` of network beyond the
/// cells, sides rounded up to 10 um.
fn cell(
    ar: f64,
    count: u32,
    seed: u64,
    max: f64,
    steps: usize,
    margin: f64,
    per_axis: f64,
) -> SceneSpec {
    let r0 = (50.0f64 / std::f64::consts::PI).sqrt();
    let (a, b) = (r0 * ar.sqrt(), r0 / ar.sqrt());
    let sep = if count == 2 { 50.0 } else { 0.0 };
    let m = margin + per_axis * a;
    let round = |w: f64| (w / 10.0).ceil() * 10.0;
    let width = round(2.0 * (a + sep / 2.0 + m));
    let height = round(2.0 * (b + m));
    let text = format!(
        r#"
[domain]
width_um = {width}
height_um = {height}
[network]
concentration_mg_ml = 3.0
seed = {seed}
n_el = 4
[cells]
aspect_ratio = {ar}
count = {count}
{pair}
[contraction]
max = {max}
step = {}
"#,
        max / steps as f64,
        pair = if count == 2 {
            format!("separation_um = {sep}")
        } else {
            String::new()
        },
    );
    SceneSpec::from_toml(&text).unwrap()
}

fn solve(spec: &SceneSpec) -> (SceneRecord, SceneAnalysis) {
    let rec = run_scene("t", spec, &mut |_| {}, None).unwrap();
    assert!(rec.failure.is_none(), "{:?}", rec.failure);
    let Some(KindAnalysis::Cell(a)) = analyze_record(&rec, &Options::default()).unwrap() else {
        panic!("a cell scene has a cell analysis");
    };
    (rec, *a)
}

/// The largest relative differences between the two runs at their common
/// contractions: (energy, rings 1-3 `E_R` along LA).
fn compare(
    coarse: &(SceneRecord, SceneAnalysis),
    fine: &(SceneRecord, SceneAnalysis),
) -> (f64, f64, usize) {
    let (mut de, mut der, mut matched) = (0.0f64, 0.0f64, 0usize);
    for (k, s) in coarse.0.steps.iter().enumerate() {
        let Some(j) = fine
            .0
            .steps
            .iter()
            .position(|t| (t.load_factor - s.load_factor).abs() < 1e-12)
        else {
            continue;
        };
        matched += 1;
        let e = fine.0.steps[j].energy;
        de = de.max(((e - s.energy) / s.energy).abs());
        for ring in 0..3 {
            let (x, y) = (coarse.1.la[k][ring].ratio(), fine.1.la[j][ring].ratio());
            if x.is_finite() && y.is_finite() {
                der = der.max(((y - x) / x).abs());
            } else {
                assert_eq!(x.is_finite(), y.is_finite(), "ring {ring} at step {k}");
            }
        }
    }
    (de, der, matched)
}

/// The largest relative differences `check` allows between the two paths:
/// in total energy and in rings 1-3 `E_R` along LA.
#[derive(Clone, Copy)]
struct Limits {
    energy: f64,
    rings: f64,
}

/// The CI tests' small domains: measured up to 1.1e-14 in energy and
/// 1.9e-10 in rings 1-3 `E_R` (the AR 1 pair of seed 1), both seeds. The
/// energy is stationary (its error quadratic in the states'); the rings are
/// not, so their bound is the solver's tolerance's scale, 1e-6 (module doc).
const SMALL: Limits = Limits {
    energy: 1e-11,
    rings: 1e-6,
};

/// Both paths of each seed to the end, compared at every coarse step within
/// `limits`; the limit points crossed by the coarse paths of all seeds,
/// returned.
#[allow(clippy::too_many_arguments)]
fn check(
    ar: f64,
    count: u32,
    seeds: &[u64],
    max: f64,
    steps: usize,
    margin: f64,
    per_axis: f64,
    limits: Limits,
) -> usize {
    let mut points = 0;
    for &seed in seeds {
        let coarse = solve(&cell(ar, count, seed, max, steps, margin, per_axis));
        let fine = solve(&cell(ar, count, seed, max, 2 * steps, margin, per_axis));
        let (de, der, matched) = compare(&coarse, &fine);
        assert_eq!(coarse.0.steps.len(), steps, "the coarse path is complete");
        assert_eq!(fine.0.steps.len(), 2 * steps, "the fine path is complete");
        assert_eq!(matched, steps, "every coarse step has its fine twin");
        let crossed = |r: &SceneRecord| r.limit_points.len();
        points += crossed(&coarse.0);
        println!(
            "AR {ar} x {count}, seed {seed}: {steps} / {} steps: energy {de:.1e}, rings 1-3 E_R {der:.1e}; limit points {} / {}",
            2 * steps,
            crossed(&coarse.0),
            crossed(&fine.0)
        );
        assert!(
            de < limits.energy,
            "AR {ar} x {count}, seed {seed}: energy {de:.2e} apart"
        );
        assert!(
            der < limits.rings,
            "AR {ar} x {count}, seed {seed}: rings 1-3 E_R {der:.2e} apart"
        );
    }
    points
}

/// Single cells of AR 1, 4 and 16 to 55 % in 11 and 22 steps, seed `seed`,
/// 25 um of network around them.
fn single_cells(seed: u64) {
    let points: usize = [1.0, 4.0, 16.0]
        .iter()
        .map(|&ar| check(ar, 1, &[seed], 0.55, 11, 25.0, 0.0, SMALL))
        .sum();
    assert!(points > 0, "no limit point crossed: the test means nothing");
}

/// Pairs of AR 1 and AR 16 cells 50 um apart to 90 % in 18 and 36 steps,
/// seed `seed`, 25 um of network around them.
fn pairs(seed: u64) {
    let points: usize = [1.0, 16.0]
        .iter()
        .map(|&ar| check(ar, 2, &[seed], 0.9, 18, 25.0, 0.0, SMALL))
        .sum();
    assert!(points > 0, "no limit point crossed: the test means nothing");
}

// One test per seed, so that the test threads share the work.

#[test]
fn single_cells_of_seed_1_reach_the_same_states_in_11_and_22_steps() {
    single_cells(1);
}

#[test]
fn single_cells_of_seed_2_reach_the_same_states_in_11_and_22_steps() {
    single_cells(2);
}

#[test]
fn pairs_of_seed_1_reach_the_same_states_in_18_and_36_steps() {
    pairs(1);
}

#[test]
fn pairs_of_seed_2_reach_the_same_states_in_18_and_36_steps() {
    pairs(2);
}

/// The quick preset's single cells (60 um + 3 semi-axes of network), both
/// seeds, 11 and 22 steps to 55 %: energy within 3e-12 and rings 1-3
/// `E_R` within 1e-6 as in the CI tests. Measured at the default path
/// tolerance 0.25 (2026-12-24): energy up to 2.1e-14, rings up to 4.6e-11.
#[test]
#[ignore = "the quick preset's cells: minutes (with the pairs' test, 522 s on 2 cores)"]
fn quick_preset_cells_reach_the_same_states() {
    let limits = Limits {
        energy: 3e-12,
        rings: 1e-6,
    };
    for ar in [1.0, 4.0, 16.0] {
        check(ar, 1, &[1, 2], 0.55, 11, 60.0, 3.0, limits);
    }
}

/// The quick preset's pairs, both seeds, 18 and 36 steps to 90 %: energy
/// within 2e-12 and rings 1-3 `E_R` within 1e-6 as in the CI tests.
/// Measured at the default path tolerance 0.25 (2026-12-24; both tests
/// together 522 s): energy up to 2.3e-14, rings up to 1.7e-10 (the AR 16
/// pair of seed 2, after 16 and 15 limit points; seed 1 25 and 22).
#[test]
#[ignore = "the quick preset's pairs: minutes (with the cells' test, 522 s on 2 cores; at the path tolerance 0.5 it failed on the AR 16 pair of seed 1, BENCHMARKS.md)"]
fn quick_preset_pairs_reach_the_same_states() {
    let limits = Limits {
        energy: 2e-12,
        rings: 1e-6,
    };
    for ar in [1.0, 16.0] {
        check(ar, 2, &[1, 2], 0.9, 18, 60.0, 3.0, limits);
    }
}

/// Newton and FIRE as the primary method follow the same path: on a scene
/// that crosses a limit point, every output state's energy agrees within
/// 1e-11 relative (measured up to 4.4e-15; two solves, so the headroom
/// over round-off is kept), and
/// so do the limit points crossed.
#[test]
fn newton_and_fire_reach_the_same_states() {
    // AR 1, seed 1, to 40 % in 8 steps in a 10 um margin (4 204 free
    // DOFs): one limit point; FIRE takes about 10 s, Newton 0.2 s.
    let mut newton = cell(1.0, 1, 1, 0.4, 8, 10.0, 0.0);
    let mut fire = newton.clone();
    if let (SceneSpec::Cell(n), SceneSpec::Cell(f)) = (&mut newton, &mut fire) {
        n.solver.method = fibernet_core::params::solver::SolverMethod::Newton;
        f.solver.method = fibernet_core::params::solver::SolverMethod::Fire;
    }
    let a = solve(&newton).0;
    let b = solve(&fire).0;
    assert!(
        !a.limit_points.is_empty(),
        "the scene must cross a limit point for the test to mean anything"
    );
    for (x, y) in a.steps.iter().zip(&b.steps) {
        let d = ((x.energy - y.energy) / x.energy).abs();
        println!(
            "contraction {:.3}: Newton {:.9e}, FIRE {:.9e} ({d:.1e})",
            0.4 * x.load_factor,
            x.energy,
            y.energy
        );
        assert!(
            d < 1e-11,
            "at load {}: {} vs {}",
            x.load_factor,
            x.energy,
            y.energy
        );
    }
    assert_eq!(a.steps.len(), b.steps.len());
    assert_eq!(
        a.limit_points.len(),
        b.limit_points.len(),
        "limit points crossed"
    );
}
