//! Two-pass refinement by the discretisation indicator (`network.refine`):
//! the second pass refines exactly the segments the first pass flagged,
//! moves the energy towards the fine discretisation's, and without flagged
//! segments the record is the plain load path.

use fibernet_core::model::LOCAL_ROTATION;
use fibernet_core::record::SceneRecord;
use fibernet_core::scene::{Meta, SceneSpec};
use fibernet_sweep::runner::{flagged_segments, run_scene};

/// A 60 um box at 3 mg/ml (seed 7) around one AR 4 cell, contracted to
/// 20 % in two steps (its fibers beside the cell buckle), with the given
/// `[network]` lines.
fn scene(network: &str) -> SceneSpec {
    parse(network).unwrap()
}

fn parse(network: &str) -> Result<SceneSpec, fibernet_core::CoreError> {
    parse_with(network, 0.1)
}

fn parse_with(network: &str, step: f64) -> Result<SceneSpec, fibernet_core::CoreError> {
    SceneSpec::from_toml(&format!(
        r#"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 7
{network}
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.2
step = {step}
"#
    ))
}

fn solve(spec: &SceneSpec) -> SceneRecord {
    let rec = run_scene("t", spec, &mut |_| {}, None).unwrap();
    assert!(rec.failure.is_none(), "{:?}", rec.failure);
    rec
}

fn attr(rec: &SceneRecord, name: &str) -> i64 {
    match rec.attrs.iter().find(|(k, _)| k == name) {
        Some((_, Meta::I64(v))) => *v,
        other => panic!("{name}: {other:?}"),
    }
}

/// The segment of each element of the scene as built.
fn segments_of(spec: &SceneSpec) -> Vec<u32> {
    spec.build()
        .unwrap()
        .element_segments()
        .expect("a network scene")
        .to_vec()
}

/// The flagged segments that are stubs (one element: docs/model.md), which
/// stay one element when refined.
fn stubs(flagged: &[u32], segment_of: &[u32]) -> usize {
    flagged
        .iter()
        .filter(|&&f| segment_of.iter().filter(|&&s| s == f).count() == 1)
        .count()
}

fn last_energy(rec: &SceneRecord) -> f64 {
    rec.steps.last().unwrap().energy
}

/// The refined pass has `n_el = 8` in exactly the segments whose elements
/// rotated more than 0.05 rad relative to their chords in the plain
/// `n_el = 2` solution (recomputed here from that solution's stored field)
/// but stubs (one element either way), 2 elsewhere, and its energy at 20 %
/// is at least three times closer to the uniform `n_el = 8` energy than
/// the `n_el = 2` energy is (measured 68 times: 1.8e-4 against 1.2e-2).
///
/// In five steps of 4 % (the first pass too): in two steps of 10 % the
/// buckled fibers of the uniform `n_el = 8` network took one of two
/// equilibria 1.1 % apart in energy depending on the predictor's finite
/// difference (a relative change of 1e-3 in the first level's start), so
/// the comparison measured the branch, not the discretisation; at 4 % and
/// 2 % steps every discretisation stays on one branch with either.
#[test]
fn refines_the_flagged_segments_towards_the_fine_energy() {
    let steps = |network: &str| parse_with(network, 0.04).unwrap();
    let coarse = solve(&steps("n_el = 2"));
    let fine = solve(&steps("n_el = 8"));
    let refined = solve(&steps(
        "n_el = 2\nrefine = { above_rad = 0.05, n_el = 8, first_pass_steps = 5 }",
    ));

    // The flagged segments, from the coarse record (elements come segment by
    // segment, two per segment).
    let segment_of = segments_of(&steps("n_el = 2"));
    let flagged = flagged_segments(&coarse.fields, &segment_of, 0.05);
    let most: f64 = coarse
        .fields
        .iter()
        .flat_map(|f| f.element_field(LOCAL_ROTATION).unwrap().iter().copied())
        .fold(0.0, f64::max);
    assert!(most > 0.05 && !flagged.is_empty(), "largest {most}");
    assert!(
        flagged.len() < segment_of.len() / 4,
        "{} flagged",
        flagged.len()
    );
    let n_stubs = stubs(&flagged, &segment_of);
    assert_eq!(
        attr(&refined, "refined_segments"),
        (flagged.len() - n_stubs) as i64
    );
    assert_eq!(
        attr(&refined, "first_pass_elements"),
        coarse.mesh.n_elements() as i64
    );
    assert_eq!(
        refined.mesh.n_elements(),
        coarse.mesh.n_elements() + 6 * (flagged.len() - n_stubs)
    );
    assert_eq!(
        attr(&refined, "first_pass_iterations"),
        coarse.steps.iter().map(|s| s.iterations).sum::<usize>() as i64
    );

    let (e2, e8, er) = (
        last_energy(&coarse),
        last_energy(&fine),
        last_energy(&refined),
    );
    let (err2, err_r) = ((e2 - e8).abs() / e8, (er - e8).abs() / e8);
    println!("energy error against n_el 8: n_el 2 {err2:.3e}, refined {err_r:.3e}");
    assert!(err_r * 3.0 < err2, "n_el 2 {err2:.3e}, refined {err_r:.3e}");
}

