//! The `shear` scene kind (a square network box, bottom edge clamped, top
//! edge moved sideways): stress from reactions against the energy
//! derivative, energy = work, the small-strain modulus below the affine
//! bound and rising with concentration, and orientation (one network
//! turned by 90 degrees gives the same modulus). The generator's isotropy
//! is tested on its orientations (`networks.rs`), not on moduli over seeds.

use crate::common;

use common::solve_scene;
use fibernet_core::scene::network_box::MEASURES;
use fibernet_core::scene::SceneSpec;
use fibernet_core::solve::{solve_path_at, Newton, NewtonOptions, StepOptions};

/// A 100 um box of 10 um fibers (the paper's), two elements per segment.
fn shear(concentration: f64, seed: u64, edge: &str, strain: &str) -> String {
    format!(
        r#"
kind = "shear"
name = "shear"
loaded_edge = "{edge}"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = {concentration}
seed = {seed}
n_el = 2
[strain]
{strain}
"#
    )
}

/// Stress from the top-edge reactions against `dU/d gamma / (W^2 h_ref)`
/// at every output step of a graded sweep (10 steps, 0.2 % to 30 %), the
/// derivative by central differences over `+-0.1 %` of the step's strain:
/// within 1e-4 (measured 7.2e-7). Energy = work: the energy density at
/// every step against the integral of the stress (Hermite cubic between
/// steps, from the stress and its derivative at both ends), within 1 %.
/// That is the rule's error over the graded steps, not round-off: measured
/// 2e-5 to 6e-4 up to 10 %, and 8.5e-3 at 17 %, after a step of 7.3 %
/// across the curve's stiffening (4.0e-3 at 30 %). It is set by the
/// curve, the same on every machine; a finer sweep would lower it.
#[test]
fn shear_stress_is_the_energy_derivative_and_energy_is_work() {
    let spec = SceneSpec::from_toml(&shear(
        3.0,
        2,
        "top",
        "max = 0.3\nfirst = 0.002\nsteps = 10",
    ))
    .unwrap();
    assert_eq!(spec.kind().name(), "shear");
    let mut scene = spec.build().unwrap();
    let outputs = scene.load_factors().unwrap();
    let h = 1e-3;
    let targets: Vec<f64> = outputs
        .iter()
        .flat_map(|&t| [t * (1.0 - h), t, t * (1.0 + h)])
        .collect();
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
    assert!(res.complete(), "{:?}", res.failure);
    let fields: Vec<_> = res
        .steps
        .iter()
        .map(|s| model.state(&s.u, s.load_factor))
        .collect();
    let m: Vec<Vec<f64>> = fields.iter().map(|f| scene.measure(f)).collect();
    let g: Vec<f64> = res.steps.iter().map(|s| load.at(s.load_factor)).collect();
    let (mut tau, mut dtau, mut w, mut gam) = (vec![], vec![], vec![], vec![]);
    let (mut fd_worst, mut work_worst) = (0.0f64, 0.0f64);
    for k in 0..outputs.len() {
        let (a, b, c) = (3 * k, 3 * k + 1, 3 * k + 2);
        let dw = (m[c][1] - m[a][1]) / (g[c] - g[a]);
        fd_worst = fd_worst.max((dw / m[b][0] - 1.0).abs());
        assert!(m[b][0] > 0.0, "step {k}: shear stress {}", m[b][0]);
        assert!(
            (dw / m[b][0] - 1.0).abs() < 1e-4,
            "step {k}, strain {:.4}: dW/dgamma {dw} vs stress {} Pa",
            g[b],
            m[b][0]
        );
        let shares = m[b][2] + m[b][3] + m[b][4];
        assert!((shares - 1.0).abs() < 1e-12, "shares sum to {shares}");
        tau.push(m[b][0]);
        dtau.push((m[c][0] - m[a][0]) / (g[c] - g[a]));
        w.push(m[b][1]);
        gam.push(g[b]);
    }
    // The first interval from the unloaded state: tau linear there.
    let mut work = 0.5 * gam[0] * tau[0];
    for k in 1..gam.len() {
        let d = gam[k] - gam[k - 1];
        work += d / 2.0 * (tau[k - 1] + tau[k]) + d * d / 12.0 * (dtau[k - 1] - dtau[k]);
        work_worst = work_worst.max((work / w[k] - 1.0).abs());
        assert!(
            (work / w[k] - 1.0).abs() < 0.01,
            "strain {:.4}: work {work} vs energy density {} J/m^3",
            gam[k],
            w[k]
        );
    }
    println!("dW/dgamma within {fd_worst:.1e} of the stress, work within {work_worst:.1e} of W");
}

