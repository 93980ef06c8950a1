//! Writing result files.

use std::path::Path;

use hdf5_pure::{AttrValue, FileBuilder, GroupBuilder};

use super::{FORMAT, FORMAT_VERSION};
use crate::error::SweepError;
use crate::scene::{Attr, Extra, SceneResult};

fn s(v: impl Into<String>) -> AttrValue {
    AttrValue::VarLenString(v.into())
}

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

/// Root-level metadata of a file.
#[derive(Debug, Clone)]
pub struct FileMeta {
    /// The command line that produced the file.
    pub command: String,
    /// The whole input configuration, JSON.
    pub config_json: String,
}

fn write_extra(g: &mut GroupBuilder, x: &Extra) {
    match x {
        Extra::U32 {
            name,
            values,
            shape,
        } => {
            g.create_dataset(name)
                .with_u32_data(values)
                .with_shape(shape);
        }
        Extra::F64 {
            name,
            values,
            shape,
            unit,
        } => {
            let b = g.create_dataset(name);
            b.with_f64_data(values).with_shape(shape);
            if !unit.is_empty() {
                b.set_attr("units", s(unit.clone()));
            }
        }
    }
}

fn write_scene(parent: &mut GroupBuilder, sc: &SceneResult) {
    let mut g = parent.create_group(&sc.id);
    g.set_attr("kind", s(sc.kind.clone()));
    g.set_attr("status", s(sc.status()));
    g.set_attr(
        "error",
        s(sc.failure
            .as_ref()
            .map(|f| f.to_string())
            .unwrap_or_default()),
    );
    g.set_attr("params", s(sc.params_json.clone()));
    g.set_attr("steps_requested", AttrValue::I64(sc.steps_requested as i64));
    g.set_attr("steps_completed", AttrValue::I64(sc.steps.len() as i64));
    g.set_attr("n_free_dofs", AttrValue::I64(sc.n_free as i64));
    g.set_attr("wall_time_s", AttrValue::F64(sc.wall_time_s));
    for (name, v) in &sc.extras.attrs {
        let v = match v {
            Attr::Str(t) => s(t.clone()),
            Attr::F64(x) => AttrValue::F64(*x),
            Attr::I64(i) => AttrValue::I64(*i),
        };
        g.set_attr(name, v);
    }

    let (n, m, ns) = (
        sc.nodes.len() as u64,
        sc.elements.len() as u64,
        sc.steps.len() as u64,
    );
    let mut net = g.create_group("network");
    let nodes: Vec<f64> = sc.nodes.iter().flatten().copied().collect();
    net.create_dataset("nodes")
        .with_f64_data(&nodes)
        .with_shape(&[n, 2])
        .set_attr("units", s("um"));
    let elements: Vec<u32> = sc.elements.iter().flatten().copied().collect();
    net.create_dataset("elements")
        .with_u32_data(&elements)
        .with_shape(&[m, 2]);
    let pres: Vec<u32> = sc
        .prescribed
        .iter()
        .flat_map(|&(nd, c)| [nd, c as u32])
        .collect();
    net.create_dataset("prescribed")
        .with_u32_data(&pres)
        .with_shape(&[sc.prescribed.len() as u64, 2])
        .set_attr("columns", s("node, component (0 ux, 1 uy, 2 theta)"));
    for x in &sc.extras.network {
        write_extra(&mut net, x);
    }
    g.add_group(net.finish());

    let mut st = g.create_group("steps");
    let steps = &sc.steps;
    let col = |f: &dyn Fn(&crate::scene::StepResult) -> f64| -> Vec<f64> {
        steps.iter().map(f).collect()
    };
    st.create_dataset("load_factor")
        .with_f64_data(&col(&|x| x.record.load_factor))
        .with_shape(&[ns]);
    let disp: Vec<f64> = steps
        .iter()
        .flat_map(|x| x.fields.displacement.iter().flatten().copied())
        .collect();
    let big = |b: &mut hdf5_pure::DatasetBuilder, rows: u64, width: &[u64]| {
        if ns > 0 && rows > 0 {
            let mut chunk = vec![1, rows];
            chunk.extend_from_slice(width);
            b.with_chunks(&chunk).with_deflate(4);
        }
    };
    {
        let b = st.create_dataset("displacement");
        b.with_f64_data(&disp).with_shape(&[ns, n, 3]);
        big(b, n, &[3]);
        b.set_attr("units", s("um, um, rad"));
    }
    let energy: Vec<f64> = steps
        .iter()
        .flat_map(|x| {
            x.fields
                .energy
                .iter()
                .flat_map(|e| [e.stretch, e.bend, e.shear])
        })
        .collect();
    {
        let b = st.create_dataset("energy");
        b.with_f64_data(&energy).with_shape(&[ns, m, 3]);
        big(b, m, &[3]);
        b.set_attr("units", s("pN um"));
        b.set_attr("columns", s("stretch, bend, shear"));
    }
    let strain: Vec<f64> = steps
        .iter()
        .flat_map(|x| x.fields.axial_strain.iter().copied())
        .collect();
    {
        let b = st.create_dataset("axial_strain");
        b.with_f64_data(&strain).with_shape(&[ns, m]);
        big(b, m, &[]);
    }
    let reaction: Vec<f64> = steps
        .iter()
        .flat_map(|x| x.fields.reaction.iter().flatten().copied())
        .collect();
    {
        let b = st.create_dataset("reaction");
        b.with_f64_data(&reaction).with_shape(&[ns, n, 3]);
        big(b, n, &[3]);
        b.set_attr("units", s("pN, pN, pN um"));
    }
    let conv: Vec<u8> = vec![1; steps.len()];
    st.create_dataset("converged")
        .with_u8_data(&conv)
        .with_shape(&[ns]);
    let u32col = |f: &dyn Fn(&crate::scene::StepResult) -> usize| -> Vec<u32> {
        steps.iter().map(|x| f(x) as u32).collect()
    };
    st.create_dataset("newton_iterations")
        .with_u32_data(&u32col(&|x| x.record.iterations))
        .with_shape(&[ns]);
    st.create_dataset("residual")
        .with_f64_data(&col(&|x| x.record.residual))
        .with_shape(&[ns]);
    st.create_dataset("energy_change")
        .with_f64_data(&col(&|x| x.record.energy_change))
        .with_shape(&[ns])
        .set_attr("units", s("pN um"));
    st.create_dataset("cuts")
        .with_u32_data(&u32col(&|x| x.record.cuts))
        .with_shape(&[ns]);
    st.create_dataset("negative_pivots")
        .with_u32_data(&u32col(&|x| x.record.negative_pivots))
        .with_shape(&[ns]);
    let methods: Vec<&str> = steps.iter().map(|x| x.record.method).collect();
    st.create_dataset("method").with_vlen_strings(&methods);
    for x in &sc.extras.steps {
        write_extra(&mut st, x);
    }
    g.add_group(st.finish());
    parent.add_group(g.finish());
}

