//! Every measure of one scene, step by step: what `fibernet analyze` stores
//! under `/scenes/<id>/analysis` and what ensembles and phase diagrams pool.

use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;

use crate::data::SceneData;
use crate::displacement::{self, DisplacementZone};
use crate::interaction::{critical_contraction, Strip, StripEnergy, StripSpec};
use crate::orientation::{orientation, Orientation};
use crate::rings::{Axis, Ring, RingIndex, RingSpec};
use crate::sed;
use crate::zone::{zone, Zone};

/// Options of the per-scene analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Rings.
    pub rings: RingSpec,
    /// Two-cell strip.
    pub strip: StripSpec,
    /// Orientation is measured within `a + orientation_reach_um` of the centre, um.
    pub orientation_reach_um: f64,
    /// Displacement threshold of the displacement zone, um.
    pub displacement_threshold_um: f64,
    /// Pixel of the displacement map for the zone, um.
    pub pixel_um: f64,
    /// Pool scenes whose accepted state is a saddle at some step (default:
    /// left out, and listed).
    pub include_saddles: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rings: RingSpec::default(),
            strip: StripSpec::default(),
            orientation_reach_um: 40.0,
            displacement_threshold_um: 1.0,
            pixel_um: 1.0,
            include_saddles: false,
        }
    }
}

/// Finest pixel of the displacement map, um: a map of a 1 mm domain at
/// this pixel holds 1e8 values.
pub const MIN_PIXEL_UM: f64 = 0.1;

/// `value` of option `field` must be finite and above `low` (or at least
/// `low` when `inclusive`).
pub(crate) fn positive(
    field: &str,
    value: f64,
    low: f64,
    inclusive: bool,
) -> Result<(), AnalysisError> {
    let ok = value.is_finite() && if inclusive { value >= low } else { value > low };
    if ok {
        return Ok(());
    }
    Err(AnalysisError::Option {
        field: field.to_string(),
        rule: format!(
            "must be a finite number {} {low}, got {value}",
            if inclusive { ">=" } else { ">" }
        ),
    })
}

impl Options {
    /// Refuse options no analysis can use, naming the option and the rule:
    /// ring and strip widths and the orientation reach above 0, the ring
    /// reach at least 0, the displacement threshold above 0 and the pixel
    /// at least [`MIN_PIXEL_UM`].
    pub fn validate(&self) -> Result<(), AnalysisError> {
        positive("rings.width_um", self.rings.width_um, 0.0, false)?;
        positive("rings.reach_um", self.rings.reach_um, 0.0, true)?;
        positive("strip.width_um", self.strip.width_um, 0.0, false)?;
        positive(
            "orientation_reach_um",
            self.orientation_reach_um,
            0.0,
            false,
        )?;
        positive(
            "displacement_threshold_um",
            self.displacement_threshold_um,
            0.0,
            false,
        )?;
        positive("pixel_um", self.pixel_um, MIN_PIXEL_UM, true)
    }
}

/// The measures of one scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SceneAnalysis {
    /// Scene id.
    pub id: String,
    /// Aspect ratio.
    pub aspect_ratio: f64,
    /// Seed.
    pub seed: u64,
    /// Separation of two cells, um.
    pub separation_um: Option<f64>,
    /// `r0`, um.
    pub r0_um: f64,
    /// Semi-axes of the cell, um.
    pub semi_axes_um: [f64; 2],
    /// Contraction per step.
    pub contraction: Vec<f64>,
    /// LA ring profile per step.
    pub la: Vec<Vec<Ring>>,
    /// SA ring profile per step.
    pub sa: Vec<Vec<Ring>>,
    /// LA ring profile per step with rings from the surface in the tip cone ([`crate::rings::RingMode::Surface`]).
    pub la_cone: Vec<Vec<Ring>>,
    /// LA zone per step.
    pub zone_la: Vec<Option<Zone>>,
    /// LA zone per step in the tip cone.
    pub zone_la_cone: Vec<Option<Zone>>,
    /// SA zone per step.
    pub zone_sa: Vec<Option<Zone>>,
    /// SED of the LA rings per step, J/m^3.
    pub sed_la: Vec<Vec<f64>>,
    /// SED of the SA rings per step, J/m^3.
    pub sed_sa: Vec<Vec<f64>>,
    /// Orientation of LA and SA sectors in the reference state.
    pub orientation_initial: (Orientation, Orientation),
    /// Orientation of LA and SA sectors per step.
    pub orientation: Vec<(Orientation, Orientation)>,
    /// Displacement zone per step.
    pub displacement_zone: Vec<DisplacementZone>,
    /// Two cells: strip energies per step.
    pub strip: Option<Vec<StripEnergy>>,
    /// Two cells: critical contraction (None: no tract formed).
    pub critical_contraction: Option<f64>,
    /// Limit points the solver's path crossed in each stored step (empty:
    /// not recorded, as in files written before the defined path).
    #[serde(default)]
    pub limit_points: Vec<usize>,
    /// The scene against its clipped twin (`None`: no twin was solved;
    /// [`crate::domain_check`]).
    #[serde(default)]
    pub domain_check: Option<crate::domain_check::DomainCheck>,
}

