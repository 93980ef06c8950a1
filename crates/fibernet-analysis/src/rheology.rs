//! Gel rheology from strain sweeps (the paper's Figures 8 and 9): the
//! small-strain modulus, the two knees and the energy density at 10 %, per
//! curve and over the seeds of one network (an ensemble).
//!
//! Per curve (strain `gamma_k`, stress `tau_k`, tangent `d tau / d gamma`,
//! energy shares, energy density `W_k`):
//! - `G0`: least-squares slope through the origin of `tau(gamma)` over the
//!   steps with `gamma <= 1 %` (at least the first step), with its fit range;
//! - energy knee: the first strain where the stretching share overtakes the
//!   bending share (`E_R = E_stretch / E_bend = 1` over the whole sample),
//!   linear between steps; none when stretching already dominates at the
//!   first step or never does;
//! - modulus knee: the first strain after the fit range where the tangent
//!   modulus reaches `2 G0`, linear between steps;
//! - `W(10 %)`: the energy density at 10 % strain, interpolated as a power
//!   law between the steps around it;
//! - the bilinear fit of `tau(gamma)` over every step, whose break is a
//!   third knee ([`crate::bilinear`]).
//!
//! The affine bound: an affine simple shear `gamma` stretches a straight
//! fiber at angle `phi` by `eps = gamma sin phi cos phi`; over an isotropic
//! network of line density `rho` (fiber length per area) the stretching
//! energy per area is `rho EA <sin^2 cos^2> gamma^2 / 2 = rho EA gamma^2 / 16`,
//! so `G_affine = rho EA / (8 h_ref)` per slab depth (docs/model.md).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use fibernet_core::scene::Kind;

use crate::ensemble::{spread, Spread};
use crate::network_box::BoxAnalysis;

/// Largest strain of the small-strain fit.
pub const G0_FIT_MAX_STRAIN: f64 = 0.01;
/// The strain of the energy density the paper quotes.
pub const W_STRAIN: f64 = 0.1;

/// The scalar measures of one strain sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveSummary {
    /// Small-strain modulus (stress unit: Pa for boxes, pN for one fiber).
    pub g0: f64,
    /// The largest strain of its fit.
    pub g0_fit_max_strain: f64,
    /// Steps in its fit.
    pub g0_fit_steps: usize,
    /// Strain where stretching overtakes bending.
    pub knee_energy_strain: Option<f64>,
    /// Stretching dominates from the first step on.
    pub stretch_dominated_from_start: bool,
    /// Strain where the tangent modulus reaches `2 G0`.
    pub knee_modulus_strain: Option<f64>,
    /// Energy density (or energy) at 10 % strain.
    pub w10: Option<f64>,
    /// The bilinear fit over every step ([`crate::bilinear`]).
    #[serde(default)]
    pub bilinear: Option<crate::bilinear::Bilinear>,
}

/// The first `x` where `a - b` turns from negative to non-negative (linear
/// between samples).
pub fn crossing(x: &[f64], a: &[f64], b: &[f64]) -> Option<f64> {
    (1..x.len().min(a.len()).min(b.len())).find_map(|k| {
        let (d0, d1) = (a[k - 1] - b[k - 1], a[k] - b[k]);
        (d0 < 0.0 && d1 >= 0.0).then(|| x[k - 1] + (x[k] - x[k - 1]) * d0 / (d0 - d1))
    })
}

/// `y(at)` interpolated as a power law between the samples around `at`
/// (linear where a value is not positive); none outside the samples.
pub fn power_law_at(x: &[f64], y: &[f64], at: f64) -> Option<f64> {
    let k = x.iter().position(|&v| v >= at)?;
    if (x[k] - at).abs() <= 1e-12 * at {
        return Some(y[k]);
    }
    if k == 0 {
        return None;
    }
    let (x0, x1, y0, y1) = (x[k - 1], x[k], y[k - 1], y[k]);
    Some(if y0 > 0.0 && y1 > 0.0 && x0 > 0.0 {
        let p = (y1 / y0).ln() / (x1 / x0).ln();
        y0 * (at / x0).powf(p)
    } else {
        y0 + (y1 - y0) * (at - x0) / (x1 - x0)
    })
}

