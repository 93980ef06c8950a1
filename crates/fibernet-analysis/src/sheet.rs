//! The measures of a neo-Hookean sheet (the continuum twin, paper Figure
//! 7): the `|u| > 1 um` zone per step, measured as on the networks
//! ([`crate::displacement`]), and the radial decay of `|u|` at the largest
//! contraction.
//!
//! A sheet's nodes are sparse far from the cells (elements grow to 2 r0),
//! so its magnitude map is not a mean over nodes per pixel (that would
//! leave most far pixels empty and cut the connected region short) but the
//! finite-element field itself at every pixel centre: the pixel's
//! triangle (by its corners) and the element's shape functions at the
//! point's barycentric coordinates (quadratic for Tri6: exact for the
//! straight-sided elements, which every element not on a cell is).

use serde::{Deserialize, Serialize};

use fibernet_core::continuum::triangle::{Shape, Tri3, Tri6};
use fibernet_core::geometry::P2;
use fibernet_core::mesh::ElementType;
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::SceneSpec;

use crate::data::{polar, SceneData};
use crate::displacement::{self, DisplacementZone};
use crate::error::AnalysisError;
use crate::sed::Raster;

/// What `analyze` computes for a sheet scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SheetAnalysis {
    /// Scene id.
    pub id: String,
    /// Aspect ratio of the cells.
    pub aspect_ratio: f64,
    /// Centre separation of two cells, um.
    pub separation_um: Option<f64>,
    /// `r0`, um.
    pub r0_um: f64,
    /// The sheet's shear modulus, Pa, and where it comes from.
    pub mu_pa: f64,
    /// Source of `mu_pa`.
    pub mu_source: String,
    /// Contraction per stored step.
    pub contraction: Vec<f64>,
    /// The `|u| > threshold` zone per stored step.
    pub displacement_zone: Vec<DisplacementZone>,
    /// At the last step: `r / r0` bin centres from the first cell's centre.
    pub decay_r_over_r0: Vec<f64>,
    /// The mean `|u|` (um) of the nodes in each bin.
    pub decay_u_um: Vec<f64>,
}

/// The displacement of every stored step of a sheet record, `[ux, uy, 0]`
/// per node (the record's DOFs per node, whatever their number).
pub fn displacements(rec: &SceneRecord) -> Vec<Vec<[f64; 3]>> {
    let d = rec.dof_names.len();
    rec.fields
        .iter()
        .map(|f| {
            f.displacement
                .chunks_exact(d)
                .map(|u| [u[0], u[1], 0.0])
                .collect()
        })
        .collect()
}

/// `|u|` of the displacement `u` on `rec`'s mesh at every pixel centre of
/// `map` ([`field_map`]).
pub fn record_map(rec: &SceneRecord, u: &[[f64; 3]], map: &mut Raster) {
    field_map(
        &rec.mesh.nodes,
        rec.mesh.element_type,
        &rec.mesh.connectivity,
        u,
        map,
    );
}

