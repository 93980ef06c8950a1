//! Two rules of Newton's (solve/newton.rs, docs/model.md section 5) on
//! models small enough to solve by hand:
//!
//! - convergence needs the Newton decrement `|R . du| <= energy_rel |U|`
//!   besides the residual test: with a force scale so large that the
//!   residual test holds from the start, the decrement alone decides; the
//!   accepted iterate meets it, and a looser `energy_rel` stops earlier at
//!   an iterate that does not;
//! - an exactly zero pivot (a singular tangent) is refactored as
//!   `K + 1e-13 D`, and the solve goes on to the closed-form minimum (a
//!   tangent singular along a direction the residual has no part in, as a
//!   network's mechanism that carries no force).

use fibernet_core::assembly::{DofMap, Pattern};
use fibernet_core::loads::Loads;
use fibernet_core::mesh::{ElementType, MeshRef};
use fibernet_core::model::{EnergyModel, Eval};
use fibernet_core::solve::{Minimizer, Newton, NewtonOptions, Tolerances};

/// Energy, gradient and dense Hessian of a state.
type EnergyFn = fn(&[f64]) -> (f64, Vec<f64>, Vec<Vec<f64>>);

/// `n` free unknowns (`n` nodes of one DOF, one element through them) with
/// energy, gradient and dense Hessian from `f`, and the force scale
/// `force_scale` reported with every residual.
struct Small {
    n: usize,
    f: EnergyFn,
    force_scale: f64,
    pattern: Pattern,
}

impl Small {
    fn new(n: usize, f: EnergyFn, force_scale: f64) -> Self {
        let nodes: Vec<[f64; 2]> = (0..n).map(|i| [i as f64, 0.0]).collect();
        // One element through the nodes, so the pattern is dense (for one
        // unknown: a beam from a held node).
        let (nodes, conn, ty, loads) = match n {
            1 => {
                let mut loads = Loads::new(1);
                loads.prescribe(0, 0, 0.0);
                (
                    vec![[0.0, 0.0], [1.0, 0.0]],
                    vec![0u32, 1],
                    ElementType::Beam2,
                    loads,
                )
            }
            2 => (nodes, vec![0u32, 1], ElementType::Beam2, Loads::new(1)),
            _ => panic!("1 or 2 unknowns"),
        };
        let dofs = DofMap::new(nodes.len(), &loads);
        let mesh = MeshRef {
            nodes: &nodes,
            element_type: ty,
            connectivity: &conn,
        };
        Small {
            n,
            f,
            force_scale,
            pattern: Pattern::new(mesh, &dofs),
        }
    }
}

