//! Inputs refused before any work, as exit 1 with the option or field and
//! its rule, the input left untouched (issue 25's table; every new option
//! adds its rows here).

use crate::common;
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

/// A small study, a valid input for `study` (rows append an axis or a base key).
const STUDY: &str = r#"
name = "tiny-study"
kind = "study"
seeds = [1]
[base]
network = { concentration_mg_ml = 3.0, n_el = 2 }
contraction = { max = 0.5, step = 0.25 }
domain = { margin_um = 25.0, margin_per_semi_axis = 0.0 }
single_cell = { aspect_ratios = [1.0] }
"#;

/// A small neo-Hookean sheet without `material.mu_pa`.
const SHEET_WITHOUT_MU: &str = r#"
kind = "neo_hookean"
[domain]
width_um = 40.0
height_um = 40.0
[cells]
aspect_ratio = 1.0
[material]
thickness_um = 25.0
[contraction]
max = 0.1
step = 0.05
"#;

/// A small neo-Hookean sheet with a mesh of about 1e10 triangles.
const SHEET_FINE: &str = r#"
kind = "neo_hookean"
[domain]
width_um = 40.0
height_um = 40.0
[cells]
aspect_ratio = 1.0
[material]
mu_pa = 975.0
[mesh]
h_hole_r0 = 0.0001
h_far_r0 = 0.0001
[contraction]
max = 0.1
step = 0.05
"#;

/// [`SCENE`] with a cell of 0.5 um^2.
const TINY_CELL: &str = r#"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
seed = 3
[cells]
aspect_ratio = 2.0
area_um2 = 0.5
[contraction]
max = 0.1
step = 0.05
"#;

/// A shear box of 10 um fibers with 20 000 output steps.
const SHEAR_BOX: &str = r#"
kind = "shear"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 3.0
[strain]
max = 0.5
step = 0.000025
"#;

/// A shear box of 10 um fibers 90 um wide.
const SHEAR_NARROW: &str = r#"
kind = "shear"
[domain]
width_um = 90.0
height_um = 90.0
[network]
concentration_mg_ml = 3.0
[strain]
max = 0.1
step = 0.05
"#;

/// A shear box that is not square.
const SHEAR_OBLONG: &str = r#"
kind = "shear"
[domain]
width_um = 120.0
height_um = 100.0
[network]
concentration_mg_ml = 3.0
[strain]
max = 0.1
step = 0.05
"#;

