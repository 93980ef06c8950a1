//! Detection of unrestrained rigid-body modes before any factorisation.
//!
//! A connected frame with rigid joints, and a connected plane continuum, has
//! exactly three zero-energy modes: the plane rigid-body motions
//! `t_x = (1, 0, [0])`, `t_y = (0, 1, [0])` and the rotation about the
//! centroid `r = (-(y - y_c) / s, (x - x_c) / s, [1])` at every node (`s`
//! the component size, for scaling; the bracketed rotation component exists
//! for beam nodes only). They are restrained when the 3 columns restricted to
//! the prescribed DOFs of the component have rank 3; the rank is read from
//! the eigenvalues of their 3x3 Gram matrix. Connectivity is by elements of
//! any arity.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::error::CoreError;
use crate::loads::{Loads, THETA, UX, UY};
use crate::mesh::MeshRef;

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

/// Connected components of the mesh's node graph: a component id per node.
pub fn components(mesh: MeshRef<'_>) -> Vec<u32> {
    components_with(mesh, std::iter::empty())
}

/// Connected components of the node graph of the elements and of the
/// node pairs `joined` (tied nodes move together under a rigid motion).
pub fn components_with(mesh: MeshRef<'_>, joined: impl Iterator<Item = (u32, u32)>) -> Vec<u32> {
    let n = mesh.nodes.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let join = |parent: &mut Vec<u32>, i: u32, j: u32| {
        let (a, b) = (find(parent, i), find(parent, j));
        if a != b {
            parent[a.max(b) as usize] = a.min(b);
        }
    };
    for e in 0..mesh.n_elements() {
        let ids = mesh.element(e);
        for &j in &ids[1..] {
            join(&mut parent, ids[0], j);
        }
    }
    for (i, j) in joined {
        join(&mut parent, i, j);
    }
    (0..n as u32).map(|i| find(&mut parent, i)).collect()
}

/// Fail with [`CoreError::Floppy`] when some component of the mesh keeps a
/// rigid-body mode that the prescribed DOFs do not remove.
pub fn check_restrained(mesh: MeshRef<'_>, loads: &Loads) -> Result<(), CoreError> {
    let d = loads.dofs_per_node as u32;
    let comp = components_with(mesh, loads.ties.iter().map(|(&s, &m)| (s / d, m / d)));
    let n = mesh.nodes.len();
    // Centroid, size and node count per component root.
    let mut sum = vec![[0.0f64; 3]; n];
    for (i, &c) in comp.iter().enumerate() {
        let p = mesh.nodes[i];
        sum[c as usize][0] += p[0];
        sum[c as usize][1] += p[1];
        sum[c as usize][2] += 1.0;
    }
    let mut size = vec![0.0f64; n];
    for (i, &c) in comp.iter().enumerate() {
        let s = sum[c as usize];
        let (xc, yc) = (s[0] / s[2], s[1] / s[2]);
        let p = mesh.nodes[i];
        size[c as usize] = size[c as usize].max((p[0] - xc).hypot(p[1] - yc));
    }
    let mut gram = vec![Matrix3::<f64>::zeros(); n];
    let mut n_prescribed = vec![0usize; n];
    for &dof in loads.prescribed.keys() {
        let (node, component) = loads.split(dof);
        let node = node as usize;
        let c = comp[node] as usize;
        let s = sum[c];
        let (xc, yc) = (s[0] / s[2], s[1] / s[2]);
        let scale = size[c].max(f64::MIN_POSITIVE);
        let p = mesh.nodes[node];
        let row = match component {
            UX => [1.0, 0.0, -(p[1] - yc) / scale],
            UY => [0.0, 1.0, (p[0] - xc) / scale],
            THETA => [0.0, 0.0, 1.0],
            _ => [0.0, 0.0, 0.0],
        };
        let v = nalgebra::Vector3::from(row);
        gram[c] += v * v.transpose();
        n_prescribed[c] += 1;
    }
    for c in 0..n {
        if comp[c] as usize != c {
            continue;
        }
        let eig = SymmetricEigen::new(gram[c]).eigenvalues;
        let max = eig.iter().cloned().fold(0.0, f64::max);
        let free_modes = eig.iter().filter(|&&l| l <= 1e-10 * max.max(1.0)).count();
        if free_modes > 0 {
            let nodes = sum[c][2] as usize;
            return Err(CoreError::Floppy(format!(
                "the connected part of {nodes} node(s) containing node {c} has {free_modes} \
                 unrestrained rigid-body mode(s) ({} prescribed DOF(s) in it); fix or \
                 prescribe more of its DOFs, or remove it",
                n_prescribed[c]
            )));
        }
    }
    Ok(())
}
