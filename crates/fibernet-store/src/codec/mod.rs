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
//! - a nested struct is a subgroup; a variant with content is a group
//!   holding one entry named for the variant.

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
                let i = i64::try_from(u).map_err(|_| at(Error(format!("{u} exceeds i64"))))?;
                t.attr(&k, AttrValue::I64(i));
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
    for n in items {
        match *n {
            Node::Float(x) => f.push(x),
            Node::Int(i) if float => f.push(i as f64),
            Node::UInt(v) if float => f.push(v as f64),
            Node::Int(i) => {
                u.push(u32::try_from(i).map_err(|_| {
                    Error(format!("integer datasets hold 0 to {}, got {i}", u32::MAX))
                })?)
            }
            Node::UInt(v) => {
                u.push(u32::try_from(v).map_err(|_| {
                    Error(format!("integer datasets hold 0 to {}, got {v}", u32::MAX))
                })?)
            }
            ref other => {
                return Err(Error(format!(
                    "a dataset holds numbers, flags or text alike, got {} among them",
                    other.what()
                )))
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
        let keys: Vec<String> = first.iter().map(|(k, _)| k.clone()).collect();
        let mut columns: Vec<(String, Vec<Node>)> =
            keys.iter().map(|k| (k.clone(), Vec::new())).collect();
        for (i, item) in items.into_iter().enumerate() {
            let Node::Map(entries) = item else {
                unreachable!()
            };
            if entries.len() != keys.len() || entries.iter().zip(&keys).any(|((a, _), b)| a != b) {
                return Err(Error(format!(
                    "element {i} has other fields than the first"
                )));
            }
            for ((_, v), (_, col)) in entries.into_iter().zip(columns.iter_mut()) {
                if v == Node::Absent {
                    return Err(Error(format!("element {i} leaves a field out")));
                }
                col.push(v);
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
    match v {
        AttrValue::U8(b) => Node::Bool(*b != 0),
        AttrValue::F64(x) => Node::Float(*x),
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
        Data::U8(v) => v.iter().map(|&x| Node::Bool(x != 0)).collect(),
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
