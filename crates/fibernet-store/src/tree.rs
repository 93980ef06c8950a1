//! An in-memory tree of groups, attributes and datasets: the one description
//! of a scene that every backend writes (a new file through `FileBuilder`, an
//! open file through staged edits) and that reading a file gives back (for
//! merging and comparing).
//!
//! Storage rule: the per-step fields (datasets under `fields/<step>/`) are
//! chunked along their first dimension, at most 32 768 rows a chunk, and
//! deflated (level 1: on the default scene it writes in 0.4 s instead of 0.7 s at level 4,
//! for a file 4 % larger); everything else is contiguous.

use hdf5_pure::{AttrValue, DatasetBuilder, GroupBuilder};

/// Values of a dataset.
#[derive(Debug, Clone, PartialEq)]
pub enum Data {
    /// 64-bit floats.
    F64(Vec<f64>),
    /// 32-bit floats (fields of sweeps stored at single precision).
    F32(Vec<f32>),
    /// 32-bit unsigned integers.
    U32(Vec<u32>),
    /// Bytes (flags).
    U8(Vec<u8>),
    /// Variable-length UTF-8 strings.
    Str(Vec<String>),
}

/// A dataset: values, shape, attributes, and whether it is chunked and deflated.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Values, row-major.
    pub data: Data,
    /// Shape.
    pub shape: Vec<u64>,
    /// Attributes (string attributes are variable-length).
    pub attrs: Vec<(String, AttrValue)>,
    /// Chunked along the first dimension and deflated.
    pub compressed: bool,
}

/// A group: attributes, datasets and subgroups, in insertion order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tree {
    /// Attributes.
    pub attrs: Vec<(String, AttrValue)>,
    /// Datasets by name.
    pub datasets: Vec<(String, Dataset)>,
    /// Subgroups by name.
    pub groups: Vec<(String, Tree)>,
}

/// Largest chunk dimension written (see [`Dataset::build`]).
pub const MAX_CHUNK_DIM: u64 = 32768;

/// A variable-length string attribute value (h5py reads it as `str`).
pub fn vstr(v: impl Into<String>) -> AttrValue {
    AttrValue::VarLenString(v.into())
}

impl Tree {
    /// Add an attribute.
    pub fn attr(&mut self, name: &str, value: AttrValue) -> &mut Self {
        self.attrs.push((name.to_string(), value));
        self
    }

    /// Add a dataset; returns it for attributes.
    pub fn dataset(&mut self, name: &str, data: Data, shape: Vec<u64>) -> &mut Dataset {
        self.datasets.push((
            name.to_string(),
            Dataset {
                data,
                shape,
                attrs: Vec::new(),
                compressed: false,
            },
        ));
        &mut self.datasets.last_mut().expect("just pushed").1
    }

    /// Add a subgroup; returns it.
    pub fn group(&mut self, name: &str) -> &mut Tree {
        self.groups.push((name.to_string(), Tree::default()));
        &mut self.groups.last_mut().expect("just pushed").1
    }

    /// A subgroup by name.
    pub fn get_group(&self, name: &str) -> Option<&Tree> {
        self.groups.iter().find(|(n, _)| n == name).map(|(_, g)| g)
    }

