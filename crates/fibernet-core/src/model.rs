//! The energy-model interface the minimisers work on, and its frame implementation.
//!
//! A model has free unknowns `u` and, at load factor `lambda`, a total energy
//! `U(u) = sum_e U_e(d(u, lambda)) - lambda f_ext . u`, its gradient (the
//! residual `R = f_int - lambda f_ext` on the free DOFs) and its Hessian (the
//! tangent, symmetric, upper triangle in a fixed [`Pattern`]).

use crate::assembly::{Block, DofMap, Pattern};
use crate::beam::{corotate_from, Chord, Corotated, EnergySplit};
use crate::continuum::attached::AttachedSheet;
use crate::error::CoreError;
use crate::frame::Frame;
use crate::loads::{Loads, FRAME_DOFS, THETA};
use crate::mesh::MeshRef;

/// What an evaluation returns besides the gradient.
#[derive(Debug, Clone, Copy, Default)]
pub struct Eval {
    /// Total energy `U`, pN um.
    pub energy: f64,
    /// Force scale for relative residuals: the norm of the internal force over
    /// all DOFs (reactions included) plus the norm of the applied loads, pN.
    pub force_scale: f64,
    /// Round-off level of the residual, pN: the norm over the free DOFs of
    /// `4 eps sum_e (|f_e| + w_e)`, the rounding of the sum of element forces
    /// plus the force error `w_e` from rounding each element's chord: axial
    /// and, for beams, the bending terms that dominate short elements
    /// ([`crate::beam::Corotated::round_off`]). A residual below
    /// it cannot be resolved and counts as zero (a 70 000-element chain of
    /// 0.01 um elements stalled at 1.1e-9 relative otherwise).
    pub force_noise: f64,
}

/// What an assembly pass leaves for the residual: the full displacement
/// and the per-DOF internal forces, their absolute sums and the loads.
pub(crate) struct Assembled<'a> {
    pub(crate) dofs: &'a DofMap,
    pub(crate) loads: &'a Loads,
    pub(crate) lambda: f64,
    pub(crate) full: &'a [f64],
    pub(crate) fint: &'a [f64],
    pub(crate) fabs: &'a [f64],
    pub(crate) fext: &'a [f64],
    /// `|fext|`, computed once with the model ([`load_norm`]).
    pub(crate) fext_norm: f64,
}

/// The norm of the full-load vector `fext` (constant for a model, so kept
/// with it rather than summed at every evaluation).
pub(crate) fn load_norm(fext: &[f64]) -> f64 {
    fext.iter().map(|v| v * v).sum::<f64>().sqrt()
}

impl Assembled<'_> {
    /// The total energy (`energy` of the elements less the work of the
    /// loads) and, when `g` is given, the residual on the free DOFs
    /// (`net`: scratch per DOF), the force scale and the round-off level.
    pub(crate) fn finish(&self, energy: f64, g: Option<&mut [f64]>, net: &mut [f64]) -> Eval {
        let mut work = 0.0;
        for (&dof, &f) in &self.loads.forces {
            work += self.lambda * f * self.full[dof as usize];
        }
        let (mut scale, mut noise) = (0.0, 0.0);
        if let Some(g) = g {
            for (r, (&fi, &fe)) in net.iter_mut().zip(self.fint.iter().zip(self.fext)) {
                *r = fi - self.lambda * fe;
            }
            self.dofs.gather(net, g);
            let fi: f64 = self.fint.iter().map(|v| v * v).sum::<f64>().sqrt();
            scale = fi + self.lambda.abs() * self.fext_norm;
            let na: f64 = self
                .dofs
                .free_dofs
                .iter()
                .map(|&d| self.fabs[d as usize].powi(2))
                .sum();
            noise = 4.0 * f64::EPSILON * na.sqrt();
        }
        Eval {
            energy: energy - work,
            force_scale: scale,
            force_noise: noise,
        }
    }
}

