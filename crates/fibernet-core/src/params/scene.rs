//! Cell scenes: the TOML presets of `data/scenes/` and their validation.
//!
//! ```toml
//! name = "single-cell-ar4"
//! [domain]
//! width_um = 120.0
//! height_um = 120.0
//! [network]
//! fiber_length_um = 10.0
//! concentration_mg_ml = 3.0      # or line_density_per_um = 1.115
//! seed = 1
//! n_el = 4
//! [material]                     # optional; defaults E = 200 MPa, nu = 0.3, r = 0.125 um
//! radius_um = 0.125
//! [cells]
//! aspect_ratio = 4.0
//! count = 1                      # 2: two cells on the x axis, separation_um apart
//! [contraction]
//! max = 0.55
//! step = 0.025
//! ```

use serde::{Deserialize, Serialize};

use super::material::Material;
use super::solver::SolverSpec;
use crate::error::CoreError;

/// Specific volume of collagen, ml/g (Appendix A of the paper).
pub const COLLAGEN_SPECIFIC_VOLUME_ML_PER_G: f64 = 0.73;

/// The rectangular domain `[-w/2, w/2] x [-h/2, h/2]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Width along x, um.
    pub width_um: f64,
    /// Height along y, um.
    pub height_um: f64,
}

/// How the random network is made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkGenSpec {
    /// Fiber length `L`, um.
    #[serde(default = "default_fiber_length")]
    pub fiber_length_um: f64,
    /// Collagen concentration `c`, mg/ml (mapped to a line density, see [`NetworkGenSpec::line_density`]).
    #[serde(default)]
    pub concentration_mg_ml: Option<f64>,
    /// Line density `rho` (fiber length per area), 1/um; instead of a concentration.
    #[serde(default)]
    pub line_density_per_um: Option<f64>,
    /// Depth of the slab whose fibers are laid into the plane, um.
    #[serde(default = "default_h_ref")]
    pub h_ref_um: f64,
    /// Seed of the network's random generator.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Beam elements per segment (>= 2 in cell scenes: one cannot buckle).
    #[serde(default = "default_n_el")]
    pub n_el: usize,
    /// Crossings closer than this fraction of `L` along a fiber merge into one node.
    #[serde(default = "default_merge")]
    pub merge_tolerance: f64,
    /// Remove dangling ends (exact: they carry no load).
    #[serde(default = "yes")]
    pub prune_dangling: bool,
}

fn default_fiber_length() -> f64 {
    10.0
}
fn default_h_ref() -> f64 {
    25.0
}
fn default_seed() -> u64 {
    1
}
fn default_n_el() -> usize {
    4
}
fn default_merge() -> f64 {
    1e-3
}
fn yes() -> bool {
    true
}
fn default_area() -> f64 {
    50.0
}
fn default_count() -> usize {
    1
}

/// The cells of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellsSpec {
    /// Aspect ratio `a / b` (>= 1).
    pub aspect_ratio: f64,
    /// Cell area `pi a b`, um^2.
    #[serde(default = "default_area")]
    pub area_um2: f64,
    /// One cell at the centre, or two on the x axis.
    #[serde(default = "default_count")]
    pub count: usize,
    /// Centre-to-centre separation of two cells, um.
    #[serde(default)]
    pub separation_um: Option<f64>,
    /// Direction of the long axes from x, degrees.
    #[serde(default)]
    pub angle_deg: f64,
    /// Clamp the rotation of the nodes on the cell surface (default: free).
    #[serde(default)]
    pub clamp_rotation: bool,
}

/// Contraction stepping: 0 to `max` in steps of `step`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContractionSpec {
    /// Largest contraction strain, in (0, 1).
    pub max: f64,
    /// Step, in (0, max].
    pub step: f64,
}

impl Default for ContractionSpec {
    fn default() -> Self {
        ContractionSpec {
            max: 0.55,
            step: 0.025,
        }
    }
}

