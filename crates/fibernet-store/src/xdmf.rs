//! The XDMF description written beside every result file (`results.h5` ->
//! `results.xmf`): ParaView and meshio open each scene's mesh with every
//! per-step field as a time series, reading the data from the HDF5 file
//! itself (no conversion step).
//!
//! XDMF 3: per scene a temporal collection whose grids are the stored
//! steps (time = the scene's load quantity: contraction, strain or load
//! factor); every grid names the same mesh datasets (`mesh/nodes` as XY
//! geometry, `mesh/elements` as a Polyline or Triangle topology) and the
//! datasets of its step under `fields/<kkkk>/` as attributes: node-centred
//! `displacement` (a 2-vector), further DOFs (`theta`) and `reaction`;
//! cell-centred `energy` (one column per part) and the element fields. Each
//! attribute points at one whole dataset, which both ParaView and meshio
//! read (meshio reads no hyperslabs). Checked with meshio 5.3 (CI) and
//! VTK 9.7's XDMF reader, which ParaView uses: every scene a block, the
//! displacement a 3-vector with z = 0, every step a time.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use hdf5_pure::DType;

use fibernet_core::mesh::ElementType;
use fibernet_core::scene::far_field::{FAR_FIELD_ELEMENT, FAR_FIELD_ELEMENTS};

use crate::error::StoreError;
use crate::file::ResultFile;
use crate::keys::*;
use crate::record::attr_str;

/// The XDMF file that belongs to `h5`: the same name with `.xmf`.
pub fn path_for(h5: &Path) -> PathBuf {
    h5.with_extension("xmf")
}