/// Evaluations of a model since it was built, by what they computed (the
/// calls through [`EnergyModel`]; `kernels` counts every pass of the
/// element kernels, those of a frame's `fields` too).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Evaluations {
    /// The energy only (line searches, predictor choices, branch checks).
    pub energy: usize,
    /// The energy and the gradient (residual).
    pub gradient: usize,
    /// The energy, the gradient and the tangent.
    pub tangent: usize,
    /// Passes of the element kernels (the others reused the states of a
    /// displacement unchanged to the bit).
    pub kernels: usize,
}

impl std::ops::Sub for Evaluations {
    type Output = Evaluations;
    fn sub(self, o: Evaluations) -> Evaluations {
        Evaluations {
            energy: self.energy - o.energy,
            gradient: self.gradient - o.gradient,
            tangent: self.tangent - o.tangent,
            kernels: self.kernels - o.kernels,
        }
    }
}

impl std::ops::AddAssign for Evaluations {
    fn add_assign(&mut self, o: Evaluations) {
        self.energy += o.energy;
        self.gradient += o.gradient;
        self.tangent += o.tangent;
        self.kernels += o.kernels;
    }
}

/// The [`EnergyModel`] methods an element model derives from its DOF map
/// (`dofs`), load factor (`lambda`), sparsity `pattern`, `force_floor`,
/// `length_scale`, a count of its `evaluations` and one evaluation `evaluate(u, gradient, tangent)` of
/// the energy with the gradient and the tangent where asked: the frame and
/// the sheet, written once.
macro_rules! element_model_methods {
    () => {
        fn n_free(&self) -> usize {
            self.dofs.n_free()
        }
        fn set_load_factor(&mut self, lambda: f64) {
            self.lambda = lambda;
        }
        fn load_factor(&self) -> f64 {
            self.lambda
        }
        fn energy(&mut self, u: &[f64]) -> f64 {
            self.evaluations.energy += 1;
            self.evaluate(u, None, None).energy
        }
        fn gradient(&mut self, u: &[f64], g: &mut [f64]) -> Eval {
            self.evaluations.gradient += 1;
            self.evaluate(u, Some(g), None)
        }
        fn hessian(&mut self, u: &[f64], g: &mut [f64], h: &mut [f64]) -> Eval {
            self.evaluations.tangent += 1;
            self.evaluate(u, Some(g), Some(h))
        }
        fn evaluations(&self) -> $crate::model::Evaluations {
            self.evaluations
        }
        fn pattern(&self) -> &Pattern {
            &self.pattern
        }
        fn force_floor(&self) -> f64 {
            self.force_floor
        }
        fn length_scale(&self) -> f64 {
            self.length_scale
        }
    };
}
pub(crate) use element_model_methods;

/// An energy to be minimised over free unknowns at a load factor.
pub trait EnergyModel {
    /// Number of free unknowns.
    fn n_free(&self) -> usize;
    /// Set the load factor `lambda` (prescribed values and loads scale with it).
    fn set_load_factor(&mut self, lambda: f64);
    /// The current load factor.
    fn load_factor(&self) -> f64;
    /// Energy only.
    fn energy(&mut self, u: &[f64]) -> f64;
    /// Energy and gradient `g = dU/du`.
    fn gradient(&mut self, u: &[f64], g: &mut [f64]) -> Eval;
    /// Energy, gradient, and the Hessian's upper-triangle values in [`EnergyModel::pattern`].
    fn hessian(&mut self, u: &[f64], g: &mut [f64], h: &mut [f64]) -> Eval;
    /// The fixed sparsity pattern of the Hessian.
    fn pattern(&self) -> &Pattern;
    /// A force below which a residual counts as zero whatever the scale, pN.
    fn force_floor(&self) -> f64;
    /// A length scale of the unknowns (for step sizes of escape directions), um.
    fn length_scale(&self) -> f64;
    /// The energy as a function of the free unknowns marked in `inside`
    /// alone, every other unknown held at its value in `u` (at the current
    /// load factor): a model of the elements that depend on them, for
    /// nonlinear elimination ([`crate::solve::relax`]). `None` where the
    /// model does not provide one.
    fn restrict(&self, u: &[f64], inside: &[bool]) -> Option<Restriction> {
        let _ = (u, inside);
        None
    }
    /// Whether [`EnergyModel::restrict`] gives restricted models.
    fn can_restrict(&self) -> bool {
        false
    }
    /// The drag of every free unknown: the diagonal `D` of the overdamped
    /// dynamics `D du/dt = -R(u)` that the quasi-static path follows at a
    /// limit point ([`crate::solve::flow`]). Only ratios matter (the time
    /// scale of the flow is arbitrary). Default: 1 for every unknown.
    fn drag(&self, d: &mut [f64]) {
        d.fill(1.0);
    }
    /// Which free unknowns are translations (um), the ones the path error
    /// and the flow's local error are measured on (rotations are not).
    /// Default: every unknown.
    fn translations(&self, t: &mut [bool]) {
        t.fill(true);
    }
    /// The largest translation of a prescribed DOF per unit load factor,
    /// um (the boundary's own motion; 0 for a model loaded by forces only).
    /// Default: 0.
    fn prescribed_rate(&self) -> f64 {
        0.0
    }
    /// The evaluations made since the model was built (for `fibernet
    /// bench`). Default: none counted.
    fn evaluations(&self) -> Evaluations {
        Evaluations::default()
    }
}

