//! The parts scene kinds share: the domain, how the random network is made
//! (with the concentration mapping of Appendix A of Nair et al.), and the
//! steps of a load ramp. The kinds themselves are in [`crate::scene`].

use serde::{Deserialize, Serialize};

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
    /// Default: `10.0`.
    #[serde(default = "default_fiber_length")]
    pub fiber_length_um: f64,
    /// Collagen concentration `c`, mg/ml (mapped to a line density, see [`NetworkGenSpec::line_density`]).
    #[serde(default)]
    pub concentration_mg_ml: Option<f64>,
    /// Line density `rho` (fiber length per area), 1/um; instead of a concentration.
    #[serde(default)]
    pub line_density_per_um: Option<f64>,
    /// Depth of the slab whose fibers are laid into the plane, um.
    /// Default: `25.0`.
    #[serde(default = "default_h_ref")]
    pub h_ref_um: f64,
    /// Seed of the network's random generator.
    /// Default: `1`.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Beam elements per segment (>= 2 in cell scenes: one cannot buckle);
    /// with `element_length_um`, the most per segment.
    /// Default: `4`.
    #[serde(default = "default_n_el")]
    pub n_el: usize,
    /// Elements by segment length (adaptive), um: a segment of length `L`
    /// gets `ceil(L / h)` elements, at least 2 and at most `n_el`, and one
    /// where it cannot buckle within the strains of a scene (its clamped
    /// Euler strain `(pi r / L)^2` is at least 1, i.e. `L <= pi r`). Unset:
    /// `n_el` for every segment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub element_length_um: Option<f64>,
    /// Crossings closer than this fraction of `L` along a fiber merge into one node.
    /// Default: `0.001`.
    #[serde(default = "default_merge")]
    pub merge_tolerance: f64,
    /// Remove dangling ends (exact: they carry no load).
    /// Default: `true`.
    #[serde(default = "yes")]
    pub prune_dangling: bool,
    /// Generate the fibers over this box (um, centred, at least the domain)
    /// and clip them to the domain, so domains of several sizes share their
    /// common part (the domain-size check); default: the domain itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generation_box_um: Option<[f64; 2]>,
    /// How fibers join at a crossing.
    /// Default: `"welded"`.
    #[serde(default, skip_serializing_if = "Crosslink::is_welded")]
    pub crosslinks: Crosslink,
    /// Refinement by the discretisation indicator: the load path is solved
    /// on this mesh in `first_pass_steps` equal steps, the segments whose
    /// elements rotated more than `above_rad` relative to their chords at
    /// one of them get `n_el` elements, and the path is solved on that mesh
    /// (whose result is the scene's). Unset: one pass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refine: Option<RefineSpec>,
}

/// Two-pass refinement of the segments the discretisation indicator flags
/// (`local_rotation`, [`crate::beam::Corotated::local_rotation`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefineSpec {
    /// A segment is refined where one of its elements' local rotation
    /// exceeded this at a stored step of the first pass, rad.
    pub above_rad: f64,
    /// Elements of a refined segment (more than the first pass gave it).
    /// Default: `8`.
    #[serde(default = "default_refine_n_el")]
    pub n_el: usize,
    /// Equal load steps of the first pass (it only finds the segments:
    /// measured, two steps flag the same segments as the scene's eleven).
    /// Default: `2`.
    #[serde(default = "default_first_pass_steps")]
    pub first_pass_steps: usize,
}

fn default_refine_n_el() -> usize {
    8
}
fn default_first_pass_steps() -> usize {
    2
}

/// The crosslink model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Crosslink {
    /// Rigid: the fibers share position and rotation (the paper's).
    #[default]
    Welded,
    /// Pinned: the fibers share the position, each keeps its own rotation
    /// (the crosslink transmits no moment).
    Pinned,
}

impl Crosslink {
    fn is_welded(&self) -> bool {
        *self == Crosslink::Welded
    }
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

/// Contraction stepping: 0 to `max` in steps of `step`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContractionSpec {
    /// Largest contraction strain, in (0, 1).
    /// Default: `0.55`.
    pub max: f64,
    /// Step, in (0, max].
    /// Default: `0.025`.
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

/// A positive finite number, or an error naming `field`.
pub(crate) fn positive(field: &str, v: f64) -> Result<(), CoreError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CoreError::invalid(
            field,
            format!("must be a positive finite number, got {v}"),
        ))
    }
}

/// Strain steps of a load ramp from 0 to `max`: equal steps of `step`, or
/// `steps` steps graded geometrically from `first` to `max` (finer at small
/// strain, where the knee of a dense network lies).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrainSpec {
    /// Largest strain.
    pub max: f64,
    /// Equal steps of this size.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
    /// Graded steps: the first strain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first: Option<f64>,
    /// Graded steps: how many.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
}

impl Default for StrainSpec {
    /// 30 steps graded from 0.1 % to 50 %.
    fn default() -> Self {
        StrainSpec {
            max: 0.5,
            step: None,
            first: Some(0.001),
            steps: Some(30),
        }
    }
}

