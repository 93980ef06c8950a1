//! The quasi-static path (solve/stepping.rs, solve/flow.rs) on models whose
//! path is known in closed form: between limit points the state follows
//! its stable branch; past one it is the end of the gradient flow from the
//! last stable state, whatever the output steps.
//!
//! - The shallow von Mises truss under a dead load (a double well tilted by
//!   the load): the upright branch ends at a fold, the truss snaps through
//!   to the inverted branch; both branches are roots of a cubic (Cardano).
//! - A particle pulled through a periodic potential by a soft spring (the
//!   Prandtl-Tomlinson model of stick-slip): past the fold of its well the
//!   flow runs downhill to the next well, while a Newton step from the
//!   fold, where the tangent vanishes, lands wells away.

use fibernet_core::assembly::{DofMap, Pattern};
use fibernet_core::loads::Loads;
use fibernet_core::mesh::{ElementType, MeshRef};
use fibernet_core::model::{EnergyModel, Eval};
use fibernet_core::solve::{
    solve_path, Fire, FireOptions, Minimizer, Newton, NewtonOptions, PathResult, StepOptions,
};

/// One unknown `x` with energy `f(x, lambda) = [U, U', U'']`.
struct Scalar {
    f: fn(f64, f64) -> [f64; 3],
    lambda: f64,
    pattern: Pattern,
}

impl Scalar {
    fn new(f: fn(f64, f64) -> [f64; 3]) -> Self {
        // Two nodes of one DOF each, the first held: one free unknown.
        let nodes = [[0.0, 0.0], [1.0, 0.0]];
        let conn = [0u32, 1];
        let mut loads = Loads::new(1);
        loads.prescribe(0, 0, 0.0);
        let dofs = DofMap::new(2, &loads);
        let mesh = MeshRef {
            nodes: &nodes,
            element_type: ElementType::Beam2,
            connectivity: &conn,
        };
        Scalar {
            f,
            lambda: 0.0,
            pattern: Pattern::new(mesh, &dofs),
        }
    }
}