/// Summarise one sweep (see the module docs).
pub fn summarize(
    strain: &[f64],
    stress: &[f64],
    tangent: &[f64],
    stretch_share: &[f64],
    bend_share: &[f64],
    energy: &[f64],
) -> CurveSummary {
    let fit = strain
        .iter()
        .take_while(|&&g| g <= G0_FIT_MAX_STRAIN * (1.0 + 1e-12))
        .count()
        .max(1)
        .min(strain.len());
    let (sxy, sxx) = (0..fit).fold((0.0, 0.0), |(a, b), k| {
        (a + strain[k] * stress[k], b + strain[k] * strain[k])
    });
    let g0 = if fit > 0 && sxx > 0.0 {
        sxy / sxx
    } else {
        f64::NAN
    };
    let twice = vec![2.0 * g0; tangent.len()];
    let knee_modulus_strain = if g0.is_finite() && fit < strain.len() {
        crossing(&strain[fit - 1..], &tangent[fit - 1..], &twice[fit - 1..])
    } else {
        None
    };
    CurveSummary {
        g0,
        g0_fit_max_strain: if fit > 0 { strain[fit - 1] } else { f64::NAN },
        g0_fit_steps: fit,
        knee_energy_strain: crossing(strain, stretch_share, bend_share),
        stretch_dominated_from_start: matches!(
            (stretch_share.first(), bend_share.first()),
            (Some(s), Some(b)) if s >= b
        ),
        knee_modulus_strain,
        w10: power_law_at(strain, energy, W_STRAIN),
        bilinear: crate::bilinear::fit(strain, stress),
    }
}

/// The network of a box, as far as the rheology needs it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxNetwork {
    /// The scene parameters with name and seed removed (JSON): members of
    /// one ensemble share it.
    pub key: String,
    /// Collagen concentration, mg/ml (none when a line density is given).
    pub concentration_mg_ml: Option<f64>,
    /// Line density `rho`, 1/um.
    pub line_density_per_um: f64,
    /// Fiber length `L`, um.
    pub fiber_length_um: f64,
    /// Fiber radius `r_f`, um.
    pub radius_um: f64,
    /// Fiber Young's modulus, Pa.
    pub young_modulus_pa: f64,
    /// Mean crosslink spacing `l_c = pi / (2 rho)`, um.
    pub crosslink_spacing_um: f64,
    /// Slab depth of the concentration mapping, um.
    pub h_ref_um: f64,
    /// Box width, um.
    pub width_um: f64,
}

impl BoxNetwork {
    /// `L / l_c`.
    pub fn length_over_spacing(&self) -> f64 {
        self.fiber_length_um / self.crosslink_spacing_um
    }

    /// `kappa = (r_f / (2 l_c))^2`: bending over stretching stiffness at the crosslink scale.
    pub fn kappa(&self) -> f64 {
        (self.radius_um / (2.0 * self.crosslink_spacing_um)).powi(2)
    }

    /// The affine bound `rho E A / (8 h_ref)`, Pa.
    pub fn affine_modulus_pa(&self) -> f64 {
        let ea = self.young_modulus_pa * std::f64::consts::PI * self.radius_um.powi(2);
        self.line_density_per_um * ea / (8.0 * self.h_ref_um)
    }

    /// A short label: the concentration, or the line density.
    pub fn label(&self) -> String {
        match self.concentration_mg_ml {
            Some(c) => format!("{c} mg/ml"),
            None => format!("rho {:.3}/um", self.line_density_per_um),
        }
    }
}

/// The shear ensemble of one network over its seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RheologyGroup {
    /// The network.
    pub network: BoxNetwork,
    /// Scene ids of the members.
    pub ids: Vec<String>,
    /// Their seeds.
    pub seeds: Vec<u64>,
    /// Strain per step (the members' common steps).
    pub strain: Vec<f64>,
    /// Members that reached each step.
    pub count: Vec<usize>,
    /// Mean and sample standard deviation of the shear stress per step, Pa.
    pub stress_mean_pa: Vec<f64>,
    /// Standard deviation of the stress per step, Pa.
    pub stress_std_pa: Vec<f64>,
    /// Mean energy density per step, J/m^3.
    pub energy_density_mean_j_m3: Vec<f64>,
    /// Stretching, bending and shear share of the pooled energy per step.
    pub shares: Vec<[f64; 3]>,
    /// The measures of the mean curve.
    pub pooled: CurveSummary,
    /// Spread over members of `G0`, Pa.
    pub g0_pa: Spread,
    /// Spread of the energy knee (none: no crossing in the sweep).
    pub knee_energy: Spread,
    /// Spread of the modulus knee.
    pub knee_modulus: Spread,
    /// Spread of `W(10 %)`, J/m^3.
    pub w10_j_m3: Spread,
}