/// The largest `|value|` of a prescribed translation DOF at full load
/// (`dofs_per_node` DOFs per node, the rotation, if any, third).
pub(crate) fn prescribed_translation_rate(dofs: &DofMap) -> f64 {
    dofs.prescribed
        .iter()
        .filter(|(d, _)| (*d as usize % dofs.dofs_per_node) < 2)
        .fold(0.0f64, |m, (_, v)| m.max(v.abs()))
}

/// Lumped drag of beams: a uniform drag per unit length on every element
/// (`int_0^l |v|^2 ds`), diagonalised by the HRZ rule (Hinton, Rock and
/// Zienkiewicz, Earthquake Eng. Struct. Dyn. 4, 245 (1976)): each end's
/// translations take `l / 2`, its rotation `l^3 / 78` (the consistent
/// rotational entry `l^3 / 105` scaled as the translational ones are to the
/// element's total). Summed per node into `full` (3 values per node).
pub fn beam_drag(frame: &Frame, full: &mut [f64]) {
    full.fill(0.0);
    for (e, &[i, j]) in frame.elements.iter().enumerate() {
        let l = frame.element_length(e);
        for n in [i as usize, j as usize] {
            full[3 * n] += 0.5 * l;
            full[3 * n + 1] += 0.5 * l;
            full[3 * n + 2] += l * l * l / 78.0;
        }
    }
}

/// The per-free-unknown values of a per-DOF lumped quantity (tied DOFs add
/// into their master's entry), with a floor of `1e-12` of the largest so
/// that no free unknown is without drag.
pub(crate) fn gather_lumped(dofs: &DofMap, full: &[f64], d: &mut [f64]) {
    dofs.gather(full, d);
    let max = d.iter().fold(0.0f64, |m, v| m.max(*v));
    let floor = if max > 0.0 { 1e-12 * max } else { 1.0 };
    for v in d.iter_mut() {
        *v = v.max(floor);
    }
}

/// A model of part of the unknowns, the rest held: its energy differs from
/// the whole model's by a constant (the elements that do not depend on them).
pub struct Restriction {
    /// The restricted model (load factor set).
    pub model: Box<dyn EnergyModel>,
    /// The whole model's free index of each of its unknowns.
    pub free: Vec<u32>,
}

/// A per-element field of a state beyond the energies (for example the
/// axial strain of beams), with its name and unit as stored in result files.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementField {
    /// Dataset name.
    pub name: String,
    /// Unit (empty when dimensionless).
    pub unit: String,
    /// One value per element.
    pub values: Vec<f64>,
}

/// The fields of one state of any model, in the model's own layout.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fields {
    /// Full displacement, `dofs_per_node` values per node (um, rad).
    pub displacement: Vec<f64>,
    /// Internal force at prescribed DOFs (the reaction) and at loaded DOFs
    /// (equal to the applied load at equilibrium), zero elsewhere, same
    /// layout (pN, pN um).
    pub reaction: Vec<f64>,
    /// Energy of every element, one value per energy part, pN um.
    pub energy: Vec<f64>,
    /// Further per-element fields.
    pub element: Vec<ElementField>,
}

