//! The layout of a scene as a [`Tree`], and writing whole files.

use std::path::Path;

use hdf5_pure::{AttrValue, FileBuilder};

use super::tree::{into_builder, vstr, Data, Tree};
use super::{FORMAT, FORMAT_VERSION};
use crate::error::SweepError;
use crate::scene::{Attr, Extra, SceneResult, StepResult};

/// Seconds since 1970 as `YYYY-MM-DDTHH:MM:SSZ` (proleptic Gregorian, UTC).
pub fn iso8601_utc(secs: u64) -> String {
    let days = (secs / 86400) as i64;
    let rem = secs % 86400;
    // Howard Hinnant's civil_from_days.
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

/// The current time as [`iso8601_utc`].
pub fn now_utc() -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    iso8601_utc(now)
}

/// Root-level metadata of a file.
#[derive(Debug, Clone)]
pub struct FileMeta {
    /// The command line that produced the file.
    pub command: String,
    /// The whole input configuration, JSON.
    pub config_json: String,
}

fn extra(g: &mut Tree, x: &Extra) {
    match x {
        Extra::U32 {
            name,
            values,
            shape,
        } => {
            g.dataset(name, Data::U32(values.clone()), shape.clone());
        }
        Extra::F64 {
            name,
            values,
            shape,
            unit,
        } => {
            let d = g.dataset(name, Data::F64(values.clone()), shape.clone());
            if shape.len() > 1 {
                d.chunked_per_step();
            }
            if !unit.is_empty() {
                d.attr("units", vstr(unit.clone()));
            }
        }
    }
}

/// Precision of the per-step fields (displacement, energy, axial strain,
/// reaction) in a file; everything else is always stored as it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FieldPrecision {
    /// 64-bit floats (the default).
    #[default]
    F64,
    /// 32-bit floats: half the file for large sweeps; relative rounding 6e-8.
    F32,
}

fn field(v: Vec<f64>, p: FieldPrecision) -> Data {
    match p {
        FieldPrecision::F64 => Data::F64(v),
        FieldPrecision::F32 => Data::F32(v.into_iter().map(|x| x as f32).collect()),
    }
}

