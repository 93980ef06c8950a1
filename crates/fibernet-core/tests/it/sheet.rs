//! The neo-Hookean sheet through the solvers: the patch test, homogeneous
//! stretches against their closed forms, a contracting hole in a clamped
//! annulus against the linear solution with the elements' convergence
//! orders, energy = work, and Newton against FIRE.

use fibernet_core::continuum::sheet::{SheetMaterial, SheetModel};
use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::mesh::ElementType;
use fibernet_core::model::{EnergyModel, FieldModel};
use fibernet_core::solve::{
    solve_path, Fire, FireOptions, Minimizer, Newton, NewtonOptions, PathResult, StepOptions,
};

const MU: f64 = 300.0;
const H: f64 = 25.0;

fn material() -> SheetMaterial {
    SheetMaterial {
        mu_pa: MU,
        bulk_modulus_pa: None,
        thickness_um: H,
    }
}

fn solve(model: &mut SheetModel, steps: usize, m: &mut dyn Minimizer) -> PathResult {
    let u0 = vec![0.0; model.n_free()];
    let res = solve_path(
        model,
        steps,
        &u0,
        m,
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    if let Some(f) = &res.failure {
        panic!("{f}");
    }
    res
}

fn newton() -> Newton {
    Newton::new(NewtonOptions::default())
}

/// A structured mesh of the mapped grid `(s, t) in [0, 1] x [0, 1]` ->
/// `map(s, t)`, `ns x nt` cells each cut into two triangles (Tri6: mid-side
/// nodes on the mapped grid, so curved sides follow the map). `periodic`:
/// `t = 1` is `t = 0` (an annulus). Returns nodes, connectivity and the
/// grid index `(p, q)` of every node.
#[allow(clippy::type_complexity)]
fn grid(
    ns: usize,
    nt: usize,
    quadratic: bool,
    periodic: bool,
    map: impl Fn(f64, f64) -> [f64; 2],
) -> (Vec<[f64; 2]>, Vec<u32>, Vec<(usize, usize)>) {
    let k = if quadratic { 2 } else { 1 };
    let (np, nq) = (k * ns + 1, if periodic { k * nt } else { k * nt + 1 });
    let mut nodes = Vec::new();
    let mut at = Vec::new();
    for p in 0..np {
        for q in 0..nq {
            nodes.push(map(p as f64 / (k * ns) as f64, q as f64 / (k * nt) as f64));
            at.push((p, q));
        }
    }
    let id = |p: usize, q: usize| (p * nq + q % nq) as u32;
    let mut conn = Vec::new();
    for i in 0..ns {
        for j in 0..nt {
            let (p, q) = (k * i, k * j);
            if quadratic {
                conn.extend([
                    id(p, q),
                    id(p + 2, q),
                    id(p + 2, q + 2),
                    id(p + 1, q),
                    id(p + 2, q + 1),
                    id(p + 1, q + 1),
                ]);
                conn.extend([
                    id(p, q),
                    id(p + 2, q + 2),
                    id(p, q + 2),
                    id(p + 1, q + 1),
                    id(p + 1, q + 2),
                    id(p, q + 1),
                ]);
            } else {
                conn.extend([id(p, q), id(p + 1, q), id(p + 1, q + 1)]);
                conn.extend([id(p, q), id(p + 1, q + 1), id(p, q + 1)]);
            }
        }
    }
    (nodes, conn, at)
}

fn kind(quadratic: bool) -> ElementType {
    if quadratic {
        ElementType::Tri6
    } else {
        ElementType::Tri3
    }
}

/// Patch test: a uniform deformation imposed on the boundary of a
/// distorted mesh is reproduced inside to 1e-10 (both elements).
#[test]
fn patch_test() {
    for quadratic in [false, true] {
        let (nodes, conn, at) = grid(4, 3, quadratic, false, |s, t| {
            // A smooth distortion that keeps the boundary straight.
            let w = 0.15 * (std::f64::consts::PI * s).sin() * (std::f64::consts::PI * t).sin();
            [10.0 * s + 3.0 * w, 6.0 * t - 2.0 * w]
        });
        let (f11, f12, f21, f22) = (1.25, 0.15, -0.1, 0.85);
        let target = |p: [f64; 2]| {
            [
                (f11 - 1.0) * p[0] + f12 * p[1],
                f21 * p[0] + (f22 - 1.0) * p[1],
            ]
        };
        let k = if quadratic { 2 } else { 1 };
        let mut loads = Loads::new(2);
        for (i, &(p, q)) in at.iter().enumerate() {
            if p == 0 || q == 0 || p == 4 * k || q == 3 * k {
                let u = target(nodes[i]);
                loads
                    .prescribe(i as u32, UX, u[0])
                    .prescribe(i as u32, UY, u[1]);
            }
        }
        let mut model =
            SheetModel::new(nodes.clone(), kind(quadratic), conn, material(), loads).unwrap();
        let res = solve(&mut model, 3, &mut newton());
        let last = res.steps.last().unwrap();
        let f = model.state(&last.u, 1.0);
        let mut worst = 0.0f64;
        for (i, p) in nodes.iter().enumerate() {
            let u = target(*p);
            worst = worst.max((f.displacement[2 * i] - u[0]).abs());
            worst = worst.max((f.displacement[2 * i + 1] - u[1]).abs());
        }
        assert!(
            worst < 1e-10,
            "quadratic {quadratic}: worst nodal error {worst} um"
        );
    }
}

/// Uniaxial stretch `lambda` of a 10 x 4 um rectangle: the left edge held
/// in x, the right edge moved by `(lambda - 1) L`; transverse edges free
/// (one node held in y) gives `mu (lambda - lambda^-2)`, held in y gives
/// `mu (lambda - lambda^-3)`, both as the right edge's reaction over `W h`,
/// within 1e-9, the solver's tolerance (the elements reproduce the
/// homogeneous state exactly, so only the residual is left; measured up
/// to 1.3e-14).
#[test]
fn homogeneous_stretch_free_and_held() {
    let (lx, ly) = (10.0, 4.0);
    for held in [false, true] {
        for lambda in [1.5f64, 2.0] {
            let (nodes, conn, at) = grid(5, 2, true, false, |s, t| [lx * s, ly * t]);
            let mut loads = Loads::new(2);
            let mut right = Vec::new();
            for (i, &(p, q)) in at.iter().enumerate() {
                let i = i as u32;
                if p == 0 {
                    loads.prescribe(i, UX, 0.0);
                }
                if p == 10 {
                    loads.prescribe(i, UX, (lambda - 1.0) * lx);
                    right.push(i as usize);
                }
                let edge = q == 0 || q == 4;
                let corner = p == 0 && q == 0;
                if (held && edge) || corner {
                    loads.prescribe(i, UY, 0.0);
                }
            }
            let mut model =
                SheetModel::new(nodes, ElementType::Tri6, conn, material(), loads).unwrap();
            let res = solve(&mut model, 8, &mut newton());
            let f = model.state(&res.steps.last().unwrap().u, 1.0);
            let force: f64 = right.iter().map(|&i| f.reaction[2 * i]).sum();
            let nominal = force / (ly * H);
            let want = if held {
                MU * (lambda - lambda.powi(-3))
            } else {
                MU * (lambda - lambda.powi(-2))
            };
            println!(
                "held {held}, lambda {lambda}: stress {:.1e} off",
                nominal / want - 1.0
            );
            assert!(
                (nominal - want).abs() < 1e-9 * want,
                "held {held}, lambda {lambda}: {nominal} Pa against {want} Pa"
            );
        }
    }
}

/// The annulus `a <= r <= b` with its outer edge clamped and its hole
/// contracted by `eps`: displacement nodes and its exact linear solution
/// `u_r = A r + B / r` (any material: both edges have prescribed
/// displacements), `A = eps a^2 / (b^2 - a^2)`, `B = -A b^2`.
fn annulus(nr: usize, nt: usize, quadratic: bool, eps: f64) -> (SheetModel, Vec<[f64; 2]>, f64) {
    let (a, b) = (4.0, 16.0);
    let (nodes, conn, at) = grid(nr, nt, quadratic, true, |s, t| {
        let r = a + (b - a) * s;
        let th = 2.0 * std::f64::consts::PI * t;
        [r * th.cos(), r * th.sin()]
    });
    let k = if quadratic { 2 } else { 1 };
    let mut loads = Loads::new(2);
    for (i, &(p, _)) in at.iter().enumerate() {
        let x = nodes[i];
        if p == 0 {
            loads
                .prescribe(i as u32, UX, -eps * x[0])
                .prescribe(i as u32, UY, -eps * x[1]);
        } else if p == k * nr {
            loads
                .prescribe(i as u32, UX, 0.0)
                .prescribe(i as u32, UY, 0.0);
        }
    }
    let model = SheetModel::new(nodes.clone(), kind(quadratic), conn, material(), loads).unwrap();
    (model, nodes, a)
}

fn annulus_error(nr: usize, quadratic: bool) -> f64 {
    let eps = 1e-6;
    let (a, b) = (4.0f64, 16.0f64);
    let (mut model, nodes, _) = annulus(nr, 4 * nr, quadratic, eps);
    let res = solve(&mut model, 1, &mut newton());
    let f = model.state(&res.steps.last().unwrap().u, 1.0);
    let big_a = eps * a * a / (b * b - a * a);
    let big_b = -big_a * b * b;
    let mut worst = 0.0f64;
    for (i, x) in nodes.iter().enumerate() {
        let r = x[0].hypot(x[1]);
        let ur = big_a * r + big_b / r;
        let (ex, ey) = (ur * x[0] / r, ur * x[1] / r);
        let e = (f.displacement[2 * i] - ex).hypot(f.displacement[2 * i + 1] - ey);
        worst = worst.max(e);
    }
    worst / (eps * a)
}

/// The contracting hole against the linear solution: the nodal error falls
/// at the element's order between 8 and 16 rings (observed 1.91 for Tri3
/// and 3.52 for Tri6, asserted above 1.8 and 2.7), the nodal errors at 16
/// rings 2.3e-3 and 4.5e-5 of eps a (asserted below 0.05 and 4.5e-3).
#[test]
fn annulus_converges_at_the_elements_order() {
    for (quadratic, min_order, max_error) in [(false, 1.8, 0.05), (true, 2.7, 4.5e-3)] {
        let (e1, e2) = (annulus_error(8, quadratic), annulus_error(16, quadratic));
        let order = (e1 / e2).log2();
        eprintln!("quadratic {quadratic}: errors {e1:.3e} {e2:.3e}, order {order:.2}");
        assert!(
            order > min_order,
            "quadratic {quadratic}: errors {e1:.3e}, {e2:.3e}, order {order:.2}"
        );
        assert!(e2 < max_error, "quadratic {quadratic}: relative error {e2}");
    }
}

/// Energy = work along a large contraction (trapezoid rule over 40 steps:
/// 2e-4, measured 1.6e-6, the rule's error), and Newton and FIRE find the
/// same state (energy 1e-11, two solves; measured 1.2e-15).
#[test]
fn energy_equals_work_and_newton_agrees_with_fire() {
    let eps = 0.4;
    let steps = 40;
    let (mut model, _, _) = annulus(3, 12, true, eps);
    let res = solve(&mut model, steps, &mut newton());
    let presc = model.dofs.prescribed.clone();
    let mut work = 0.0;
    let mut prev = vec![0.0; presc.len()];
    for s in &res.steps {
        let f = model.state(&s.u, s.load_factor);
        let now: Vec<f64> = presc.iter().map(|&(d, _)| f.reaction[d as usize]).collect();
        for (k, &(_, v)) in presc.iter().enumerate() {
            work += 0.5 * (now[k] + prev[k]) * v / steps as f64;
        }
        prev = now;
    }
    let last = res.steps.last().unwrap();
    model.set_load_factor(1.0);
    let energy = model.energy(&last.u);
    println!("energy {energy}, work {work}: {:.1e}", work / energy - 1.0);
    assert!(
        (energy - work).abs() < 2e-4 * energy,
        "energy {energy} pN um, work {work} pN um"
    );
    let (mut fire_model, _, _) = annulus(3, 12, true, eps);
    let mut fire = Fire::new(FireOptions::default());
    let fres = solve(&mut fire_model, 4, &mut fire);
    fire_model.set_load_factor(1.0);
    let fe = fire_model.energy(&fres.steps.last().unwrap().u);
    println!("FIRE {fe}, Newton {energy}: {:.1e}", fe / energy - 1.0);
    assert!(
        (fe - energy).abs() < 1e-11 * energy,
        "FIRE {fe}, Newton {energy}"
    );
}

/// The total radial force on the hole of the annulus at a large contraction
/// (eps 0.5), on `nr` rings of Tri6.
fn hole_force(nr: usize) -> f64 {
    let (mut model, nodes, _) = annulus(nr, 4 * nr, true, 0.5);
    let res = solve(&mut model, 10, &mut newton());
    let f = model.state(&res.steps.last().unwrap().u, 1.0);
    let mut total = 0.0;
    for (i, x) in nodes.iter().enumerate() {
        let r = x[0].hypot(x[1]);
        if (r - 4.0).abs() < 1e-9 {
            // Inward pull the hole must exert: reaction along -x / r.
            total -= (f.reaction[2 * i] * x[0] + f.reaction[2 * i + 1] * x[1]) / r;
        }
    }
    total
}

/// The exact hole force of that annulus (`a` 4 um, `b` 16 um, outer edge
/// clamped, hole contracted by `eps`): the axisymmetric finite-strain
/// solution of the incompressible plane-stress neo-Hookean sheet,
/// `W = mu / 2 (l_r^2 + l_t^2 + l_r^-2 l_t^-2 - 3)` per reference volume.
/// With `r(R)`, `l_r = r'`, `l_t = r / R` and `p = R dW/dl_r`, equilibrium
/// is `dp/dR = dW/dl_t`; shooting on `l_r(a)` (bisection) with RK4 over
/// 4000 steps meets `r(b) = b`, and the inward force on the hole is
/// `2 pi h p(a)`.
fn exact_hole_force(eps: f64) -> f64 {
    let (a, b) = (4.0f64, 16.0f64);
    let w1 = |lr: f64, lt: f64| MU * (lr - 1.0 / (lr.powi(3) * lt * lt));
    let w2 = |lr: f64, lt: f64| MU * (lt - 1.0 / (lr * lr * lt.powi(3)));
    // l_r from dW/dl_r = q at l_t (increasing in l_r): Newton from `guess`.
    let stretch = |q: f64, lt: f64, guess: f64| {
        let mut l = guess;
        for _ in 0..60 {
            let f = w1(l, lt) - q;
            let df = MU * (1.0 + 3.0 / (l.powi(4) * lt * lt));
            let next = (l - f / df).max(0.5 * l);
            if (next - l).abs() < 1e-15 * l {
                return next;
            }
            l = next;
        }
        l
    };
    // r(b) for a shot l_r(a) = l0, and p(a).
    let shoot = |l0: f64| -> (f64, f64) {
        let n = 4000;
        let h = (b - a) / n as f64;
        let r_a = (1.0 - eps) * a;
        let p_a = a * w1(l0, r_a / a);
        let (mut r, mut p, mut lr) = (r_a, p_a, l0);
        let rhs = |rr: f64, y: [f64; 2], lr: &mut f64| -> [f64; 2] {
            let lt = y[0] / rr;
            *lr = stretch(y[1] / rr, lt, *lr);
            [*lr, w2(*lr, lt)]
        };
        for k in 0..n {
            let rr = a + h * k as f64;
            let y = [r, p];
            let k1 = rhs(rr, y, &mut lr);
            let k2 = rhs(
                rr + h / 2.0,
                [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
                &mut lr,
            );
            let k3 = rhs(
                rr + h / 2.0,
                [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
                &mut lr,
            );
            let k4 = rhs(rr + h, [y[0] + h * k3[0], y[1] + h * k3[1]], &mut lr);
            r += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            p += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        }
        (r, p_a)
    };
    let (mut lo, mut hi) = (1.0f64, 20.0f64);
    assert!(
        shoot(lo).0 < b && shoot(hi).0 > b,
        "the bracket holds the shot"
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid).0 < b {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-14 {
            break;
        }
    }
    2.0 * std::f64::consts::PI * H * shoot(0.5 * (lo + hi)).1
}

/// The shooting reference itself: at small contraction it is the linear
/// solution's hole force, `2 pi a h sigma_r(a)` with `E = 3 mu`, `nu = 1/2`:
/// `sigma_r(a) = 4 mu A (3/2 + b^2 / (2 a^2))`, `A = eps a^2 / (b^2 - a^2)`,
/// to 1e-5.
#[test]
fn the_shooting_reference_is_linear_at_small_contraction() {
    let (a, b, eps) = (4.0f64, 16.0f64, 1e-6);
    let big_a = eps * a * a / (b * b - a * a);
    let linear =
        2.0 * std::f64::consts::PI * a * H * 4.0 * MU * big_a * (1.5 + 0.5 * b * b / (a * a));
    let exact = exact_hole_force(eps);
    assert!(
        ((exact - linear) / linear).abs() < 1e-5,
        "shooting {exact}, linear {linear}"
    );
}

/// Large contraction (eps 0.5): the hole force on 4, 8 and 16 rings of Tri6
/// converges to the exact axisymmetric value (224 356 pN) at an observed
/// order above 2 (measured 2.6 and 3.1: errors 5.0e3, 8.4e2, 96 pN), and
/// the finest lies within 1e-3 of it (measured 4.3e-4).
#[test]
fn large_contraction_converges_to_the_exact_hole_force() {
    let exact = exact_hole_force(0.5);
    let f: Vec<f64> = [4, 8, 16].iter().map(|&n| hole_force(n)).collect();
    let e: Vec<f64> = f.iter().map(|x| (x - exact).abs()).collect();
    let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    eprintln!("hole forces {f:?} pN, exact {exact:.6e}, errors {e:?}, orders {orders:?}");
    assert!(orders.iter().all(|&p| p > 2.0), "orders {orders:?}");
    assert!(e[2] < 1e-3 * exact, "finest {} against {exact}", f[2]);
}