/// The most output steps of a load path.
pub const MAX_STEPS: usize = 10_000;

/// The smallest first strain of graded steps, relative to the largest.
pub const MIN_FIRST_STRAIN_RATIO: f64 = 1e-6;

impl StrainSpec {
    /// The strain of every output step.
    pub fn values(&self) -> Vec<f64> {
        match (self.step, self.first, self.steps) {
            (Some(step), _, _) => {
                let n = (self.max / step).round() as usize;
                (1..=n).map(|k| self.max * k as f64 / n as f64).collect()
            }
            (None, Some(first), Some(n)) if n >= 2 => (0..n)
                .map(|k| {
                    if k + 1 == n {
                        self.max
                    } else {
                        first * (self.max / first).powf(k as f64 / (n - 1) as f64)
                    }
                })
                .collect(),
            _ => vec![self.max],
        }
    }

    /// Number of output steps.
    pub fn n_steps(&self) -> usize {
        self.values().len()
    }

    /// The load factors of graded steps (`None` for equal steps).
    pub fn load_factors(&self) -> Option<Vec<f64>> {
        self.step
            .is_none()
            .then(|| self.values().iter().map(|s| s / self.max).collect())
    }

    /// Check `0 < max < upper` and one complete form of steps; `path` names the table.
    pub fn validate(&self, path: &str, upper: f64) -> Result<(), CoreError> {
        if !(self.max.is_finite() && self.max > 0.0 && self.max < upper) {
            return Err(CoreError::invalid(
                format!("{path}.max"),
                format!("must lie in (0, {upper}), got {}", self.max),
            ));
        }
        match (self.step, self.first, self.steps) {
            (Some(step), None, None) => ContractionSpec {
                max: self.max,
                step,
            }
            .validate(path, upper),
            (None, Some(first), Some(n)) => {
                // Below 1e-6 of the largest strain the first steps' energies
                // (quadratic in the strain) sit at round-off against the
                // last's, and their shares and moduli mean nothing.
                let floor = MIN_FIRST_STRAIN_RATIO * self.max;
                if !(first.is_finite() && first >= floor && first < self.max) {
                    return Err(CoreError::invalid(
                        format!("{path}.first"),
                        format!(
                            "must lie in [{floor:e}, {path}.max = {}) (at least {MIN_FIRST_STRAIN_RATIO:e} of it), got {}",
                            self.max,
                            if first != 0.0 && first.abs() < 1e-4 { format!("{first:e}") } else { format!("{first}") }
                        ),
                    ));
                }
                if !(2..=1000).contains(&n) {
                    return Err(CoreError::invalid(
                        format!("{path}.steps"),
                        format!("must lie in [2, 1000], got {n}"),
                    ));
                }
                Ok(())
            }
            _ => Err(CoreError::invalid(
                path,
                "give either `step` (equal steps) or `first` and `steps` (graded steps)",
            )),
        }
    }
}

impl ContractionSpec {
    /// Number of steps, `max / step` (validated to be whole).
    pub fn n_steps(&self) -> usize {
        (self.max / self.step).round() as usize
    }

    /// Check `0 < step <= max < upper` and that `step` divides `max`;
    /// `path` names the table in errors.
    pub fn validate(&self, path: &str, upper: f64) -> Result<(), CoreError> {
        let m = self;
        if !(m.max.is_finite() && m.max > 0.0 && m.max < upper) {
            return Err(CoreError::invalid(
                format!("{path}.max"),
                format!("must lie in (0, {upper}), got {}", m.max),
            ));
        }
        if !(m.step.is_finite() && m.step > 0.0 && m.step <= m.max) {
            return Err(CoreError::invalid(
                format!("{path}.step"),
                format!("must lie in (0, {path}.max = {}], got {}", m.max, m.step),
            ));
        }
        let k = (m.max / m.step).round();
        if k > MAX_STEPS as f64 {
            return Err(CoreError::invalid(
                format!("{path}.step"),
                format!(
                    "must give at most {MAX_STEPS} steps ({path}.max / {path}.step), got {:e} steps",
                    k
                ),
            ));
        }
        if (k * m.step - m.max).abs() > 1e-9 * m.max {
            return Err(CoreError::invalid(
                format!("{path}.step"),
                format!(
                    "must divide {path}.max = {} into whole steps, got {}",
                    m.max, m.step
                ),
            ));
        }
        Ok(())
    }
}

/// The size of a scene before it is built (random networks: the expected
/// counts before pruning, which removes about a third; an upper bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeEstimate {
    /// Nodes.
    pub nodes: f64,
    /// Beam elements.
    pub elements: f64,
    /// Degrees of freedom (three per node).
    pub dofs: f64,
    /// Memory of building and solving it, one step's fields held at a time
    /// (they are written as each step converges), bytes.
    pub bytes: f64,
    /// What makes a scene of this kind large (the refusal's hint).
    pub hint: &'static str,
}

