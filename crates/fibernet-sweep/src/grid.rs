//! Cell sweeps (TOML, `data/sweeps/`, `kind = "cell"` or no `kind`): the
//! single-cell grid (aspect ratio x seeds, every contraction step stored) and
//! the two-cell grid (aspect ratio x separation x seeds), with each scene's
//! domain sized from its cells.
//!
//! ```toml
//! name = "paper"
//! seeds = [1, 2, 3, 4]                # independent networks per grid point
//! [network]                           # as in a scene file, without `seed`
//! concentration_mg_ml = 3.0
//! n_el = 4
//! [contraction]
//! max = 0.55
//! step = 0.025
//! [domain]                            # domain sizing rule (see `Sizing`)
//! margin_um = 60.0
//! margin_per_semi_axis = 3.0
//! [single_cell]
//! aspect_ratios = [1.0, 2.0, 4.0, 8.0, 16.0]
//! [two_cell]
//! aspect_ratios = [1.0, 2.0, 4.0, 8.0, 16.0]
//! separations_um = [50.0, 62.5, 75.0, 87.5, 100.0]
//! [[sweeps]]                          # further sweeps into the same file
//! name = "rheology"                   # (any scene sweep, with its kind)
//! kind = "shear"
//! seeds = [1, 2, 3, 4]
//! scene = { domain = { width_um = 100.0, height_um = 100.0 }, network = { n_el = 2 } }
//! axes = { "network.concentration_mg_ml" = [2.0, 3.0, 4.0, 5.0] }
//! ```

use serde::{Deserialize, Serialize};

use fibernet_core::params::material::Material;
use fibernet_core::params::scene::{ContractionSpec, DomainSpec, NetworkGenSpec};
use fibernet_core::params::SolverSpec;
use fibernet_core::scene::cells::CellBoundary;
use fibernet_core::scene::Kind;
use fibernet_core::scene::{CellSceneSpec, CellsSpec, SceneSpec};

use crate::error::SweepError;
use crate::plan::{invalid, validate_seeds, OutputSpec, Planned};

/// How each scene's domain is sized from its cells.
///
/// Half widths: `x_ext + m` along x and `y_ext + m` along y, where `x_ext`
/// and `y_ext` are the extents of the cells (`a + d/2` and `b`) and
/// `m = margin_um + margin_per_semi_axis * a`; rounded up to `round_to_um`.
/// With the defaults (60 um, 3) an AR 1 cell gets 160 x 160 um, AR 4 190 x 180
/// um, AR 16 250 x 220 um; the boundary checks at those sizes held 0.5 to 1.9 %
/// of the energy near the edge (seed 1, docs/history/benchmarks-log.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sizing {
    /// Margin beyond the cells, um.
    pub margin_um: f64,
    /// Extra margin per um of the long semi-axis `a`.
    pub margin_per_semi_axis: f64,
    /// Round domain sides up to a multiple of this, um.
    pub round_to_um: f64,
    /// The domain check: also solve every cell scene's *twin*, its network
    /// clipped to this fraction of the region per side (0 < s < 1; 0.8:
    /// the region grows 25 % from the twin to the scene), and store the
    /// change of rings 1-3 `E_R` between them
    /// (`fibernet_analysis::domain_check`). Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub check_scale: Option<f64>,
}

impl Default for Sizing {
    fn default() -> Self {
        Sizing {
            margin_um: 60.0,
            margin_per_semi_axis: 3.0,
            round_to_um: 10.0,
            check_scale: None,
        }
    }
}

/// The domain-check twin of a cell scene: the same network (generated over
/// the scene's generation box, by default its region) clipped to `scale`
/// of the region per side; cells, steps and far field unchanged.
pub fn domain_twin(spec: &CellSceneSpec, scale: f64) -> CellSceneSpec {
    let d = spec.domain;
    let mut twin = spec.clone();
    twin.name = spec
        .name
        .as_deref()
        .map(fibernet_analysis::domain_check::twin_id);
    twin.domain = DomainSpec {
        width_um: d.width_um * scale,
        height_um: d.height_um * scale,
    };
    twin.network.generation_box_um = Some(
        spec.network
            .generation_box_um
            .unwrap_or([d.width_um, d.height_um]),
    );
    twin
}

