//! `/phase_diagrams/scenes`: one row per scene of the file and how the
//! analysis used it (docs/file-layout.md, "The phase diagrams"), defined by
//! [`Table`] through the codec.

use serde::{Deserialize, Serialize};

use fibernet_analysis::file::{SceneEntry, Use};

use crate::codec::columns::{annotate, Note};
use crate::codec::{from_tree, to_tree, Error};
use crate::keys::{DEFINITION, UNITS};
use crate::tree::Tree;

/// The name of the table under `/phase_diagrams`.
pub const TABLE: &str = "scenes";

/// The columns of the table, one entry per scene.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Table {
    id: Vec<String>,
    kind: Vec<String>,
    aspect_ratio: Vec<f64>,
    separation_um: Vec<f64>,
    seed: Vec<u64>,
    steps_stored: Vec<u32>,
    steps_requested: Vec<u32>,
    last_load: Vec<f64>,
    saddle_steps: Vec<u32>,
    /// Absent in files analysed before the path control.
    limit_points: Option<Vec<u32>>,
    boundary_share: Vec<f64>,
    wall_time_s: Vec<f64>,
    /// `pooled`, `truncated` or `excluded`.
    #[serde(rename = "use")]
    used: Vec<String>,
    /// Why a scene was excluded (empty otherwise).
    reason: Vec<String>,
}

const NOTES: [Note; 5] = [
    (
        "",
        DEFINITION,
        "every scene of the file and how the analysis used it: pooled, truncated (its converged steps pooled) or excluded (reason)",
    ),
    (
        "aspect_ratio",
        DEFINITION,
        "of the cells; NaN: a kind without cells",
    ),
    (
        "separation_um",
        DEFINITION,
        "centre separation of two cells, um; NaN: one cell or none",
    ),
    (
        "boundary_share",
        DEFINITION,
        "largest share of the strain energy within one fiber length of the edge over the steps; NaN: not measured for this kind",
    ),
    ("wall_time_s", UNITS, "s"),
];

/// The table of `rows`.
pub fn write(rows: &[SceneEntry]) -> Result<Tree, Error> {
    let col = |f: fn(&SceneEntry) -> usize| rows.iter().map(|r| f(r) as u32).collect();
    let table = Table {
        id: rows.iter().map(|r| r.id.clone()).collect(),
        kind: rows.iter().map(|r| r.kind.clone()).collect(),
        aspect_ratio: rows.iter().map(|r| r.aspect_ratio).collect(),
        separation_um: rows.iter().map(|r| r.separation_um).collect(),
        seed: rows.iter().map(|r| r.seed).collect(),
        steps_stored: col(|r| r.steps.0),
        steps_requested: col(|r| r.steps.1),
        last_load: rows.iter().map(|r| r.last_load).collect(),
        saddle_steps: col(|r| r.saddle_steps),
        limit_points: Some(col(|r| r.limit_points)),
        boundary_share: rows.iter().map(|r| r.boundary_share).collect(),
        wall_time_s: rows.iter().map(|r| r.wall_time_s).collect(),
        used: rows.iter().map(|r| r.used.label().to_string()).collect(),
        reason: rows
            .iter()
            .map(|r| match &r.used {
                Use::Excluded(why) => why.clone(),
                _ => String::new(),
            })
            .collect(),
    };
    let mut t = to_tree(&table)?;
    annotate(&mut t, &NOTES);
    Ok(t)
}

/// The rows of the table `t`.
pub fn read(t: &Tree) -> Result<Vec<SceneEntry>, Error> {
    let c: Table = from_tree(t)?;
    let n = c.id.len();
    let crossed = c.limit_points.unwrap_or_else(|| vec![0; n]);
    let lengths = [
        ("kind", c.kind.len()),
        ("aspect_ratio", c.aspect_ratio.len()),
        ("separation_um", c.separation_um.len()),
        ("seed", c.seed.len()),
        ("steps_stored", c.steps_stored.len()),
        ("steps_requested", c.steps_requested.len()),
        ("last_load", c.last_load.len()),
        ("saddle_steps", c.saddle_steps.len()),
        ("limit_points", crossed.len()),
        ("boundary_share", c.boundary_share.len()),
        ("wall_time_s", c.wall_time_s.len()),
        ("use", c.used.len()),
        ("reason", c.reason.len()),
    ];
    if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
        return Err(Error(format!(
            "column `{name}` has {len} rows, `id` {n}: every column has a row per scene"
        )));
    }
    Ok((0..n)
        .map(|k| SceneEntry {
            id: c.id[k].clone(),
            kind: c.kind[k].clone(),
            aspect_ratio: c.aspect_ratio[k],
            separation_um: c.separation_um[k],
            seed: c.seed[k],
            steps: (c.steps_stored[k] as usize, c.steps_requested[k] as usize),
            last_load: c.last_load[k],
            saddle_steps: c.saddle_steps[k] as usize,
            limit_points: crossed[k] as usize,
            boundary_share: c.boundary_share[k],
            wall_time_s: c.wall_time_s[k],
            used: match c.used[k].as_str() {
                "pooled" => Use::Pooled,
                "truncated" => Use::Truncated,
                _ => Use::Excluded(c.reason[k].clone()),
            },
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codec::columns::unknown_notes;

    #[test]
    fn every_note_names_a_stored_column() {
        let stale = unknown_notes::<Table>(&NOTES, &[]).unwrap();
        assert!(stale.is_empty(), "{stale:?}");
    }

    #[test]
    fn rows_come_back_and_ragged_columns_are_refused() {
        let rows = vec![
            SceneEntry {
                id: "a".into(),
                kind: "cell".into(),
                aspect_ratio: 4.0,
                separation_um: f64::NAN,
                seed: 7,
                steps: (3, 5),
                last_load: 0.3,
                saddle_steps: 1,
                limit_points: 2,
                boundary_share: 0.01,
                wall_time_s: 1.5,
                used: Use::Truncated,
            },
            SceneEntry {
                id: "b".into(),
                kind: "shear".into(),
                used: Use::Excluded("failed at step 2".into()),
                ..rows_default()
            },
        ];
        let t = write(&rows).unwrap();
        assert_eq!(t.get_dataset("use").unwrap().shape, [2]);
        let back = read(&t).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[0].steps, (3, 5));
        assert_eq!(back[0].limit_points, 2);
        assert!(matches!(back[0].used, Use::Truncated));
        assert!(back[0].separation_um.is_nan());
        assert!(matches!(&back[1].used, Use::Excluded(w) if w == "failed at step 2"));
        let mut short = t.clone();
        short.datasets.retain(|(n, _)| n != "seed");
        let e = read(&short).unwrap_err().to_string();
        assert!(e.contains("seed"), "{e}");
    }

    fn rows_default() -> SceneEntry {
        SceneEntry {
            id: String::new(),
            kind: String::new(),
            aspect_ratio: f64::NAN,
            separation_um: f64::NAN,
            seed: 0,
            steps: (0, 0),
            last_load: 0.0,
            saddle_steps: 0,
            limit_points: 0,
            boundary_share: f64::NAN,
            wall_time_s: 0.0,
            used: Use::Pooled,
        }
    }
}