/// Memory per DOF of a solved scene (the factor, the model, the solvers'
/// workspaces and the flow's), bytes: an upper bound, from the peak resident
/// memory of `fibernet run` (BENCHMARKS.md).
pub const BYTES_PER_DOF: f64 = 2700.0;
/// Memory per DOF of one stored step's fields (displacements, reactions,
/// energies, strains, and their copy being written), bytes.
pub const BYTES_PER_DOF_STEP: f64 = 30.0;

impl SizeEstimate {
    /// Memory in GB.
    pub fn gigabytes(&self) -> f64 {
        self.bytes / 1e9
    }
}

impl NetworkGenSpec {
    /// The expected size of this network in `domain` with fibers of radius
    /// `radius_um`: fibers `rho (W + L)(H + L) / L`,
    /// crossings `rho^2 W H / pi` (isotropic lines of length density `rho`),
    /// segments two per crossing plus one per fiber, of which the share
    /// `p = 1 - exp(-2 rho r)` are stubs of one element (a fiber meets
    /// crossings at the rate `2 rho / pi` per um, so its segments are
    /// exponential in length and `p` is their chance to be no longer than
    /// `pi r`), the rest `n_el` elements (an upper bound with
    /// `element_length_um`; with `refine`, its `n_el`, the bound where every
    /// segment is refined); nodes at crossings, fiber ends and inside
    /// segments.
    pub fn estimate(&self, domain: &DomainSpec, radius_um: f64) -> SizeEstimate {
        let (w, h, l) = (domain.width_um, domain.height_um, self.fiber_length_um);
        let rho = self.line_density(radius_um);
        let fibers = rho * (w + l) * (h + l) / l;
        let crossings = rho * rho * w * h / std::f64::consts::PI;
        let segments = 2.0 * crossings + fibers;
        let stubs = segments * (1.0 - (-2.0 * rho * radius_um).exp());
        let n_el = self.refine.map_or(self.n_el, |r| r.n_el.max(self.n_el)) as f64;
        let elements = stubs + (segments - stubs) * n_el;
        let nodes = crossings + 2.0 * fibers + (segments - stubs) * (n_el - 1.0);
        let dofs = 3.0 * nodes;
        SizeEstimate {
            nodes,
            elements,
            dofs,
            bytes: dofs * (BYTES_PER_DOF + BYTES_PER_DOF_STEP),
            hint: "counted before pruning; thin fibers at a fixed concentration make dense networks (the line density grows as 1 / r^2), as do large domains",
        }
    }
}

impl NetworkGenSpec {
    /// The longest stub, um: a segment no longer than `pi r` of fibers of
    /// radius `radius_um` is one element whatever the rule.
    pub fn stub_length_um(radius_um: f64) -> f64 {
        std::f64::consts::PI * radius_um
    }

    /// Elements of a segment of length `length_um` with fibers of radius
    /// `radius_um`: one for a stub no longer than `pi r` (docs/model.md:
    /// it cannot buckle, one two-node beam is exact for it in the linear
    /// range, and elements shorter than their radius only add spurious
    /// nanometre-scale equilibria), else `n_el`, or by the adaptive rule of
    /// `element_length_um`.
    pub fn elements_per_segment(&self, length_um: f64, radius_um: f64) -> usize {
        if length_um <= Self::stub_length_um(radius_um) {
            return 1;
        }
        match self.element_length_um {
            None => self.n_el,
            Some(h) => ((length_um / h).ceil() as usize).clamp(2, self.n_el.max(2)),
        }
    }
}

impl DomainSpec {
    /// Check both sides.
    pub fn validate(&self) -> Result<(), CoreError> {
        positive("domain.width_um", self.width_um)?;
        positive("domain.height_um", self.height_um)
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
        if let Some([gx, gy]) = self.generation_box_um {
            positive("network.generation_box_um[0]", gx)?;
            positive("network.generation_box_um[1]", gy)?;
        }
        if self.n_el < 2 {
            return Err(CoreError::invalid(
                "network.n_el",
                format!(
                    "must be >= 2 (one element per segment cannot buckle), got {}",
                    self.n_el
                ),
            ));
        }
        if let Some(h) = self.element_length_um {
            positive("network.element_length_um", h)?;
        }
        if let Some(r) = self.refine {
            positive("network.refine.above_rad", r.above_rad)?;
            if !(1..=1000).contains(&r.first_pass_steps) {
                return Err(CoreError::invalid(
                    "network.refine.first_pass_steps",
                    format!("must lie in [1, 1000], got {}", r.first_pass_steps),
                ));
            }
            if r.n_el <= self.n_el || r.n_el > 64 {
                return Err(CoreError::invalid(
                    "network.refine.n_el",
                    format!(
                        "must lie in (network.n_el = {}, 64] (a refined segment gets more elements), got {}",
                        self.n_el, r.n_el
                    ),
                ));
            }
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