/// The single-cell grid: aspect ratios (times seeds times contraction steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleCellGrid {
    /// Aspect ratios.
    pub aspect_ratios: Vec<f64>,
    /// Contraction steps of this grid (default: the sweep's).
    #[serde(default)]
    pub contraction: Option<ContractionSpec>,
}

/// The two-cell grid: aspect ratios times centre separations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoCellGrid {
    /// Aspect ratios.
    pub aspect_ratios: Vec<f64>,
    /// Centre-to-centre separations, um.
    pub separations_um: Vec<f64>,
    /// Contraction steps of this grid (default: the sweep's); the paper's
    /// two-cell map reaches about 90 %.
    #[serde(default)]
    pub contraction: Option<ContractionSpec>,
}

/// Cell options shared by every scene of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CellOptions {
    /// Cell area, um^2.
    pub area_um2: f64,
    /// Clamp the rotation of cell-surface nodes.
    pub clamp_rotation: bool,
    /// Prescribed contraction (default) or a traction cell.
    #[serde(skip_serializing_if = "CellBoundary::is_default")]
    pub boundary: CellBoundary,
    /// Inward pressure of a traction cell at the last step, Pa.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_pa: Option<f64>,
}

impl Default for CellOptions {
    fn default() -> Self {
        CellOptions {
            area_um2: 50.0,
            clamp_rotation: false,
            boundary: CellBoundary::Displacement,
            pressure_pa: None,
        }
    }
}

/// A whole cell sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellSweep {
    /// Sweep name.
    pub name: String,
    /// Where the model's parameters come from, printed with the model in
    /// reports (e.g. what a calibrated network was calibrated on).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<String>,
    /// Network seeds: one realisation per seed and grid point.
    pub seeds: Vec<u64>,
    /// Network generation (its `seed` is taken from `seeds`).
    pub network: NetworkGenSpec,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Contraction steps.
    #[serde(default)]
    pub contraction: ContractionSpec,
    /// Domain sizing.
    #[serde(default)]
    pub domain: Sizing,
    /// Cell options.
    #[serde(default)]
    pub cells: CellOptions,
    /// Single-cell grid.
    #[serde(default)]
    pub single_cell: Option<SingleCellGrid>,
    /// Two-cell grid.
    #[serde(default)]
    pub two_cell: Option<TwoCellGrid>,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
    /// A continuum far field around every cell scene's network (the
    /// scene's `[far_field]`). Default: none (clamped edges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub far_field: Option<fibernet_core::scene::far_field::FarFieldSpec>,
    /// What is stored.
    #[serde(default)]
    pub output: OutputSpec,
    /// Further sweeps of other kinds into the same file (`[[sweeps]]`, each
    /// a sweep file of its kind with its `kind`): the rheology of the
    /// network, a single fiber.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<crate::axes::SceneSweep>,
}

/// The load path in one sentence, with its measured path error
/// (BENCHMARKS.md, the path-tolerance study).
pub fn describe_path(tolerance: f64) -> String {
    let head = format!(
        "Load path: the defined quasi-static path (path tolerance {tolerance}; limit points crossed by \
         gradient flow, fibernet docs/model.md section 4; the claims' path column counts those behind each number)."
    );
    // The largest differences from the path at 0.0625 measured in the
    // path-tolerance study (BENCHMARKS.md), four seeds of the quick preset's
    // cells, AR 16 pair and 3 mg/ml shear box, every stored step.
    let measured = if !tolerance.is_finite() {
        return "Load path: uncontrolled (path_tolerance = inf): each output step solved as it comes, which put \
                rings 1-3 E_R of the quick preset's AR 16 pair up to 21 % off the converged path (fibernet BENCHMARKS.md, path tolerance)."
            .to_string();
    } else if tolerance <= 0.25 {
        "measured at 0.25 against 0.0625: rings 1-3 E_R within 3e-7 %, first-ring SED 4e-9 %, zones and \
         critical contractions identical, dS 2e-10, shear stress 3e-11 %"
    } else if tolerance <= 0.75 {
        "measured at 0.5 and 0.75 against 0.0625: rings 1-3 E_R within 0.004 %, first-ring SED 0.0006 %, \
         zones and critical contractions identical, dS 2.2e-4, shear stress 3e-11 %"
    } else {
        return format!("{head} The path error was not measured above 0.75; at 0.75 the truss test's snap was missed.");
    };
    format!(
        "{head} Path error ({measured}; the quick preset's scenes over four seeds, fibernet BENCHMARKS.md, \
         the path-tolerance study)."
    )
}