impl Fields {
    /// The values of the element field `name`, if present.
    pub fn element_field(&self, name: &str) -> Option<&[f64]> {
        self.element
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.values.as_slice())
    }
}

/// An energy model that also reports its mesh, the meaning of its DOFs and
/// energy parts, and the fields of a state: what a scene record stores.
pub trait FieldModel: EnergyModel {
    /// The mesh the energy lives on.
    fn mesh(&self) -> MeshRef<'_>;
    /// DOF numbering and prescribed DOFs.
    fn dofs(&self) -> &DofMap;
    /// Names of the DOFs of a node (`["ux", "uy", "theta"]` for beams).
    fn dof_names(&self) -> &'static [&'static str];
    /// Names of the parts of the element energy (`["stretch", "bend", "shear"]` for beams).
    fn energy_parts(&self) -> &'static [&'static str];
    /// The fields of the state `u` at load factor `lambda` (the model's own
    /// load factor is left unchanged).
    fn state(&mut self, u: &[f64], lambda: f64) -> Fields;
}

/// Names of the energy parts of a beam element.
pub const BEAM_ENERGY_PARTS: [&str; 3] = ["stretch", "bend", "shear"];

/// Name of the beam element field holding the chord strain `(l - l0) / l0`.
pub const AXIAL_STRAIN: &str = "axial_strain";

/// Name of the beam element field holding the larger end rotation relative
/// to the chord (rad, [`crate::beam::Corotated::local_rotation`]): the
/// discretisation indicator of corotational elements.
pub const LOCAL_ROTATION: &str = "local_rotation";

/// A frame with its boundary conditions, as an [`EnergyModel`].
#[derive(Debug, Clone)]
pub struct FrameModel {
    /// The structure.
    pub frame: Frame,
    /// Boundary conditions and loads at full load.
    pub loads: Loads,
    /// DOF numbering.
    pub dofs: DofMap,
    /// Continuum elements on the frame's nodes (a far field), if any.
    pub sheet: Option<AttachedSheet>,
    pattern: Pattern,
    lambda: f64,
    full: Vec<f64>,
    fint: Vec<f64>,
    fabs: Vec<f64>,
    fext: Vec<f64>,
    fext_norm: f64,
    net: Vec<f64>,
    /// The corotational state of every element in the last evaluation,
    /// filled by the kernels ([`crate::parallel`]) and reused while the
    /// displacement is unchanged.
    states: Vec<BeamState>,
    /// The energy of every element in the last evaluation, pN um.
    energies: Vec<f64>,
    /// The reference chord of every element (computed once).
    chords: Vec<Chord>,
    /// Whether `states` belong to `full` (false until the first evaluation).
    states_current: bool,
    force_floor: f64,
    length_scale: f64,
    evaluations: Evaluations,
}

/// Per-element results of a state.
#[derive(Debug, Clone, Default)]
pub struct StateFields {
    /// Full displacement `(ux, uy, theta)` per node.
    pub displacement: Vec<[f64; 3]>,
    /// Energy split per element.
    pub energy: Vec<EnergySplit>,
    /// Reaction `(fx, fy, moment)` per node at prescribed DOFs, zero elsewhere.
    pub reaction: Vec<[f64; 3]>,
    /// Axial (chord) strain `(l - l0) / l0` per element.
    pub axial_strain: Vec<f64>,
    /// Larger end rotation relative to the chord per element, rad.
    pub local_rotation: Vec<f64>,
}

/// The frame valid, and its loads valid with 3 DOFs per node.
fn check_frame_loads(frame: &Frame, loads: &Loads) -> Result<(), CoreError> {
    frame.validate()?;
    loads.validate(frame.n_nodes())?;
    if loads.dofs_per_node != 3 {
        return Err(CoreError::invalid(
            "loads",
            format!(
                "a beam frame has 3 DOFs per node, got loads for {}",
                loads.dofs_per_node
            ),
        ));
    }
    Ok(())
}