/// The shear ensembles of `boxes` (kind `shear`), one per network,
/// sorted by concentration (or line density), fiber length and radius.
pub fn ensembles(boxes: &[BoxAnalysis]) -> Vec<RheologyGroup> {
    let mut groups: BTreeMap<String, Vec<&BoxAnalysis>> = BTreeMap::new();
    for b in boxes.iter().filter(|b| b.kind == Kind::Shear.name()) {
        groups.entry(b.network.key.clone()).or_default().push(b);
    }
    let mut out: Vec<RheologyGroup> = groups.into_values().map(|m| group(&m)).collect();
    out.sort_by(|a, b| {
        let k = |g: &RheologyGroup| {
            (
                g.network
                    .concentration_mg_ml
                    .unwrap_or(g.network.line_density_per_um),
                g.network.fiber_length_um,
                g.network.radius_um,
                g.network.young_modulus_pa,
            )
        };
        k(a).partial_cmp(&k(b)).unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}

fn group(members: &[&BoxAnalysis]) -> RheologyGroup {
    let longest = members
        .iter()
        .max_by_key(|m| m.strain.len())
        .expect("a group has members");
    let strain = longest.strain.clone();
    let n = strain.len();
    let mut count = vec![0usize; n];
    let (mut mean, mut std, mut w) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut energy = vec![[0.0; 3]; n];
    for k in 0..n {
        let at: Vec<&&BoxAnalysis> = members.iter().filter(|m| m.strain.len() > k).collect();
        count[k] = at.len();
        let s = spread(&at.iter().map(|m| Some(m.stress_pa[k])).collect::<Vec<_>>());
        mean[k] = s.mean;
        std[k] = s.std;
        w[k] = at.iter().map(|m| m.energy_density_j_m3[k]).sum::<f64>() / at.len() as f64;
        for m in &at {
            for (e, share) in energy[k].iter_mut().zip(m.shares[k]) {
                *e += share * m.energy_density_j_m3[k];
            }
        }
    }
    let shares: Vec<[f64; 3]> = energy
        .iter()
        .map(|e| {
            let t: f64 = e.iter().sum();
            if t > 0.0 {
                [e[0] / t, e[1] / t, e[2] / t]
            } else {
                [f64::NAN; 3]
            }
        })
        .collect();
    let tangent = crate::network_box::tangent(&strain, &mean);
    let col = |i: usize| shares.iter().map(|s| s[i]).collect::<Vec<_>>();
    let pooled = summarize(&strain, &mean, &tangent, &col(0), &col(1), &w);
    let per = |f: &dyn Fn(&CurveSummary) -> Option<f64>| {
        spread(&members.iter().map(|m| f(&m.summary)).collect::<Vec<_>>())
    };
    RheologyGroup {
        network: members[0].network.clone(),
        ids: members.iter().map(|m| m.id.clone()).collect(),
        seeds: members.iter().map(|m| m.seed).collect(),
        strain,
        count,
        stress_mean_pa: mean,
        stress_std_pa: std,
        energy_density_mean_j_m3: w,
        shares,
        pooled,
        g0_pa: per(&|s| s.g0.is_finite().then_some(s.g0)),
        knee_energy: per(&|s| s.knee_energy_strain),
        knee_modulus: per(&|s| s.knee_modulus_strain),
        w10_j_m3: per(&|s| s.w10),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bilinear curve: `G0 = 100` to 10 %, then 500; shares crossing at 20 %.
    /// Exact data, so `G0` within 1e-11 and the knees within 1e-13
    /// (measured 0: round-off).
    #[test]
    fn summary_of_a_constructed_curve() {
        let strain: Vec<f64> = (1..=40).map(|k| 0.005 * k as f64).collect();
        let stress: Vec<f64> = strain
            .iter()
            .map(|&g| {
                if g <= 0.1 {
                    100.0 * g
                } else {
                    10.0 + 500.0 * (g - 0.1)
                }
            })
            .collect();
        let tangent = crate::network_box::tangent(&strain, &stress);
        let st: Vec<f64> = strain.iter().map(|&g| g / 0.4).collect();
        let be: Vec<f64> = st.iter().map(|s| 1.0 - s).collect();
        let w: Vec<f64> = strain.iter().map(|&g| 3.0 * g * g).collect();
        let s = summarize(&strain, &stress, &tangent, &st, &be, &w);
        assert!((s.g0 - 100.0).abs() < 1e-11, "{}", s.g0);
        assert_eq!(s.g0_fit_steps, 2);
        assert!((s.g0_fit_max_strain - 0.01).abs() < 1e-12);
        let ke = s.knee_energy_strain.unwrap();
        let km = s.knee_modulus_strain.unwrap();
        println!(
            "G0 {:.1e}, knees {:.1e} and {:.1e} off",
            s.g0 - 100.0,
            ke - 0.2,
            km - 0.0975
        );
        assert!((ke - 0.2).abs() < 1e-13, "{ke}");
        // The central-difference tangent is 100 at 9.5 %, 300 at 10 %
        // (its stencil straddles the kink) and 500 beyond: 2 G0 at 9.75 %.
        assert!((km - 0.0975).abs() < 1e-13, "{km}");
        let w10 = s.w10.unwrap();
        assert!((w10 - 0.03).abs() < 1e-12, "{w10}");
        assert!(!s.stretch_dominated_from_start);
    }

    #[test]
    fn power_law_interpolation_is_exact_for_power_laws() {
        let x = [0.05, 0.2];
        let y = [0.05f64.powf(2.5), 0.2f64.powf(2.5)];
        let v = power_law_at(&x, &y, 0.1).unwrap();
        assert!((v / 0.1f64.powf(2.5) - 1.0).abs() < 1e-12);
        assert!(power_law_at(&x, &y, 0.3).is_none());
        assert!(power_law_at(&x, &y, 0.01).is_none());
    }
}