    /// A dataset by name.
    pub fn get_dataset(&self, name: &str) -> Option<&Dataset> {
        self.datasets
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, d)| d)
    }

    /// An attribute by name.
    pub fn get_attr(&self, name: &str) -> Option<&AttrValue> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl Dataset {
    /// Add an attribute.
    pub fn attr(&mut self, name: &str, value: AttrValue) -> &mut Self {
        self.attrs.push((name.to_string(), value));
        self
    }

    /// Mark as chunked along the first dimension and deflated.
    pub fn compressed(&mut self) -> &mut Self {
        self.compressed = true;
        self
    }

    /// Fill a dataset builder.
    pub fn build(&self, b: &mut DatasetBuilder) {
        match &self.data {
            Data::F64(v) => {
                b.with_f64_data(v);
            }
            Data::F32(v) => {
                b.with_f32_data(v);
            }
            Data::U32(v) => {
                b.with_u32_data(v);
            }
            Data::U8(v) => {
                b.with_u8_data(v);
            }
            Data::Str(v) => {
                let refs: Vec<&str> = v.iter().map(String::as_str).collect();
                b.with_vlen_strings(&refs);
            }
        }
        if !matches!(self.data, Data::Str(_)) {
            b.with_shape(&self.shape);
        }
        let rows = self.shape.first().copied().unwrap_or(0);
        let rest: u64 = self.shape.iter().skip(1).product();
        if self.compressed && rows > 0 && rest > 0 && !matches!(self.data, Data::Str(_)) {
            // Keep every chunk dimension below 2^16: hdf5-pure 0.47.0 encodes
            // larger chunk dimensions with a width HDF5 (h5py) refuses
            // ("stored chunk dimension encoding length does not match"),
            // measured with 99 729 x 3 chunks.
            let mut chunk = self.shape.clone();
            chunk[0] = chunk[0].min(MAX_CHUNK_DIM);
            b.with_chunks(&chunk).with_deflate(1);
        }
        for (n, v) in &self.attrs {
            b.set_attr(n, v.clone());
        }
    }
}

/// Write `tree` into a group being built for a new file.
pub fn into_builder(tree: &Tree, g: &mut GroupBuilder) {
    for (n, v) in &tree.attrs {
        g.set_attr(n, v.clone());
    }
    for (n, d) in &tree.datasets {
        d.build(g.create_dataset(n));
    }
    for (n, sub) in &tree.groups {
        let mut child = g.create_group(n);
        into_builder(sub, &mut child);
        g.add_group(child.finish());
    }
}

/// Stage `tree` as new contents of a group of an open file.
pub fn into_staged(tree: &Tree, g: &mut hdf5_pure::StagedGroup<'_>) {
    for (n, v) in &tree.attrs {
        g.set_attr(n, v.clone());
    }
    for (n, d) in &tree.datasets {
        g.create_dataset(n, |b| d.build(b));
    }
    for (n, sub) in &tree.groups {
        g.create_group_with(n, |child| into_staged(sub, child));
    }
}

/// Read the group at `path` of `file` back into a tree (datasets of the
/// types this layout writes; compression is restored for the datasets of
/// per-step field groups).
pub fn read_tree(file: &hdf5_pure::File, path: &str) -> Result<Tree, hdf5_pure::Error> {
    use hdf5_pure::DType;
    let g = file.group(path)?;
    let mut t = Tree::default();
    let mut attrs: Vec<(String, AttrValue)> = g.attrs()?.into_iter().collect();
    attrs.sort_by(|a, b| a.0.cmp(&b.0));
    t.attrs = attrs;
    let mut names = g.datasets()?;
    names.sort();
    let in_fields = path
        .rsplit('/')
        .nth(1)
        .is_some_and(|parent| parent == crate::keys::FIELDS);
    for n in names {
        let d = file.dataset(&format!("{path}/{n}"))?;
        let shape = d.shape()?;
        let data = match d.dtype()? {
            DType::F64 => Data::F64(d.read_f64()?),
            DType::F32 => Data::F32(d.read_f32()?),
            DType::U8 => Data::U8(d.read_u8()?),
            DType::U32
            | DType::U16
            | DType::I32
            | DType::I64
            | DType::U64
            | DType::I16
            | DType::I8 => Data::U32(d.read_u32()?),
            _ => Data::Str(d.read_string()?),
        };
        let mut da: Vec<(String, AttrValue)> = d.attrs()?.into_iter().collect();
        da.sort_by(|a, b| a.0.cmp(&b.0));
        t.datasets.push((
            n,
            Dataset {
                data,
                compressed: in_fields,
                shape,
                attrs: da,
            },
        ));
    }
    let mut groups = g.groups()?;
    groups.sort();
    for n in groups {
        let sub = read_tree(file, &format!("{path}/{n}"))?;
        t.groups.push((n, sub));
    }
    Ok(t)
}