impl FrameModel {
    /// Build the model; validates the frame and loads and checks that no
    /// rigid-body mode is left free.
    pub fn new(frame: Frame, loads: Loads) -> Result<Self, CoreError> {
        check_frame_loads(&frame, &loads)?;
        crate::solve::floppy::check_restrained(frame.mesh(), &loads)?;
        Ok(Self::from_checked(frame, loads, None))
    }

    /// A frame with continuum elements on its nodes (a far field): the
    /// sheet's energy adds to the frame's. Nodes of the sheet alone must
    /// have their rotation prescribed (they have no rotational stiffness).
    /// The rigid-body check runs on the beams and the sheet's edges
    /// together.
    pub fn with_sheet(frame: Frame, loads: Loads, sheet: AttachedSheet) -> Result<Self, CoreError> {
        check_frame_loads(&frame, &loads)?;
        if let Some(&n) = sheet
            .connectivity
            .iter()
            .find(|&&n| n as usize >= frame.n_nodes())
        {
            return Err(CoreError::invalid(
                "far_field",
                format!(
                    "node id {n} out of range ({} nodes in the frame)",
                    frame.n_nodes()
                ),
            ));
        }
        let mut in_beam = vec![false; frame.n_nodes()];
        for &[i, j] in &frame.elements {
            in_beam[i as usize] = true;
            in_beam[j as usize] = true;
        }
        if let Some(n) = sheet.connectivity.iter().find(|&&n| {
            !in_beam[n as usize] && !loads.prescribed.contains_key(&(3 * n + THETA as u32))
        }) {
            return Err(CoreError::invalid(
                "far_field",
                format!("node {n} belongs to the sheet alone and its rotation is free (it has no stiffness): prescribe it"),
            ));
        }
        let mut edges: Vec<u32> = frame.elements.iter().flatten().copied().collect();
        let arity = sheet.element_type.arity();
        for ids in sheet.connectivity.chunks_exact(arity) {
            for &j in &ids[1..] {
                edges.extend([ids[0], j]);
            }
        }
        let joined = MeshRef {
            nodes: &frame.nodes,
            element_type: crate::mesh::ElementType::Beam2,
            connectivity: &edges,
        };
        crate::solve::floppy::check_restrained(joined, &loads)?;
        Ok(Self::from_checked(frame, loads, Some(sheet)))
    }

    /// The sheet's strain energy at the full displacement `full` (3 entries
    /// per node), pN um; 0 without a sheet.
    pub fn sheet_energy(&self, full: &[f64]) -> f64 {
        self.sheet
            .as_ref()
            .map_or(0.0, |s| s.energy(&self.frame.nodes, full))
    }

    /// The model of a frame and loads already checked (a restriction of a
    /// checked model: every part of it touches a held node or holds the
    /// whole model's prescribed DOFs, so it is restrained).
    fn from_checked(frame: Frame, loads: Loads, sheet: Option<AttachedSheet>) -> Self {
        let dofs = DofMap::new(frame.n_nodes(), &loads);
        let pattern = match &sheet {
            None => Pattern::new(frame.mesh(), &dofs),
            Some(sheet) => Pattern::with_blocks(
                &[Block::whole(frame.mesh(), &dofs), sheet.block(&frame.nodes)],
                &dofs,
            ),
        };
        let n_dof = dofs.n_dof();
        let mut fext = vec![0.0; n_dof];
        for (&dof, &v) in &loads.forces {
            fext[dof as usize] = v;
        }
        let max_ea = frame.sections.iter().map(|s| s.ea).fold(0.0, f64::max);
        let (n_beams, n_sheet) = (
            frame.n_elements(),
            sheet.as_ref().map_or(0, AttachedSheet::n_elements),
        );
        // The mean beam length; a sub-model of triangles alone takes their
        // mean size.
        let mean_len = if n_beams > 0 {
            (0..n_beams).map(|e| frame.element_length(e)).sum::<f64>() / n_beams as f64
        } else {
            let s = sheet.as_ref().expect("a model has elements");
            (0..n_sheet)
                .map(|e| s.area(&frame.nodes, e).sqrt())
                .sum::<f64>()
                / n_sheet as f64
        };
        // The round-off floor of the forces: the stiffer of the beams' and
        // the sheet's (its stress `mu (F - J^-2 F^-T)` cancels at small strain).
        let sheet_floor = sheet.as_ref().map_or(0.0, |s| {
            1e-13 * s.material.mu_pa * s.material.thickness_um * mean_len
        });
        let chords = (0..n_beams)
            .map(|e| {
                let [i, j] = frame.elements[e];
                Chord::new(
                    frame.section(e),
                    frame.nodes[i as usize],
                    frame.nodes[j as usize],
                )
            })
            .collect();
        FrameModel {
            frame,
            loads,
            dofs,
            sheet,
            pattern,
            lambda: 0.0,
            full: vec![0.0; n_dof],
            fint: vec![0.0; n_dof],
            fabs: vec![0.0; n_dof],
            fext_norm: load_norm(&fext),
            fext,
            net: vec![0.0; n_dof],
            states: vec![BeamState::default(); n_beams],
            energies: vec![0.0; n_beams],
            chords,
            states_current: false,
            evaluations: Evaluations::default(),
            force_floor: (1e-13 * max_ea).max(sheet_floor),
            length_scale: mean_len,
        }
    }

