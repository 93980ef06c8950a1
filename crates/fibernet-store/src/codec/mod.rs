//! A serde codec between typed values and the HDF5 tree ([`Tree`]): the
//! layout of a stored type follows from the type, so writing and reading it
//! cannot drift apart.
//!
//! Rules (a struct, or a map with text keys, is a group):
//! - a scalar field is an attribute: floats `F64` (NaN kept), integers
//!   `I64`, flags `U8` (0 or 1), text and unit enum variants strings;
//! - `None` is absent; reading an absent `Option` gives `None`, an absent
//!   required field is an error that names it;
//! - a sequence of numbers is a dataset (`F64` when any is a float, else
//!   `U32`), of flags `U8`, of text strings; a sequence of equally long
//!   sequences of numbers a two-dimensional dataset `(n, m)`;
//! - a sequence of structs is a group of columns: one dataset per field,
//!   row `i` of each the `i`-th struct (nested structs: nested groups of
//!   columns);
//! - a nested struct is a subgroup (a unit or a unit struct an empty
//!   one); a variant with content is a group holding one entry named for
//!   the variant, a variant without (`V`, `V(None)`) its name as text.
//!
//! Not supported: `None` inside a sequence, negative integers and integers
//! above `u32::MAX` inside a sequence, text in two dimensions, three or more
//! dimensions, and what serde buffers through `deserialize_any`
//! (`#[serde(flatten)]`, internally tagged and untagged enums).

pub mod columns;
mod de;
mod node;
mod ser;

use hdf5_pure::AttrValue;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::tree::{vstr, Data, Tree};
pub use node::{Error, Node};

/// The tree of `v`, a struct or a map with text keys.
pub fn to_tree<T: Serialize + ?Sized>(v: &T) -> Result<Tree, Error> {
    match ser::to_node(v)? {
        Node::Map(entries) => map_tree(entries),
        other => Err(Error(format!(
            "a stored value is a struct or a map, got {}",
            other.what()
        ))),
    }
}

/// A `T` read from the tree `t` (written by [`to_tree`]).
pub fn from_tree<T: DeserializeOwned>(t: &Tree) -> Result<T, Error> {
    de::from_node(tree_node(t))
}

fn map_tree(entries: Vec<(String, Node)>) -> Result<Tree, Error> {
    let mut t = Tree::default();
    for (k, n) in entries {
        let at = |e: Error| Error(format!("`{k}`: {e}"));
        match n {
            Node::Absent => {}
            Node::Bool(b) => {
                t.attr(&k, AttrValue::U8(u8::from(b)));
            }
            Node::Int(i) => {
                t.attr(&k, AttrValue::I64(i));
            }
            Node::UInt(u) => {
                t.attr(
                    &k,
                    i64::try_from(u).map_or(AttrValue::U64(u), AttrValue::I64),
                );
            }
            Node::Float(x) => {
                t.attr(&k, AttrValue::F64(x));
            }
            Node::Str(s) => {
                t.attr(&k, vstr(s));
            }
            Node::Map(sub) => t.groups.push((k.clone(), map_tree(sub).map_err(at)?)),
            Node::Seq(items) => seq_into(&mut t, &k, items).map_err(at)?,
        }
    }
    Ok(t)
}

/// The values of a sequence of scalars as one dataset's data.
fn scalars(items: &[Node]) -> Result<Data, Error> {
    if items.iter().all(|n| matches!(n, Node::Str(_))) && !items.is_empty() {
        return Ok(Data::Str(
            items
                .iter()
                .map(|n| match n {
                    Node::Str(s) => s.clone(),
                    _ => unreachable!(),
                })
                .collect(),
        ));
    }
    if items.iter().all(|n| matches!(n, Node::Bool(_))) && !items.is_empty() {
        return Ok(Data::U8(
            items
                .iter()
                .map(|n| u8::from(matches!(n, Node::Bool(true))))
                .collect(),
        ));
    }
    let float = items.iter().any(|n| matches!(n, Node::Float(_)));
    let mut f = Vec::with_capacity(items.len());
    let mut u = Vec::with_capacity(items.len());
    for (i, n) in items.iter().enumerate() {
        match *n {
            Node::Float(x) => f.push(x),
            Node::Int(v) if float => f.push(v as f64),
            Node::UInt(v) if float => f.push(v as f64),
            Node::Int(v) => u.push(u32::try_from(v).map_err(|_| {
                Error(format!(
                    "element {i}: integer datasets hold 0 to {}, got {v}",
                    u32::MAX
                ))
            })?),
            Node::UInt(v) => u.push(u32::try_from(v).map_err(|_| {
                Error(format!(
                    "element {i}: integer datasets hold 0 to {}, got {v}",
                    u32::MAX
                ))
            })?),
            ref other => {
                let none = if *other == Node::Absent {
                    " (None has no stored form inside a sequence)"
                } else {
                    ""
                };
                return Err(Error(format!(
                    "element {i}: a dataset holds numbers, flags or text alike, got {} among them{none}",
                    other.what()
                )));
            }
        }
    }
    Ok(if float || items.is_empty() {
        Data::F64(f)
    } else {
        Data::U32(u)
    })
}