impl CellSweep {
    /// The domain of a scene with cells of aspect ratio `ar`, separation `d`.
    pub fn domain_for(&self, ar: f64, d: Option<f64>) -> DomainSpec {
        let r0 = (self.cells.area_um2 / std::f64::consts::PI).sqrt();
        let (a, b) = (r0 * ar.sqrt(), r0 / ar.sqrt());
        let s = &self.domain;
        let m = s.margin_um + s.margin_per_semi_axis * a;
        let round = |w: f64| (w / s.round_to_um).ceil() * s.round_to_um;
        DomainSpec {
            width_um: round(2.0 * (a + d.unwrap_or(0.0) / 2.0 + m)),
            height_um: round(2.0 * (b + m)),
        }
    }

    /// The model of the sweep in one sentence for reports (`ring_width_um`:
    /// the ring width of the analysis the numbers come from).
    pub fn describe_model(&self, ring_width_um: f64) -> String {
        let beam = match self.material.beam {
            fibernet_core::params::BeamTheory::Timoshenko => "Timoshenko",
            fibernet_core::params::BeamTheory::EulerBernoulli => "Euler-Bernoulli",
        };
        let density = match (
            self.network.concentration_mg_ml,
            self.network.line_density_per_um,
        ) {
            (Some(c), _) => format!(
                "{c} mg/ml mapped to a line density by Appendix A with h_ref = {} um",
                self.network.h_ref_um
            ),
            (None, Some(rho)) => format!("line density {rho} 1/um"),
            (None, None) => "no density".into(),
        };
        let net = &self.network;
        let mut elements = match net.element_length_um {
            Some(h) => format!(
                "ceil(length / {h} um) elements per segment (2 to {})",
                net.n_el.max(2)
            ),
            None => format!("{} elements per segment", net.n_el),
        };
        if let Some(r) = net.refine {
            elements.push_str(&format!(
                " and {} in the segments whose elements rotated more than {} rad against their chords \
                 in a {}-step first pass",
                r.n_el, r.above_rad, r.first_pass_steps
            ));
        }
        let edge = match &self.far_field {
            None => "domain edge clamped".to_string(),
            Some(f) => format!(
                "the network region surrounded by a continuum far field (a neo-Hookean sheet of mu = {} Pa, {}, \
                 out to {} domain widths, clamped there; the measures read the network region only)",
                f.mu_pa.map_or_else(
                    || format!("? ({})", f.mu_source),
                    |m| fibernet_analysis::report::format::sig(m, 3)
                ),
                match f.bulk_modulus_pa {
                    None => "incompressible".to_string(),
                    Some(k) => format!("bulk modulus {k} Pa"),
                },
                f.size_factor
            ),
        };
        let radius = if (self.material.radius_um - 0.125).abs() < 1e-12 {
            "0.125 um (the paper writes 250 nm; at the same concentration that radius gives a quarter of \
             the line density, at 3 mg/ml L / l_c = 1.8, below the rigidity threshold: fibernet docs/model.md)"
                .to_string()
        } else {
            format!("{} um", self.material.radius_um)
        };
        format!(
            "2D Mikado network, L = {} um, {density}, fiber radius {radius}, E = {} MPa, {elements}, \
             {beam} corotational beams; cells of area {} um^2 contracting isotropically, {edge}. \
             E_R is the ratio of summed stretching to summed bending energy in {} um rings (seeds pooled). {}",
            self.network.fiber_length_um,
            self.material.young_modulus_pa / 1e6,
            self.cells.area_um2,
            ring_width_um,
            describe_path(self.solver.stepping.path_tolerance)
        )
    }