impl EnergyModel for Small {
    fn n_free(&self) -> usize {
        self.n
    }
    fn set_load_factor(&mut self, _: f64) {}
    fn load_factor(&self) -> f64 {
        1.0
    }
    fn energy(&mut self, u: &[f64]) -> f64 {
        (self.f)(u).0
    }
    fn gradient(&mut self, u: &[f64], g: &mut [f64]) -> Eval {
        let (e, d, _) = (self.f)(u);
        g.copy_from_slice(&d);
        Eval {
            energy: e,
            force_scale: self.force_scale,
            force_noise: 0.0,
        }
    }
    fn hessian(&mut self, u: &[f64], g: &mut [f64], h: &mut [f64]) -> Eval {
        let (_, _, k) = (self.f)(u);
        let p = &self.pattern;
        for c in 0..self.n {
            for q in p.col_ptr[c] as usize..p.col_ptr[c + 1] as usize {
                h[q] = k[p.row_idx[q] as usize][c];
            }
        }
        self.gradient(u, g)
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn force_floor(&self) -> f64 {
        0.0
    }
    fn length_scale(&self) -> f64 {
        1.0
    }
}

/// `U = x^4 / 4 + x^2 / 2 - x`: one minimum, at the real root of
/// `x^3 + x - 1`.
fn quartic(u: &[f64]) -> (f64, Vec<f64>, Vec<Vec<f64>>) {
    let x = u[0];
    (
        x.powi(4) / 4.0 + x * x / 2.0 - x,
        vec![x.powi(3) + x - 1.0],
        vec![vec![3.0 * x * x + 1.0]],
    )
}

/// The root of `x^3 + x - 1` (Cardano).
fn quartic_root() -> f64 {
    let s = (31.0f64 / 108.0).sqrt();
    (0.5 + s).cbrt() + (0.5 - s).cbrt()
}

/// The decrement `|R K^-1 R|` of `quartic` at `x`, in closed form.
fn decrement(x: f64) -> f64 {
    let r = x.powi(3) + x - 1.0;
    r * r / (3.0 * x * x + 1.0)
}

/// Minimise from `u`: the iterations and the decrement `|R . du|` of the
/// accepted iterate (Newton then takes that last step `du` before it
/// returns, so the state returned is one quadratic step further).
fn solve(model: &mut Small, u: &mut [f64], energy_rel: f64) -> (usize, f64) {
    let mut newton = Newton::new(NewtonOptions {
        tolerances: Tolerances {
            residual_rel: 1e-9,
            energy_rel,
        },
        ..NewtonOptions::default()
    });
    match newton.minimize(model, u) {
        Ok(s) => (s.counts.iterations, s.energy_change),
        Err(e) => panic!("{:?}", e.failure),
    }
}

#[test]
fn the_newton_decrement_decides_convergence_when_the_residual_test_holds_at_once() {
    // |R| <= 1e-9 * 1e12 from the first iterate on (|R(0)| = 1).
    let mut model = Small::new(1, quartic, 1e12);
    let root = quartic_root();
    assert!((root.powi(3) + root - 1.0).abs() < 1e-15);
    let u_min = quartic(&[root]).0.abs();
    let mut tight = [0.0];
    let (it_tight, dec_tight) = solve(&mut model, &mut tight, 1e-12);
    // The accepted iterate's decrement (the solver's, and the closed form's
    // at the state before the last step) meets the tight bound ...
    assert!(dec_tight <= 1e-12 * u_min, "decrement {dec_tight:e}");
    // ... and the state after the last quadratic step is the root to
    // round-off (measured 2e-15).
    assert!(
        (tight[0] - root).abs() < 1e-13,
        "{} against {root}",
        tight[0]
    );
    assert!(decrement(tight[0]) <= 1e-12 * u_min);
    let mut loose = [0.0];
    let (it_loose, dec_loose) = solve(&mut model, &mut loose, 1e-3);
    assert!(
        it_loose < it_tight,
        "the looser decrement stops earlier: {it_loose} against {it_tight} iterations"
    );
    assert!(dec_loose <= 1e-3 * u_min, "decrement {dec_loose:e}");
    assert!(
        dec_loose > 1e-12 * u_min,
        "the loose run's accepted iterate would have passed the tight decrement: {dec_loose:e}"
    );
}

/// `U = (x + y)^2 / 2 + (x - y)^4 / 4 - (x + y)`: at the origin the tangent
/// is `[[1, 1], [1, 1]]`, singular (its second pivot is `1 - 1 = 0`
/// exactly), with the residual `(-1, -1)` orthogonal to its null vector
/// `(1, -1)`, as a network's residual is to a mechanism that carries no
/// force; the minimum is `x - y = 0`, `x + y = 1`: `(1/2, 1/2)`, where the
/// tangent is singular again.
fn singular_start(u: &[f64]) -> (f64, Vec<f64>, Vec<Vec<f64>>) {
    let (s, d) = (u[0] + u[1], u[0] - u[1]);
    let q = 3.0 * d * d;
    (
        s * s / 2.0 + d.powi(4) / 4.0 - s,
        vec![s + d.powi(3) - 1.0, s - d.powi(3) - 1.0],
        vec![vec![1.0 + q, 1.0 - q], vec![1.0 - q, 1.0 + q]],
    )
}

#[test]
fn a_zero_pivot_is_shifted_and_newton_reaches_the_minimum() {
    let mut model = Small::new(2, singular_start, 1.0);
    let mut newton = Newton::new(NewtonOptions::default());
    let mut u = [0.0, 0.0];
    let stats = newton
        .minimize(&mut model, &mut u)
        .unwrap_or_else(|e| panic!("{:?}", e.failure));
    assert!(
        stats.counts.zero_pivots >= 1,
        "the start's tangent must meet a zero pivot: {:?}",
        stats.counts
    );
    assert!(
        (u[0] - 0.5).abs() < 1e-8 && (u[1] - 0.5).abs() < 1e-8,
        "minimum (1/2, 1/2), reached {u:?}"
    );
    // The shift makes the zero pivot positive and no other negative. The
    // 1e-8 is not the convergence criteria's (along the null direction the
    // energy is quartic: they bound x - y to about 1e-3) but the shifted
    // 2 x 2 factor's exact arithmetic, which keeps x = y to round-off
    // (measured 2.5e-14).
    assert_eq!(stats.final_negative_pivots, 0);
}
