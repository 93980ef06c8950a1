//! Loading scenes of a result file into the analysis types.

use anyhow::{anyhow, Context, Result};
use fibernet_analysis::SceneData;
use fibernet_core::geometry::Ellipse;
use fibernet_sweep::store::read::{attr_str, ResultFile};

fn rows3(v: Vec<f64>) -> Vec<[f64; 3]> {
    v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// The ids of the complete cell scenes of a file.
pub fn cell_scene_ids(f: &ResultFile) -> Result<Vec<String>> {
    let mut out = Vec::new();
    for id in f.scene_ids()? {
        let a = f.attrs(&format!("scenes/{id}"))?;
        if attr_str(&a, "kind").as_deref() == Some("cell")
            && attr_str(&a, "status").as_deref() == Some("complete")
        {
            out.push(id);
        }
    }
    Ok(out)
}

/// Load one cell scene; `fields`: also displacements and strains.
pub fn load_scene(f: &ResultFile, id: &str, fields: bool) -> Result<SceneData> {
    let g = format!("scenes/{id}");
    let a = f.attrs(&g)?;
    let params: serde_json::Value =
        serde_json::from_str(&attr_str(&a, "params").unwrap_or_default())
            .context("scene params")?;
    let cells: Vec<serde_json::Value> =
        serde_json::from_str(&attr_str(&a, "cells").unwrap_or_default()).context("scene cells")?;
    let num = |v: &serde_json::Value| {
        v.as_f64()
            .ok_or_else(|| anyhow!("scene {id}: bad number in cells"))
    };
    let cells = cells
        .iter()
        .map(|c| {
            Ok(Ellipse {
                centre: [num(&c["centre_um"][0])?, num(&c["centre_um"][1])?],
                a: num(&c["a_um"])?,
                b: num(&c["b_um"])?,
                angle: num(&c["angle_rad"])?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let (nodes, _) = f.f64s(&format!("{g}/network/nodes"))?;
    let (elements, _) = f.u32s(&format!("{g}/network/elements"))?;
    let (contraction, _) = f.f64s(&format!("{g}/steps/contraction"))?;
    let (energy, eshape) = f.f64s(&format!("{g}/steps/energy"))?;
    let m = eshape.get(1).copied().unwrap_or(0) as usize;
    let energy: Vec<Vec<[f64; 3]>> = if m == 0 {
        Vec::new()
    } else {
        energy
            .chunks_exact(3 * m)
            .map(|c| rows3(c.to_vec()))
            .collect()
    };
    let (displacement, axial_strain) = if fields {
        let (d, dshape) = f.f64s(&format!("{g}/steps/displacement"))?;
        let n = dshape.get(1).copied().unwrap_or(0) as usize;
        let (s, _) = f.f64s(&format!("{g}/steps/axial_strain"))?;
        (
            if n == 0 {
                Vec::new()
            } else {
                d.chunks_exact(3 * n).map(|c| rows3(c.to_vec())).collect()
            },
            if m == 0 {
                Vec::new()
            } else {
                s.chunks_exact(m).map(|c| c.to_vec()).collect()
            },
        )
    } else {
        (Vec::new(), Vec::new())
    };
    let getf = |k: &str| a.get(k).and_then(|v| v.as_f64());
    Ok(SceneData {
        id: id.to_string(),
        aspect_ratio: getf("aspect_ratio").unwrap_or(f64::NAN),
        seed: a.get("seed").and_then(|v| v.as_i64()).unwrap_or(0) as u64,
        separation_um: getf("separation_um").filter(|d| d.is_finite()),
        r0_um: getf("r0_um").unwrap_or(f64::NAN),
        h_ref_um: params["network"]["h_ref_um"].as_f64().unwrap_or(25.0),
        domain_um: [
            params["domain"]["width_um"].as_f64().unwrap_or(f64::NAN),
            params["domain"]["height_um"].as_f64().unwrap_or(f64::NAN),
        ],
        cells,
        nodes: nodes.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        elements: elements.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        contraction,
        energy,
        displacement,
        axial_strain,
    })
}