/// The first pass takes its own steps: with `first_pass_steps = 1` the
/// flagged segments are those of a plain one-step solve to 20 %, while the
/// record keeps the scene's two steps.
#[test]
fn the_first_pass_takes_its_own_steps() {
    let one_step = solve(&parse_with("n_el = 2", 0.2).unwrap());
    let segment_of = segments_of(&parse_with("n_el = 2", 0.2).unwrap());
    let flagged = flagged_segments(&one_step.fields, &segment_of, 0.05);
    let refined = solve(&scene(
        "n_el = 2\nrefine = { above_rad = 0.05, n_el = 8, first_pass_steps = 1 }",
    ));
    let n_stubs = stubs(&flagged, &segment_of);
    assert_eq!(
        attr(&refined, "refined_segments"),
        (flagged.len() - n_stubs) as i64
    );
    assert_eq!(attr(&refined, "refine_first_pass_steps"), 1);
    assert_eq!(refined.steps.len(), 2);
}

/// A first pass that stops early says so in the record's warnings (here
/// Newton gets two iterations, no cuts, no path control (whose gradient flow
/// would converge) and no fallback: nothing converges).
#[test]
fn a_first_pass_that_stops_is_reported() {
    let mut spec = scene("n_el = 2\nrefine = { above_rad = 0.05, first_pass_steps = 1 }");
    if let SceneSpec::Cell(c) = &mut spec {
        c.solver.newton.max_iterations = 2;
        c.solver.stepping.max_cuts = 0;
        c.solver.stepping.path_tolerance = f64::INFINITY;
        c.solver.fallback = false;
    }
    let rec = run_scene("t", &spec, &mut |_| {}, None).unwrap();
    assert_eq!(attr(&rec, "refined_segments"), 0);
    assert!(
        rec.warnings.iter().any(|w| w.starts_with(
            "the refinement's first pass stopped after 0 of its 1 steps (no convergence at load factor 1.0000"
        )),
        "{:?}",
        rec.warnings
    );
}

/// A threshold above every element's rotation flags nothing: the record is
/// the plain load path (same mesh and energies), with `refined_segments = 0`.
#[test]
fn nothing_flagged_is_the_plain_path() {
    let plain = solve(&scene("n_el = 2"));
    let refined = solve(&scene("n_el = 2\nrefine = { above_rad = 10.0, n_el = 8 }"));
    assert_eq!(attr(&refined, "refined_segments"), 0);
    assert_eq!(refined.mesh.n_elements(), plain.mesh.n_elements());
    for (a, b) in plain.steps.iter().zip(&refined.steps) {
        assert_eq!(a.energy, b.energy);
    }
}

/// The size check of a refined scene takes the bound where every segment
/// is refined: the estimate of uniform `refine.n_el`.
#[test]
fn the_size_estimate_bounds_the_refined_mesh() {
    let est = |network: &str| match scene(network) {
        SceneSpec::Cell(c) => c.network.estimate(&c.domain, c.material.radius_um),
        _ => unreachable!(),
    };
    let refined = est("n_el = 2\nrefine = { above_rad = 0.05, n_el = 8 }");
    let uniform = est("n_el = 8");
    assert_eq!(refined.elements, uniform.elements);
    assert_eq!(refined.bytes, uniform.bytes);
    assert!(est("n_el = 2").elements < refined.elements);
}

/// Bad refinement settings name the field and the rule.
#[test]
fn bad_refinement_is_refused() {
    let err = |network: &str| match parse(network) {
        Ok(spec) => spec.validate().unwrap_err().to_string(),
        Err(e) => e.to_string(),
    };
    let e = err("n_el = 4\nrefine = { above_rad = 0.05, n_el = 4 }");
    assert!(
        e.contains("network.refine.n_el") && e.contains("(network.n_el = 4, 64]"),
        "{e}"
    );
    let e = err("refine = { above_rad = -1.0 }");
    assert!(e.contains("network.refine.above_rad"), "{e}");
    let e = err("refine = { above = 0.1 }");
    assert!(e.contains("above"), "{e}");
    let e = err("refine = { above_rad = 0.05, first_pass_steps = 0 }");
    assert!(e.contains("network.refine.first_pass_steps"), "{e}");
}

/// The model sentence of a report names the refinement of a sweep with
/// `network.refine`, and the adaptive rule where it is used.
#[test]
fn the_report_model_names_the_refinement() {
    use fibernet_sweep::plan::SweepSpec;
    let sweep = |network: &str| {
        let text = format!(
            "name = \"r\"\nseeds = [1]\n[network]\nconcentration_mg_ml = 3.0\n{network}\n\
             [contraction]\nmax = 0.1\nstep = 0.1\n[single_cell]\naspect_ratios = [1.0]\n"
        );
        match SweepSpec::from_toml(&text).unwrap() {
            SweepSpec::Cell(c) => c.describe_model(2.0),
            _ => panic!("a cell sweep"),
        }
    };
    let plain = sweep("n_el = 4");
    assert!(plain.contains(", 4 elements per segment,"), "{plain}");
    let refined = sweep("n_el = 2\nrefine = { above_rad = 0.1 }");
    assert!(
        refined.contains(
            "2 elements per segment and 8 in the segments whose elements rotated more than 0.1 rad \
             against their chords in a 2-step first pass"
        ),
        "{refined}"
    );
    let adaptive = sweep("element_length_um = 0.5");
    assert!(
        adaptive.contains("ceil(length / 0.5 um) elements per segment (2 to 4)"),
        "{adaptive}"
    );
}