impl EnergyModel for Scalar {
    fn n_free(&self) -> usize {
        1
    }
    fn set_load_factor(&mut self, lambda: f64) {
        self.lambda = lambda;
    }
    fn load_factor(&self) -> f64 {
        self.lambda
    }
    fn energy(&mut self, u: &[f64]) -> f64 {
        (self.f)(u[0], self.lambda)[0]
    }
    fn gradient(&mut self, u: &[f64], g: &mut [f64]) -> Eval {
        let [e, d, _] = (self.f)(u[0], self.lambda);
        g[0] = d;
        Eval {
            energy: e,
            force_scale: 1.0,
            force_noise: 0.0,
        }
    }
    fn hessian(&mut self, u: &[f64], g: &mut [f64], h: &mut [f64]) -> Eval {
        let [_, _, k] = (self.f)(u[0], self.lambda);
        h[0] = k;
        self.gradient(u, g)
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn force_floor(&self) -> f64 {
        1e-14
    }
    fn length_scale(&self) -> f64 {
        1.0
    }
}

fn path(
    model: &mut Scalar,
    x0: f64,
    steps: usize,
    primary: &mut dyn Minimizer,
    options: StepOptions,
) -> PathResult {
    let r = solve_path(model, steps, &[x0], primary, None, &options, &mut |_| {});
    assert!(r.complete(), "{:?}", r.failure);
    r
}

/// The shallow von Mises truss, scaled: `U = x^4/4 - x^2/2 - c x` with
/// `c = lambda C`; the fold (`c* = 2 / (3 sqrt 3)`, where `U' = U'' = 0` at
/// `x = -1/sqrt 3`) lies at `lambda* = 0.45` (between output steps).
const LAMBDA_STAR: f64 = 0.45;
const C: f64 = 0.384_900_179_459_750_5 / LAMBDA_STAR; // 2 / (3 sqrt 3) / lambda*

fn truss(x: f64, lambda: f64) -> [f64; 3] {
    let c = lambda * C;
    [
        x.powi(4) / 4.0 - x * x / 2.0 - c * x,
        x.powi(3) - x - c,
        3.0 * x * x - 1.0,
    ]
}

/// The roots of `x^3 - x - c = 0` (Cardano): three real ones (ascending)
/// below the fold, one above.
fn cubic_roots(c: f64) -> Vec<f64> {
    let s = 2.0 / 3f64.sqrt();
    let q = 1.5 * 3f64.sqrt() * c; // (3 sqrt 3 / 2) c
    if q.abs() < 1.0 {
        let t = q.acos() / 3.0;
        let mut r: Vec<f64> = (0..3)
            .map(|k| s * (t - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos())
            .collect();
        r.sort_by(f64::total_cmp);
        r
    } else {
        vec![s * q.signum() * (q.abs().acosh() / 3.0).cosh()]
    }
}

/// The truss from its upright well (`x = -1`) under a load rising to
/// `1 / 0.45` times the fold load: up to the fold every output state is the smallest root
/// of the cubic, past it the only root (the inverted truss), to 1e-8,
/// with 10, 7 and 24 output steps alike; one snap is recorded within the
/// load tolerance (`path_tolerance / 8` of the spacing) of the fold (and at
/// most one point more just before it, releasing under 1e-3 of the snap's
/// energy), with the energy of the snap, `U(-1/sqrt 3) - U(2/sqrt 3) = 3/4`
/// at the fold, within 2 % (the flow runs up to one load tolerance past
/// it). Newton and FIRE as the primary method give the same states.
#[test]
fn von_mises_truss_snaps_through_at_its_fold() {
    let opts = StepOptions::default();
    for steps in [10usize, 7, 24] {
        for fire in [false, true] {
            let mut model = Scalar::new(truss);
            let mut newton = Newton::new(NewtonOptions::default());
            let mut f = Fire::new(FireOptions::default());
            let primary: &mut dyn Minimizer = if fire { &mut f } else { &mut newton };
            let r = path(&mut model, -1.0, steps, primary, opts);
            for s in &r.steps {
                let roots = cubic_roots(s.load_factor * C);
                let expected = if s.load_factor < LAMBDA_STAR {
                    roots[0]
                } else {
                    *roots.last().unwrap()
                };
                // The residual tolerance 1e-9 over U'' (0.35 at the output
                // step nearest the fold) bounds the state's error.
                assert!(
                    (s.u[0] - expected).abs() < 1e-8,
                    "{steps} steps, fire {fire}: at load {} x = {} against {expected}",
                    s.load_factor,
                    s.u[0]
                );
            }
            // One snap; any other point is the flow run where the branch
            // curves too sharply for the predictor just before the fold,
            // releasing next to no energy (docs/model.md).
            let snaps: Vec<_> = r
                .limit_points
                .iter()
                .filter(|p| p.energy_released > 1e-3 * 0.75)
                .collect();
            assert_eq!(
                snaps.len(),
                1,
                "{steps} steps, fire {fire}: {:?}",
                r.limit_points
            );
            assert!(r.limit_points.len() <= 2, "{:?}", r.limit_points);
            let p = snaps[0];
            let tolerance = opts.path_tolerance / 8.0 / steps as f64;
            assert!(
                p.load_factor_before <= LAMBDA_STAR + 1e-12
                    && p.load_factor >= LAMBDA_STAR
                    && p.load_factor - p.load_factor_before <= tolerance * (1.0 + 1e-9),
                "{steps} steps: {p:?}"
            );
            assert!(
                (p.energy_released - 0.75).abs() < 0.02 * 0.75,
                "{steps} steps, fire {fire}: released {}",
                p.energy_released
            );
            let crossed: usize = r.steps.iter().map(|s| s.counts.limit_points).sum();
            assert_eq!(crossed, r.limit_points.len());
        }
    }
}

/// The Prandtl-Tomlinson particle: `U = A (1 - cos 2 pi x) / (2 pi)^2 +
/// k (x - lambda X)^2 / 2` (wells at the integers, `A = 1`, a soft spring
/// `k = 0.15` dragged to `X = 1.5`). Its first well ends at a fold near
/// `lambda = 0.88`; the flow from there runs downhill to the first minimum
/// to its right (the second well, near `x = 1`), found here independently by
/// bisection on `U'` between the fold and `x = 1.5`. With path control the
/// last state is that minimum for 4 and 9 output steps; without it, the
/// Newton step from the converged state before the fold (a coarse load
/// step that crosses it) lands in another well. The test can fail: the
/// uncontrolled path is asserted to end elsewhere.
#[test]
fn past_a_fold_the_flow_reaches_the_near_well() {
    fn pt(x: f64, lambda: f64) -> [f64; 3] {
        let (k, big_x) = (0.15, 1.5);
        let w = 2.0 * std::f64::consts::PI;
        let d = x - lambda * big_x;
        [
            (1.0 - (w * x).cos()) / (w * w) + 0.5 * k * d * d,
            (w * x).sin() / w + k * d,
            (w * x).cos() + k,
        ]
    }
    // The fold of the first well: U'' = 0 at x* = acos(-k) / 2 pi, where U' = 0.
    let xs = (-0.15f64).acos() / (2.0 * std::f64::consts::PI);
    let lam_star =
        (xs + (2.0 * std::f64::consts::PI * xs).sin() / (2.0 * std::f64::consts::PI * 0.15)) / 1.5;
    assert!((0.8..0.95).contains(&lam_star), "{lam_star}");
    // The near well at lambda = 1: the first root of U' right of x*, by bisection.
    let (mut a, mut b) = (xs + 0.5, 1.25);
    assert!(pt(a, 1.0)[1] < 0.0 && pt(b, 1.0)[1] > 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if pt(m, 1.0)[1] < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    let near = 0.5 * (a + b);
    for steps in [4usize, 9] {
        let mut model = Scalar::new(pt);
        let mut newton = Newton::new(NewtonOptions::default());
        let r = path(&mut model, 0.0, steps, &mut newton, StepOptions::default());
        let last = r.steps.last().unwrap().u[0];
        println!(
            "{steps} steps: x = {last} (near well {near}), {:?}",
            r.limit_points
        );
        assert!(
            (last - near).abs() < 1e-9,
            "{steps} steps: {last} against {near}"
        );
        assert_eq!(r.limit_points.len(), 1);
        let p = &r.limit_points[0];
        assert!(
            p.load_factor_before < lam_star && p.load_factor >= lam_star,
            "{p:?}"
        );
    }
    let mut model = Scalar::new(pt);
    let mut newton = Newton::new(NewtonOptions::default());
    let r = path(
        &mut model,
        0.0,
        4,
        &mut newton,
        StepOptions::default().uncontrolled(),
    );
    let last = r.steps.last().unwrap().u[0];
    println!("uncontrolled: x = {last}");
    assert!(
        (last - near).abs() > 0.5,
        "the uncontrolled path ended in the near well too: {last}"
    );
}

/// `path_tolerance` is validated (in (0, 1), or inf for no control), `inf`
/// is accepted as a TOML number or the string "inf", and survives the JSON
/// a result file stores the scene's parameters in.
#[test]
fn path_tolerance_is_checked_and_round_trips() {
    use fibernet_core::params::solver::SolverSpec;
    let parse = |text: &str| -> SolverSpec { toml::from_str(text).unwrap() };
    for text in [
        "[stepping]\npath_tolerance = inf",
        "[stepping]\npath_tolerance = \"inf\"",
    ] {
        let s = parse(text);
        assert_eq!(s.stepping.path_tolerance, f64::INFINITY, "{text}");
        s.validate("solver").unwrap();
        let json = serde_json::to_string(&s).unwrap();
        let back: SolverSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s, "{json}");
    }
    let s = parse("[stepping]\npath_tolerance = 0.125");
    let back: SolverSpec = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back.stepping.path_tolerance, 0.125);
    for (bad, rule) in [
        ("0.0", "must be in [0.001, 1)"),
        ("1e-300", "must be in [0.001, 1)"),
        ("1.5", "must be in [0.001, 1)"),
        ("-inf", "must be in [0.001, 1)"),
        ("nan", "must be in [0.001, 1)"),
    ] {
        let s = parse(&format!("[stepping]\npath_tolerance = {bad}"));
        let e = s.validate("solver").unwrap_err().to_string();
        assert!(
            e.contains("solver.stepping.path_tolerance") && e.contains(rule),
            "{bad}: {e}"
        );
    }
    assert!(toml::from_str::<SolverSpec>("[stepping]\npath_tolerance = \"big\"").is_err());
}

/// The drag of the flow (the HRZ lumping of a uniform drag per unit length
/// or area): on a chain of beams of lengths 1 and 2 clamped at one end, the
/// middle node's translations take (1 + 2) / 2 and its rotation
/// (1 + 8) / 78, the free end 2 / 2 and 8 / 78; on one Tri6 of area 1/2
/// with two corners clamped, the free corner takes A / 19 and each mid-side
/// node 16 A / 57 (the six sum to the area per direction).
#[test]
fn drag_lumps_length_and_area() {
    use fibernet_core::continuum::sheet::{SheetMaterial, SheetModel};
    use fibernet_core::frame::Frame;
    use fibernet_core::model::FrameModel;
    use fibernet_core::params::material::{BeamTheory, Material};
    let section = Material {
        young_modulus_pa: 2.0e8,
        poisson_ratio: 0.3,
        radius_um: 0.125,
        beam: BeamTheory::Timoshenko,
    }
    .section();
    let frame = Frame::uniform(
        vec![[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]],
        vec![[0, 1], [1, 2]],
        section,
    );
    let mut loads = Loads::new(3);
    loads.clamp(0);
    let model = FrameModel::new(frame, loads).unwrap();
    let mut d = vec![0.0; model.n_free()];
    model.drag(&mut d);
    let expected = [1.5, 1.5, 9.0 / 78.0, 1.0, 1.0, 8.0 / 78.0];
    assert_eq!(d.len(), expected.len());
    for (got, want) in d.iter().zip(expected) {
        assert!((got - want).abs() < 1e-15, "{d:?}");
    }
    let mut t = vec![false; model.n_free()];
    model.translations(&mut t);
    assert_eq!(t, [true, true, false, true, true, false]);

    let nodes = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [0.0, 1.0],
        [0.5, 0.0],
        [0.5, 0.5],
        [0.0, 0.5],
    ];
    let mut loads = Loads::new(2);
    loads.clamp(0).clamp(1);
    let sheet = SheetModel::new(
        nodes,
        ElementType::Tri6,
        vec![0, 1, 2, 3, 4, 5],
        SheetMaterial {
            mu_pa: 1.0,
            bulk_modulus_pa: None,
            thickness_um: 1.0,
        },
        loads,
    )
    .unwrap();
    let mut d = vec![0.0; sheet.n_free()];
    sheet.drag(&mut d);
    let a = 0.5;
    // Free: corner 2 and the three midsides (the element's three corners
    // and three midsides lump 3 / 19 + 48 / 57 = 1 of its area).
    let expected: Vec<f64> = [a / 19.0, a / 19.0]
        .into_iter()
        .chain(std::iter::repeat_n(16.0 * a / 57.0, 6))
        .collect();
    assert_eq!(d.len(), expected.len());
    for (got, want) in d.iter().zip(expected) {
        assert!((got - want).abs() < 1e-15, "{d:?}");
    }
}
