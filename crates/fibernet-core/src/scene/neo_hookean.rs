//! The `neo_hookean` kind: the same cells in a hyperelastic sheet, the
//! continuum twin of the networks (the paper's Figure 7).
//!
//! The domain rectangle minus the cells (ellipses as in [`super::cells`])
//! is meshed with graded triangles ([`crate::continuum::mesher`]); the
//! sheet is plane-stress incompressible neo-Hookean with shear modulus
//! `mu` and the networks' slab depth as thickness
//! ([`crate::continuum::sheet`]). The boundary conditions are the
//! networks': every node on a cell surface moves by `-eps (p - c)` at
//! contraction `eps`, every node on the domain edge is clamped, and the
//! contraction steps are the same.
//!
//! ```toml
//! kind = "neo_hookean"
//! name = "sheet-ar1"
//! [domain]
//! width_um = 160.0
//! height_um = 160.0
//! [cells]
//! aspect_ratio = 1.0
//! [material]
//! mu_pa = 975.0                  # small-strain shear modulus, Pa
//! mu_source = "G0 of the 3 mg/ml shear ensemble, quick preset"
//! thickness_um = 25.0            # the networks' h_ref
//! [mesh]                         # optional; sizes in r0
//! h_hole_r0 = 0.1                # at the cells (at most b / 4)
//! h_far_r0 = 2.0                 # far from them
//! element = "tri6"               # or "tri3"
//! [contraction]
//! max = 0.55
//! step = 0.025
//! ```

use serde::{Deserialize, Serialize};

use super::cells::{
    CellBoundary, CellsSpec, ASPECT_RATIO, CELLS, CELL_COUNT, CONTRACTION, FIXED, R0, SEPARATION,
};
use super::{Description, KindSpec, LoadPath, Measure, Meta, Scene};
use crate::continuum::mesher::{self, MeshSpec};
use crate::continuum::sheet::{SheetMaterial, SheetModel};
use crate::error::CoreError;
use crate::geometry::Ellipse;
use crate::loads::{Loads, UX, UY};
use crate::mesh::ElementType;
use crate::model::{EnergyModel, FieldModel, Fields};
use crate::params::scene::{positive, ContractionSpec, DomainSpec};
use crate::params::solver::SolverSpec;

fn default_thickness() -> f64 {
    25.0
}

/// The sheet's material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheetMaterialSpec {
    /// Small-strain shear modulus, Pa; required, unless the caller sets it
    /// (`fibernet run --mu-from` takes it from a shear ensemble).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_pa: Option<f64>,
    /// Where `mu_pa` comes from (stored with the scene).
    #[serde(default)]
    pub mu_source: String,
    /// Thickness: the networks' slab depth `h_ref`, um.
    #[serde(default = "default_thickness")]
    pub thickness_um: f64,
}

impl Default for SheetMaterialSpec {
    fn default() -> Self {
        SheetMaterialSpec {
            mu_pa: None,
            mu_source: String::new(),
            thickness_um: default_thickness(),
        }
    }
}

/// Element type of the sheet.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SheetElement {
    /// Linear triangles.
    Tri3,
    /// Quadratic triangles (default).
    #[default]
    Tri6,
}

/// Mesh sizes, in units of `r0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SheetMeshSpec {
    /// Edge length at the cells, in `r0` (and at most a quarter of the short semi-axis).
    /// Default: `0.1`.
    pub h_hole_r0: f64,
    /// Edge length far from the cells, in `r0`.
    /// Default: `2.0`.
    pub h_far_r0: f64,
    /// Growth of the edge length per unit distance.
    /// Default: `0.3`.
    pub grading: f64,
    /// Smallest angle, degrees.
    /// Default: `25.0`.
    pub min_angle_deg: f64,
    /// Element type.
    /// Default: `"tri6"`.
    pub element: SheetElement,
}

impl Default for SheetMeshSpec {
    fn default() -> Self {
        SheetMeshSpec {
            h_hole_r0: 0.1,
            h_far_r0: 2.0,
            grading: 0.3,
            min_angle_deg: 25.0,
            element: SheetElement::Tri6,
        }
    }
}

/// A whole neo-Hookean sheet scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeoHookeanSceneSpec {
    /// Scene name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Domain.
    pub domain: DomainSpec,
    /// Cells (displacement-controlled; rotations do not exist in a sheet).
    pub cells: CellsSpec,
    /// Material (`mu_pa` required unless the caller sets it).
    #[serde(default)]
    pub material: SheetMaterialSpec,
    /// Mesh sizes.
    #[serde(default)]
    pub mesh: SheetMeshSpec,
    /// Contraction steps.
    #[serde(default)]
    pub contraction: ContractionSpec,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
}