/// A whole cell scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Scene name (the group name in the result file).
    #[serde(default)]
    pub name: Option<String>,
    /// Domain.
    pub domain: DomainSpec,
    /// Network generation.
    pub network: NetworkGenSpec,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Cells.
    pub cells: CellsSpec,
    /// Contraction steps.
    #[serde(default)]
    pub contraction: ContractionSpec,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
}

fn positive(field: &str, v: f64) -> Result<(), CoreError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CoreError::invalid(
            field,
            format!("must be a positive finite number, got {v}"),
        ))
    }
}

impl NetworkGenSpec {
    /// Line density `rho`, 1/um: given directly, or from the concentration by
    /// Appendix A of the paper: volume fraction `phi = c v_c` (`v_c` = 0.73
    /// ml/g), 3D length density `rho3 = phi / (pi r_f^2)`, and `rho = rho3
    /// h_ref`, the fibers of a slab of depth `h_ref` laid into the plane (the
    /// model's assumption; the paper leaves the 3D-to-2D step open).
    pub fn line_density(&self, radius_um: f64) -> f64 {
        match (self.line_density_per_um, self.concentration_mg_ml) {
            (Some(rho), _) => rho,
            (None, Some(c)) => {
                let phi = c * 1e-3 * COLLAGEN_SPECIFIC_VOLUME_ML_PER_G;
                phi / (std::f64::consts::PI * radius_um * radius_um) * self.h_ref_um
            }
            (None, None) => f64::NAN,
        }
    }

    /// Check the fields.
    pub fn validate(&self) -> Result<(), CoreError> {
        positive("network.fiber_length_um", self.fiber_length_um)?;
        positive("network.h_ref_um", self.h_ref_um)?;
        match (self.concentration_mg_ml, self.line_density_per_um) {
            (Some(_), Some(_)) => {
                return Err(CoreError::invalid(
                    "network",
                    "give either concentration_mg_ml or line_density_per_um, not both",
                ))
            }
            (None, None) => {
                return Err(CoreError::invalid(
                    "network",
                    "needs concentration_mg_ml or line_density_per_um",
                ))
            }
            (Some(c), None) => positive("network.concentration_mg_ml", c)?,
            (None, Some(r)) => positive("network.line_density_per_um", r)?,
        }
        if self.n_el < 2 {
            return Err(CoreError::invalid(
                "network.n_el",
                format!(
                    "must be >= 2 in cell scenes (one element per segment cannot buckle), got {}",
                    self.n_el
                ),
            ));
        }
        if !(self.merge_tolerance.is_finite()
            && self.merge_tolerance >= 0.0
            && self.merge_tolerance < 0.1)
        {
            return Err(CoreError::invalid(
                "network.merge_tolerance",
                format!(
                    "must lie in [0, 0.1) (a fraction of the fiber length), got {}",
                    self.merge_tolerance
                ),
            ));
        }
        Ok(())
    }
}

impl CellsSpec {
    /// Semi-axes `(a, b)`: `a = r0 sqrt(AR)`, `b = r0 / sqrt(AR)`, `r0 = sqrt(area / pi)`.
    pub fn semi_axes(&self) -> (f64, f64) {
        let r0 = (self.area_um2 / std::f64::consts::PI).sqrt();
        (r0 * self.aspect_ratio.sqrt(), r0 / self.aspect_ratio.sqrt())
    }

    /// Radius `r0` of the circle of the same area, um.
    pub fn r0(&self) -> f64 {
        (self.area_um2 / std::f64::consts::PI).sqrt()
    }

    /// Cell centres: the origin, or `(-d/2, 0)` and `(d/2, 0)` rotated by `angle_deg`.
    pub fn centres(&self) -> Vec<[f64; 2]> {
        if self.count == 2 {
            let d = self.separation_um.unwrap_or(0.0) / 2.0;
            let (s, c) = self.angle_deg.to_radians().sin_cos();
            vec![[-d * c, -d * s], [d * c, d * s]]
        } else {
            vec![[0.0, 0.0]]
        }
    }
}

impl SceneSpec {
    /// Parse TOML text; serde's messages name missing and unknown keys.
    pub fn from_toml(text: &str) -> Result<Self, CoreError> {
        toml::from_str(text).map_err(|e| CoreError::invalid("scene file", e.to_string()))
    }

