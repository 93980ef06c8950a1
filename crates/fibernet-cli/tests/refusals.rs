//! Inputs refused before any work, as exit 1 with the option or field and
//! its rule, the input left untouched (issue 25's table; every new option
//! adds its rows here).

mod common;
use common::{fibernet, scratch};

const SCENE: &str = r#"
name = "tiny"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
seed = 3
[cells]
aspect_ratio = 2.0
[contraction]
max = 0.1
step = 0.05
"#;

/// The smoke sweep, a valid input for `sweep`.
const SWEEP: &str = include_str!("../../../data/sweeps/smoke.toml");

/// One row: the arguments (`SCENE` stands for the input file: `base`, or
/// [`SCENE`] where empty, with `extra` appended), and a piece of the
/// message that names the rule.
struct Row {
    args: &'static [&'static str],
    base: &'static str,
    extra: &'static str,
    says: &'static str,
}

const ROWS: &[Row] = &[
    Row {
        args: &["run", "SCENE", "-o", "SCENE", "-q"],
        base: "",
        extra: "",
        says: "is the input",
    },
    Row {
        args: &[
            "export-network",
            "SCENE",
            "--contraction",
            "0.1",
            "-o",
            "SCENE",
        ],
        base: "",
        extra: "",
        says: "is the input",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "--max-memory-gb", "0"],
        base: "",
        extra: "",
        says: "--max-memory-gb must be a positive finite number, got 0",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "--max-memory-gb", "NaN"],
        base: "",
        extra: "",
        says: "--max-memory-gb must be a positive finite number, got NaN",
    },
    Row {
        args: &["sweep", "SCENE", "-o", "OUT", "-j", "100000"],
        base: SWEEP,
        extra: "",
        says: "-j must be at most",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "",
        extra: "[solver.fire]\nf_dec = 1.5\n",
        says: "solver.fire.f_dec: must be in (0, 1), got 1.5",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "",
        extra: "[solver.fire]\nf_inc = 0.9\n",
        says: "solver.fire.f_inc: must be a finite number > 1, got 0.9",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "",
        extra: "[solver.fire]\ndt_start = 1.0\ndt_max = 0.5\n",
        says: "solver.fire.dt_start: must be <= fire.dt_max (0.5), got 1",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "",
        extra: "[solver.fire]\nmax_iterations = 0\n",
        says: "solver.fire.max_iterations: must be >= 1, got 0",
    },
];

#[test]
fn bad_inputs_are_refused_before_work_and_leave_the_input() {
    let dir = scratch("refusals", "table");
    for (i, row) in ROWS.iter().enumerate() {
        let scene = dir.join(format!("s{i}.toml"));
        let base = if row.base.is_empty() { SCENE } else { row.base };
        let text = format!("{base}{}", row.extra);
        std::fs::write(&scene, &text).unwrap();
        let out = dir.join(format!("o{i}.h5"));
        let args: Vec<String> = row
            .args
            .iter()
            .map(|a| match *a {
                "SCENE" => scene.to_str().unwrap().to_string(),
                "OUT" => out.to_str().unwrap().to_string(),
                other => other.to_string(),
            })
            .collect();
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, err) = fibernet(&refs);
        assert_eq!(code, 1, "{:?}: exit {code}: {err}", row.args);
        assert!(
            err.contains(row.says),
            "{:?}: expected `{}` in `{err}`",
            row.args,
            row.says
        );
        assert_eq!(
            std::fs::read_to_string(&scene).unwrap(),
            text,
            "{:?}: the input changed",
            row.args
        );
        assert!(!out.exists(), "{:?}: an output was written", row.args);
    }
}

/// `export-network` refuses a scene with `network.refine` (its refined
/// mesh exists only after a first solve) instead of writing another
/// network than the scene solves.
#[test]
fn export_of_a_refined_scene_is_refused() {
    let dir = scratch("refusals", "refine");
    let scene = dir.join("r.toml");
    std::fs::write(
        &scene,
        SCENE.replace(
            "seed = 3",
            "seed = 3\nn_el = 2\nrefine = { above_rad = 0.05 }",
        ),
    )
    .unwrap();
    let out = dir.join("r.json");
    let (code, err) = fibernet(&[
        "export-network",
        scene.to_str().unwrap(),
        "--contraction",
        "0.1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("network.refine"), "{err}");
    assert!(!out.exists());
}
