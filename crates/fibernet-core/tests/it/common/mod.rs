//! Helpers shared by the verification tests: structures and reference solutions.
#![allow(dead_code, missing_docs)]

use fibernet_core::frame::Frame;
use fibernet_core::loads::Loads;
use fibernet_core::model::FrameModel;
use fibernet_core::params::material::{BeamTheory, Material, Section};
use fibernet_core::solve::{solve_path, Minimizer, PathResult, StepOptions};

/// A material with the given radius and beam theory (E = 200 MPa, nu = 0.3).
pub fn material(radius_um: f64, beam: BeamTheory) -> Material {
    Material {
        young_modulus_pa: 2.0e8,
        poisson_ratio: 0.3,
        radius_um,
        beam,
    }
}

/// A straight line of `n_el` elements from (0, 0) to (L cos a, L sin a),
/// with optional lateral offsets `w(s)` (s in [0, 1]) normal to the line.
pub fn line(
    n_el: usize,
    length: f64,
    angle: f64,
    section: Section,
    w: impl Fn(f64) -> f64,
) -> Frame {
    let (c, s) = (angle.cos(), angle.sin());
    let nodes = (0..=n_el)
        .map(|k| {
            let t = k as f64 / n_el as f64;
            let (x, y) = (t * length, w(t));
            [c * x - s * y, s * x + c * y]
        })
        .collect();
    let elements = (0..n_el as u32).map(|k| [k, k + 1]).collect();
    Frame::uniform(nodes, elements, section)
}

/// Run a load path; panics with the failure message when it does not complete.
pub fn run(
    model: &mut FrameModel,
    steps: usize,
    primary: &mut dyn Minimizer,
    fallback: Option<&mut dyn Minimizer>,
) -> PathResult {
    let u0 = vec![0.0; fibernet_core::model::EnergyModel::n_free(model)];
    let res = solve_path(
        model,
        steps,
        &u0,
        primary,
        fallback,
        &StepOptions::default(),
        &mut |_| {},
    );
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    res
}

#[allow(unused_imports)]
pub use fibernet_core::reference::elastica_tip;

/// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A small random frame: a perturbed `nx x ny` grid with all horizontal and
/// vertical bars and a random half of the diagonals; bottom row clamped.
pub fn random_frame(
    nx: usize,
    ny: usize,
    spacing: f64,
    section: Section,
    seed: u64,
) -> (Frame, Loads) {
    let mut rng = Rng(seed);
    let id = |i: usize, j: usize| (j * nx + i) as u32;
    let mut nodes = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let jitter = if j == 0 || j == ny - 1 { 0.0 } else { 0.3 };
            nodes.push([
                spacing * (i as f64 + jitter * (rng.next() - 0.5)),
                spacing * (j as f64 + jitter * (rng.next() - 0.5)),
            ]);
        }
    }
    let mut elements = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                elements.push([id(i, j), id(i + 1, j)]);
            }
            if j + 1 < ny {
                elements.push([id(i, j), id(i, j + 1)]);
                if i + 1 < nx && rng.next() < 0.5 {
                    elements.push([id(i, j), id(i + 1, j + 1)]);
                }
            }
        }
    }
    let mut loads = Loads::default();
    for i in 0..nx {
        loads.clamp(id(i, 0));
    }
    (Frame::uniform(nodes, elements, section), loads)
}

pub mod reissner;

/// `model` solved from rest in `steps` equal steps with Newton (default
/// options, no fallback); a failure panics with its message.
pub fn newton_path(
    model: &mut dyn fibernet_core::model::EnergyModel,
    steps: usize,
) -> fibernet_core::solve::PathResult {
    use fibernet_core::solve::{solve_path, Newton, NewtonOptions, StepOptions};
    let u0 = vec![0.0; model.n_free()];
    let mut newton = Newton::new(NewtonOptions::default());
    let res = solve_path(
        model,
        steps,
        &u0,
        &mut newton,
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    res
}

/// Solve a scene along its own load path (graded or equal steps, the
/// latter by the runner's own `equal_targets`) with Newton: its load values
/// and the measures of every step.
pub fn solve_scene(scene: &mut dyn fibernet_core::scene::Scene) -> (Vec<f64>, Vec<Vec<f64>>) {
    use fibernet_core::solve::{equal_targets, solve_path_at, Newton, NewtonOptions};
    let n = scene.n_steps();
    let targets = scene.load_factors().unwrap_or_else(|| equal_targets(n));
    let load = scene.load();
    let mut newton = Newton::new(NewtonOptions::default());
    let model = scene.model();
    let u0 = vec![0.0; model.n_free()];
    let res = solve_path_at(
        model,
        &targets,
        &u0,
        &mut newton,
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    let fields: Vec<_> = res
        .steps
        .iter()
        .map(|s| model.state(&s.u, s.load_factor))
        .collect();
    let loads = res.steps.iter().map(|s| load.at(s.load_factor)).collect();
    (loads, fields.iter().map(|f| scene.measure(f)).collect())
}

/// The small network scene of the solver tests, as TOML: a 60 um box at
/// 3 mg/ml (seed 7) around one AR 4 cell, contracted to `max` in steps of
/// `step` (it passes instabilities by 40 %).
pub fn ar4_scene_toml(max: f64, step: f64) -> String {
    format!(
        r#"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 7
[cells]
aspect_ratio = 4.0
[contraction]
max = {max}
step = {step}
"#
    )
}
