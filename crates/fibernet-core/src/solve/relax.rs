//! Nonlinear elimination of a concentrated residual: a local Newton solve
//! on the few unknowns that hold it, before the global factorisation.
//!
//! In a contracting network the residual of a predicted or partly
//! converged state sits in a handful of DOFs (the short elements beside a
//! cell, a fiber piece swinging between two buckled shapes): measured on
//! the default scene, 10 of 73 831 free DOFs held 90 % of `|R|^2` after the
//! predictor. A global Newton step then spends a factorisation of the whole
//! tangent on a local nonlinearity, and takes several (Cai and Li,
//! "Inexact Newton methods with restricted additive Schwarz based
//! nonlinear elimination", SIAM J. Sci. Comput. 33, 2011, for the idea:
//! eliminate the unknowns that make Newton stagnate by solving for them
//! with the others held).
//!
//! The unknowns `S`: the smallest set of free DOFs carrying a share
//! `share` of `|R|^2` (at most `max_seeds` of them), grown by `hops`
//! rings of the tangent's graph (one ring: every DOF sharing an element)
//! to at most `max_unknowns_share` of the free DOFs.
//! The elements depending on `S` with every other DOF held form a model of
//! their own ([`EnergyModel::restrict`]) whose energy differs from the
//! whole one by a constant; it is minimised by the safeguarded Newton
//! method (line search, flipped pivots, saddle escape) and the result kept
//! only where the whole energy fell. The global iteration then resumes at
//! the relaxed state, whose residual lies outside `S` (at its rim).
//! Measured (BENCHMARKS.md): two AR 16 cells to 90 % in 92 instead of 361
//! global iterations, 0.39x the time; the default scene 0.91x.

use std::time::Instant;

use super::newton::{Newton, NewtonOptions};
use super::{LevelStats, Minimizer};
use crate::assembly::Pattern;
use crate::model::EnergyModel;

/// Options of the local solve (`solver.newton.relax`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxOptions {
    /// Relax before a global factorisation where the conditions below hold.
    /// Default: `true`.
    pub enabled: bool,
    /// Only where the relative residual is above this.
    /// Default: `1e-6`.
    pub above_rel: f64,
    /// The seeds carry this share of `|R|^2`.
    /// Default: `0.999`.
    pub share: f64,
    /// At most this many seed DOFs (the largest, where more would be needed
    /// for `share`).
    /// Default: `5000`.
    pub max_seeds: usize,
    /// Rings of neighbours added around the seeds.
    /// Default: `10`.
    pub hops: usize,
    /// The local unknowns are at most this share of the free DOFs (the
    /// rings stop growing there).
    /// Default: `0.05`.
    pub max_unknowns_share: f64,
    /// Local solves per load level at most.
    /// Default: `16`.
    pub max_per_level: usize,
    /// Iteration limit of a local solve.
    /// Default: `30`.
    pub max_iterations: usize,
}

impl Default for RelaxOptions {
    fn default() -> Self {
        RelaxOptions {
            enabled: true,
            above_rel: 1e-6,
            share: 0.999,
            max_seeds: 5000,
            hops: 10,
            max_unknowns_share: 0.05,
            max_per_level: 16,
            max_iterations: 30,
        }
    }
}

/// What one local solve did.
#[derive(Debug, Clone, Copy, Default)]
pub struct Relaxed {
    /// Unknowns of the local problem.
    pub unknowns: usize,
    /// Its Newton iterations.
    pub iterations: usize,
    /// Whole-model energy decrease, pN um.
    pub energy_drop: f64,
}

/// The tangent's graph over the free DOFs (both triangles), built once per pattern.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    ptr: Vec<u32>,
    adj: Vec<u32>,
}