/// The small-strain modulus `G0 = tau / gamma` at 0.05 % strain.
fn g0(concentration: f64, seed: u64, edge: &str) -> (f64, f64) {
    let spec = SceneSpec::from_toml(&shear(
        concentration,
        seed,
        edge,
        "max = 0.0005\nstep = 0.0005",
    ))
    .unwrap();
    let mut scene = spec.build().unwrap();
    assert_eq!(scene.measures()[0].name, MEASURES[0].name);
    let (gamma, m) = solve_scene(scene.as_mut());
    let SceneSpec::Shear(s) = &spec else {
        unreachable!()
    };
    let net = &s.0.network;
    let rho = net.line_density(s.0.material.radius_um);
    let affine = rho * s.0.material.section().ea / (8.0 * net.h_ref_um);
    (m[0][0] / gamma[0], affine)
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// `G0` below the affine bound `rho E A / (8 h_ref)` for every network, and
/// rising with concentration from 2 to 5 mg/ml: the mean of `ln G0` over
/// 4 seeds rises from each concentration to the next by more than 2
/// standard errors of the difference (Welch's one-sided test, from the
/// seeds' spread of `ln G0`). Measured: geometric means 19, 991, 5 098 and
/// 13 237 Pa, the rises 18, 7.5 and 11 standard errors. For the tightest
/// (7.5) a new random stream fails the bound with a probability of about
/// 5e-5 to 2e-4 (Monte Carlo over the t statistic's noncentrality 6.5-7.5
/// and 3-6 degrees of freedom). `G0` grows like a power of the
/// concentration, so the logarithm is the scale on which seeds spread
/// alike at every concentration.
#[test]
fn small_strain_modulus_is_below_affine_and_rises_with_concentration() {
    let mut means = Vec::new();
    for c in [2.0, 3.0, 4.0, 5.0] {
        let g: Vec<f64> = (1..=4)
            .map(|seed| {
                let (g, affine) = g0(c, seed, "top");
                assert!(
                    g > 0.0 && g < affine,
                    "{c} mg/ml seed {seed}: G0 {g} Pa vs affine {affine} Pa"
                );
                g.ln()
            })
            .collect();
        let (m, sd) = mean_std(&g);
        println!(
            "{c} mg/ml: G0 {:.0} Pa (geometric mean), ln G0 {m:.3} +- {sd:.3} over 4 seeds",
            m.exp()
        );
        means.push((c, (m, sd)));
    }
    for w in means.windows(2) {
        let ((c0, (m0, s0)), (c1, (m1, s1))) = (w[0], w[1]);
        let se = (s0 * s0 / 4.0 + s1 * s1 / 4.0).sqrt();
        println!(
            "{c0} -> {c1} mg/ml: ln G0 rises {:.1} standard errors",
            (m1 - m0) / se
        );
        assert!(
            m1 - m0 > 2.0 * se,
            "ln G0 {m0} +- {s0} at {c0} mg/ml, {m1} +- {s1} at {c1} mg/ml (standard error {se})"
        );
    }
}

/// Orientation: the same network turned by 90 degrees, `(x, y) -> (-y, x)`
/// (exact in floating point), its prescribed displacements turned with it,
/// so that the top edge moving along x becomes the left edge moving along
/// y. Measured by the scene's own nominal stress (the turned box read as a
/// box sheared along y), `G0 = tau / gamma` at 0.05 % is the original's to
/// 1e-10 and the energy to 1e-12 for each of 3 networks; what can differ is
/// the rounding of the turned chords' directions and the Newton iterates
/// (measured: 2-5e-12 in `G0`, 1-3e-14 in the energy). That the generator
/// makes networks alike along x and y is `networks.rs`'s
/// `fiber_orientations_are_uniform`.
#[test]
fn a_network_turned_by_90_degrees_has_the_same_modulus() {
    use fibernet_core::frame::Frame;
    use fibernet_core::loads::Loads;
    use fibernet_core::model::FrameModel;
    use fibernet_core::scene::network_box::{BoxLoad, BoxScene, Edge};
    for seed in 1..=3 {
        let SceneSpec::Shear(s) =
            SceneSpec::from_toml(&shear(3.0, seed, "top", "max = 0.0005\nstep = 0.0005")).unwrap()
        else {
            unreachable!()
        };
        let original = BoxScene::build_with(&s.0, BoxLoad::Shear).unwrap();
        let turn = |p: [f64; 2]| [-p[1], p[0]];
        let frame = &original.model.frame;
        let turned_frame = Frame {
            nodes: frame.nodes.iter().map(|&p| turn(p)).collect(),
            ..frame.clone()
        };
        let l = &original.model.loads;
        let mut loads = Loads {
            ties: l.ties.clone(),
            ..Loads::default()
        };
        for (&dof, &v) in &l.prescribed {
            let (node, c) = (dof / 3, dof % 3);
            let (ux, uy) = (
                l.prescribed.get(&(3 * node)).copied(),
                l.prescribed.get(&(3 * node + 1)).copied(),
            );
            let value = match (c, ux, uy) {
                (0, _, Some(uy)) => -uy,
                (1, Some(ux), _) => ux,
                (2, _, _) => v,
                _ => panic!("node {node}: only one translation prescribed"),
            };
            loads.prescribed.insert(dof, value);
        }
        assert!(l.forces.is_empty());
        let mut turned = original.clone();
        turned.model = FrameModel::new(turned_frame, loads).unwrap();
        turned.spec.loaded_edge = Edge::Right;
        let mut g0_energy = Vec::new();
        for mut scene in [original, turned] {
            let (gamma, m) = solve_scene(&mut scene);
            g0_energy.push((m[0][0] / gamma[0], m[0][1]));
        }
        let ((g, e), (gt, et)) = (g0_energy[0], g0_energy[1]);
        assert!(g > 0.0 && e > 0.0);
        assert!(
            ((gt - g) / g).abs() < 1e-10,
            "seed {seed}: G0 {g} Pa, turned {gt} Pa"
        );
        assert!(
            ((et - e) / e).abs() < 1e-12,
            "seed {seed}: energy density {e}, turned {et}"
        );
    }
}