/// The group of one scene in the layout of the README, fields at precision `p`.
pub fn scene_tree(sc: &SceneResult, p: FieldPrecision) -> Tree {
    let mut g = Tree::default();
    g.attr("kind", vstr(sc.kind.clone()))
        .attr("status", vstr(sc.status()))
        .attr(
            "error",
            vstr(
                sc.failure
                    .as_ref()
                    .map(|f| f.to_string())
                    .unwrap_or_default(),
            ),
        )
        .attr("params", vstr(sc.params_json.clone()))
        .attr("steps_requested", AttrValue::I64(sc.steps_requested as i64))
        .attr("steps_completed", AttrValue::I64(sc.steps.len() as i64))
        .attr("n_free_dofs", AttrValue::I64(sc.n_free as i64))
        .attr("wall_time_s", AttrValue::F64(sc.wall_time_s));
    for (name, v) in &sc.extras.attrs {
        let v = match v {
            Attr::Str(t) => vstr(t.clone()),
            Attr::F64(x) => AttrValue::F64(*x),
            Attr::I64(i) => AttrValue::I64(*i),
        };
        g.attr(name, v);
    }
    let (n, m, ns) = (
        sc.nodes.len() as u64,
        sc.elements.len() as u64,
        sc.steps.len() as u64,
    );
    let net = g.group("network");
    net.dataset(
        "nodes",
        Data::F64(sc.nodes.iter().flatten().copied().collect()),
        vec![n, 2],
    )
    .attr("units", vstr("um"));
    net.dataset(
        "elements",
        Data::U32(sc.elements.iter().flatten().copied().collect()),
        vec![m, 2],
    );
    let pres: Vec<u32> = sc
        .prescribed
        .iter()
        .flat_map(|&(nd, c)| [nd, c as u32])
        .collect();
    net.dataset(
        "prescribed",
        Data::U32(pres),
        vec![sc.prescribed.len() as u64, 2],
    )
    .attr("columns", vstr("node, component (0 ux, 1 uy, 2 theta)"));
    for x in &sc.extras.network {
        extra(net, x);
    }
    let steps = &sc.steps;
    let col = |f: &dyn Fn(&StepResult) -> f64| -> Data { Data::F64(steps.iter().map(f).collect()) };
    let ucol = |f: &dyn Fn(&StepResult) -> usize| -> Data {
        Data::U32(steps.iter().map(|x| f(x) as u32).collect())
    };
    let st = g.group("steps");
    st.dataset("load_factor", col(&|x| x.record.load_factor), vec![ns]);
    let disp = steps
        .iter()
        .flat_map(|x| x.fields.displacement.iter().flatten().copied())
        .collect();
    st.dataset("displacement", field(disp, p), vec![ns, n, 3])
        .chunked_per_step()
        .attr("units", vstr("um, um, rad"));
    let energy = steps
        .iter()
        .flat_map(|x| {
            x.fields
                .energy
                .iter()
                .flat_map(|e| [e.stretch, e.bend, e.shear])
        })
        .collect();
    st.dataset("energy", field(energy, p), vec![ns, m, 3])
        .chunked_per_step()
        .attr("units", vstr("pN um"))
        .attr("columns", vstr("stretch, bend, shear"));
    let strain = steps
        .iter()
        .flat_map(|x| x.fields.axial_strain.iter().copied())
        .collect();
    st.dataset("axial_strain", field(strain, p), vec![ns, m])
        .chunked_per_step();
    let reaction = steps
        .iter()
        .flat_map(|x| x.fields.reaction.iter().flatten().copied())
        .collect();
    st.dataset("reaction", field(reaction, p), vec![ns, n, 3])
        .chunked_per_step()
        .attr("units", vstr("pN, pN, pN um"));
    st.dataset("converged", Data::U8(vec![1; steps.len()]), vec![ns]);
    st.dataset(
        "newton_iterations",
        ucol(&|x| x.record.iterations),
        vec![ns],
    );
    st.dataset("residual", col(&|x| x.record.residual), vec![ns]);
    st.dataset("energy_change", col(&|x| x.record.energy_change), vec![ns])
        .attr("units", vstr("pN um"));
    st.dataset("cuts", ucol(&|x| x.record.cuts), vec![ns]);
    st.dataset(
        "negative_pivots",
        ucol(&|x| x.record.negative_pivots),
        vec![ns],
    );
    st.dataset(
        "method",
        Data::Str(steps.iter().map(|x| x.record.method.to_string()).collect()),
        vec![ns],
    );
    for x in &sc.extras.steps {
        extra(st, x);
    }
    g
}

/// The root attributes and `/config` of a file.
pub fn root_tree(meta: &FileMeta) -> Tree {
    let mut t = Tree::default();
    t.attr("format", vstr(FORMAT))
        .attr("format_version", AttrValue::I64(FORMAT_VERSION))
        .attr("fibernet_version", vstr(env!("CARGO_PKG_VERSION")))
        .attr("created", vstr(now_utc()))
        .attr("command", vstr(meta.command.clone()));
    t.group("config")
        .attr("json", vstr(meta.config_json.clone()));
    t.group("scenes");
    t
}

/// Write `tree` as a new file, atomically (temporary name, then rename).
pub fn write_tree_file(path: &Path, tree: &Tree) -> Result<(), SweepError> {
    let mut fb = FileBuilder::new();
    for (n, v) in &tree.attrs {
        fb.set_attr(n, v.clone());
    }
    for (n, d) in &tree.datasets {
        d.build(fb.create_dataset(n));
    }
    for (n, sub) in &tree.groups {
        let mut g = fb.create_group(n);
        into_builder(sub, &mut g);
        fb.add_group(g.finish());
    }
    let bytes = fb.finish().map_err(|e| SweepError::Hdf5 {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let tmp = path.with_extension("h5.tmp");
    let io = |p: &Path, e: std::io::Error| SweepError::Io {
        path: p.display().to_string(),
        source: e,
    };
    std::fs::write(&tmp, &bytes).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| io(path, e))?;
    Ok(())
}

/// Write a new file holding `scenes`, atomically.
pub fn write_file(path: &Path, meta: &FileMeta, scenes: &[SceneResult]) -> Result<(), SweepError> {
    let mut t = root_tree(meta);
    let sg = t
        .groups
        .iter_mut()
        .find(|(n, _)| n == "scenes")
        .map(|(_, g)| g)
        .expect("root has scenes");
    for sc in scenes {
        sg.groups
            .push((sc.id.clone(), scene_tree(sc, FieldPrecision::F64)));
    }
    write_tree_file(path, &t)
}
