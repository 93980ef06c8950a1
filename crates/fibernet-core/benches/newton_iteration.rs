//! Cost of one Newton iteration against one numeric factorisation, on a
//! frame of about 1e5 DOF: a perturbed triangulated lattice (33 489 nodes,
//! 99 k elements, r = 0.125 um beams of 1 um) with its edge clamped and a
//! central disc of nodes pulled 20 % towards the centre, like a contracting
//! cell. Run with `cargo bench -p fibernet-core --bench newton_iteration`.

use std::time::Instant;

use fibernet_core::frame::Frame;
use fibernet_core::loads::{Loads, THETA, UX, UY};
use fibernet_core::model::{EnergyModel, FrameModel};
use fibernet_core::params::material::Material;
use fibernet_core::solve::linear::{FactorPath, SparseSolver};
use fibernet_core::solve::{Minimizer, Newton, NewtonOptions};

fn lattice(k: usize) -> FrameModel {
    let mut state: u64 = 12345;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let id = |i: usize, j: usize| (j * k + i) as u32;
    let mut nodes = Vec::with_capacity(k * k);
    for j in 0..k {
        for i in 0..k {
            let edge = i == 0 || j == 0 || i == k - 1 || j == k - 1;
            let jit = if edge { 0.0 } else { 0.3 };
            nodes.push([i as f64 + jit * rnd(), j as f64 + jit * rnd()]);
        }
    }
    let mut elements = Vec::new();
    for j in 0..k {
        for i in 0..k {
            if i + 1 < k {
                elements.push([id(i, j), id(i + 1, j)]);
            }
            if j + 1 < k {
                elements.push([id(i, j), id(i, j + 1)]);
                if i + 1 < k {
                    elements.push([id(i, j), id(i + 1, j + 1)]);
                }
            }
        }
    }
    let section = Material::default().section();
    let mut loads = Loads::default();
    let c = (k - 1) as f64 / 2.0;
    let radius = k as f64 / 10.0;
    for j in 0..k {
        for i in 0..k {
            let p = nodes[j * k + i];
            if i == 0 || j == 0 || i == k - 1 || j == k - 1 {
                loads.clamp(id(i, j));
            } else if (p[0] - c).hypot(p[1] - c) < radius {
                loads.prescribe(id(i, j), UX, -0.2 * (p[0] - c));
                loads.prescribe(id(i, j), UY, -0.2 * (p[1] - c));
                loads.prescribe(id(i, j), THETA, 0.0);
            }
        }
    }
    FrameModel::new(Frame::uniform(nodes, elements, section), loads).unwrap()
}

fn best<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let t = Instant::now();
    // LATTICE=N: an N x N lattice instead of the default 183 x 183.
    let side = std::env::var("LATTICE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(183);
    let mut model = lattice(side);
    let t_build = t.elapsed().as_secs_f64();
    let n = model.n_free();
    let nnz = model.pattern().nnz();
    let t = Instant::now();
    let mut solver = SparseSolver::new(model.pattern()).unwrap();
    let t_symbolic = t.elapsed().as_secs_f64();
    model.set_load_factor(0.05);
    let u = vec![0.0; n];
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; nnz];
    let t_assemble = best(5, || model.hessian(&u, &mut g, &mut h));
    let t_gradient = best(5, || model.gradient(&u, &mut g));
    let t_ldlt = best(5, || solver.factor_ldlt(&h, 0.0).unwrap());
    let t_llt = best(5, || solver.factor_llt(&h));
    solver.factor_ldlt(&h, 0.0).unwrap();
    let mut x = vec![0.0; n];
    let b: Vec<f64> = g.iter().map(|v| -v).collect();
    let t_solve = best(5, || solver.solve(&b, &mut x));
    // A whole load level of the safeguarded Newton method.
    let mut newton = Newton::new(NewtonOptions::default());
    let mut uu = u.clone();
    let t = Instant::now();
    let stats = newton.minimize(&mut model, &mut uu).unwrap();
    let t_level = t.elapsed().as_secs_f64();
    let iters = stats.counts.iterations.max(1);
    // The next level, with the symbolic analysis already held.
    model.set_load_factor(0.10);
    let t = Instant::now();
    let stats2 = newton.minimize(&mut model, &mut uu).unwrap();
    let t_level2 = t.elapsed().as_secs_f64();
    println!("frame: {} nodes, {} elements, {n} free DOFs, {nnz} stored tangent entries (upper), factor {} values", model.frame.n_nodes(), model.frame.n_elements(), solver.factor_nnz());
    println!("build model + pattern       {:8.1} ms", 1e3 * t_build);
    println!(
        "symbolic analysis (AMD)     {:8.1} ms  (once per structure)",
        1e3 * t_symbolic
    );
    println!("assemble R and K            {:8.1} ms", 1e3 * t_assemble);
    println!("assemble R only             {:8.1} ms", 1e3 * t_gradient);
    println!("numeric LDL^T               {:8.1} ms", 1e3 * t_ldlt);
    println!("numeric LL^T                {:8.1} ms", 1e3 * t_llt);
    println!("solve + residual check      {:8.1} ms", 1e3 * t_solve);
    println!(
        "Newton level: {} iterations, {} factorisations, {:.1} ms per iteration = {:.2} x one numeric LDL^T",
        stats.counts.iterations,
        stats.counts.factorizations,
        1e3 * t_level / iters as f64,
        t_level / iters as f64 / t_ldlt
    );
    println!(
        "next level (symbolic reused): {} iterations, {} factorisations, {:.1} ms per iteration = {:.2} x one numeric LDL^T",
        stats2.counts.iterations,
        stats2.counts.factorizations,
        1e3 * t_level2 / stats2.counts.iterations.max(1) as f64,
        t_level2 / stats2.counts.iterations.max(1) as f64 / t_ldlt
    );
    // The factorisation paths on the same tangent (same pattern, same values).
    println!("path        symbolic   LDL^T    solve   factor values  block flop ratio");
    for path in [
        FactorPath::Blocked,
        FactorPath::Simplicial,
        FactorPath::Supernodal,
    ] {
        let t = Instant::now();
        let mut s = SparseSolver::with_path(model.pattern(), path).unwrap();
        let t_sym = t.elapsed().as_secs_f64();
        let t_f = best(5, || s.factor_ldlt(&h, 0.0).unwrap());
        let t_s = best(5, || s.solve(&b, &mut x));
        println!(
            "{:<10} {:7.1} ms {:6.1} ms {:6.1} ms {:>10}  {}",
            format!("{path:?}"),
            1e3 * t_sym,
            1e3 * t_f,
            1e3 * t_s,
            s.factor_nnz(),
            s.flop_ratio().map_or("-".into(), |r| format!("{r:.1}"))
        );
    }
}
