//! A neo-Hookean sheet (Tri3 or Tri6 mesh, two DOFs per node) as an
//! [`EnergyModel`] and [`FieldModel`]: the same Newton, FIRE, load stepping
//! and failure handling as the beam frames run on it unchanged.
//!
//! `U(u) = sum_e U_e(u_e) - lambda f_ext . u` with the element energies of
//! [`super::triangle`] (thickness `h`, shear modulus `mu`); prescribed
//! displacements scale with the load factor as for frames ([`Loads`]).
//! Per state it reports the element energies (one part, `strain`) and the
//! mean strain energy density per element (J/m^3).

use crate::assembly::{DofMap, Pattern};
use crate::error::CoreError;
use crate::loads::{Loads, PLANE_DOFS};
use crate::mesh::{ElementType, MeshRef};
use crate::model::{element_model_methods, ElementField, EnergyModel, Eval, FieldModel, Fields};

use super::neo_hookean::Law;
use super::triangle::{self, Tri3, Tri6};

/// Names of the energy parts of a sheet element.
pub const SHEET_ENERGY_PARTS: [&str; 1] = ["strain"];
/// Name of the per-element mean strain energy density field, J/m^3.
pub const ENERGY_DENSITY: &str = "energy_density";

/// The material and thickness of a sheet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetMaterial {
    /// Small-strain shear modulus, Pa (= pN/um^2).
    pub mu_pa: f64,
    /// Small-strain in-plane bulk modulus, Pa: the compressible law of
    /// [`super::neo_hookean`] when given, the plane-stress incompressible
    /// one (whose bulk modulus is `3 mu`) when `None`.
    pub bulk_modulus_pa: Option<f64>,
    /// Thickness (the networks' slab depth `h_ref`), um.
    /// Default: `25.0`.
    pub thickness_um: f64,
}

impl SheetMaterial {
    /// The strain-energy law.
    pub fn law(&self) -> Law {
        match self.bulk_modulus_pa {
            None => Law::Incompressible { mu: self.mu_pa },
            Some(k) => Law::Compressible { mu: self.mu_pa, k },
        }
    }
}

/// A triangulated sheet with its boundary conditions.
#[derive(Debug, Clone)]
pub struct SheetModel {
    /// Reference node positions, um.
    pub nodes: Vec<[f64; 2]>,
    /// Tri3 or Tri6.
    pub element_type: ElementType,
    /// Node ids, `arity` per element.
    pub connectivity: Vec<u32>,
    /// Material and thickness.
    pub material: SheetMaterial,
    /// Boundary conditions and loads at full load.
    pub loads: Loads,
    /// DOF numbering.
    pub dofs: DofMap,
    pattern: Pattern,
    lambda: f64,
    full: Vec<f64>,
    fint: Vec<f64>,
    fabs: Vec<f64>,
    fext: Vec<f64>,
    fext_norm: f64,
    net: Vec<f64>,
    force_floor: f64,
    length_scale: f64,
    evaluations: crate::model::Evaluations,
}