    /// The corotational state of element `e` of `frame` (reference chords
    /// `chords`) under the expanded full displacement `full`, with the
    /// round-off weights of its force components
    /// ([`Corotated::round_off`] of its largest displacement component).
    #[inline]
    fn element_state(frame: &Frame, chords: &[Chord], full: &[f64], e: usize) -> BeamState {
        let [i, j] = frame.elements[e];
        let (i, j) = (i as usize, j as usize);
        let d = [
            full[3 * i],
            full[3 * i + 1],
            full[3 * i + 2],
            full[3 * j],
            full[3 * j + 1],
            full[3 * j + 2],
        ];
        let st = corotate_from(&chords[e], &d);
        let dmag = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        BeamState {
            round_off: st.round_off(dmag),
            st,
        }
    }

    /// Evaluate element by element. `g`: gradient on free DOFs; `h`: Hessian values.
    fn evaluate(&mut self, u: &[f64], g: Option<&mut [f64]>, h: Option<&mut [f64]>) -> Eval {
        let changed = self.dofs.expand_changed(u, self.lambda, &mut self.full);
        let want_force = g.is_some();
        let mut h = h;
        // The kernels, in parallel where allowed; the states of an unchanged
        // displacement are those of the last evaluation (a line search's
        // accepted trial, then the tangent there; a residual, then its
        // tangent). Kept by every evaluation, an energy alone too: that
        // reuse saved 46 of 206 kernel passes of the peer network, and its
        // run was 1-3 % faster than keeping the energies alone.
        let (frame, chords, full) = (&self.frame, &self.chords, &self.full);
        let fresh = changed || !self.states_current;
        if fresh {
            self.evaluations.kernels += 1;
            // False until the fill completes (a kernel that panics leaves no
            // states claimed for the new displacement).
            self.states_current = false;
            crate::parallel::fill_pair(&mut self.states, &mut self.energies, |e| {
                let b = Self::element_state(frame, chords, full, e);
                let energy = b.st.energy_total();
                (b, energy)
            });
            self.states_current = true;
        }
        // The sums, in element order.
        let mut energy = 0.0;
        for &w in &self.energies {
            energy += w;
        }
        if want_force {
            self.fint.fill(0.0);
            self.fabs.fill(0.0);
        }
        if let Some(h) = h.as_deref_mut() {
            h.fill(0.0);
        }
        if want_force || h.is_some() {
            for (e, b) in self.states.iter().enumerate() {
                if want_force {
                    let [i, j] = self.frame.elements[e];
                    let (i, j) = (i as usize, j as usize);
                    let (f, w) = (b.st.force(), b.round_off);
                    for k in 0..3 {
                        let kin = w[k / 2];
                        self.fint[3 * i + k] += f[k];
                        self.fint[3 * j + k] += f[3 + k];
                        self.fabs[3 * i + k] += f[k].abs() + kin;
                        self.fabs[3 * j + k] += f[3 + k].abs() + kin;
                    }
                }
                if let Some(h) = h.as_deref_mut() {
                    let k = b.st.tangent();
                    self.pattern.scatter(e, |a, b| k[(a, b)], h);
                }
            }
        }
        if let Some(sheet) = &self.sheet {
            energy += if want_force || h.is_some() {
                sheet.add(
                    &self.frame.nodes,
                    &self.full,
                    &mut self.fint,
                    &mut self.fabs,
                    h.map(|h| (&self.pattern.blocks[1], h)),
                )
            } else {
                sheet.energy(&self.frame.nodes, &self.full)
            };
        }
        let state = Assembled {
            dofs: &self.dofs,
            loads: &self.loads,
            lambda: self.lambda,
            full: &self.full,
            fint: &self.fint,
            fabs: &self.fabs,
            fext: &self.fext,
            fext_norm: self.fext_norm,
        };
        state.finish(energy, g, &mut self.net)
    }