/// `|u|` at every pixel centre of `map` from the element field (NaN
/// outside the mesh and inside the cells).
pub fn field_map(
    nodes: &[P2],
    element_type: ElementType,
    connectivity: &[u32],
    disp: &[[f64; 3]],
    map: &mut Raster,
) {
    map.values.iter_mut().for_each(|v| *v = f64::NAN);
    let k = element_type.arity();
    for c in connectivity.chunks_exact(k) {
        let p = [0, 1, 2].map(|a| nodes[c[a] as usize]);
        let (lo, hi) = (
            [
                p[0][0].min(p[1][0]).min(p[2][0]),
                p[0][1].min(p[1][1]).min(p[2][1]),
            ],
            [
                p[0][0].max(p[1][0]).max(p[2][0]),
                p[0][1].max(p[1][1]).max(p[2][1]),
            ],
        );
        let i0 = (((lo[0] - map.origin[0]) / map.pixel - 0.5).ceil()).max(0.0) as usize;
        let j0 = (((lo[1] - map.origin[1]) / map.pixel - 0.5).ceil()).max(0.0) as usize;
        let i1 = (((hi[0] - map.origin[0]) / map.pixel - 0.5).floor()).min(map.nx as f64 - 1.0);
        let j1 = (((hi[1] - map.origin[1]) / map.pixel - 0.5).floor()).min(map.ny as f64 - 1.0);
        if i1 < 0.0 || j1 < 0.0 {
            continue;
        }
        let det =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        for j in j0..=j1 as usize {
            for i in i0..=i1 as usize {
                let q = [
                    map.origin[0] + (i as f64 + 0.5) * map.pixel,
                    map.origin[1] + (j as f64 + 0.5) * map.pixel,
                ];
                let xi = ((q[0] - p[0][0]) * (p[2][1] - p[0][1])
                    - (p[2][0] - p[0][0]) * (q[1] - p[0][1]))
                    / det;
                let eta = ((p[1][0] - p[0][0]) * (q[1] - p[0][1])
                    - (q[0] - p[0][0]) * (p[1][1] - p[0][1]))
                    / det;
                let z = 1.0 - xi - eta;
                let tol = -1e-12;
                if xi < tol || eta < tol || z < tol {
                    continue;
                }
                let n: Vec<f64> = if k == 6 {
                    <Tri6 as Shape<6>>::eval(xi, eta).0.to_vec()
                } else {
                    <Tri3 as Shape<3>>::eval(xi, eta).0.to_vec()
                };
                let (mut ux, mut uy) = (0.0, 0.0);
                for (a, w) in n.iter().enumerate() {
                    let d = disp[c[a] as usize];
                    ux += w * d[0];
                    uy += w * d[1];
                }
                map.values[j * map.nx + i] = ux.hypot(uy);
            }
        }
    }
}

/// Fine pixels of the sheet's displacement zone: `r0 / FINE`.
const FINE: f64 = 100.0;
/// The most fine pixels along a side of the zone's window.
const MAX_FINE: f64 = 2000.0;