/// Analyse `scene` (every stored step).
pub fn analyze_scene(scene: &SceneData, o: &Options) -> SceneAnalysis {
    let cell = scene.cells[0];
    let idx = RingIndex::new(scene, &o.rings);
    let la: Vec<Vec<Ring>> = scene
        .energy
        .iter()
        .map(|e| idx.profile(e, Axis::La))
        .collect();
    let sa: Vec<Vec<Ring>> = scene
        .energy
        .iter()
        .map(|e| idx.profile(e, Axis::Sa))
        .collect();
    let cone_spec = RingSpec {
        mode: crate::rings::RingMode::Surface,
        ..o.rings
    };
    let cone_idx = RingIndex::new(scene, &cone_spec);
    let la_cone: Vec<Vec<Ring>> = scene
        .energy
        .iter()
        .map(|e| cone_idx.profile(e, Axis::La))
        .collect();
    let r0 = scene.r0_um;
    let reach = cell.a + o.orientation_reach_um;
    let has_disp = scene.displacement.len() == scene.energy.len();
    let orientation_steps = if has_disp {
        scene
            .displacement
            .iter()
            .map(|d| orientation(scene, Some(d), reach))
            .collect()
    } else {
        Vec::new()
    };
    let half = [scene.domain_um[0] / 2.0, scene.domain_um[1] / 2.0];
    let displacement_zone = if has_disp {
        scene
            .displacement
            .iter()
            .map(|d| {
                let m = displacement::magnitude_map(scene, d, o.pixel_um, half);
                displacement::zone(scene, d, &m, o.displacement_threshold_um)
            })
            .collect()
    } else {
        Vec::new()
    };
    let strip = Strip::new(scene, &o.strip).map(|s| {
        scene
            .energy
            .iter()
            .map(|e| s.energies(e))
            .collect::<Vec<_>>()
    });
    let critical = strip
        .as_ref()
        .and_then(|s| critical_contraction(&scene.contraction, s));
    SceneAnalysis {
        id: scene.id.clone(),
        aspect_ratio: scene.aspect_ratio,
        seed: scene.seed,
        separation_um: scene.separation_um,
        r0_um: r0,
        semi_axes_um: [cell.a, cell.b],
        contraction: scene.contraction.clone(),
        zone_la: la.iter().map(|p| zone(p, r0)).collect(),
        zone_la_cone: la_cone.iter().map(|p| zone(p, r0)).collect(),
        la_cone,
        zone_sa: sa.iter().map(|p| zone(p, r0)).collect(),
        sed_la: la
            .iter()
            .map(|p| sed::profile(p, cell.a, cell.b, Axis::La, scene.h_ref_um))
            .collect(),
        sed_sa: sa
            .iter()
            .map(|p| sed::profile(p, cell.a, cell.b, Axis::Sa, scene.h_ref_um))
            .collect(),
        la,
        sa,
        orientation_initial: orientation(scene, None, reach),
        orientation: orientation_steps,
        displacement_zone,
        strip,
        critical_contraction: critical,
        limit_points: Vec::new(),
        domain_check: None,
    }
}