fn seq_into(t: &mut Tree, k: &str, items: Vec<Node>) -> Result<(), Error> {
    let n = items.len() as u64;
    if !items.is_empty() && items.iter().all(|x| matches!(x, Node::Map(_))) {
        // A sequence of structs: a group of columns.
        let Node::Map(first) = &items[0] else {
            unreachable!()
        };
        let mut columns: Vec<(String, Vec<Node>)> =
            first.iter().map(|(k, _)| (k.clone(), Vec::new())).collect();
        for (i, item) in items.into_iter().enumerate() {
            let Node::Map(mut entries) = item else {
                unreachable!()
            };
            for (k, col) in columns.iter_mut() {
                let at = entries.iter().position(|(e, _)| e == k);
                match at.map(|p| entries.swap_remove(p).1) {
                    Some(Node::Absent) | None => {
                        return Err(Error(format!(
                            "element {i} has no `{k}` (a column needs every row; None has no stored form inside a sequence)"
                        )))
                    }
                    Some(v) => col.push(v),
                }
            }
            if let Some((k, _)) = entries.first() {
                return Err(Error(format!(
                    "element {i} has a field `{k}` the first element has not"
                )));
            }
        }
        let group = map_tree(
            columns
                .into_iter()
                .map(|(k, col)| (k, Node::Seq(col)))
                .collect(),
        )?;
        t.groups.push((k.to_string(), group));
        return Ok(());
    }
    if !items.is_empty() && items.iter().all(|x| matches!(x, Node::Seq(_))) {
        let m = match &items[0] {
            Node::Seq(r) => r.len(),
            _ => unreachable!(),
        };
        let mut flat = Vec::with_capacity(items.len() * m);
        for (i, r) in items.into_iter().enumerate() {
            let Node::Seq(r) = r else { unreachable!() };
            if r.len() != m {
                return Err(Error(format!(
                    "row {i} has {} values, the first {m}: a two-dimensional dataset is rectangular",
                    r.len()
                )));
            }
            flat.extend(r);
        }
        if flat.iter().any(|x| matches!(x, Node::Str(_))) {
            return Err(Error(
                "text datasets are one-dimensional: a sequence of sequences of text has no stored form"
                    .into(),
            ));
        }
        t.dataset(k, scalars(&flat)?, vec![n, m as u64]);
        return Ok(());
    }
    let data = scalars(&items)?;
    t.dataset(k, data, vec![n]);
    Ok(())
}

fn attr_node(v: &AttrValue) -> Node {
    if let Some(s) = v.as_str() {
        return Node::Str(s.to_string());
    }
    let seq = Node::Seq;
    match v {
        AttrValue::U8(b) => Node::UInt(u64::from(*b)),
        AttrValue::F64(x) => Node::Float(*x),
        AttrValue::F64Array(v) => seq(v.iter().map(|&x| Node::Float(x)).collect()),
        AttrValue::I64Array(v) => seq(v.iter().map(|&x| Node::Int(x)).collect()),
        AttrValue::I32Array(v) => seq(v.iter().map(|&x| Node::Int(x.into())).collect()),
        AttrValue::U32Array(v) => seq(v.iter().map(|&x| Node::UInt(x.into())).collect()),
        AttrValue::U64Array(v) => seq(v.iter().map(|&x| Node::UInt(x)).collect()),
        AttrValue::F32(x) => Node::Float(f64::from(*x)),
        AttrValue::U16(u) => Node::UInt(u64::from(*u)),
        AttrValue::U32(u) => Node::UInt(u64::from(*u)),
        AttrValue::U64(u) => Node::UInt(*u),
        other => match other.as_i64() {
            Some(i) => Node::Int(i),
            None => match other.as_f64() {
                Some(x) => Node::Float(x),
                None => Node::Absent,
            },
        },
    }
}

fn data_nodes(d: &Data) -> Vec<Node> {
    match d {
        Data::F64(v) => v.iter().map(|&x| Node::Float(x)).collect(),
        Data::F32(v) => v.iter().map(|&x| Node::Float(f64::from(x))).collect(),
        Data::U32(v) => v.iter().map(|&x| Node::UInt(u64::from(x))).collect(),
        Data::U8(v) => v.iter().map(|&x| Node::UInt(u64::from(x))).collect(),
        Data::Str(v) => v.iter().map(|s| Node::Str(s.clone())).collect(),
    }
}

fn tree_node(t: &Tree) -> Node {
    let mut entries: Vec<(String, Node)> = t
        .attrs
        .iter()
        .map(|(k, v)| (k.clone(), attr_node(v)))
        .collect();
    for (k, d) in &t.datasets {
        let values = data_nodes(&d.data);
        let node = match d.shape.as_slice() {
            [_, m] if *m > 0 => Node::Seq(
                values
                    .chunks(*m as usize)
                    .map(|r| Node::Seq(r.to_vec()))
                    .collect(),
            ),
            [n, _] => Node::Seq(vec![Node::Seq(Vec::new()); *n as usize]),
            _ => Node::Seq(values),
        };
        entries.push((k.clone(), node));
    }
    for (k, g) in &t.groups {
        entries.push((k.clone(), tree_node(g)));
    }
    Node::Map(entries)
}

#[cfg(test)]
mod tests;