impl Graph {
    /// The symmetric adjacency of `pattern` (diagonal left out).
    pub fn new(pattern: &Pattern) -> Self {
        let n = pattern.dim();
        let mut count = vec![0u32; n + 1];
        for c in 0..n {
            for &r in &pattern.row_idx[pattern.col_ptr[c] as usize..pattern.col_ptr[c + 1] as usize]
            {
                if r as usize != c {
                    count[r as usize + 1] += 1;
                    count[c + 1] += 1;
                }
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut next = count.clone();
        let mut adj = vec![0u32; count[n] as usize];
        for c in 0..n {
            for &r in &pattern.row_idx[pattern.col_ptr[c] as usize..pattern.col_ptr[c + 1] as usize]
            {
                let r = r as usize;
                if r != c {
                    adj[next[r] as usize] = c as u32;
                    next[r] += 1;
                    adj[next[c] as usize] = r as u32;
                    next[c] += 1;
                }
            }
        }
        Graph { ptr: count, adj }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.ptr.len().saturating_sub(1)
    }

    /// True without vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn neighbours(&self, v: usize) -> &[u32] {
        &self.adj[self.ptr[v] as usize..self.ptr[v + 1] as usize]
    }
}

/// The seeds: the fewest DOFs holding `share` of `sum g_i^2`, at most
/// `max_seeds` of them (the largest); `None` for a zero or non-finite `g`.
pub fn seeds(g: &[f64], share: f64, max_seeds: usize) -> Option<Vec<u32>> {
    let total: f64 = g.iter().map(|v| v * v).sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let mut idx: Vec<u32> = (0..g.len() as u32).collect();
    let k = max_seeds.min(g.len());
    if k == 0 {
        return None;
    }
    let key = |i: &u32| std::cmp::Reverse(ordered(g[*i as usize] * g[*i as usize]));
    if k < idx.len() {
        idx.select_nth_unstable_by_key(k - 1, key);
        idx.truncate(k);
    }
    idx.sort_unstable_by_key(key);
    let mut acc = 0.0;
    for (n, &i) in idx.iter().enumerate() {
        acc += g[i as usize] * g[i as usize];
        if acc >= share * total {
            idx.truncate(n + 1);
            break;
        }
    }
    Some(idx)
}

/// A total order key for non-negative finite values.
fn ordered(v: f64) -> u64 {
    v.to_bits()
}

/// Mark the seeds and `hops` rings of their neighbours in `inside`, at most
/// `cap` in all (the seeds first, then ring by ring); returns how many are
/// marked.
pub fn grow(graph: &Graph, seeds: &[u32], hops: usize, cap: usize, inside: &mut [bool]) -> usize {
    inside.iter_mut().for_each(|v| *v = false);
    let mut front: Vec<u32> = Vec::new();
    for &s in seeds.iter().take(cap) {
        if !inside[s as usize] {
            inside[s as usize] = true;
            front.push(s);
        }
    }
    let mut count = front.len();
    'rings: for _ in 0..hops {
        let mut next = Vec::new();
        for &v in &front {
            for &w in graph.neighbours(v as usize) {
                if count >= cap {
                    break 'rings;
                }
                if !inside[w as usize] {
                    inside[w as usize] = true;
                    next.push(w);
                    count += 1;
                }
            }
        }
        front = next;
    }
    count
}

/// Minimise the energy over the unknowns marked in `inside`, the others
/// held: `u` is updated where the local solve lowered the energy. `newton`:
/// the options of the local Newton iterations (its own relaxation off).
pub fn relax(
    model: &dyn EnergyModel,
    u: &mut [f64],
    inside: &[bool],
    newton: &NewtonOptions,
    max_iterations: usize,
    stats: &mut LevelStats,
) -> Option<Relaxed> {
    let t = Instant::now();
    let mut r = model.restrict(u, inside)?;
    let mut local: Vec<f64> = r.free.iter().map(|&f| u[f as usize]).collect();
    let e0 = r.model.energy(&local);
    let mut options = *newton;
    options.relax.enabled = false;
    options.max_iterations = max_iterations;
    let mut solver = Newton::new(options);
    let (iterations, factorizations) = match solver.minimize(r.model.as_mut(), &mut local) {
        Ok(s) => (s.counts.iterations, s.counts.factorizations),
        Err(e) => (e.stats.counts.iterations, e.stats.counts.factorizations),
    };
    let e1 = r.model.energy(&local);
    stats.counts.local_solves += 1;
    stats.counts.local_iterations += iterations;
    stats.counts.local_factorizations += factorizations;
    let kept = e1.is_finite() && e1 < e0;
    if kept {
        for (&f, &v) in r.free.iter().zip(&local) {
            u[f as usize] = v;
        }
    }
    stats.time.local_s += t.elapsed().as_secs_f64();
    kept.then_some(Relaxed {
        unknowns: local.len(),
        iterations,
        energy_drop: e0 - e1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_the_fewest_carrying_the_share() {
        let g = [0.1, -3.0, 0.2, 2.0, 0.0, 0.05];
        // |g|^2: 9 and 4 of 13.0525: 0.9 needs both.
        assert_eq!(seeds(&g, 0.9, 10), Some(vec![1, 3]));
        assert_eq!(seeds(&g, 0.5, 10), Some(vec![1]));
        assert_eq!(seeds(&g, 0.9, 1), Some(vec![1]));
        assert_eq!(seeds(&[0.0; 3], 0.9, 3), None);
    }
}

#[cfg(test)]
mod grow_tests {
    use super::*;
    use crate::assembly::{DofMap, Pattern};
    use crate::loads::Loads;
    use crate::mesh::{ElementType, MeshRef};

    /// A chain of 10 nodes with one DOF each (node 0 fixed): rings are
    /// neighbours along it, and the cap stops them.
    #[test]
    fn rings_follow_the_graph_up_to_the_cap() {
        let nodes: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, 0.0]).collect();
        let conn: Vec<u32> = (0..9).flat_map(|i| [i, i + 1]).collect();
        let mesh = MeshRef {
            nodes: &nodes,
            element_type: ElementType::Beam2,
            connectivity: &conn,
        };
        let mut loads = Loads::new(1);
        loads.prescribed.insert(0, 0.0);
        let dofs = DofMap::new(10, &loads);
        let graph = Graph::new(&Pattern::new(mesh, &dofs));
        assert_eq!(graph.len(), 9);
        let mut inside = vec![false; 9];
        // Free index k is node k + 1.
        assert_eq!(grow(&graph, &[4], 2, 100, &mut inside), 5);
        let marked: Vec<usize> = (0..9).filter(|&i| inside[i]).collect();
        assert_eq!(marked, vec![2, 3, 4, 5, 6]);
        assert_eq!(grow(&graph, &[4], 2, 3, &mut inside), 3);
        assert_eq!(grow(&graph, &[0, 8], 1, 100, &mut inside), 4);
    }
}
