//! Phase diagrams assembled from scene analyses: the single-cell zone of
//! influence over aspect ratio x contraction (paper Figure 5) and the
//! two-cell critical contraction over aspect ratio x separation (Figure 6e),
//! both pooled over seeds with the per-seed spread.

use serde::{Deserialize, Serialize};

use crate::analysis::SceneAnalysis;
use crate::ensemble::{critical_ensemble, zone_ensemble, zone_of, Profile, Spread};

/// The single-cell phase diagram.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SingleCellPhase {
    /// Aspect ratios (rows).
    pub aspect_ratios: Vec<f64>,
    /// Contractions (columns).
    pub contraction: Vec<f64>,
    /// Pooled LA zone, r / r0 from the centre; NaN for "none".
    pub zone_la: Vec<Vec<f64>>,
    /// Pooled SA zone, r / r0; NaN for "none".
    pub zone_sa: Vec<Vec<f64>>,
    /// Pooled LA zone in the tip cone with rings from the surface, r / r0; NaN for "none".
    pub zone_la_cone: Vec<Vec<f64>>,
    /// Per-seed spread of the LA zone (`n + n_none` seeds reached the step).
    pub spread_la: Vec<Vec<Spread>>,
    /// Seeds per aspect ratio.
    pub seeds: Vec<usize>,
    /// Seeds pooled in each cell (those that reached the step).
    pub seeds_pooled: Vec<Vec<usize>>,
}

/// The two-cell phase diagram.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TwoCellPhase {
    /// Aspect ratios (rows).
    pub aspect_ratios: Vec<f64>,
    /// Separations, um (columns).
    pub separations_um: Vec<f64>,
    /// Pooled critical contraction; NaN where no tract formed.
    pub critical: Vec<Vec<f64>>,
    /// Per-seed spread.
    pub spread: Vec<Vec<Spread>>,
    /// Largest contraction reached per cell (a NaN means: not even there).
    pub max_contraction: Vec<Vec<f64>>,
    /// Seeds pooled in each cell.
    pub seeds_pooled: Vec<Vec<usize>>,
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup();
    v
}

/// The single-cell diagram from the single-cell analyses: the contraction
/// axis of the longest scene, each cell pooling the seeds that reached it.
pub fn single_cell(scenes: &[SceneAnalysis]) -> Option<SingleCellPhase> {
    let singles: Vec<&SceneAnalysis> = scenes
        .iter()
        .filter(|s| s.separation_um.is_none())
        .collect();
    if singles.is_empty() {
        return None;
    }
    let ars = sorted_unique(singles.iter().map(|s| s.aspect_ratio).collect());
    let contraction = singles
        .iter()
        .max_by_key(|s| s.contraction.len())
        .map(|s| s.contraction.clone())
        .unwrap_or_default();
    let steps = contraction.len();
    let mut p = SingleCellPhase {
        aspect_ratios: ars.clone(),
        contraction,
        zone_la: vec![],
        zone_sa: vec![],
        zone_la_cone: vec![],
        spread_la: vec![],
        seeds: vec![],
        seeds_pooled: vec![],
    };
    for ar in ars {
        let members: Vec<&SceneAnalysis> = singles
            .iter()
            .copied()
            .filter(|s| s.aspect_ratio == ar)
            .collect();
        let (mut la, mut sa, mut sp, mut cone) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut pooled = Vec::new();
        for k in 0..steps {
            let (z, s) = zone_ensemble(&members, k, true);
            la.push(z.map_or(f64::NAN, |z| z.r_over_r0));
            pooled.push(s.n + s.n_none);
            sp.push(s);
            cone.push(
                zone_of(&members, k, Profile::LaCone)
                    .0
                    .map_or(f64::NAN, |z| z.r_over_r0),
            );
            sa.push(
                zone_ensemble(&members, k, false)
                    .0
                    .map_or(f64::NAN, |z| z.r_over_r0),
            );
        }
        p.zone_la.push(la);
        p.zone_sa.push(sa);
        p.zone_la_cone.push(cone);
        p.spread_la.push(sp);
        p.seeds.push(members.len());
        p.seeds_pooled.push(pooled);
    }
    Some(p)
}

/// The two-cell diagram from the two-cell analyses.
pub fn two_cell(scenes: &[SceneAnalysis]) -> Option<TwoCellPhase> {
    let twos: Vec<&SceneAnalysis> = scenes
        .iter()
        .filter(|s| s.separation_um.is_some())
        .collect();
    if twos.is_empty() {
        return None;
    }
    let ars = sorted_unique(twos.iter().map(|s| s.aspect_ratio).collect());
    let ds = sorted_unique(twos.iter().filter_map(|s| s.separation_um).collect());
    let mut p = TwoCellPhase {
        aspect_ratios: ars.clone(),
        separations_um: ds.clone(),
        critical: vec![],
        spread: vec![],
        max_contraction: vec![],
        seeds_pooled: vec![],
    };
    for &ar in &ars {
        let (mut row, mut srow, mut mrow, mut nrow) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for &d in &ds {
            let members: Vec<&SceneAnalysis> = twos
                .iter()
                .copied()
                .filter(|s| s.aspect_ratio == ar && s.separation_um == Some(d))
                .collect();
            let (c, s) = critical_ensemble(&members);
            row.push(c.unwrap_or(f64::NAN));
            srow.push(s);
            nrow.push(members.len());
            mrow.push(
                members
                    .iter()
                    .filter_map(|m| m.contraction.last().copied())
                    .fold(f64::NAN, f64::max),
            );
        }
        p.critical.push(row);
        p.spread.push(srow);
        p.max_contraction.push(mrow);
        p.seeds_pooled.push(nrow);
    }
    Some(p)
}
