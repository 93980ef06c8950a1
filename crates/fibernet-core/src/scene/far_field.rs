//! The continuum far field of a cell scene (`[far_field]`): instead of
//! clamping the network's edge, a neo-Hookean sheet of shear modulus
//! `mu_pa` (and, given, bulk modulus `bulk_modulus_pa`) and the network's
//! slab depth `h_ref` surrounds it out to a
//! rectangle `size_factor` times the domain, clamped there. Every node where
//! a fiber crosses the domain edge is a node of the sheet too
//! ([`crate::continuum::surround`]), with its rotation free; the sheet's own
//! nodes carry a prescribed zero rotation. The sheet stands in for the
//! network where its strains are small: `mu_pa` is the network's small-strain
//! shear modulus `G0` (a shear ensemble of the same network measures it).
//!
//! ```toml
//! [far_field]
//! mu_pa = 975.0          # the network's G0, Pa (or `run --mu-from FILE`)
//! size_factor = 20.0     # outer boundary: 20 domain widths
//! ```

use serde::{Deserialize, Serialize};

use super::neo_hookean::SheetElement;
use super::random_network::id_set;
use super::{IdSet, Meta};
use crate::continuum::attached::AttachedSheet;
use crate::continuum::sheet::SheetMaterial;
use crate::continuum::surround::{surround, FarFieldGrid};
use crate::error::CoreError;
use crate::geometry::P2;
use crate::loads::{Loads, THETA, UX, UY};
use crate::mesh::ElementType;

/// The `[far_field]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FarFieldSpec {
    /// Shear modulus of the sheet, Pa: the network's `G0`. Required, unless
    /// the caller sets it (`fibernet run --mu-from`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_pa: Option<f64>,
    /// In-plane bulk modulus of the sheet, Pa: the network's `K` (an
    /// equibiaxial box ensemble measures it, `loaded_edge = "all"`). Given,
    /// the sheet is the compressible neo-Hookean law with both moduli;
    /// absent, the plane-stress incompressible one, whose `K` is `3 mu`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bulk_modulus_pa: Option<f64>,
    /// Where `mu_pa` comes from (set with it by `--mu-from`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub mu_source: String,
    /// The outer boundary's width and height over the domain's.
    /// Default: `20.0`.
    #[serde(default = "default_size_factor")]
    pub size_factor: f64,
    /// Edge length far out, over the domain's larger side.
    /// Default: `2.0`.
    #[serde(default = "default_h_far")]
    pub h_far_over_width: f64,
    /// Growth of the edge length per unit distance from the network.
    /// Default: `0.3`.
    #[serde(default = "default_grading")]
    pub grading: f64,
    /// Smallest triangle angle, degrees.
    /// Default: `25.0`.
    #[serde(default = "default_min_angle")]
    pub min_angle_deg: f64,
    /// Element type: linear triangles by default (against quadratic ones
    /// they move the cell pressure by at most 2 % and the near-cell rings
    /// by at most 4 % at a third of the cost, BENCHMARKS).
    /// Default: `"tri3"`.
    #[serde(default = "default_element")]
    pub element: SheetElement,
}

fn default_size_factor() -> f64 {
    20.0
}
fn default_h_far() -> f64 {
    2.0
}
fn default_grading() -> f64 {
    0.3
}
fn default_min_angle() -> f64 {
    25.0
}
fn default_element() -> SheetElement {
    SheetElement::Tri3
}

impl FarFieldSpec {
    /// Check every field; errors name it and the rule.
    pub fn validate(&self) -> Result<(), CoreError> {
        let Some(mu) = self.mu_pa else {
            return Err(CoreError::invalid(
                "far_field.mu_pa",
                "is required: the network's G0 in Pa (or `fibernet run --mu-from FILE` with a shear ensemble)",
            ));
        };
        // K >= mu (2-D Poisson ratio >= 0): below it the compressible
        // energy has no lower bound as J -> 0.
        let k = self.bulk_modulus_pa.unwrap_or(mu);
        let rules: [(&str, f64, bool, &str); 6] = [
            ("far_field.mu_pa", mu, mu > 0.0, "> 0"),
            (
                "far_field.bulk_modulus_pa",
                k,
                k >= mu,
                ">= far_field.mu_pa",
            ),
            (
                "far_field.size_factor",
                self.size_factor,
                (2.0..=1000.0).contains(&self.size_factor),
                "in [2, 1000]",
            ),
            (
                "far_field.h_far_over_width",
                self.h_far_over_width,
                self.h_far_over_width > 0.0,
                "> 0",
            ),
            (
                "far_field.grading",
                self.grading,
                self.grading > 0.0 && self.grading <= 1.0,
                "in (0, 1]",
            ),
            (
                "far_field.min_angle_deg",
                self.min_angle_deg,
                self.min_angle_deg > 0.0 && self.min_angle_deg <= 30.0,
                "in (0, 30]",
            ),
        ];
        for (name, v, ok, rule) in rules {
            if !(v.is_finite() && ok) {
                return Err(CoreError::invalid(
                    name,
                    format!("must be {rule}, got {}", crate::error::num(v)),
                ));
            }
        }
        Ok(())
    }
}

