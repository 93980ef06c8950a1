//! The analysis of network-box scenes (`stretch`): the stress-strain curve,
//! its tangent modulus, the energy density and the energy shares per step,
//! from the measures the scene stored (`fibernet_core::scene::network_box`).

use serde::{Deserialize, Serialize};

use fibernet_core::record::SceneRecord;
use fibernet_core::scene::network_box::MEASURES;

use crate::error::AnalysisError;

/// The measures of one box scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxAnalysis {
    /// Scene id.
    pub id: String,
    /// Scene kind (`stretch`).
    pub kind: String,
    /// Network seed.
    pub seed: u64,
    /// Nominal strain per step.
    pub strain: Vec<f64>,
    /// Nominal stress per step, Pa.
    pub stress_pa: Vec<f64>,
    /// Tangent modulus `d stress / d strain` per step (central differences,
    /// one-sided at the ends, the unloaded state included), Pa.
    pub tangent_modulus_pa: Vec<f64>,
    /// Nominal strain energy density per step, J/m^3.
    pub energy_density_j_m3: Vec<f64>,
    /// Stretching, bending and shear shares of the energy per step.
    pub shares: Vec<[f64; 3]>,
    /// Share of stretching-dominated elements per step.
    pub stretch_dominated: Vec<f64>,
}

/// The tangent of `y(x)` with `(0, 0)` prepended: central differences inside,
/// one-sided at the last point.
pub fn tangent(x: &[f64], y: &[f64]) -> Vec<f64> {
    let xs: Vec<f64> = std::iter::once(0.0).chain(x.iter().copied()).collect();
    let ys: Vec<f64> = std::iter::once(0.0).chain(y.iter().copied()).collect();
    let n = xs.len();
    (1..n)
        .map(|k| {
            let (a, b) = if k + 1 < n {
                (k - 1, k + 1)
            } else {
                (k - 1, k)
            };
            (ys[b] - ys[a]) / (xs[b] - xs[a])
        })
        .collect()
}

/// Analyse a box-scene record.
pub fn analyze_box(rec: &SceneRecord) -> Result<BoxAnalysis, AnalysisError> {
    let get = |k: usize| -> Result<Vec<f64>, AnalysisError> {
        rec.measure(MEASURES[k].name)
            .map(<[f64]>::to_vec)
            .ok_or_else(|| AnalysisError::Data {
                scene: rec.id.clone(),
                reason: format!("has no measure {}", MEASURES[k].name),
            })
    };
    let stress = get(0)?;
    let (st, be, sh) = (get(2)?, get(3)?, get(4)?);
    let strain = rec.load.values.clone();
    Ok(BoxAnalysis {
        id: rec.id.clone(),
        kind: rec.spec.kind().to_string(),
        seed: rec.spec.seed().unwrap_or(0),
        tangent_modulus_pa: tangent(&strain, &stress),
        strain,
        stress_pa: stress,
        energy_density_j_m3: get(1)?,
        shares: (0..st.len()).map(|k| [st[k], be[k], sh[k]]).collect(),
        stretch_dominated: get(5)?,
    })
}
