//! The analysis of single-fiber scenes (`fiber`, the paper's Figure 9a):
//! the top force and energy against the sideways strain, the energy shares,
//! and the knee where stretching overtakes bending beside its small-strain
//! estimate `sqrt(25/3) r / L` (`fibernet_core::scene::fiber`).

use serde::{Deserialize, Serialize};

use fibernet_core::record::{SceneRecord, Series};
use fibernet_core::scene::fiber::{FIBER_STRAIN, MEASURES};
use fibernet_core::scene::SceneSpec;

use crate::error::AnalysisError;
use crate::network_box::{column, tangent, to_named_series};
use crate::rheology::{summarize, CurveSummary};

/// The measures of one fiber scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FiberAnalysis {
    /// Scene id.
    pub id: String,
    /// Fiber length, um.
    pub length_um: f64,
    /// Fiber angle to the x axis, degrees.
    pub angle_deg: f64,
    /// Sideways top displacement over the length, per step.
    pub strain: Vec<f64>,
    /// x reaction at the top, pN.
    pub force_x_pn: Vec<f64>,
    /// Strain energy, pN um.
    pub energy_pn_um: Vec<f64>,
    /// Stretching, bending and shear shares per step.
    pub shares: Vec<[f64; 3]>,
    /// The knee estimate `sqrt(25/3) r / L`.
    pub knee_estimate: f64,
    /// Small-strain stiffness (pN per unit strain) and the knees.
    pub summary: CurveSummary,
}

const COLUMNS: [(&str, &str, &str); 6] = [
    (FIBER_STRAIN, "", "sideways top displacement / L"),
    (MEASURES[0].name, MEASURES[0].unit, MEASURES[0].doc),
    (MEASURES[2].name, MEASURES[2].unit, MEASURES[2].doc),
    (MEASURES[3].name, MEASURES[3].unit, MEASURES[3].doc),
    (MEASURES[4].name, MEASURES[4].unit, MEASURES[4].doc),
    (MEASURES[5].name, MEASURES[5].unit, MEASURES[5].doc),
];

impl FiberAnalysis {
    fn new(rec: &SceneRecord, cols: [Vec<f64>; 6]) -> Option<Self> {
        let SceneSpec::Fiber(spec) = &rec.spec else {
            return None;
        };
        let [strain, force, energy, st, be, sh] = cols;
        let tan = tangent(&strain, &force);
        let summary = summarize(&strain, &force, &tan, &st, &be, &energy);
        Some(FiberAnalysis {
            id: rec.id.clone(),
            length_um: spec.length_um,
            angle_deg: spec.angle_deg,
            shares: (0..st.len()).map(|k| [st[k], be[k], sh[k]]).collect(),
            strain,
            force_x_pn: force,
            energy_pn_um: energy,
            knee_estimate: spec.knee_estimate(),
            summary,
        })
    }

    /// The analysis as named per-step series.
    pub fn to_series(&self) -> Vec<Series> {
        let cols = vec![
            self.strain.clone(),
            self.force_x_pn.clone(),
            self.energy_pn_um.clone(),
            self.shares.iter().map(|s| s[0]).collect(),
            self.shares.iter().map(|s| s[1]).collect(),
            self.shares.iter().map(|s| s[2]).collect(),
        ];
        to_named_series(&COLUMNS, cols)
    }

    /// The analysis from its series and the scene's record (without fields).
    pub fn from_series(rec: &SceneRecord, series: &[Series]) -> Option<Self> {
        let get = |k: usize| column(series, COLUMNS[k].0);
        Self::new(rec, [get(0)?, get(1)?, get(2)?, get(3)?, get(4)?, get(5)?])
    }
}

/// Analyse a fiber-scene record.
pub fn analyze_fiber(rec: &SceneRecord) -> Result<FiberAnalysis, AnalysisError> {
    let get = |k: usize| -> Result<Vec<f64>, AnalysisError> {
        rec.measure(MEASURES[k].name)
            .map(<[f64]>::to_vec)
            .ok_or_else(|| AnalysisError::Data {
                scene: rec.id.clone(),
                reason: format!("has no measure {}", MEASURES[k].name),
            })
    };
    let cols = [
        rec.load.values.clone(),
        get(0)?,
        get(2)?,
        get(3)?,
        get(4)?,
        get(5)?,
    ];
    FiberAnalysis::new(rec, cols).ok_or_else(|| AnalysisError::Data {
        scene: rec.id.clone(),
        reason: "is not a fiber scene".into(),
    })
}