fn number_type(d: &DType) -> (&'static str, u32) {
    match d {
        DType::F32 => ("Float", 4),
        DType::U32 => ("UInt", 4),
        DType::U8 => ("UInt", 1),
        DType::I32 => ("Int", 4),
        DType::I64 => ("Int", 8),
        _ => ("Float", 8),
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One `DataItem` pointing at the dataset `path` of the file named `h5name`.
fn item(f: &ResultFile, h5name: &str, path: &str) -> Result<String, StoreError> {
    let (shape, dtype) = f.shape_dtype(path)?;
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let (nt, prec) = number_type(&dtype);
    Ok(format!(
        "<DataItem Dimensions=\"{}\" NumberType=\"{nt}\" Precision=\"{prec}\" Format=\"HDF\">{}:/{}</DataItem>",
        dims.join(" "),
        esc(h5name),
        esc(path)
    ))
}

/// The XDMF text describing every scene of `f` (whose file is named `h5name`
/// in the same folder).
pub fn describe(f: &ResultFile, h5name: &str) -> Result<String, StoreError> {
    let mut x = String::from(
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n",
    );
    for id in f.scene_ids()? {
        let g = format!("{SCENES}/{id}");
        if !f.exists(&format!("{g}/{FIELDS}")) {
            continue;
        }
        let a = f.attrs(&g)?;
        let Some(et) = attr_str(&a, ELEMENT_TYPE).and_then(|t| ElementType::from_name(&t)) else {
            continue;
        };
        let load_name = attr_str(&a, LOAD_NAME).unwrap_or_default();
        let node_fields: Vec<String> = attr_str(&a, DOF_NAMES)
            .unwrap_or_default()
            .split(',')
            .map(|s| s.trim().to_string())
            .chain([DISPLACEMENT.to_string(), REACTION.to_string()])
            .collect();
        let time = if load_name.is_empty() {
            f.f64s(&format!("{g}/{STEPS}/{LOAD_FACTOR}"))?.0
        } else {
            f.f64s(&format!("{g}/{STEPS}/{load_name}"))?.0
        };
        let steps = f.groups(&format!("{g}/{FIELDS}"))?;
        // A far field: its triangles on the same nodes, with the node
        // fields, before the network's grid (readers that take one grid,
        // such as meshio's, take the last: the network).
        let far = format!("{g}/{MESH}/{FAR_FIELD_ELEMENTS}");
        let far_type = attr_str(&a, FAR_FIELD_ELEMENT).and_then(|t| ElementType::from_name(&t));
        if let (true, Some(ft)) = (f.exists(&far), far_type) {
            let sheet = Mesh {
                name: format!("{id} far field"),
                element_type: ft,
                elements: far,
                cell_fields: false,
            };
            temporal_grid(&mut x, f, h5name, &g, &sheet, &steps, &time, &node_fields)?;
        }
        let network = Mesh {
            name: id.clone(),
            element_type: et,
            elements: format!("{g}/{MESH}/{ELEMENTS}"),
            cell_fields: true,
        };
        temporal_grid(&mut x, f, h5name, &g, &network, &steps, &time, &node_fields)?;
    }
    x.push_str("  </Domain>\n</Xdmf>\n");
    Ok(x)
}

/// The elements of one grid of a scene.
struct Mesh {
    name: String,
    element_type: ElementType,
    /// The connectivity dataset, `(M, k)`.
    elements: String,
    /// Whether the per-element fields belong to these elements.
    cell_fields: bool,
}

/// One temporal collection: a uniform grid per stored step, on the scene's
/// nodes, with its node fields (and its element fields when `cell_fields`).
#[allow(clippy::too_many_arguments)]
fn temporal_grid(
    x: &mut String,
    f: &ResultFile,
    h5name: &str,
    g: &str,
    mesh: &Mesh,
    steps: &[String],
    time: &[f64],
    node_fields: &[String],
) -> Result<(), StoreError> {
    let (eshape, _) = f.shape_dtype(&mesh.elements)?;
    let m = eshape.first().copied().unwrap_or(0);
    let topo = item(f, h5name, &mesh.elements)?;
    let geo = item(f, h5name, &format!("{g}/{MESH}/{NODES}"))?;
    let _ = writeln!(
        x,
        "    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">",
        esc(&mesh.name)
    );
    for (k, step) in steps.iter().enumerate() {
        let fg = format!("{g}/{FIELDS}/{step}");
        let _ = writeln!(
            x,
            "      <Grid Name=\"{} step {}\" GridType=\"Uniform\">",
            esc(&mesh.name),
            k + 1
        );
        let _ = writeln!(
            x,
            "        <Time Value=\"{:e}\"/>",
            time.get(k).copied().unwrap_or(k as f64)
        );
        let _ = writeln!(
            x,
            "        <Topology TopologyType=\"{}\" NumberOfElements=\"{m}\" NodesPerElement=\"{}\">{topo}</Topology>",
            mesh.element_type.xdmf_topology(),
            mesh.element_type.arity()
        );
        let _ = writeln!(x, "        <Geometry GeometryType=\"XY\">{geo}</Geometry>");
        for name in f.datasets(&fg)? {
            let path = format!("{fg}/{name}");
            let (shape, _) = f.shape_dtype(&path)?;
            let cell = !node_fields.contains(&name);
            if cell && !mesh.cell_fields {
                continue;
            }
            // VTK's XDMF readers take 2 and 3 columns as a vector (2
            // padded with z = 0, so ParaView can warp by displacement),
            // one column as a scalar; more would be one long tuple.
            let kind = match shape.get(1).copied().unwrap_or(1) {
                1 => "Scalar",
                2 | 3 => "Vector",
                _ => "Matrix",
            };
            let _ = writeln!(
                x,
                "        <Attribute Name=\"{}\" AttributeType=\"{kind}\" Center=\"{}\">{}</Attribute>",
                esc(&name),
                if cell { "Cell" } else { "Node" },
                item(f, h5name, &path)?
            );
        }
        x.push_str("      </Grid>\n");
    }
    x.push_str("    </Grid>\n");
    Ok(())
}

/// Write the XDMF description of the result file `h5` beside it (atomically).
pub fn write_beside(h5: &Path) -> Result<(), StoreError> {
    let f = ResultFile::open(h5)?;
    let name = h5
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = describe(&f, &name)?;
    let out = path_for(h5);
    let tmp = out.with_extension("xmf.tmp");
    let io = |p: &Path, e: std::io::Error| StoreError::Io {
        path: p.display().to_string(),
        cause: e,
    };
    if let Err(e) = std::fs::write(&tmp, text) {
        std::fs::remove_file(&tmp).ok();
        return Err(io(&tmp, e));
    }
    std::fs::rename(&tmp, &out).map_err(|e| io(&out, e))
}
