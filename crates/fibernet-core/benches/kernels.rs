//! Kernel micro-benchmarks (criterion): one corotational beam element
//! (state, force, tangent, round-off weights), and the assembly passes of
//! the default cell scene (energy only; residual; residual and tangent) on
//! its 27 596 elements, and the numeric factorisation and solve of its
//! tangent on the node-block and faer's simplicial path.
//! `cargo bench -p fibernet-core --bench kernels`.
// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use fibernet_core::beam::corotate;
use fibernet_core::model::EnergyModel;
use fibernet_core::params::material::Material;
use fibernet_core::scene::{CellScene, CellSceneSpec};
use fibernet_core::solve::linear::{FactorPath, SparseSolver};

fn element(c: &mut Criterion) {
    let sec = Material::default().section();
    let x2 = [0.35, 0.12];
    let d = [1e-3, -2e-3, 0.01, 1.3e-3, -1.7e-3, -0.02];
    c.bench_function("beam: corotate + force + tangent", |b| {
        b.iter(|| {
            let st = corotate(&sec, [0.0, 0.0], black_box(x2), black_box(&d));
            (st.force(), st.tangent())
        })
    });
    c.bench_function("beam: corotate + energy", |b| {
        b.iter(|| corotate(&sec, [0.0, 0.0], black_box(x2), black_box(&d)).energy_total())
    });
}

fn assembly(c: &mut Criterion) {
    let spec = CellSceneSpec::from_toml(include_str!(
        "../../../data/scenes/single-cell-ar1-100um.toml"
    ))
    .expect("the default scene parses");
    let mut scene = CellScene::build(&spec).expect("the default scene builds");
    let model = &mut scene.model;
    model.set_load_factor(0.5);
    let n = model.n_free();
    // A state away from zero: a tenth of the load's displacement pattern.
    let u: Vec<f64> = (0..n).map(|i| 1e-3 * ((i % 7) as f64 - 3.0)).collect();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; model.pattern().nnz()];
    let mut group = c.benchmark_group("default scene assembly (27 596 elements)");
    group.sample_size(30);
    group.bench_function("energy", |b| b.iter(|| model.energy(black_box(&u))));
    group.bench_function("residual", |b| {
        b.iter(|| model.gradient(black_box(&u), &mut g))
    });
    group.bench_function("residual and tangent", |b| {
        b.iter(|| model.hessian(black_box(&u), &mut g, &mut h))
    });
    group.finish();
    // The tangent at that state, factored and solved on each path.
    model.hessian(&u, &mut g, &mut h);
    let b: Vec<f64> = g.iter().map(|v| -v).collect();
    let mut x = vec![0.0; n];
    let mut group = c.benchmark_group("default scene tangent (73 831 DOFs)");
    group.sample_size(30);
    for (name, path) in [
        ("node blocks", FactorPath::Blocked),
        ("faer simplicial", FactorPath::Simplicial),
    ] {
        let mut solver = SparseSolver::with_path(model.pattern(), path).unwrap();
        group.bench_function(format!("LDL^T, {name}"), |bn| {
            bn.iter(|| solver.factor_ldlt(black_box(&h), 0.0).unwrap())
        });
        solver.factor_ldlt(&h, 0.0).unwrap();
        group.bench_function(format!("solve with residual check, {name}"), |bn| {
            bn.iter(|| solver.solve(black_box(&b), &mut x))
        });
    }
    group.finish();
}

criterion_group!(benches, element, assembly);
criterion_main!(benches);
