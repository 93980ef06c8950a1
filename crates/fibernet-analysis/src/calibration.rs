//! The calibration map (a map, not a fit): the shear ensembles of networks
//! given by line density (not concentration) over the two numbers that set
//! a network's dimensionless response, `L / l_c` and
//! `kappa = (r_f / (2 l_c))^2`, with the knees and `W(10 %)` mapped to
//! 3 mg/ml.
//!
//! Scaling: the beams are linear elastic, so a network scaled in all its
//! lengths by `s` (fiber length, crosslink spacing, radius, box) at fixed
//! strain has its energy scaled by `E s^3`; with the slab depth `h_ref`
//! fixed, energy densities and stresses scale as `E s`, knee strains not
//! at all. At 3 mg/ml a network of given `kappa` has the crosslink spacing
//! `l_c = phi h_ref / (2 pi^2 kappa)` (from `rho = phi h_ref / (pi r^2)`,
//! `l_c = pi / (2 rho)` and `r = 2 l_c sqrt(kappa)`; `phi = c v_c`), so a
//! simulated point of spacing `l_sim` maps to 3 mg/ml with
//! `s = l_c / l_sim`: `W_3mg(10 %) = s W_sim(10 %)` at the simulated `E`,
//! and `E_50 = E 50 J/m^3 / W_3mg(10 %)` is the fiber modulus that gives
//! the paper's 50 J/m^3. A knee matches the paper's ~10 % when it lies
//! within 30 % of it (the report's rule).

use serde::{Deserialize, Serialize};

use fibernet_core::params::scene::COLLAGEN_SPECIFIC_VOLUME_ML_PER_G;

use crate::rheology::RheologyGroup;

/// The paper's knee strain (Appendix B).
pub const PAPER_KNEE: f64 = 0.10;
/// The paper's energy density at 10 % shear, J/m^3 (Sec. 3.1).
pub const PAPER_W10_J_M3: f64 = 50.0;
/// The concentration the paper's cells sit in, mg/ml.
pub const PAPER_CONCENTRATION_MG_ML: f64 = 3.0;
/// The range of fiber moduli "a few 100 MPa" is read as, Pa.
pub const FEW_100_MPA: (f64, f64) = (1.0e8, 1.0e9);

/// Whether `knee` matches the paper's (within 30 %).
pub fn matches_paper(knee: f64) -> bool {
    knee.is_finite() && (knee - PAPER_KNEE).abs() <= 0.3 * PAPER_KNEE
}

/// One point of the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationPoint {
    /// `L / l_c`.
    pub length_over_spacing: f64,
    /// `kappa`.
    pub kappa: f64,
    /// Members of the ensemble.
    pub seeds: usize,
    /// Energy knee of the mean curve (NaN: none).
    pub knee_energy: f64,
    /// Stretching dominates from the first step on.
    pub stretch_from_start: bool,
    /// Stiffening knee of the mean curve (NaN: none).
    pub knee_modulus: f64,
    /// `W(10 %)` as simulated, J/m^3.
    pub w10_sim_j_m3: f64,
    /// The simulated crosslink spacing, um.
    pub spacing_sim_um: f64,
    /// The fiber modulus simulated, Pa.
    pub young_sim_pa: f64,
    /// The slab depth, um.
    pub h_ref_um: f64,
    /// The largest strain of the sweep.
    #[serde(default)]
    pub strain_max: f64,
}

impl CalibrationPoint {
    /// The crosslink spacing of this point at 3 mg/ml, um.
    pub fn spacing_3mg_um(&self) -> f64 {
        let phi = PAPER_CONCENTRATION_MG_ML * 1e-3 * COLLAGEN_SPECIFIC_VOLUME_ML_PER_G;
        phi * self.h_ref_um / (2.0 * std::f64::consts::PI.powi(2) * self.kappa)
    }

    /// Its fiber radius at 3 mg/ml, um.
    pub fn radius_3mg_um(&self) -> f64 {
        2.0 * self.spacing_3mg_um() * self.kappa.sqrt()
    }

    /// Its fiber length at 3 mg/ml, um.
    pub fn length_3mg_um(&self) -> f64 {
        self.length_over_spacing * self.spacing_3mg_um()
    }

    /// `W(10 %)` at 3 mg/ml and the simulated modulus, J/m^3.
    pub fn w10_3mg_j_m3(&self) -> f64 {
        self.w10_sim_j_m3 * self.spacing_3mg_um() / self.spacing_sim_um
    }

    /// The fiber modulus that gives `W(10 %) = 50 J/m^3` at 3 mg/ml, Pa.
    pub fn young_for_paper_w10_pa(&self) -> f64 {
        self.young_sim_pa * PAPER_W10_J_M3 / self.w10_3mg_j_m3()
    }
}

/// The map over `L / l_c` (columns) x `kappa` (rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationMap {
    /// Column values, increasing.
    pub length_over_spacing: Vec<f64>,
    /// Row values, increasing.
    pub kappa: Vec<f64>,
    /// Points `[row][column]` (None where the grid has no ensemble).
    pub points: Vec<Vec<Option<CalibrationPoint>>>,
}

/// Rounded to 3 significant digits, so realisations of one grid value meet.
fn key(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let d = 10f64.powf(x.abs().log10().floor() - 2.0);
    (x / d).round() * d
}