impl NeoHookeanSceneSpec {
    /// The mesher's input.
    pub fn mesh_spec(&self) -> MeshSpec {
        let r0 = self.cells.r0();
        let (_, b) = self.cells.semi_axes();
        MeshSpec {
            width_um: self.domain.width_um,
            height_um: self.domain.height_um,
            holes: self.cells.ellipses(),
            h_hole_um: (self.mesh.h_hole_r0 * r0).min(b / 4.0),
            h_far_um: self.mesh.h_far_r0 * r0,
            grading: self.mesh.grading,
            min_angle_deg: self.mesh.min_angle_deg,
            quadratic: self.mesh.element == SheetElement::Tri6,
        }
    }

    /// The shear modulus, Pa (NaN when unset: [`Self::validate`] refuses that).
    pub fn mu_pa(&self) -> f64 {
        self.material.mu_pa.unwrap_or(f64::NAN)
    }

    /// Check every field.
    pub fn validate(&self) -> Result<(), CoreError> {
        self.domain.validate()?;
        match self.material.mu_pa {
            None => {
                return Err(CoreError::invalid(
                    "material.mu_pa",
                    "is missing: set it, or take G0 from a shear ensemble with `fibernet run --mu-from RESULTS.h5`",
                ))
            }
            Some(mu) => positive("material.mu_pa", mu)?,
        }
        positive("material.thickness_um", self.material.thickness_um)?;
        positive("mesh.h_hole_r0", self.mesh.h_hole_r0)?;
        positive("mesh.h_far_r0", self.mesh.h_far_r0)?;
        if self.mesh.h_far_r0 < self.mesh.h_hole_r0 {
            return Err(CoreError::invalid(
                "mesh.h_far_r0",
                format!(
                    "must be at least mesh.h_hole_r0 = {}, got {}",
                    self.mesh.h_hole_r0, self.mesh.h_far_r0
                ),
            ));
        }
        let g = self.mesh.grading;
        if !(g.is_finite() && g > 0.0 && g <= 1.0) {
            return Err(CoreError::invalid(
                "mesh.grading",
                format!("must lie in (0, 1], got {g}"),
            ));
        }
        let a = self.mesh.min_angle_deg;
        if !(0.0..=30.0).contains(&a) {
            return Err(CoreError::invalid(
                "mesh.min_angle_deg",
                format!(
                    "must lie in [0, 30] (refinement terminates up to about 33 degrees), got {a}"
                ),
            ));
        }
        if self.cells.boundary != CellBoundary::Displacement || self.cells.clamp_rotation {
            return Err(CoreError::invalid(
                "cells",
                "a sheet's cells have a prescribed contraction (boundary = \"displacement\") and no rotations (clamp_rotation = false)",
            ));
        }
        // The cell rules (aspect ratio, count, separation, fitting) are the cell kind's.
        self.cells.validate_in(
            &self.domain,
            self.mesh.h_far_r0 * self.cells.r0(),
            "one far-field element, mesh.h_far_r0 r0",
        )?;
        self.contraction.validate("contraction", 1.0)?;
        self.solver.validate("solver")
    }
}

impl KindSpec for NeoHookeanSceneSpec {
    fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    fn set_name(&mut self, name: &str) {
        self.name = Some(name.to_string());
    }
    fn seed(&self) -> Option<u64> {
        None
    }
    fn set_seed(&mut self, _seed: u64) -> Result<(), CoreError> {
        Err(CoreError::invalid(
            "seeds",
            "a neo-Hookean sheet has no random network (give a sweep of it no seeds)",
        ))
    }
    fn solver(&self) -> &SolverSpec {
        &self.solver
    }
    fn n_steps(&self) -> usize {
        self.contraction.n_steps()
    }
    fn load_path(&self) -> LoadPath {
        LoadPath {
            name: CONTRACTION,
            unit: "",
            full: self.contraction.max,
        }
    }
    fn size_hint(&self) -> f64 {
        self.domain.width_um * self.domain.height_um
    }
    fn validate(&self) -> Result<(), CoreError> {
        NeoHookeanSceneSpec::validate(self)
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(NeoHookeanScene::build(self)?))
    }
    /// From the mesher's expected triangle count (before meshing): a Tri6
    /// mesh has about two nodes per triangle, a Tri3 mesh one half; two
    /// DOFs per node; memory per DOF the networks' bound (`BYTES_PER_DOF`,
    /// 2700 B; a Tri6 sheet of 239 k DOFs peaked at 2000 B per DOF).
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        use crate::params::scene::{SizeEstimate, BYTES_PER_DOF, BYTES_PER_DOF_STEP};
        let elements = self.mesh_spec().expected_triangles();
        let nodes = match self.mesh.element {
            SheetElement::Tri6 => 2.0 * elements,
            SheetElement::Tri3 => 0.5 * elements,
        };
        let dofs = 2.0 * nodes;
        Some(SizeEstimate {
            nodes,
            elements,
            dofs,
            bytes: dofs * (BYTES_PER_DOF + BYTES_PER_DOF_STEP),
            hint: "small mesh.h_hole_r0 and mesh.h_far_r0 or a large domain make fine meshes (the count grows as 1 / h^2)",
        })
    }
}

