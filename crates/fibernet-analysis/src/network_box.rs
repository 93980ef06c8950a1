//! The analysis of network-box scenes (`stretch`, `shear`): the
//! stress-strain curve, its tangent modulus, the energy density and the
//! energy shares per step, from the measures the scene stored
//! (`fibernet_core::scene::network_box`), and its summary (small-strain
//! modulus, knees, `W(10 %)`: [`crate::rheology`]).

use serde::{Deserialize, Serialize};

use fibernet_core::record::{SceneRecord, Series};
use fibernet_core::scene::network_box::{MEASURES, STRAIN};
use fibernet_core::scene::SceneSpec;

use crate::error::AnalysisError;
use crate::rheology::{summarize, BoxNetwork, CurveSummary};

/// The measures of one box scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxAnalysis {
    /// Scene id.
    pub id: String,
    /// Scene kind (`stretch` or `shear`).
    pub kind: String,
    /// Network seed.
    pub seed: u64,
    /// The network.
    pub network: BoxNetwork,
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
    /// Small-strain modulus, knees and `W(10 %)`.
    pub summary: CurveSummary,
}

/// The network of a box scene (`None` for other kinds).
pub fn box_network(spec: &SceneSpec) -> Option<BoxNetwork> {
    let b = spec.network_box()?;
    let mut v = serde_json::to_value(spec).ok()?;
    if let Some(o) = v.as_object_mut() {
        o.remove("name");
        if let Some(n) = o.get_mut("network").and_then(|n| n.as_object_mut()) {
            n.remove("seed");
        }
    }
    let rho = b.network.line_density(b.material.radius_um);
    Some(BoxNetwork {
        key: v.to_string(),
        concentration_mg_ml: b.network.concentration_mg_ml,
        line_density_per_um: rho,
        fiber_length_um: b.network.fiber_length_um,
        radius_um: b.material.radius_um,
        young_modulus_pa: b.material.young_modulus_pa,
        crosslink_spacing_um: std::f64::consts::PI / (2.0 * rho),
        h_ref_um: b.network.h_ref_um,
        width_um: b.domain.width_um,
    })
}

fn summary_of(
    strain: &[f64],
    stress: &[f64],
    tangent: &[f64],
    shares: &[[f64; 3]],
    w: &[f64],
) -> CurveSummary {
    let col = |i: usize| shares.iter().map(|s| s[i]).collect::<Vec<_>>();
    summarize(strain, stress, tangent, &col(0), &col(1), w)
}

/// Named per-step columns `(name, unit, meaning)` with their values, as series.
pub(crate) fn to_named_series(
    columns: &[(&str, &str, &str)],
    values: Vec<Vec<f64>>,
) -> Vec<Series> {
    columns
        .iter()
        .zip(values)
        .map(|(&(name, unit, doc), values)| Series {
            name: name.into(),
            unit: unit.into(),
            doc: doc.into(),
            values,
        })
        .collect()
}

/// The values of the series `name`, if present.
pub(crate) fn column(series: &[Series], name: &str) -> Option<Vec<f64>> {
    series
        .iter()
        .find(|s| s.name == name)
        .map(|s| s.values.clone())
}

/// The stored columns: name, unit, meaning (the measures keep the names
/// the scene stored them under).
const COLUMNS: [(&str, &str, &str); 8] = [
    (STRAIN, "", "nominal strain"),
    ("stress_pa", "Pa", "nominal stress"),
    (
        "tangent_modulus_pa",
        "Pa",
        "d stress / d strain, central differences",
    ),
    (MEASURES[1].name, MEASURES[1].unit, MEASURES[1].doc),
    (MEASURES[2].name, MEASURES[2].unit, MEASURES[2].doc),
    (MEASURES[3].name, MEASURES[3].unit, MEASURES[3].doc),
    (MEASURES[4].name, MEASURES[4].unit, MEASURES[4].doc),
    (MEASURES[5].name, MEASURES[5].unit, MEASURES[5].doc),
];

impl BoxAnalysis {
    /// The analysis as named per-step series (what a file stores).
    pub fn to_series(&self) -> Vec<Series> {
        let cols = vec![
            self.strain.clone(),
            self.stress_pa.clone(),
            self.tangent_modulus_pa.clone(),
            self.energy_density_j_m3.clone(),
            self.shares.iter().map(|s| s[0]).collect(),
            self.shares.iter().map(|s| s[1]).collect(),
            self.shares.iter().map(|s| s[2]).collect(),
            self.stretch_dominated.clone(),
        ];
        to_named_series(&COLUMNS, cols)
    }

    /// The analysis from its series (as [`BoxAnalysis::to_series`] gives
    /// them) and the scene's record (without fields).
    pub fn from_series(rec: &SceneRecord, series: &[Series]) -> Option<Self> {
        let get = |name: &str| column(series, name);
        let (st, be, sh) = (get(COLUMNS[4].0)?, get(COLUMNS[5].0)?, get(COLUMNS[6].0)?);
        let shares: Vec<[f64; 3]> = (0..st.len()).map(|k| [st[k], be[k], sh[k]]).collect();
        let (strain, stress, tangent, w) = (
            get(COLUMNS[0].0)?,
            get(COLUMNS[1].0)?,
            get(COLUMNS[2].0)?,
            get(COLUMNS[3].0)?,
        );
        Some(BoxAnalysis {
            id: rec.id.clone(),
            kind: rec.spec.kind().to_string(),
            seed: rec.spec.seed().unwrap_or(0),
            network: box_network(&rec.spec)?,
            summary: summary_of(&strain, &stress, &tangent, &shares, &w),
            strain,
            stress_pa: stress,
            tangent_modulus_pa: tangent,
            energy_density_j_m3: w,
            shares,
            stretch_dominated: get(COLUMNS[7].0)?,
        })
    }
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
    let shares: Vec<[f64; 3]> = (0..st.len()).map(|k| [st[k], be[k], sh[k]]).collect();
    let tangent = tangent(&strain, &stress);
    let w = get(1)?;
    Ok(BoxAnalysis {
        id: rec.id.clone(),
        kind: rec.spec.kind().to_string(),
        seed: rec.spec.seed().unwrap_or(0),
        network: box_network(&rec.spec).ok_or_else(|| AnalysisError::Data {
            scene: rec.id.clone(),
            reason: "is not a network box".into(),
        })?,
        summary: summary_of(&strain, &stress, &tangent, &shares, &w),
        tangent_modulus_pa: tangent,
        strain,
        stress_pa: stress,
        energy_density_j_m3: w,
        shares,
        stretch_dominated: get(5)?,
    })
}