fn unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The map of the ensembles given by line density, when they span at
/// least two values of each number.
pub fn map(groups: &[RheologyGroup]) -> Option<CalibrationMap> {
    let pts: Vec<CalibrationPoint> = groups
        .iter()
        .filter(|g| g.network.concentration_mg_ml.is_none())
        .map(|g| CalibrationPoint {
            length_over_spacing: key(g.network.length_over_spacing()),
            kappa: key(g.network.kappa()),
            seeds: g.ids.len(),
            knee_energy: g.pooled.knee_energy_strain.unwrap_or(f64::NAN),
            stretch_from_start: g.pooled.stretch_dominated_from_start,
            knee_modulus: g.pooled.knee_modulus_strain.unwrap_or(f64::NAN),
            w10_sim_j_m3: g.pooled.w10.unwrap_or(f64::NAN),
            spacing_sim_um: g.network.crosslink_spacing_um,
            young_sim_pa: g.network.young_modulus_pa,
            h_ref_um: g.network.h_ref_um,
            strain_max: g.strain.last().copied().unwrap_or(f64::NAN),
        })
        .collect();
    let xs = unique(pts.iter().map(|p| p.length_over_spacing).collect());
    let ys = unique(pts.iter().map(|p| p.kappa).collect());
    if xs.len() < 2 || ys.len() < 2 {
        return None;
    }
    let mut grid = vec![vec![None; xs.len()]; ys.len()];
    for p in pts {
        let i = xs.iter().position(|&x| x == p.length_over_spacing)?;
        let j = ys.iter().position(|&y| y == p.kappa)?;
        grid[j][i] = Some(p);
    }
    Some(CalibrationMap {
        length_over_spacing: xs,
        kappa: ys,
        points: grid,
    })
}

impl CalibrationMap {
    /// A map of one number per point (NaN where there is none).
    pub fn values(&self, f: impl Fn(&CalibrationPoint) -> f64) -> Vec<Vec<f64>> {
        self.points
            .iter()
            .map(|row| {
                row.iter()
                    .map(|p| p.as_ref().map_or(f64::NAN, &f))
                    .collect()
            })
            .collect()
    }

    /// The points whose knee (energy definition, or stiffening with
    /// `modulus`) matches the paper's.
    pub fn matching(&self, modulus: bool) -> Vec<&CalibrationPoint> {
        self.points
            .iter()
            .flatten()
            .flatten()
            .filter(|p| {
                matches_paper(if modulus {
                    p.knee_modulus
                } else {
                    p.knee_energy
                })
            })
            .collect()
    }

    /// The point closest to the paper's knee by both definitions (the sum
    /// of the absolute log ratios; a missing knee counts as far off),
    /// preferring points that match by both.
    pub fn best(&self) -> Option<&CalibrationPoint> {
        let off = |k: f64| {
            if k.is_finite() && k > 0.0 {
                (k / PAPER_KNEE).ln().abs()
            } else {
                10.0
            }
        };
        let score = |p: &CalibrationPoint| {
            let both = matches_paper(p.knee_energy) && matches_paper(p.knee_modulus);
            (if both { 0.0 } else { 100.0 }) + off(p.knee_energy) + off(p.knee_modulus)
        };
        self.points
            .iter()
            .flatten()
            .flatten()
            .filter(|p| p.w10_sim_j_m3.is_finite())
            .min_by(|a, b| score(a).total_cmp(&score(b)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(lc_sim: f64, kappa: f64, w: f64) -> CalibrationPoint {
        CalibrationPoint {
            length_over_spacing: 7.0,
            kappa,
            seeds: 2,
            knee_energy: 0.1,
            stretch_from_start: false,
            knee_modulus: 0.12,
            w10_sim_j_m3: w,
            spacing_sim_um: lc_sim,
            young_sim_pa: 2e8,
            h_ref_um: 25.0,
            strain_max: 0.5,
        }
    }

    /// The 3 mg/ml realisation of the paper's own network (r = 0.125 um at
    /// 3 mg/ml: l_c = 1.408 um, kappa = 1.97e-3) is itself; energy density
    /// scales with the spacing; E_50 makes W(10 %) = 50. Closed-form
    /// scalings: 1e-12 relative (measured 0).
    #[test]
    fn mapping_to_3_mg_ml() {
        let lc = 1.4083339613426595;
        let kappa = (0.125f64 / (2.0 * lc)).powi(2);
        let p = point(lc, kappa, 5.0);
        let q = point(1.0, kappa, 5.0);
        println!(
            "w10 {:.1e}, scaled {:.1e}, E {:.1e} (relative)",
            p.w10_3mg_j_m3() / 5.0 - 1.0,
            q.w10_3mg_j_m3() / (5.0 * lc) - 1.0,
            p.young_for_paper_w10_pa() / 2e9 - 1.0
        );
        assert!((p.spacing_3mg_um() / lc - 1.0).abs() < 1e-12);
        assert!((p.radius_3mg_um() - 0.125).abs() < 1e-12);
        assert!((p.w10_3mg_j_m3() / 5.0 - 1.0).abs() < 1e-12);
        assert!((q.w10_3mg_j_m3() / (5.0 * lc) - 1.0).abs() < 1e-12);
        assert!((p.young_for_paper_w10_pa() / 2e9 - 1.0).abs() < 1e-12);
        assert!(matches_paper(0.125) && !matches_paper(0.135) && !matches_paper(f64::NAN));
    }
}