impl SheetModel {
    /// Build the model; checks the mesh, the loads, that every element has
    /// a positive reference area, and that no rigid-body mode is free.
    pub fn new(
        nodes: Vec<[f64; 2]>,
        element_type: ElementType,
        connectivity: Vec<u32>,
        material: SheetMaterial,
        loads: Loads,
    ) -> Result<Self, CoreError> {
        check_mesh(&nodes, element_type, &connectivity, material, "")?;
        if loads.dofs_per_node != 2 {
            return Err(CoreError::invalid(
                "loads",
                format!(
                    "a sheet has 2 DOFs per node, got loads for {}",
                    loads.dofs_per_node
                ),
            ));
        }
        loads.validate(nodes.len())?;
        let mesh = MeshRef {
            nodes: &nodes,
            element_type,
            connectivity: &connectivity,
        };
        let total_area: f64 = (0..mesh.n_elements())
            .map(|e| element_area(&nodes, element_type, mesh.element(e)))
            .sum();
        crate::solve::floppy::check_restrained(mesh, &loads)?;
        let dofs = DofMap::new(nodes.len(), &loads);
        let pattern = Pattern::new(mesh, &dofs);
        let n_dof = dofs.n_dof();
        let mut fext = vec![0.0; n_dof];
        for (&dof, &v) in &loads.forces {
            fext[dof as usize] = v;
        }
        let size = (total_area / mesh.n_elements() as f64).sqrt();
        Ok(SheetModel {
            force_floor: 1e-13 * material.mu_pa * material.thickness_um * size,
            length_scale: size,
            evaluations: Default::default(),
            nodes,
            element_type,
            connectivity,
            material,
            loads,
            dofs,
            pattern,
            lambda: 0.0,
            full: vec![0.0; n_dof],
            fint: vec![0.0; n_dof],
            fabs: vec![0.0; n_dof],
            fext_norm: crate::model::load_norm(&fext),
            fext,
            net: vec![0.0; n_dof],
        })
    }

    /// The mesh.
    pub fn mesh_ref(&self) -> MeshRef<'_> {
        MeshRef {
            nodes: &self.nodes,
            element_type: self.element_type,
            connectivity: &self.connectivity,
        }
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.connectivity.len() / self.element_type.arity()
    }

    fn evaluate(&mut self, u: &[f64], g: Option<&mut [f64]>, h: Option<&mut [f64]>) -> Eval {
        self.dofs.expand(u, self.lambda, &mut self.full);
        let want_force = g.is_some() || h.is_some();
        self.fint.iter_mut().for_each(|v| *v = 0.0);
        self.fabs.iter_mut().for_each(|v| *v = 0.0);
        let mut h = h;
        if let Some(h) = h.as_deref_mut() {
            h.iter_mut().for_each(|v| *v = 0.0);
        }
        let (law, t) = (self.material.law(), self.material.thickness_um);
        let arity = self.element_type.arity();
        let mut energy = 0.0;
        for e in 0..self.n_elements() {
            let ids = &self.connectivity[arity * e..arity * (e + 1)];
            if !want_force {
                energy += match self.element_type {
                    ElementType::Tri3 => {
                        let (x, d) = gather::<3>(&self.nodes, &self.full, ids, 2);
                        triangle::energy::<Tri3, 3>(&x, &d, law, t)
                    }
                    _ => {
                        let (x, d) = gather::<6>(&self.nodes, &self.full, ids, 2);
                        triangle::energy::<Tri6, 6>(&x, &d, law, t)
                    }
                };
                continue;
            }
            let ok = match self.element_type {
                ElementType::Tri3 => {
                    let (x, d) = gather::<3>(&self.nodes, &self.full, ids, 2);
                    triangle::element::<Tri3, 3, 6>(&x, &d, law, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(&mut self.fint, &mut self.fabs, ids, f.as_slice(), 2);
                        if let Some(h) = h.as_deref_mut() {
                            self.pattern.scatter(e, |a, b| k[(a, b)], h);
                        }
                    })
                }
                _ => {
                    let (x, d) = gather::<6>(&self.nodes, &self.full, ids, 2);
                    triangle::element::<Tri6, 6, 12>(&x, &d, law, t).map(|(en, f, k)| {
                        energy += en;
                        scatter_force(&mut self.fint, &mut self.fabs, ids, f.as_slice(), 2);
                        if let Some(h) = h.as_deref_mut() {
                            self.pattern.scatter(e, |a, b| k[(a, b)], h);
                        }
                    })
                }
            };
            if ok.is_none() {
                energy = f64::INFINITY;
            }
        }
        crate::model::Assembled {
            dofs: &self.dofs,
            loads: &self.loads,
            lambda: self.lambda,
            full: &self.full,
            fint: &self.fint,
            fabs: &self.fabs,
            fext: &self.fext,
            fext_norm: self.fext_norm,
        }
        .finish(energy, g, &mut self.net)
    }
}

