//! Flat layouts from typed parts: a part (a struct of columns) is written
//! into its parent group with a name prefix (`la_er`, `la_stretch`, ...)
//! instead of as a subgroup, and read back by the names its type gives, so
//! a flat layout is still defined once, by its types.
//!
//! - [`hoist`] moves the attributes, datasets and groups of a part's tree
//!   into the parent, each name prefixed;
//! - [`lower`] takes them back: exactly the names of the part's type
//!   (from the tree of `T::default()`), so `la_` never takes `la_cone_er`;
//! - [`annotate`] adds units and definitions to the datasets of a tree
//!   from a table beside the type ([`Note`]), checked by [`unknown_notes`].

use serde::Serialize;

use super::{to_tree, Error};
use crate::tree::{vstr, Tree};

/// An attribute added to a stored entry: `(entry, attribute, text)`; the
/// entry `""` is the group itself.
pub type Note = (&'static str, &'static str, &'static str);

/// Move every entry of `part` into `parent`, named `{prefix}{name}`.
pub fn hoist(parent: &mut Tree, prefix: &str, part: Tree) {
    let name = |n: String| format!("{prefix}{n}");
    parent
        .attrs
        .extend(part.attrs.into_iter().map(|(n, v)| (name(n), v)));
    parent
        .datasets
        .extend(part.datasets.into_iter().map(|(n, d)| (name(n), d)));
    parent
        .groups
        .extend(part.groups.into_iter().map(|(n, g)| (name(n), g)));
}

/// The names a `T` is stored under (its attributes, datasets and groups
/// with every `Option` unset).
pub fn names_of<T: Serialize + Default>() -> Result<Vec<String>, Error> {
    let t = to_tree(&T::default())?;
    Ok(t.attrs
        .into_iter()
        .map(|(n, _)| n)
        .chain(t.datasets.into_iter().map(|(n, _)| n))
        .chain(t.groups.into_iter().map(|(n, _)| n))
        .collect())
}

/// The part of `parent` a `T` was hoisted from with `prefix`, its names
/// unprefixed; `None` when `parent` holds none of them (an optional part
/// not written).
pub fn lower<T: Serialize + Default>(parent: &Tree, prefix: &str) -> Result<Option<Tree>, Error> {
    let mut part = Tree::default();
    for n in names_of::<T>()? {
        let full = format!("{prefix}{n}");
        if let Some(v) = parent.get_attr(&full) {
            part.attrs.push((n.clone(), v.clone()));
        }
        if let Some(d) = parent.get_dataset(&full) {
            part.datasets.push((n.clone(), d.clone()));
        }
        if let Some(g) = parent.get_group(&full) {
            part.groups.push((n, g.clone()));
        }
    }
    let empty = part.attrs.is_empty() && part.datasets.is_empty() && part.groups.is_empty();
    Ok((!empty).then_some(part))
}

/// Add the attributes of `notes` to the entries of `t` they name (an entry
/// not in `t`, an optional one unset, is skipped).
pub fn annotate(t: &mut Tree, notes: &[Note]) {
    for &(entry, attr, text) in notes {
        if entry.is_empty() {
            t.attr(attr, vstr(text));
        } else if let Some((_, d)) = t.datasets.iter_mut().find(|(n, _)| n == entry) {
            d.attr(attr, vstr(text));
        } else if let Some((_, g)) = t.groups.iter_mut().find(|(n, _)| n == entry) {
            g.attr(attr, vstr(text));
        }
    }
}

/// The entries of `notes` that name nothing a `T` stores (a field renamed
/// or removed without its note); empty when every note has its entry.
/// `optional` lists the names of the `T`'s `Option` fields, which
/// [`names_of`] cannot see.
pub fn unknown_notes<T: Serialize + Default>(
    notes: &[Note],
    optional: &[&str],
) -> Result<Vec<String>, Error> {
    let names = names_of::<T>()?;
    Ok(notes
        .iter()
        .map(|n| n.0)
        .filter(|e| !e.is_empty() && !optional.contains(e) && !names.iter().any(|n| n == e))
        .map(str::to_string)
        .collect())
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    use super::*;
    use crate::codec::from_tree;

    #[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
    struct Part {
        width_um: f64,
        er: Vec<Vec<f64>>,
        count: Vec<u32>,
    }

    fn part(x: f64) -> Part {
        Part {
            width_um: x,
            er: vec![vec![x, 2.0 * x], vec![3.0, f64::NAN]],
            count: vec![1, 2],
        }
    }

    #[test]
    fn hoisted_parts_come_back_by_their_own_names_only() {
        let mut parent = Tree::default();
        hoist(&mut parent, "la_cone_", to_tree(&part(5.0)).unwrap());
        hoist(&mut parent, "la_", to_tree(&part(1.0)).unwrap());
        let names: Vec<&str> = parent.datasets.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["la_cone_er", "la_cone_count", "la_er", "la_count"]);
        assert_eq!(parent.get_dataset("la_er").unwrap().shape, [2, 2]);
        assert!(parent.get_attr("la_cone_width_um").is_some());
        // `la_` takes its three names, not the tip cone's.
        let la = lower::<Part>(&parent, "la_").unwrap().unwrap();
        assert_eq!(la.datasets.len() + la.attrs.len(), 3);
        let back: Part = from_tree(&la).unwrap();
        assert_eq!(back.width_um, 1.0);
        assert_eq!(back.er[0], [1.0, 2.0]);
        assert!(back.er[1][1].is_nan());
        let cone: Part = from_tree(&lower::<Part>(&parent, "la_cone_").unwrap().unwrap()).unwrap();
        assert_eq!(cone.width_um, 5.0);
        assert!(lower::<Part>(&parent, "sa_").unwrap().is_none());
    }

    #[test]
    fn a_part_missing_a_column_is_an_error_that_names_it() {
        let mut parent = Tree::default();
        hoist(&mut parent, "la_", to_tree(&part(1.0)).unwrap());
        parent.datasets.retain(|(n, _)| n != "la_count");
        let la = lower::<Part>(&parent, "la_").unwrap().unwrap();
        let e = from_tree::<Part>(&la).unwrap_err().to_string();
        assert!(e.contains("count"), "{e}");
    }

    #[test]
    fn notes_land_on_their_entries_and_unknown_ones_are_found() {
        let mut t = to_tree(&part(1.0)).unwrap();
        let notes: [Note; 2] = [("er", "definition", "a ratio"), ("", "kind", "cell")];
        annotate(&mut t, &notes);
        let er = t.get_dataset("er").unwrap();
        assert_eq!(er.attrs[0].1.as_str(), Some("a ratio"));
        assert_eq!(t.get_attr("kind").unwrap().as_str(), Some("cell"));
        assert!(unknown_notes::<Part>(&notes, &[]).unwrap().is_empty());
        let stale: [Note; 1] = [("ratio", "units", "1")];
        assert_eq!(unknown_notes::<Part>(&stale, &[]).unwrap(), ["ratio"]);
        assert!(unknown_notes::<Part>(&stale, &["ratio"])
            .unwrap()
            .is_empty());
    }
}