    /// The scene name, or `fallback`.
    pub fn name_or(&self, fallback: &str) -> String {
        self.name.clone().unwrap_or_else(|| fallback.to_string())
    }

    /// Number of contraction steps, `max / step` (validated to be whole).
    pub fn n_steps(&self) -> usize {
        (self.contraction.max / self.contraction.step).round() as usize
    }

    /// Check every field and the rules that join them.
    pub fn validate(&self) -> Result<(), CoreError> {
        positive("domain.width_um", self.domain.width_um)?;
        positive("domain.height_um", self.domain.height_um)?;
        self.network.validate()?;
        self.material.validate("material")?;
        self.solver.validate("solver")?;
        let c = &self.cells;
        if !(c.aspect_ratio.is_finite() && c.aspect_ratio >= 1.0) {
            return Err(CoreError::invalid(
                "cells.aspect_ratio",
                format!("must be >= 1, got {}", c.aspect_ratio),
            ));
        }
        positive("cells.area_um2", c.area_um2)?;
        if !c.angle_deg.is_finite() {
            return Err(CoreError::invalid(
                "cells.angle_deg",
                format!("must be finite, got {}", c.angle_deg),
            ));
        }
        let (a, _) = c.semi_axes();
        match (c.count, c.separation_um) {
            (1, None) => {}
            (1, Some(_)) => {
                return Err(CoreError::invalid(
                    "cells.separation_um",
                    "applies only to count = 2",
                ));
            }
            (2, None) => {
                return Err(CoreError::invalid(
                    "cells.separation_um",
                    "is needed for count = 2",
                ))
            }
            (2, Some(d)) => {
                positive("cells.separation_um", d)?;
                if d <= 2.0 * a {
                    return Err(CoreError::invalid(
                        "cells.separation_um",
                        format!("must exceed the cell length 2a = {:.3} um (the cells would overlap), got {d}", 2.0 * a),
                    ));
                }
            }
            (n, _) => {
                return Err(CoreError::invalid(
                    "cells.count",
                    format!("must be 1 or 2, got {n}"),
                ))
            }
        }
        let m = &self.contraction;
        if !(m.max.is_finite() && m.max > 0.0 && m.max < 1.0) {
            return Err(CoreError::invalid(
                "contraction.max",
                format!("must lie in (0, 1), got {}", m.max),
            ));
        }
        if !(m.step.is_finite() && m.step > 0.0 && m.step <= m.max) {
            return Err(CoreError::invalid(
                "contraction.step",
                format!(
                    "must lie in (0, contraction.max = {}], got {}",
                    m.max, m.step
                ),
            ));
        }
        let k = (m.max / m.step).round();
        if (k * m.step - m.max).abs() > 1e-9 * m.max {
            return Err(CoreError::invalid(
                "contraction.step",
                format!(
                    "must divide contraction.max = {} into whole steps, got {}",
                    m.max, m.step
                ),
            ));
        }
        // The cells and one fiber length around them must lie inside the domain.
        let l = self.network.fiber_length_um;
        let (wx, wy) = (self.domain.width_um / 2.0, self.domain.height_um / 2.0);
        let (sa, ca) = c.angle_deg.to_radians().sin_cos();
        let (a, b) = c.semi_axes();
        let ex = ((a * ca).powi(2) + (b * sa).powi(2)).sqrt();
        let ey = ((a * sa).powi(2) + (b * ca).powi(2)).sqrt();
        for (k, p) in c.centres().iter().enumerate() {
            if p[0].abs() + ex + l > wx || p[1].abs() + ey + l > wy {
                return Err(CoreError::invalid(
                    "cells",
                    format!(
                        "cell {k} (half extents {ex:.2} x {ey:.2} um at ({:.2}, {:.2})) plus one fiber length ({l} um) does not fit in the domain of {} x {} um",
                        p[0], p[1], self.domain.width_um, self.domain.height_um
                    ),
                ));
            }
        }
        Ok(())
    }
}