/// Attribute: the shear modulus, Pa.
pub const MU: &str = "mu_pa";
/// Attribute: where the shear modulus comes from.
pub const MU_SOURCE: &str = "mu_source";
/// Attribute: the smallest corner angle of the mesh, degrees.
pub const MIN_ANGLE: &str = "mesh_min_angle_deg";
/// Id set: nodes on the cell surfaces.
pub const HOLE_NODES: &str = "cell_nodes";
/// Id set: the cell of each of them.
pub const HOLE_OF: &str = "cell_of";

/// A built sheet scene.
#[derive(Debug, Clone)]
pub struct NeoHookeanScene {
    /// The scene as given.
    pub spec: NeoHookeanSceneSpec,
    /// The sheet with its boundary conditions (load factor = eps / eps_max).
    pub model: SheetModel,
    /// The cells.
    pub cells: Vec<Ellipse>,
    /// Nodes on the cells and their cell.
    pub hole_nodes: Vec<(u32, u8)>,
    /// Clamped nodes (domain edge).
    pub edge_nodes: Vec<u32>,
    /// The smallest corner angle of the mesh, degrees.
    pub min_angle_deg: f64,
}

impl NeoHookeanScene {
    /// Mesh the domain and set up the sheet.
    pub fn build(spec: &NeoHookeanSceneSpec) -> Result<Self, CoreError> {
        spec.validate()?;
        let m = mesher::mesh(&spec.mesh_spec())?;
        let cells = spec.cells.ellipses();
        let eps = spec.contraction.max;
        let mut loads = Loads::new(2);
        for &(i, c) in &m.hole_nodes {
            let p = m.nodes[i as usize];
            let cc = cells[c as usize].centre;
            loads
                .prescribe(i, UX, -eps * (p[0] - cc[0]))
                .prescribe(i, UY, -eps * (p[1] - cc[1]));
        }
        for &i in &m.edge_nodes {
            loads.clamp(i);
        }
        let material = SheetMaterial {
            mu_pa: spec.mu_pa(),
            bulk_modulus_pa: None,
            thickness_um: spec.material.thickness_um,
        };
        let model = SheetModel::new(m.nodes, m.element_type, m.connectivity, material, loads)?;
        Ok(NeoHookeanScene {
            spec: spec.clone(),
            model,
            cells,
            hole_nodes: m.hole_nodes,
            edge_nodes: m.edge_nodes,
            min_angle_deg: m.min_angle_deg,
        })
    }
}

impl Scene for NeoHookeanScene {
    fn model(&mut self) -> &mut dyn FieldModel {
        &mut self.model
    }
    fn n_steps(&self) -> usize {
        self.spec.contraction.n_steps()
    }
    fn load(&self) -> LoadPath {
        KindSpec::load_path(&self.spec)
    }
    fn measures(&self) -> &'static [Measure] {
        &[]
    }
    fn measure(&self, _fields: &Fields) -> Vec<f64> {
        Vec::new()
    }
    fn warnings(&self, _measured: &[Vec<f64>]) -> Vec<String> {
        Vec::new()
    }
    fn describe(&self) -> Description {
        let c = &self.spec.cells;
        let mut attrs = vec![
            (ASPECT_RATIO.to_string(), Meta::F64(c.aspect_ratio)),
            (CELL_COUNT.to_string(), Meta::I64(c.count as i64)),
            (R0.to_string(), Meta::F64(c.r0())),
            (MU.to_string(), Meta::F64(self.spec.mu_pa())),
            (
                MU_SOURCE.to_string(),
                Meta::Str(self.spec.material.mu_source.clone()),
            ),
            (MIN_ANGLE.to_string(), Meta::F64(self.min_angle_deg)),
        ];
        if let Some(d) = c.separation_um {
            attrs.push((SEPARATION.to_string(), Meta::F64(d)));
        }
        attrs.push((
            CELLS.to_string(),
            Meta::Str(super::cells::cells_json(&self.cells)),
        ));
        let set = super::random_network::id_set;
        Description {
            attrs,
            sets: vec![
                set(
                    FIXED,
                    "clamped nodes (domain edge)",
                    self.edge_nodes.clone(),
                ),
                set(
                    HOLE_NODES,
                    "nodes on the cell surfaces",
                    self.hole_nodes.iter().map(|h| h.0).collect(),
                ),
                set(
                    HOLE_OF,
                    "cell of each of cell_nodes",
                    self.hole_nodes.iter().map(|h| u32::from(h.1)).collect(),
                ),
            ],
        }
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn summary(&self) -> String {
        let kind = match self.model.element_type {
            ElementType::Tri3 => "Tri3",
            _ => "Tri6",
        };
        format!(
            "{} {kind} elements, {} free DOFs, smallest angle {:.1} deg, mu {} Pa",
            self.model.n_elements(),
            self.model.n_free(),
            self.min_angle_deg,
            self.spec.mu_pa()
        )
    }
}