/// Check a sheet's elements against its `nodes`: Tri3 or Tri6, whole
/// elements, node ids in range, a valid material and a positive reference
/// area per element; error fields are prefixed with `prefix` (`far_field.`
/// for a far field) and name the mesh `mesh` (or the prefix itself).
pub(crate) fn check_mesh(
    nodes: &[[f64; 2]],
    element_type: ElementType,
    connectivity: &[u32],
    material: SheetMaterial,
    prefix: &str,
) -> Result<(), CoreError> {
    let mesh = if prefix.is_empty() {
        "mesh".to_string()
    } else {
        prefix.trim_end_matches('.').to_string()
    };
    if !matches!(element_type, ElementType::Tri3 | ElementType::Tri6) {
        return Err(CoreError::invalid(
            mesh,
            "a sheet is made of Tri3 or Tri6 elements",
        ));
    }
    let arity = element_type.arity();
    if connectivity.is_empty() || !connectivity.len().is_multiple_of(arity) {
        return Err(CoreError::invalid(
            mesh,
            format!("connectivity must hold {arity} node ids per element"),
        ));
    }
    if let Some(&bad) = connectivity.iter().find(|&&i| i as usize >= nodes.len()) {
        return Err(CoreError::invalid(
            mesh,
            format!("node id {bad} out of range ({} nodes)", nodes.len()),
        ));
    }
    let positive = |field: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(CoreError::invalid(
                format!("{prefix}{field}"),
                format!("must be a positive finite number, got {v}"),
            ))
        }
    };
    positive("mu_pa", material.mu_pa)?;
    positive("thickness_um", material.thickness_um)?;
    if let Some(k) = material.bulk_modulus_pa {
        if k < material.mu_pa {
            return Err(CoreError::invalid(
                format!("{prefix}bulk_modulus_pa"),
                format!(
                    "must be >= mu_pa ({}: a 2-D Poisson ratio >= 0, below which the energy is unbounded as J -> 0), got {k}",
                    material.mu_pa
                ),
            ));
        }
        positive("bulk_modulus_pa", k)?;
    }
    for (e, ids) in connectivity.chunks_exact(arity).enumerate() {
        let a = element_area(nodes, element_type, ids);
        if a.is_nan() || a <= 0.0 {
            return Err(CoreError::invalid(
                mesh,
                format!("element {e} has reference area {a} (must be positive: nodes counter-clockwise)"),
            ));
        }
    }
    Ok(())
}

/// Reference area of the element `ids`, um^2.
pub(crate) fn element_area(nodes: &[[f64; 2]], t: ElementType, ids: &[u32]) -> f64 {
    match t {
        ElementType::Tri3 => triangle::area::<Tri3, 3>(&[0, 1, 2].map(|k| nodes[ids[k] as usize])),
        _ => triangle::area::<Tri6, 6>(&[0, 1, 2, 3, 4, 5].map(|k| nodes[ids[k] as usize])),
    }
}

/// Reference positions and translations of the nodes `ids` from a full
/// displacement vector of `stride` entries per node (2 for a sheet, 3 on a
/// frame's nodes).
pub(crate) fn gather<const N: usize>(
    nodes: &[[f64; 2]],
    full: &[f64],
    ids: &[u32],
    stride: usize,
) -> ([[f64; 2]; N], [[f64; 2]; N]) {
    let mut x = [[0.0; 2]; N];
    let mut d = [[0.0; 2]; N];
    for a in 0..N {
        let i = ids[a] as usize;
        x[a] = nodes[i];
        d[a] = [full[stride * i], full[stride * i + 1]];
    }
    (x, d)
}

/// Add an element's nodal forces `f` (`(fx, fy)` per node) and their
/// magnitudes into full vectors of `stride` entries per node.
pub(crate) fn scatter_force(
    fint: &mut [f64],
    fabs: &mut [f64],
    ids: &[u32],
    f: &[f64],
    stride: usize,
) {
    for (a, &i) in ids.iter().enumerate() {
        for c in 0..2 {
            let dof = stride * i as usize + c;
            fint[dof] += f[2 * a + c];
            fabs[dof] += f[2 * a + c].abs();
        }
    }
}

