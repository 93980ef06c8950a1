//! The parts of a stored cell analysis, each a struct of columns written
//! into the scene's flat `analysis` group under a name prefix
//! ([`crate::codec::columns`]): ring profiles and zones ([`rings`]),
//! orientation ([`orientation`]), the displacement zone ([`displacement`],
//! shared with the sheets), the two-cell strip ([`strip`]) and the domain
//! check against a clipped twin ([`domain`]). Each has its
//! units and definitions beside it, and a conversion each way.

pub mod displacement;
pub mod domain;
pub mod orientation;
pub mod rings;
pub mod strip;

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::codec::columns::{annotate, hoist, lower, Note};
use crate::codec::{from_tree, to_tree, Error};
use crate::tree::Tree;

/// `part` as a tree with its notes, hoisted into `t` under `prefix`.
pub fn put<T: Serialize>(
    t: &mut Tree,
    prefix: &str,
    part: &T,
    notes: &[Note],
) -> Result<(), Error> {
    let mut p = to_tree(part)?;
    annotate(&mut p, notes);
    hoist(t, prefix, p);
    Ok(())
}

/// The part of `t` under `prefix` (`None`: not stored).
pub fn take<T: Serialize + Default + DeserializeOwned>(
    t: &Tree,
    prefix: &str,
) -> Result<Option<T>, Error> {
    lower::<T>(t, prefix)?
        .map(|p| from_tree(&p).map_err(|e| Error(format!("`{prefix}*`: {e}"))))
        .transpose()
}

/// Row `k`, column `j` of a stored table, or an error naming it.
pub fn at<T: Copy>(v: &[Vec<T>], name: &str, k: usize, j: usize) -> Result<T, Error> {
    v.get(k)
        .and_then(|r| r.get(j))
        .copied()
        .ok_or_else(|| Error(format!("`{name}` has no step {k}, column {j}")))
}

/// Element `k` of a stored column, or an error naming it.
pub fn nth<T: Copy>(v: &[T], name: &str, k: usize) -> Result<T, Error> {
    v.get(k)
        .copied()
        .ok_or_else(|| Error(format!("`{name}` has no step {k}")))
}

/// NaN for `None`.
pub fn nan(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}