/// The smoke sweep, a valid input for `sweep`.
const SWEEP: &str = include_str!("../../../../data/sweeps/smoke.toml");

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
        // The rule's reason, 4 per core, is in the message.
        args: &["sweep", "SCENE", "-o", "OUT", "-j", "100000"],
        base: SWEEP,
        extra: "",
        says: "(4 per core on this machine's",
    },
    Row {
        // 0.5 / 2.5e-5 = 20 000 output steps, twice the most.
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: SHEAR_BOX,
        extra: "",
        says: "strain.step: must give at most 10000 steps",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: SHEAR_NARROW,
        extra: "",
        says: "domain.width_um: must be at least ten fiber lengths (100 um) for a shear box, got 90",
    },
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: SHEAR_OBLONG,
        extra: "",
        says: "domain: a shear box is square, got 120 x 100 um",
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
    // A sheet needs its modulus unless --mu-from gives it.
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: SHEET_WITHOUT_MU,
        extra: "",
        says: "material.mu_pa: is missing: set it, or take G0 from a shear ensemble",
    },
    // A sheet mesh too fine for the memory limit is refused before meshing.
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: SHEET_FINE,
        extra: "",
        says: "small mesh.h_hole_r0 and mesh.h_far_r0 or a large domain make fine meshes",
    },
    // A JSON network given as the scene.
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "{\"nodes\": []}\n",
        extra: "",
        says: "is JSON, not a scene file (TOML): a network in the JSON format is given with --network",
    },
    // Outputs whose folder does not exist are refused before the solve.
    Row {
        args: &["bench", "SCENE", "--json", "/nonexistent-fibernet-dir/b.json"],
        base: "",
        extra: "",
        says: "--json /nonexistent-fibernet-dir/b.json: the folder /nonexistent-fibernet-dir does not exist",
    },
    Row {
        args: &["sweep", "SCENE", "-o", "/nonexistent-fibernet-dir/s.h5", "-q"],
        base: SWEEP,
        extra: "",
        says: "-o /nonexistent-fibernet-dir/s.h5: the folder /nonexistent-fibernet-dir does not exist",
    },
    // Graded strain steps that start at round-off.
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: "kind = \"shear\"\n[domain]\nwidth_um = 100.0\nheight_um = 100.0\n[network]\nconcentration_mg_ml = 3.0\n[strain]\nmax = 0.01\nfirst = 1e-200\nsteps = 3\n",
        extra: "",
        says: "strain.first: must lie in [1e-8, strain.max = 0.01) (at least 1e-6 of it), got 1e-200",
    },
    // A cell too small for any fiber to reach is blamed on its size, not
    // on the network's rigidity.
    Row {
        args: &["run", "SCENE", "-o", "OUT", "-q"],
        base: TINY_CELL,
        extra: "",
        says: "cells.area_um2: no fiber path joins the cell",
    },
    // export-network writes only what the JSON format can hold.
    Row {
        args: &["export-network", "SCENE", "--contraction", "0.1", "-o", "OUT"],
        base: "[domain]\nwidth_um = 40.0\nheight_um = 40.0\n[network]\nconcentration_mg_ml = 3.0\nseed = 3\ncrosslinks = \"pinned\"\n[cells]\naspect_ratio = 2.0\n",
        extra: "",
        says: "network.crosslinks: the JSON network format shares every node's rotation, so only welded networks export",
    },
    Row {
        args: &["export-network", "SCENE", "--contraction", "0.1", "-o", "OUT"],
        base: "[domain]\nwidth_um = 40.0\nheight_um = 40.0\n[network]\nconcentration_mg_ml = 3.0\nseed = 3\n[cells]\naspect_ratio = 2.0\nboundary = \"traction\"\npressure_pa = 30.0\n",
        extra: "",
        says: "cells.boundary: export-network writes cells of prescribed contraction",
    },
    // A study axis that cannot change the model.
    Row {
        args: &["study", "SCENE", "-o", "OUT", "-q"],
        base: STUDY,
        extra: "[axes]\n\"network.seed\" = [5]\n",
        says: "axes.network.seed: cannot be a study axis",
    },
    // An axis value equal to the base's solves the base again.
    Row {
        args: &["study", "SCENE", "-o", "OUT", "-q"],
        base: STUDY,
        extra: "[axes]\n\"network.n_el\" = [2]\n",
        says: "variant n_el-2: solves the same model as base",
    },
    // The same value twice, as an integer and a float.
    Row {
        args: &["study", "SCENE", "-o", "OUT", "-q"],
        base: STUDY,
        extra: "[axes]\n\"network.fiber_length_um\" = [20, 20.0]\n",
        says: "solves the same model as fiber_length_um-20",
    },
    // A traction-cell base has no contraction to read zones at.
    Row {
        args: &["study", "SCENE", "-o", "OUT", "-q"],
        base: STUDY,
        extra: "[base.cells]\nboundary = \"traction\"\npressure_pa = 100.0\n",
        says: "base.cells.boundary: must be \"displacement\" in a study",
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

/// `study --from` reads only a file of this study's configuration: a
/// single run's file is refused, and left as it was.
#[test]
fn study_from_a_file_of_another_kind_is_refused() {
    let dir = scratch("refusals", "study-from");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let run = dir.join("run.h5");
    let (code, err) = fibernet(&[
        "run",
        scene.to_str().unwrap(),
        "-o",
        run.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let before = std::fs::read(&run).unwrap();
    let study = dir.join("study.toml");
    std::fs::write(&study, STUDY).unwrap();
    let out = dir.join("out");
    let (code, err) = fibernet(&[
        "study",
        study.to_str().unwrap(),
        "--from",
        run.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("--from") && err.contains("no /sweep group"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(&run).unwrap(),
        before,
        "the --from file changed"
    );
    assert!(!out.exists(), "an output folder was made");
}

/// `--mu-from` a file with two shear ensembles at the asked concentration
/// (here two fiber lengths) refuses to pick one silently, names both, and
/// leaves the file alone.
#[test]
fn mu_from_two_ensembles_at_one_concentration_is_refused() {
    let dir = scratch("refusals", "mu-from");
    let sweep = dir.join("two.toml");
    std::fs::write(
        &sweep,
        r#"
name = "two-at-3"
seeds = [1]
[network]
concentration_mg_ml = 3.0
[[sweeps]]
name = "shear"
kind = "shear"
seeds = [1]
[sweeps.scene]
domain = { width_um = 120.0, height_um = 120.0 }
network = { n_el = 2, concentration_mg_ml = 3.0 }
strain = { max = 0.02, first = 0.005, steps = 2 }
[sweeps.axes]
"network.fiber_length_um" = [10.0, 12.0]
"#,
    )
    .unwrap();
    let results = dir.join("two.h5");
    let r = results.to_str().unwrap();
    let (code, err) = fibernet(&["sweep", sweep.to_str().unwrap(), "-o", r, "-q"]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = fibernet(&["analyze", r]);
    assert_eq!(code, 0, "{err}");
    let before = std::fs::read(&results).unwrap();
    let sheet = dir.join("sheet.toml");
    std::fs::write(&sheet, SHEET_WITHOUT_MU).unwrap();
    let out = dir.join("sheet.h5");
    let (code, err) = fibernet(&[
        "run",
        sheet.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--mu-from",
        r,
        "-q",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("2 shear ensembles at 3 mg/ml, which differ in network.fiber_length_um (")
            && err.contains("network.fiber_length_um = 10.0")
            && err.contains("network.fiber_length_um = 12.0"),
        "{err}"
    );
    assert_eq!(std::fs::read(&results).unwrap(), before);
    assert!(!out.exists());
}

/// A traction cell pushed through its own centre is a named physical
/// failure (exit 3), not a "complete" scene with strains in the thousands;
/// the file keeps what converged before and says why it stopped.
#[test]
fn a_traction_cell_through_its_centre_fails_with_the_cause() {
    let dir = scratch("refusals", "traction");
    let scene = dir.join("t.toml");
    std::fs::write(
        &scene,
        SCENE
            .replace("width_um = 40.0", "width_um = 60.0")
            .replace("height_um = 40.0", "height_um = 60.0")
            .replace(
                "aspect_ratio = 2.0",
                "aspect_ratio = 1.0\nboundary = \"traction\"\npressure_pa = 1e5",
            )
            .replace("max = 0.1\nstep = 0.05", "max = 0.5\nstep = 0.25"),
    )
    .unwrap();
    let out = dir.join("t.h5");
    let (code, err) = fibernet(&[
        "run",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("converged to an unphysical state") && err.contains("passed its centre"),
        "{err}"
    );
    let rec = fibernet_store::ResultFile::open(&out)
        .unwrap()
        .record("tiny", false)
        .unwrap();
    let f = rec.failure.expect("the failure is stored");
    // Read back, the failure says what the run said, word for word.
    assert!(err.contains(&f.to_string()), "stored: {f}\nprinted: {err}");
    assert!(f.to_string().contains("passed its centre"), "{f}");
    // Nothing of the rejected step is kept: no step, no limit point of it.
    let fibernet_core::record::Failure::Solve(s) = &f else {
        panic!("not a solve failure: {f}")
    };
    assert_eq!(rec.steps.len(), s.step - 1);
    assert!(rec.limit_points.iter().all(|p| p.step < s.step));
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

/// A usage error (an unknown option, a missing argument) exits with 2, as
/// the README's exit codes say, before any work.
#[test]
fn usage_errors_exit_with_2() {
    let dir = scratch("refusals", "usage");
    let scene = dir.join("s.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.join("o.h5");
    for args in [
        vec![
            "run",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--no-such-option",
        ],
        vec!["run", scene.to_str().unwrap()],
        vec!["no-such-command"],
    ] {
        let (code, err) = fibernet(&args);
        assert_eq!(code, 2, "{args:?}: exit {code}: {err}");
        assert!(err.contains("Usage"), "{args:?}: {err}");
    }
    assert!(
        !out.exists(),
        "the run with an unknown option wrote its output"
    );
}