/// The HRZ-lumped share of node `k` of an element of area `a`: a Tri3's
/// nodes `a / 3`; a Tri6's corners `a / 19`, its mid-side nodes `16 a / 57`.
pub(crate) fn hrz_weight(t: ElementType, k: usize, a: f64) -> f64 {
    match (t, k) {
        (ElementType::Tri3, _) => a / 3.0,
        (_, 0..=2) => a / 19.0,
        _ => 16.0 * a / 57.0,
    }
}

impl EnergyModel for SheetModel {
    element_model_methods!();
    /// A uniform drag per unit area (`int_A |v|^2 dA`), diagonalised by the
    /// HRZ rule: a Tri3's nodes take `A / 3`; a Tri6's corners `A / 19` and
    /// its mid-side nodes `16 A / 57` (the consistent diagonal `A / 30`,
    /// `8 A / 45` scaled to the element's area).
    fn drag(&self, d: &mut [f64]) {
        let mut full = vec![0.0; self.dofs.n_dof()];
        let arity = self.element_type.arity();
        for ids in self.connectivity.chunks_exact(arity) {
            let a = element_area(&self.nodes, self.element_type, ids);
            for (k, &n) in ids.iter().enumerate() {
                let w = hrz_weight(self.element_type, k, a);
                full[2 * n as usize] += w;
                full[2 * n as usize + 1] += w;
            }
        }
        crate::model::gather_lumped(&self.dofs, &full, d);
    }
    fn prescribed_rate(&self) -> f64 {
        crate::model::prescribed_translation_rate(&self.dofs)
    }
}

impl FieldModel for SheetModel {
    fn mesh(&self) -> MeshRef<'_> {
        self.mesh_ref()
    }
    fn dofs(&self) -> &DofMap {
        &self.dofs
    }
    fn dof_names(&self) -> &'static [&'static str] {
        &PLANE_DOFS
    }
    fn energy_parts(&self) -> &'static [&'static str] {
        &SHEET_ENERGY_PARTS
    }
    fn state(&mut self, u: &[f64], lambda: f64) -> Fields {
        let keep = self.lambda;
        self.lambda = lambda;
        let mut g = vec![0.0; self.n_free()];
        self.evaluate(u, Some(&mut g), None);
        self.lambda = keep;
        let mut reaction = vec![0.0; self.full.len()];
        for &dof in self
            .dofs
            .prescribed
            .iter()
            .map(|(d, _)| d)
            .chain(self.loads.forces.keys())
        {
            reaction[dof as usize] = self.fint[dof as usize];
        }
        let (law, t) = (self.material.law(), self.material.thickness_um);
        let arity = self.element_type.arity();
        let mut energy = Vec::with_capacity(self.n_elements());
        let mut density = Vec::with_capacity(self.n_elements());
        for e in 0..self.n_elements() {
            let ids = &self.connectivity[arity * e..arity * (e + 1)];
            let (en, a) = match self.element_type {
                ElementType::Tri3 => {
                    let (x, d) = gather::<3>(&self.nodes, &self.full, ids, 2);
                    (
                        triangle::energy::<Tri3, 3>(&x, &d, law, t),
                        triangle::area::<Tri3, 3>(&x),
                    )
                }
                _ => {
                    let (x, d) = gather::<6>(&self.nodes, &self.full, ids, 2);
                    (
                        triangle::energy::<Tri6, 6>(&x, &d, law, t),
                        triangle::area::<Tri6, 6>(&x),
                    )
                }
            };
            energy.push(en);
            density.push(en / (t * a));
        }
        Fields {
            displacement: self.full.clone(),
            reaction,
            energy,
            element: vec![ElementField {
                name: ENERGY_DENSITY.into(),
                unit: "J/m^3".into(),
                values: density,
            }],
        }
    }
}