/// Write a new file holding `scenes`, atomically (temporary name, then rename).
pub fn write_file(path: &Path, meta: &FileMeta, scenes: &[SceneResult]) -> Result<(), SweepError> {
    let shown = path.display().to_string();
    let h5err = |e: &dyn std::fmt::Display| SweepError::Hdf5 {
        path: shown.clone(),
        message: e.to_string(),
    };
    let mut fb = FileBuilder::new();
    fb.set_attr("format", s(FORMAT));
    fb.set_attr("format_version", AttrValue::I64(FORMAT_VERSION));
    fb.set_attr("fibernet_version", s(env!("CARGO_PKG_VERSION")));
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    fb.set_attr("created", s(iso8601_utc(now)));
    fb.set_attr("command", s(meta.command.clone()));
    let mut cfg = fb.create_group("config");
    cfg.set_attr("json", s(meta.config_json.clone()));
    fb.add_group(cfg.finish());
    let mut sg = fb.create_group("scenes");
    for sc in scenes {
        write_scene(&mut sg, sc);
    }
    fb.add_group(sg.finish());
    let bytes = fb.finish().map_err(|e| h5err(&e))?;
    let tmp = path.with_extension("h5.tmp");
    let io = |p: &Path, e: std::io::Error| SweepError::Io {
        path: p.display().to_string(),
        source: e,
    };
    std::fs::write(&tmp, &bytes).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| io(path, e))?;
    Ok(())
}