    /// Displacements, element energies, reactions and strains of the state `u`
    /// at load factor `lambda` (the model's own load factor is left unchanged).
    pub fn fields(&mut self, u: &[f64], lambda: f64) -> StateFields {
        let mut g = vec![0.0; self.n_free()];
        let keep = self.lambda;
        self.lambda = lambda;
        self.evaluate(u, Some(&mut g), None);
        self.lambda = keep;
        let n = self.frame.n_nodes();
        let displacement = (0..n)
            .map(|i| [self.full[3 * i], self.full[3 * i + 1], self.full[3 * i + 2]])
            .collect();
        let mut reaction = vec![[0.0; 3]; n];
        for &dof in self
            .dofs
            .prescribed
            .iter()
            .map(|(d, _)| d)
            .chain(self.loads.forces.keys())
        {
            reaction[dof as usize / 3][dof as usize % 3] = self.fint[dof as usize];
        }
        let mut energy = Vec::with_capacity(self.frame.n_elements());
        let mut axial_strain = Vec::with_capacity(self.frame.n_elements());
        let mut local_rotation = Vec::with_capacity(self.frame.n_elements());
        for e in 0..self.frame.n_elements() {
            let st = &self.states[e].st;
            energy.push(st.energy(self.frame.section(e)));
            axial_strain.push(st.local[0] / st.l0);
            local_rotation.push(st.local_rotation());
        }
        StateFields {
            displacement,
            energy,
            reaction,
            axial_strain,
            local_rotation,
        }
    }
}

impl FieldModel for FrameModel {
    fn mesh(&self) -> MeshRef<'_> {
        self.frame.mesh()
    }
    fn dofs(&self) -> &DofMap {
        &self.dofs
    }
    fn dof_names(&self) -> &'static [&'static str] {
        &FRAME_DOFS
    }
    fn energy_parts(&self) -> &'static [&'static str] {
        &BEAM_ENERGY_PARTS
    }
    fn state(&mut self, u: &[f64], lambda: f64) -> Fields {
        let f = self.fields(u, lambda);
        Fields {
            displacement: f.displacement.into_iter().flatten().collect(),
            reaction: f.reaction.into_iter().flatten().collect(),
            energy: f
                .energy
                .iter()
                .flat_map(|e| [e.stretch, e.bend, e.shear])
                .collect(),
            element: vec![
                ElementField {
                    name: AXIAL_STRAIN.into(),
                    unit: String::new(),
                    values: f.axial_strain,
                },
                ElementField {
                    name: LOCAL_ROTATION.into(),
                    unit: "rad".into(),
                    values: f.local_rotation,
                },
            ],
        }
    }
}

/// A beam's corotational state in an evaluation and the round-off weights
/// of its force components.
#[derive(Debug, Clone, Copy, Default)]
struct BeamState {
    st: Corotated,
    round_off: [f64; 2],
}