/// Analyse a sheet record: the zone per step at `threshold_um` (found on a
/// map of `pixel_um` pixels, measured on pixels of `r0 / 100` over a window
/// around it), and the decay at the last step in bins of `r0 / 4`.
pub fn analyze_sheet(
    rec: &SceneRecord,
    pixel_um: f64,
    threshold_um: f64,
) -> Result<SheetAnalysis, AnalysisError> {
    let bad = |reason: String| AnalysisError::Data {
        scene: rec.id.clone(),
        reason,
    };
    let SceneSpec::NeoHookean(spec) = &rec.spec else {
        return Err(bad(format!("is a {} scene, not a sheet", rec.spec.kind())));
    };
    if !matches!(rec.mesh.element_type, ElementType::Tri3 | ElementType::Tri6) {
        return Err(bad("its mesh is not made of triangles".into()));
    }
    let displacement = displacements(rec);
    let data = SceneData {
        id: rec.id.clone(),
        aspect_ratio: spec.cells.aspect_ratio,
        separation_um: spec.cells.separation_um,
        r0_um: spec.cells.r0(),
        h_ref_um: spec.material.thickness_um,
        domain_um: [spec.domain.width_um, spec.domain.height_um],
        cells: spec.cells.ellipses(),
        nodes: rec.mesh.nodes.clone(),
        contraction: rec.load.values.clone(),
        ..Default::default()
    };
    let half = [data.domain_um[0] / 2.0, data.domain_um[1] / 2.0];
    let map = |u: &[[f64; 3]], pixel: f64, window: [f64; 2]| {
        let mut m = Raster::around(data.cells_centre(), pixel, window);
        record_map(rec, u, &mut m);
        m
    };
    let zones = displacement
        .iter()
        .map(|u| {
            // The connected region found on `pixel_um` pixels over the whole
            // sheet, then measured again on pixels of r0 / FINE (at most
            // MAX_FINE a side) over a window that holds it with two coarse
            // pixels to spare: the extents to about 1 % of r0.
            let coarse = displacement::zone(&data, u, &map(u, pixel_um, half), threshold_um);
            let r0 = data.r0_um;
            let (c0, c) = (data.cells[0].centre, data.cells_centre());
            let shift = (c0[0] - c[0]).hypot(c0[1] - c[1]);
            let extent = coarse.connected_la_over_r0.max(coarse.connected_sa_over_r0) * r0;
            let reach = extent.max(data.cells[0].a) + shift + 2.0 * pixel_um;
            let window = [half[0].min(reach), half[1].min(reach)];
            let fine = (r0 / FINE).max(2.0 * window[0].max(window[1]) / MAX_FINE);
            if fine >= pixel_um {
                return coarse;
            }
            let z = displacement::zone(&data, u, &map(u, fine, window), threshold_um);
            // A region reaching into the window's margin may run on past
            // it: keep the whole-sheet map's answer then.
            let fine_extent = z.connected_la_over_r0.max(z.connected_sa_over_r0) * r0;
            let clipped = (window[0] < half[0] || window[1] < half[1])
                && fine_extent + shift > reach - pixel_um;
            if clipped {
                coarse
            } else {
                z
            }
        })
        .collect();
    let r0 = data.r0_um;
    let (mut centres, mut means) = (Vec::new(), Vec::new());
    if let Some(u) = displacement.last() {
        let bin = 0.25;
        let mut sum: Vec<(f64, usize)> = Vec::new();
        for (p, d) in data.nodes.iter().zip(u) {
            let (r, _) = polar(&data.cells[0], *p);
            // Nodes on the hole's surface sit at r / r0 = 1 to round-off
            // (0.999999...): they belong to the first bin outside the cell.
            let b = (r / r0 / bin + 1e-6) as usize;
            if sum.len() <= b {
                sum.resize(b + 1, (0.0, 0));
            }
            sum[b].0 += d[0].hypot(d[1]);
            sum[b].1 += 1;
        }
        for (b, (s, n)) in sum.iter().enumerate() {
            if *n > 0 {
                centres.push((b as f64 + 0.5) * bin);
                means.push(s / *n as f64);
            }
        }
    }
    Ok(SheetAnalysis {
        id: rec.id.clone(),
        aspect_ratio: spec.cells.aspect_ratio,
        separation_um: spec.cells.separation_um,
        r0_um: r0,
        mu_pa: spec.mu_pa(),
        mu_source: spec.material.mu_source.clone(),
        contraction: rec.load.values.clone(),
        displacement_zone: zones,
        decay_r_over_r0: centres,
        decay_u_um: means,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The field map of a linear field on two triangles is the field at
    /// every pixel centre inside them (Tri3 and Tri6 alike), NaN outside.
    #[test]
    fn field_map_interpolates_inside_and_leaves_outside_empty() {
        let nodes = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        let u = |p: P2| [0.1 * p[0] + 0.2, -0.05 * p[1]];
        let disp: Vec<[f64; 3]> = nodes
            .iter()
            .map(|&p| {
                let v = u(p);
                [v[0], v[1], 0.0]
            })
            .collect();
        let mut m = Raster::around([2.0, 2.0], 0.5, [3.0, 3.0]);
        field_map(
            &nodes,
            ElementType::Tri3,
            &[0, 1, 2, 0, 2, 3],
            &disp,
            &mut m,
        );
        let mut inside = 0;
        for j in 0..m.ny {
            for i in 0..m.nx {
                let q = [
                    m.origin[0] + (i as f64 + 0.5) * 0.5,
                    m.origin[1] + (j as f64 + 0.5) * 0.5,
                ];
                let v = m.values[j * m.nx + i];
                if q[0] > 0.0 && q[0] < 4.0 && q[1] > 0.0 && q[1] < 4.0 {
                    let w = u(q);
                    assert!((v - w[0].hypot(w[1])).abs() < 1e-12, "{q:?}: {v}");
                    inside += 1;
                } else {
                    assert!(v.is_nan(), "{q:?} outside holds {v}");
                }
            }
        }
        assert_eq!(inside, 64);
    }
}
