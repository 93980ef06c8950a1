//! DOF numbering, loads, the sparse pattern, the floppy check and the
//! solvers on an energy model that is not a beam frame: linear
//! constant-strain triangles (three nodes, two DOFs per node), written here
//! in a few lines against the `EnergyModel` interface.

use fibernet_core::assembly::{DofMap, Pattern};
use fibernet_core::loads::{Loads, UX, UY};
use fibernet_core::mesh::{ElementType, MeshRef};
use fibernet_core::model::{EnergyModel, Eval};
use fibernet_core::solve::floppy::check_restrained;
use fibernet_core::solve::{solve_path, Newton, NewtonOptions, StepOptions};
use fibernet_core::CoreError;
use nalgebra::{DMatrix, DVector, SMatrix};

type Mat6 = SMatrix<f64, 6, 6>;

/// A structured mesh of `nx x ny` squares on `[0, lx] x [0, ly]`, each cut into two triangles.
fn mesh(nx: usize, ny: usize, lx: f64, ly: f64) -> (Vec<[f64; 2]>, Vec<u32>) {
    let mut nodes = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            nodes.push([lx * i as f64 / nx as f64, ly * j as f64 / ny as f64]);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            tris.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.extend([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (nodes, tris)
}

/// Plane-stress stiffness `t A B^T D B` of a constant-strain triangle.
fn cst(p: [[f64; 2]; 3], e: f64, nu: f64) -> Mat6 {
    let [(x1, y1), (x2, y2), (x3, y3)] = p.map(|q| (q[0], q[1]));
    let area2 = (x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1);
    let b = [y2 - y3, y3 - y1, y1 - y2];
    let c = [x3 - x2, x1 - x3, x2 - x1];
    let mut bm = SMatrix::<f64, 3, 6>::zeros();
    for a in 0..3 {
        bm[(0, 2 * a)] = b[a] / area2;
        bm[(1, 2 * a + 1)] = c[a] / area2;
        bm[(2, 2 * a)] = c[a] / area2;
        bm[(2, 2 * a + 1)] = b[a] / area2;
    }
    let k = e / (1.0 - nu * nu);
    let d = SMatrix::<f64, 3, 3>::new(
        k,
        k * nu,
        0.0,
        k * nu,
        k,
        0.0,
        0.0,
        0.0,
        k * (1.0 - nu) / 2.0,
    );
    bm.transpose() * d * bm * (0.5 * area2)
}

/// Linear triangles as an energy model: `U = u^T K u / 2` over the full DOF vector.
struct Triangles {
    tris: Vec<u32>,
    ke: Vec<Mat6>,
    dofs: DofMap,
    pattern: Pattern,
    lambda: f64,
    full: Vec<f64>,
}

impl Triangles {
    fn new(nodes: Vec<[f64; 2]>, tris: Vec<u32>, loads: &Loads) -> Result<Self, CoreError> {
        let mesh = MeshRef {
            nodes: &nodes,
            element_type: ElementType::Tri3,
            connectivity: &tris,
        };
        check_restrained(mesh, loads)?;
        let dofs = DofMap::new(nodes.len(), loads);
        let pattern = Pattern::new(mesh, &dofs);
        let ke = tris
            .chunks(3)
            .map(|t| cst([0, 1, 2].map(|a| nodes[t[a] as usize]), 1000.0, 0.3))
            .collect();
        let n = dofs.n_dof();
        Ok(Triangles {
            tris,
            ke,
            dofs,
            pattern,
            lambda: 0.0,
            full: vec![0.0; n],
        })
    }

    fn element_dofs(&self, e: usize) -> [usize; 6] {
        let t = &self.tris[3 * e..3 * e + 3];
        [0, 1, 2, 3, 4, 5].map(|k| 2 * t[k / 2] as usize + k % 2)
    }

    fn eval(&mut self, u: &[f64], g: Option<&mut [f64]>, h: Option<&mut [f64]>) -> Eval {
        self.dofs.expand(u, self.lambda, &mut self.full);
        let mut f = vec![0.0; self.full.len()];
        let mut energy = 0.0;
        let mut h = h;
        if let Some(h) = h.as_deref_mut() {
            h.iter_mut().for_each(|v| *v = 0.0);
        }
        for e in 0..self.ke.len() {
            let d = self.element_dofs(e);
            let ue = nalgebra::SVector::<f64, 6>::from_fn(|k, _| self.full[d[k]]);
            let fe = self.ke[e] * ue;
            energy += 0.5 * ue.dot(&fe);
            for k in 0..6 {
                f[d[k]] += fe[k];
            }
            if let Some(h) = h.as_deref_mut() {
                let ke = self.ke[e];
                self.pattern.scatter(e, |a, b| ke[(a, b)], h);
            }
        }
        let scale = f.iter().map(|x| x * x).sum::<f64>().sqrt();
        if let Some(g) = g {
            for (k, &dof) in self.dofs.free_dofs.iter().enumerate() {
                g[k] = f[dof as usize];
            }
        }
        Eval {
            energy,
            force_scale: scale,
            force_noise: 0.0,
        }
    }
}

impl EnergyModel for Triangles {
    fn n_free(&self) -> usize {
        self.dofs.n_free()
    }
    fn set_load_factor(&mut self, lambda: f64) {
        self.lambda = lambda;
    }
    fn load_factor(&self) -> f64 {
        self.lambda
    }
    fn energy(&mut self, u: &[f64]) -> f64 {
        self.eval(u, None, None).energy
    }
    fn gradient(&mut self, u: &[f64], g: &mut [f64]) -> Eval {
        self.eval(u, Some(g), None)
    }
    fn hessian(&mut self, u: &[f64], g: &mut [f64], h: &mut [f64]) -> Eval {
        self.eval(u, Some(g), Some(h))
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn force_floor(&self) -> f64 {
        1e-13
    }
    fn length_scale(&self) -> f64 {
        1.0
    }
}

/// Left edge held in x (and its bottom node in y), right edge pulled to `delta`.
fn pulled(nodes: &[[f64; 2]], lx: f64, delta: f64) -> Loads {
    let mut loads = Loads::new(2);
    for (i, p) in nodes.iter().enumerate() {
        if p[0] == 0.0 {
            loads.prescribe(i as u32, UX, 0.0);
            if p[1] == 0.0 {
                loads.prescribe(i as u32, UY, 0.0);
            }
        } else if p[0] == lx {
            loads.prescribe(i as u32, UX, delta);
        }
    }
    loads
}

/// The pattern holds exactly the entries of the dense assembled matrix (its
/// upper triangle over the free DOFs), and its scatter positions put every
/// element entry where a dense assembly puts it.
#[test]
fn pattern_matches_dense_assembly_for_triangles() {
    let (nodes, tris) = mesh(3, 2, 3.0, 2.0);
    let loads = pulled(&nodes, 3.0, 0.1);
    let mut m = Triangles::new(nodes, tris, &loads).unwrap();
    let n = m.n_free();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; m.pattern.nnz()];
    m.set_load_factor(1.0);
    m.hessian(&vec![0.0; n], &mut g, &mut h);
    let mut dense = DMatrix::<f64>::zeros(n, n);
    for e in 0..m.ke.len() {
        let d = m.element_dofs(e);
        for a in 0..6 {
            for b in 0..6 {
                let (ra, cb) = (m.dofs.free_of[d[a]], m.dofs.free_of[d[b]]);
                if ra != u32::MAX && cb != u32::MAX {
                    dense[(ra as usize, cb as usize)] += m.ke[e][(a, b)];
                }
            }
        }
    }
    let mut from_pattern = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        for k in m.pattern.col_ptr[j] as usize..m.pattern.col_ptr[j + 1] as usize {
            let i = m.pattern.row_idx[k] as usize;
            from_pattern[(i, j)] = h[k];
            from_pattern[(j, i)] = h[k];
        }
    }
    assert_eq!(m.pattern.element_dofs(), 6);
    assert!((&from_pattern - &dense).abs().max() <= 1e-12 * dense.abs().max());
}

/// The patch test through Newton: a uniform stretch imposed on the ends of a
/// rectangle of linear triangles is reproduced everywhere,
/// `ux = eps x`, `uy = -nu eps y` (plane stress), to round-off; the
/// solution equals a dense solve of the same system.
#[test]
fn newton_solves_the_triangle_patch_test() {
    let (lx, eps, nu) = (3.0, 0.01, 0.3);
    let (nodes, tris) = mesh(6, 4, lx, 2.0);
    let loads = pulled(&nodes, lx, eps * lx);
    let mut m = Triangles::new(nodes.clone(), tris, &loads).unwrap();
    let mut newton = Newton::new(NewtonOptions::default());
    let u0 = vec![0.0; m.n_free()];
    let res = solve_path(
        &mut m,
        1,
        &u0,
        &mut newton,
        None,
        &StepOptions::default(),
        &mut |_| {},
    );
    assert!(res.complete(), "{:?}", res.failure);
    let u = &res.steps[0].u;
    m.dofs.expand(u, 1.0, &mut m.full);
    for (i, p) in nodes.iter().enumerate() {
        assert!((m.full[2 * i] - eps * p[0]).abs() < 1e-12, "ux at {p:?}");
        assert!(
            (m.full[2 * i + 1] + nu * eps * p[1]).abs() < 1e-12,
            "uy at {p:?}"
        );
    }
    // The same unknowns from a dense solve K_ff u_f = -K_fp u_p.
    let n = m.n_free();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; m.pattern.nnz()];
    m.hessian(&vec![0.0; n], &mut g, &mut h);
    let mut k = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        for p in m.pattern.col_ptr[j] as usize..m.pattern.col_ptr[j + 1] as usize {
            let i = m.pattern.row_idx[p] as usize;
            k[(i, j)] = h[p];
            k[(j, i)] = h[p];
        }
    }
    let x = k.lu().solve(&(-DVector::from_vec(g))).unwrap();
    for i in 0..n {
        assert!((x[i] - u[i]).abs() < 1e-12, "dof {i}: {} vs {}", x[i], u[i]);
    }
}

/// The floppy check on two-DOF nodes: an unconstrained mesh has three
/// rigid-body modes; one pinned node leaves the rotation; a pin and a
/// roller restrain it.
#[test]
fn floppy_modes_of_plane_meshes() {
    let (nodes, tris) = mesh(2, 2, 2.0, 2.0);
    let view = MeshRef {
        nodes: &nodes,
        element_type: ElementType::Tri3,
        connectivity: &tris,
    };
    let free = Loads::new(2);
    let e = check_restrained(view, &free).unwrap_err().to_string();
    assert!(e.contains("3 unrestrained rigid-body mode"), "{e}");
    let mut pin = Loads::new(2);
    pin.clamp(0);
    let e = check_restrained(view, &pin).unwrap_err().to_string();
    assert!(e.contains("1 unrestrained rigid-body mode"), "{e}");
    pin.prescribe(2, UY, 0.0);
    check_restrained(view, &pin).unwrap();
    assert_eq!(pin.component_name(5), "uy");
}
