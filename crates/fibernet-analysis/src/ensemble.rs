//! Ensembles over seeds: single realisations are noisy (10 to 250 elements
//! per ring were measured), so the ring energies of all seeds are pooled
//! before the ratio is taken; the spread of the per-seed zones is reported
//! beside the pooled one. A scene whose solver stopped early takes part in
//! the steps it reached: at step `k` the pool holds the members that have
//! it, and says how many they are.

use serde::{Deserialize, Serialize};

use crate::analysis::SceneAnalysis;
use crate::interaction::{critical_contraction, StripEnergy};
use crate::rings::Ring;
use crate::zone::{zone, Zone};

/// Ring profiles summed over realisations (same rings in each); the mean
/// and median of per-element ratios are count-weighted over them.
pub fn pool_rings(profiles: &[&[Ring]]) -> Vec<Ring> {
    let Some(first) = profiles.first() else {
        return Vec::new();
    };
    let mut out: Vec<Ring> = first
        .iter()
        .map(|r| Ring {
            median: f64::NAN,
            mean: f64::NAN,
            stretch: 0.0,
            bend: 0.0,
            total: 0.0,
            count: 0,
            ..*r
        })
        .collect();
    let mut weights = vec![(0.0, 0.0, 0.0, 0.0); out.len()];
    for p in profiles {
        for ((o, r), w) in out.iter_mut().zip(p.iter()).zip(weights.iter_mut()) {
            o.stretch += r.stretch;
            o.bend += r.bend;
            o.total += r.total;
            o.count += r.count;
            let c = r.count as f64;
            if r.mean.is_finite() && c > 0.0 {
                w.0 += c * r.mean;
                w.1 += c;
            }
            if r.median.is_finite() && c > 0.0 {
                w.2 += c * r.median;
                w.3 += c;
            }
        }
    }
    // The pooled mean is the mean over all seeds' elements; the pooled
    // median is approximated by the count-weighted mean of the seeds'
    // medians (the per-element values are not kept).
    for (o, w) in out.iter_mut().zip(weights) {
        o.mean = if w.1 > 0.0 { w.0 / w.1 } else { f64::NAN };
        o.median = if w.3 > 0.0 { w.2 / w.3 } else { f64::NAN };
    }
    out
}

/// Statistics of a quantity over seeds, "none" counted apart.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Seeds with a value.
    pub n: usize,
    /// Seeds with "none".
    pub n_none: usize,
    /// Mean of the values (NaN without any).
    pub mean: f64,
    /// Sample standard deviation (NaN with fewer than two).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// The spread of `values` (None = "none").
pub fn spread(values: &[Option<f64>]) -> Spread {
    let v: Vec<f64> = values.iter().flatten().copied().collect();
    let n = v.len();
    let mean = if n > 0 {
        v.iter().sum::<f64>() / n as f64
    } else {
        f64::NAN
    };
    let std = if n > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    Spread {
        n,
        n_none: values.len() - n,
        mean,
        std,
        min: v.iter().copied().fold(f64::NAN, f64::min),
        max: v.iter().copied().fold(f64::NAN, f64::max),
    }
}

/// Which profile of a scene analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// Polar LA sector.
    La,
    /// Polar SA sector.
    Sa,
    /// Tip cone, rings from the surface.
    LaCone,
}

/// The pooled zone and the per-seed spread of the zones (r / r0) at step `k`
/// of profile `which`, over the members that reached step `k` (their number
/// is the spread's `n + n_none`).
pub fn zone_of(members: &[&SceneAnalysis], k: usize, which: Profile) -> (Option<Zone>, Spread) {
    fn pick(m: &SceneAnalysis, k: usize, which: Profile) -> &[Ring] {
        match which {
            Profile::La => &m.la[k],
            Profile::Sa => &m.sa[k],
            Profile::LaCone => &m.la_cone[k],
        }
    }
    let profiles: Vec<&[Ring]> = members
        .iter()
        .filter(|m| m.contraction.len() > k)
        .map(|m| pick(m, k, which))
        .collect();
    let r0 = members.first().map(|m| m.r0_um).unwrap_or(1.0);
    let pooled = zone(&pool_rings(&profiles), r0);
    let per: Vec<Option<f64>> = profiles
        .iter()
        .map(|p| zone(p, r0).map(|z| z.r_over_r0))
        .collect();
    (pooled, spread(&per))
}

/// [`zone_of`] for the polar LA (`la`) or SA profile.
pub fn zone_ensemble(members: &[&SceneAnalysis], k: usize, la: bool) -> (Option<Zone>, Spread) {
    zone_of(members, k, if la { Profile::La } else { Profile::Sa })
}

/// The strip energies of two-cell members pooled bin by bin at every step
/// any of them reached (each step pools the members that have it), with
/// the contraction of those steps.
pub fn pooled_strip(members: &[&SceneAnalysis]) -> (Vec<f64>, Vec<StripEnergy>) {
    let with: Vec<&SceneAnalysis> = members
        .iter()
        .copied()
        .filter(|m| m.strip.is_some())
        .collect();
    let Some(longest) = with.iter().max_by_key(|m| m.contraction.len()) else {
        return (Vec::new(), Vec::new());
    };
    let steps = longest.contraction.len();
    let pooled = (0..steps)
        .map(|k| {
            let mut bins: Option<StripEnergy> = None;
            for m in &with {
                let Some(s) = m.strip.as_ref().and_then(|s| s.get(k)) else {
                    continue;
                };
                match &mut bins {
                    None => bins = Some(s.clone()),
                    Some(b) => {
                        for (b, o) in b.iter_mut().zip(s) {
                            b.0 += o.0;
                            b.1 += o.1;
                            b.2 += o.2;
                        }
                    }
                }
            }
            bins.unwrap_or_default()
        })
        .collect();
    (longest.contraction.clone(), pooled)
}

/// Pooled critical contraction of two-cell members (strip energies pooled
/// over the members at each step, the rule of [`critical_contraction`]) and
/// the spread of the per-seed critical contractions (same rule, one seed).
pub fn critical_ensemble(members: &[&SceneAnalysis]) -> (Option<f64>, Spread) {
    let per: Vec<Option<f64>> = members.iter().map(|m| m.critical_contraction).collect();
    let (contraction, pooled) = pooled_strip(members);
    (critical_contraction(&contraction, &pooled), spread(&per))
}