/// What a built far field adds to a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltFarField {
    /// Nodes of the network (the sheet's own come after them).
    pub network_nodes: usize,
    /// The sheet's clamped outer nodes.
    pub outer_nodes: Vec<u32>,
    /// The outer rectangle's half size, um.
    pub outer_half_um: [f64; 2],
    /// Smallest triangle angle, degrees.
    pub min_angle_deg: f64,
    /// The sheet's elements (for the result file).
    pub element_type: ElementType,
    /// Node ids, `arity` per element.
    pub connectivity: Vec<u32>,
}

/// Mesh the far field around the network `nodes` whose `edge` nodes lie on
/// the domain's edge (half size `half_um`), append its nodes, and set its
/// loads: the outer edge clamped, the sheet's own rotations prescribed.
pub fn attach(
    spec: &FarFieldSpec,
    h_ref_um: f64,
    nodes: &mut Vec<P2>,
    edge: &[u32],
    half_um: [f64; 2],
    loads: &mut Loads,
) -> Result<(AttachedSheet, BuiltFarField), CoreError> {
    spec.validate()?;
    let grid = FarFieldGrid {
        size_factor: spec.size_factor,
        h_inner_um: None,
        h_far_over_width: spec.h_far_over_width,
        grading: spec.grading,
        min_angle_deg: spec.min_angle_deg,
        quadratic: spec.element == SheetElement::Tri6,
    };
    let far = surround(nodes, edge, half_um, &grid)?;
    let network_nodes = nodes.len();
    nodes.extend(&far.new_nodes);
    for n in network_nodes as u32..nodes.len() as u32 {
        loads.prescribe(n, THETA, 0.0);
    }
    for &n in &far.outer_nodes {
        loads.prescribe(n, UX, 0.0).prescribe(n, UY, 0.0);
    }
    let material = SheetMaterial {
        mu_pa: spec.mu_pa.expect("validated"),
        bulk_modulus_pa: spec.bulk_modulus_pa,
        thickness_um: h_ref_um,
    };
    let sheet = AttachedSheet::new(nodes, far.element_type, far.connectivity.clone(), material)?;
    Ok((
        sheet,
        BuiltFarField {
            network_nodes,
            outer_nodes: far.outer_nodes,
            outer_half_um: far.outer_half_um,
            min_angle_deg: far.min_angle_deg,
            element_type: far.element_type,
            connectivity: far.connectivity,
        },
    ))
}

/// Attribute: the sheet's shear modulus, Pa.
pub const FAR_FIELD_MU: &str = "far_field_mu_pa";
/// Attribute: the sheet's in-plane bulk modulus, Pa (`3 mu`: incompressible).
pub const FAR_FIELD_BULK: &str = "far_field_bulk_modulus_pa";
/// Attribute: where the sheet's shear modulus comes from (empty: given).
pub const FAR_FIELD_MU_SOURCE: &str = "far_field_mu_source";
/// Attribute: the outer rectangle's half size, um (JSON pair).
pub const FAR_FIELD_OUTER: &str = "far_field_outer_half_um";
/// Attribute: the sheet's element type.
pub const FAR_FIELD_ELEMENT: &str = "far_field_element_type";
/// Attribute: the number of network nodes (the sheet's own follow).
pub const FAR_FIELD_NETWORK_NODES: &str = "far_field_network_nodes";
/// Attribute: the mesh's smallest angle, degrees.
pub const FAR_FIELD_MIN_ANGLE: &str = "far_field_min_angle_deg";
/// Id set: the sheet's connectivity, `arity` node ids per element.
pub const FAR_FIELD_ELEMENTS: &str = "far_field_elements";

impl BuiltFarField {
    /// The scene attributes of the far field.
    pub fn attrs(&self, spec: &FarFieldSpec) -> Vec<(String, Meta)> {
        vec![
            (
                FAR_FIELD_MU.into(),
                Meta::F64(spec.mu_pa.unwrap_or(f64::NAN)),
            ),
            (
                FAR_FIELD_BULK.into(),
                Meta::F64(
                    spec.bulk_modulus_pa
                        .unwrap_or(3.0 * spec.mu_pa.unwrap_or(f64::NAN)),
                ),
            ),
            (
                FAR_FIELD_MU_SOURCE.into(),
                Meta::Str(spec.mu_source.clone()),
            ),
            (
                FAR_FIELD_OUTER.into(),
                Meta::Str(format!(
                    "[{}, {}]",
                    self.outer_half_um[0], self.outer_half_um[1]
                )),
            ),
            (
                FAR_FIELD_ELEMENT.into(),
                Meta::Str(self.element_type.name().into()),
            ),
            (
                FAR_FIELD_NETWORK_NODES.into(),
                Meta::I64(self.network_nodes as i64),
            ),
            (FAR_FIELD_MIN_ANGLE.into(), Meta::F64(self.min_angle_deg)),
        ]
    }

    /// The sheet's elements as an id set, one row per triangle.
    pub fn element_set(&self) -> IdSet {
        IdSet {
            width: self.element_type.arity(),
            ..id_set(
                FAR_FIELD_ELEMENTS,
                "the far field's triangles: node ids, one row each, corners counter-clockwise first (then the mid-side nodes of tri6)",
                self.connectivity.clone(),
            )
        }
    }
}
