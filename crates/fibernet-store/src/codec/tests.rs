//! Round trips of the codec: in memory, and through an HDF5 file written
//! and read back by the store's own tree writer and reader.

use serde::{Deserialize, Serialize};

use super::*;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Use {
    Pooled,
    Excluded(String),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Ring {
    r_inner: f64,
    count: usize,
    dominated: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Inner {
    g0_pa: f64,
    label: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Stored {
    nan: f64,
    negative: i64,
    count: usize,
    flag: bool,
    name: String,
    some: Option<f64>,
    none: Option<f64>,
    series: Vec<f64>,
    ids: Vec<u32>,
    flags: Vec<bool>,
    names: Vec<String>,
    empty: Vec<f64>,
    grid: Vec<Vec<f64>>,
    steps: (usize, usize),
    inner: Inner,
    rings: Vec<Ring>,
    profiles: Vec<Vec<f64>>,
    used: Use,
    excluded: Use,
}

fn sample() -> Stored {
    Stored {
        nan: f64::NAN,
        negative: -3,
        count: 7,
        flag: true,
        name: "cell".into(),
        some: Some(2.5),
        none: None,
        series: vec![0.0, 0.5, f64::NAN, 1.0],
        ids: vec![3, 1, 4],
        flags: vec![true, false],
        names: vec!["a".into(), "b".into()],
        empty: Vec::new(),
        grid: vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]],
        steps: (11, 22),
        inner: Inner {
            g0_pa: 975.2,
            label: "3 mg/ml".into(),
        },
        rings: vec![
            Ring {
                r_inner: 1.0,
                count: 12,
                dominated: true,
            },
            Ring {
                r_inner: 3.0,
                count: 0,
                dominated: false,
            },
        ],
        profiles: vec![vec![0.25; 4]; 3],
        used: Use::Pooled,
        excluded: Use::Excluded("a saddle at step 3".into()),
    }
}

/// Equal, NaN included (NaN == NaN here).
fn same(a: &Stored, b: &Stored) -> bool {
    let (mut a, mut b) = (a.clone(), b.clone());
    assert!(a.nan.is_nan() && b.nan.is_nan());
    assert!(a.series[2].is_nan() && b.series[2].is_nan());
    (a.nan, b.nan) = (0.0, 0.0);
    (a.series[2], b.series[2]) = (0.0, 0.0);
    a == b
}

#[test]
fn the_layout_follows_the_type() {
    let t = to_tree(&sample()).unwrap();
    assert!(matches!(t.get_attr("nan"), Some(AttrValue::F64(x)) if x.is_nan()));
    assert!(matches!(t.get_attr("flag"), Some(AttrValue::U8(1))));
    assert!(matches!(t.get_attr("count"), Some(AttrValue::I64(7))));
    assert_eq!(t.get_attr("name").and_then(|v| v.as_str()), Some("cell"));
    assert!(t.get_attr("none").is_none() && t.get_dataset("none").is_none());
    let d = |n: &str| t.get_dataset(n).unwrap();
    assert_eq!(d("series").shape, vec![4]);
    assert!(matches!(d("series").data, Data::F64(_)));
    assert_eq!(d("ids").data, Data::U32(vec![3, 1, 4]));
    assert_eq!(d("flags").data, Data::U8(vec![1, 0]));
    assert_eq!(d("grid").shape, vec![2, 3]);
    assert_eq!(d("empty").shape, vec![0]);
    assert_eq!(d("steps").data, Data::U32(vec![11, 22]));
    // A struct is a subgroup; a sequence of structs a group of columns.
    let inner = t.get_group("inner").unwrap();
    assert!(matches!(inner.get_attr("g0_pa"), Some(AttrValue::F64(_))));
    let rings = t.get_group("rings").unwrap();
    assert_eq!(
        rings.get_dataset("count").unwrap().data,
        Data::U32(vec![12, 0])
    );
    assert_eq!(
        rings.get_dataset("dominated").unwrap().data,
        Data::U8(vec![1, 0])
    );
    assert_eq!(t.get_attr("used").and_then(|v| v.as_str()), Some("Pooled"));
    let ex = t.get_group("excluded").unwrap();
    assert_eq!(
        ex.get_attr("Excluded").and_then(|v| v.as_str()),
        Some("a saddle at step 3")
    );
}

#[test]
fn values_come_back_in_memory() {
    let s = sample();
    let back: Stored = from_tree(&to_tree(&s).unwrap()).unwrap();
    assert!(same(&s, &back), "{s:?}\n{back:?}");
}

#[test]
fn values_come_back_through_an_hdf5_file() {
    let s = sample();
    let mut root = Tree::default();
    root.groups.push(("stored".into(), to_tree(&s).unwrap()));
    let dir = std::env::temp_dir().join(format!("fibernet-codec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("codec.h5");
    crate::write::write_tree_file(&path, &root).unwrap();
    let file = hdf5_pure::File::open(&path).unwrap();
    let t = crate::tree::read_tree(&file, "stored").unwrap();
    let back: Stored = from_tree(&t).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(same(&s, &back), "{s:?}\n{back:?}");
}

#[test]
fn a_missing_field_or_a_ragged_grid_is_named() {
    let mut t = to_tree(&sample()).unwrap();
    t.attrs.retain(|(k, _)| k != "count");
    let e = from_tree::<Stored>(&t).unwrap_err().to_string();
    assert!(e.contains("missing field `count`"), "{e}");
    #[derive(Serialize)]
    struct Ragged {
        grid: Vec<Vec<f64>>,
    }
    let e = to_tree(&Ragged {
        grid: vec![vec![1.0], vec![1.0, 2.0]],
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("`grid`") && e.contains("rectangular"), "{e}");
    let e = to_tree(&1.5).unwrap_err().to_string();
    assert!(e.contains("a struct or a map"), "{e}");
}

#[test]
fn the_edge_cases_a_reviewer_named_come_back_or_are_refused_by_name() {
    use std::collections::{BTreeMap, HashMap};
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    enum Maybe {
        V(Option<f64>),
    }
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Edge {
        by_seed: HashMap<u32, f64>,
        pair: (usize, f64),
        rows: Vec<HashMap<String, f64>>,
        variant_of_none: Maybe,
        big: u64,
        unit: (),
    }
    let mut a = HashMap::new();
    a.insert("x".to_string(), 1.0);
    a.insert("y".to_string(), 2.0);
    let mut b = HashMap::new();
    b.insert("y".to_string(), 4.0);
    b.insert("x".to_string(), 3.0);
    let e = Edge {
        by_seed: [(1, 0.5), (2, 0.25)].into_iter().collect(),
        pair: (11, 0.5),
        rows: vec![a, b],
        variant_of_none: Maybe::V(None),
        big: u64::MAX,
        unit: (),
    };
    let back: Edge = from_tree(&to_tree(&e).unwrap()).unwrap();
    assert_eq!(back, e);
    // A u8 attribute (as h5py writes a small integer) reads into an integer.
    #[derive(Debug, Deserialize)]
    struct Small {
        x: u8,
        flag: bool,
    }
    let mut t = Tree::default();
    t.attr("x", AttrValue::U8(2)).attr("flag", AttrValue::U8(1));
    let s: Small = from_tree(&t).unwrap();
    assert_eq!((s.x, s.flag), (2, true));
    // A column group with an attribute beside its columns.
    let mut t = to_tree(&sample()).unwrap();
    t.groups
        .iter_mut()
        .find(|(k, _)| k == "rings")
        .unwrap()
        .1
        .attr("units", vstr("um"));
    let back: Stored = from_tree(&t).unwrap();
    assert_eq!(back.rings, sample().rings);
    // Refusals name what and where.
    #[derive(Serialize)]
    struct Text2 {
        labels: Vec<Vec<String>>,
    }
    let err = to_tree(&Text2 {
        labels: vec![vec!["a".into()]],
    })
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("`labels`") && err.contains("one-dimensional"),
        "{err}"
    );
    #[derive(Serialize)]
    struct Holes {
        v: Vec<Option<f64>>,
    }
    let err = to_tree(&Holes {
        v: vec![Some(1.0), None],
    })
    .unwrap_err()
    .to_string();
    assert!(err.contains("`v`") && err.contains("element 1"), "{err}");
    let mut t = to_tree(&sample()).unwrap();
    let inner = &mut t.groups.iter_mut().find(|(k, _)| k == "inner").unwrap().1;
    inner.attrs.retain(|(k, _)| k != "label");
    let err = from_tree::<Stored>(&t).unwrap_err().to_string();
    assert!(
        err.contains("`inner`") && err.contains("missing field `label`"),
        "{err}"
    );
    let mut bad = BTreeMap::new();
    bad.insert("a/b".to_string(), 1.0);
    let err = to_tree(&bad).unwrap_err().to_string();
    assert!(err.contains("cannot name"), "{err}");
}