impl EnergyModel for FrameModel {
    element_model_methods!();
    fn restrict(&self, u: &[f64], inside: &[bool]) -> Option<Restriction> {
        self.restricted(u, inside)
    }
    fn can_restrict(&self) -> bool {
        true
    }
    fn drag(&self, d: &mut [f64]) {
        let mut full = vec![0.0; self.dofs.n_dof()];
        beam_drag(&self.frame, &mut full);
        if let Some(sheet) = &self.sheet {
            sheet.drag(&self.frame.nodes, &mut full);
        }
        gather_lumped(&self.dofs, &full, d);
    }
    fn translations(&self, t: &mut [bool]) {
        for (ti, &dof) in t.iter_mut().zip(&self.dofs.free_dofs) {
            *ti = dof % 3 != 2;
        }
    }
    fn prescribed_rate(&self) -> f64 {
        prescribed_translation_rate(&self.dofs)
    }
}

impl FrameModel {
    /// The sub-frame of the elements (beams and sheet) with a DOF in `inside`, its other DOFs
    /// prescribed at their current values (load factor 1 of the sub-model),
    /// ties among the unknowns kept, and the loads on them at the current
    /// load factor.
    fn restricted(&self, u: &[f64], inside: &[bool]) -> Option<Restriction> {
        use crate::assembly::NONE;
        let mut full = vec![0.0; self.dofs.n_dof()];
        self.dofs.expand(u, self.lambda, &mut full);
        let mut sub_of = vec![NONE; self.frame.n_nodes()];
        let mut global = Vec::new();
        let mut elements = Vec::new();
        let mut element_section = Vec::new();
        let mut l = [NONE; 6];
        for (e, nodes) in self.frame.elements.iter().enumerate() {
            self.dofs.element_free(nodes, &mut l);
            if !l.iter().any(|&f| f != NONE && inside[f as usize]) {
                continue;
            }
            let pair = nodes.map(|n| {
                let s = &mut sub_of[n as usize];
                if *s == NONE {
                    *s = global.len() as u32;
                    global.push(n);
                }
                *s
            });
            elements.push(pair);
            element_section.push(self.frame.element_section[e]);
        }
        // The sheet elements with a DOF inside, on the same sub-numbering.
        let sheet = self.sheet.as_ref().map(|sheet| {
            let arity = sheet.element_type.arity();
            let mut connectivity = Vec::new();
            for ids in sheet.connectivity.chunks_exact(arity) {
                let touches = ids.iter().any(|&n| {
                    (0..2).any(|c| {
                        let f = self.dofs.free_of[3 * n as usize + c];
                        f != NONE && inside[f as usize]
                    })
                });
                if !touches {
                    continue;
                }
                for &n in ids {
                    let s = &mut sub_of[n as usize];
                    if *s == NONE {
                        *s = global.len() as u32;
                        global.push(n);
                    }
                    connectivity.push(*s);
                }
            }
            AttachedSheet {
                element_type: sheet.element_type,
                connectivity,
                material: sheet.material,
            }
        });
        let sheet = sheet.filter(|s| !s.connectivity.is_empty());
        if elements.is_empty() && sheet.is_none() {
            return None;
        }
        let frame = Frame {
            nodes: global
                .iter()
                .map(|&n| self.frame.nodes[n as usize])
                .collect(),
            elements,
            sections: self.frame.sections.clone(),
            element_section,
        };
        let mut loads = Loads::new(3);
        for (s, &n) in global.iter().enumerate() {
            for c in 0..3 {
                let d = 3 * n as usize + c;
                let f = self.dofs.free_of[d];
                if f == NONE || !inside[f as usize] {
                    loads.prescribe(s as u32, c, full[d]);
                    continue;
                }
                let master = self.dofs.free_dofs[f as usize] as usize;
                if master != d {
                    let m = sub_of[master / 3];
                    if m == NONE {
                        return None;
                    }
                    loads.tie(s as u32, c, m);
                }
                if let Some(&v) = self.loads.forces.get(&(d as u32)) {
                    loads.force(s as u32, c, self.lambda * v);
                }
            }
        }
        let mut model = FrameModel::from_checked(frame, loads, sheet);
        model.lambda = 1.0;
        let free = model
            .dofs
            .free_dofs
            .iter()
            .map(|&ds| {
                let (s, c) = (ds as usize / 3, ds as usize % 3);
                self.dofs.free_of[3 * global[s] as usize + c]
            })
            .collect();
        Some(Restriction {
            model: Box::new(model),
            free,
        })
    }
}