    /// Every scene of the sweep, validated, sorted by id.
    pub fn plan(&self) -> Result<Vec<Planned>, SweepError> {
        validate_seeds(&self.seeds)?;
        let sz = &self.domain;
        for (f, v) in [
            ("domain.margin_um", sz.margin_um),
            ("domain.round_to_um", sz.round_to_um),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    f,
                    format!("must be a positive finite number, got {v}"),
                ));
            }
        }
        if !(sz.margin_per_semi_axis.is_finite() && sz.margin_per_semi_axis >= 0.0) {
            return Err(invalid(
                "domain.margin_per_semi_axis",
                format!("must be >= 0, got {}", sz.margin_per_semi_axis),
            ));
        }
        if let Some(c) = sz.check_scale {
            if !(c.is_finite() && c > 0.0 && c < 1.0) {
                return Err(invalid(
                    "domain.check_scale",
                    format!("must lie in (0, 1), got {c}"),
                ));
            }
        }
        let mut points: Vec<(f64, Option<f64>, ContractionSpec)> = Vec::new();
        if let Some(g) = &self.single_cell {
            if g.aspect_ratios.is_empty() {
                return Err(invalid("single_cell.aspect_ratios", "is empty"));
            }
            let c = g.contraction.unwrap_or(self.contraction);
            points.extend(g.aspect_ratios.iter().map(|&ar| (ar, None, c)));
        }
        if let Some(g) = &self.two_cell {
            if g.aspect_ratios.is_empty() || g.separations_um.is_empty() {
                return Err(invalid(
                    "two_cell",
                    "needs at least one aspect ratio and one separation",
                ));
            }
            let c = g.contraction.unwrap_or(self.contraction);
            for &ar in &g.aspect_ratios {
                points.extend(g.separations_um.iter().map(|&d| (ar, Some(d), c)));
            }
        }
        if points.is_empty() && self.sweeps.is_empty() {
            return Err(invalid(
                "sweep",
                "the grid is empty: give [single_cell] or [two_cell] with values",
            ));
        }
        let mut out = Vec::new();
        for (k, s) in self.sweeps.iter().enumerate() {
            if s.kind == Kind::Cell.name() || s.kind == Kind::Network.name() {
                return Err(invalid(
                    &format!("sweeps[{k}].kind"),
                    format!(
                        "must be a kind of scene sweep ({}), got {:?}",
                        "stretch, shear, fiber", s.kind
                    ),
                ));
            }
            out.extend(s.plan().map_err(|e| match e {
                SweepError::Core(c) => invalid(&format!("sweeps[{k}] ({})", s.name), c.to_string()),
                other => other,
            })?);
        }
        for (ar, d, contraction) in points {
            for &seed in &self.seeds {
                let id = match d {
                    None => format!("single-ar{ar}-seed{seed}"),
                    Some(d) => format!("two-ar{ar}-d{d}-seed{seed}"),
                };
                let spec = CellSceneSpec {
                    name: Some(id.clone()),
                    domain: self.domain_for(ar, d),
                    network: NetworkGenSpec {
                        seed,
                        ..self.network
                    },
                    material: self.material,
                    cells: CellsSpec {
                        aspect_ratio: ar,
                        area_um2: self.cells.area_um2,
                        count: if d.is_some() { 2 } else { 1 },
                        separation_um: d,
                        angle_deg: 0.0,
                        clamp_rotation: self.cells.clamp_rotation,
                        boundary: self.cells.boundary,
                        pressure_pa: self.cells.pressure_pa,
                    },
                    contraction,
                    solver: self.solver,
                    far_field: self.far_field.clone(),
                };
                spec.validate()
                    .map_err(|e| invalid(&format!("scene {id}"), e.to_string()))?;
                if let Some(c) = sz.check_scale {
                    let twin = domain_twin(&spec, c);
                    twin.validate().map_err(|e| {
                        invalid(
                            "domain.check_scale",
                            format!("the twin of scene {id} at {c} of its region: {e}"),
                        )
                    })?;
                    let twin = SceneSpec::Cell(twin);
                    out.push(Planned {
                        id: fibernet_analysis::domain_check::twin_id(&id),
                        seed,
                        cost: twin.size_hint(),
                        spec: twin,
                    });
                }
                let spec = SceneSpec::Cell(spec);
                out.push(Planned {
                    id,
                    seed,
                    cost: spec.size_hint(),
                    spec,
                });
            }
        }
        crate::plan::sorted_unique(out)
    }
}
