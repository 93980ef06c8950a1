//! `fibernet run --network` end to end: every verification example in
//! `data/examples/` runs through the binary, and the HDF5 it writes is read
//! back and checked against the closed-form answer; bad input fails cleanly.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common;
use common::field_path;

use fibernet_core::params::NetworkSpec;
use fibernet_store::{attr_str, ResultFile};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/examples")
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("test", name)
}

struct Out {
    code: i32,
    stderr: String,
}

fn fibernet(args: &[&str]) -> Out {
    let o = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(args)
        .output()
        .unwrap();
    Out {
        code: o.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// Run an example (or a JSON file) and open what it wrote.
fn run(input: &Path, out: &Path) -> ResultFile {
    let o = fibernet(&[
        "run",
        "--network",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    ResultFile::open(out).unwrap()
}

/// The field `name` of the last stored step; `displacement` as
/// `(ux, uy, theta)` per node.
fn last_row(f: &ResultFile, scene: &str, name: &str) -> Vec<f64> {
    let last = f.groups(&format!("scenes/{scene}/fields")).unwrap().len() - 1;
    let (v, _) = f.f64s(&field_path(scene, last, name)).unwrap();
    if name != "displacement" {
        return v;
    }
    let (theta, _) = f.f64s(&field_path(scene, last, "theta")).unwrap();
    theta
        .iter()
        .enumerate()
        .flat_map(|(i, t)| [v[2 * i], v[2 * i + 1], *t])
        .collect()
}

fn spec(name: &str) -> NetworkSpec {
    NetworkSpec::from_json(&std::fs::read_to_string(examples().join(name)).unwrap()).unwrap()
}

#[test]
fn examples_match_closed_form() {
    let dir = scratch("examples");

    // Axial bar: N = E A u / L (1e-9, the solver's tolerance), energy
    // E A u^2 / (2 L) (5e-12), as closed_form.rs; measured 2.1e-14 and
    // 4.3e-14.
    let f = run(&examples().join("axial-bar.json"), &dir.join("bar.h5"));
    let sec = spec("axial-bar.json").material.section();
    let (l, u) = (10.0, 0.01);
    let r = last_row(&f, "axial-bar", "reaction");
    assert!(
        (r[12] / (sec.ea * u / l) - 1.0).abs() < 1e-9,
        "reaction {}",
        r[12]
    );
    let e = last_row(&f, "axial-bar", "energy");
    let stretch: f64 = e.chunks(3).map(|c| c[0]).sum();
    println!(
        "axial bar: reaction {:.1e}, energy {:.1e} off",
        r[12] / (sec.ea * u / l) - 1.0,
        stretch / (sec.ea * u * u / (2.0 * l)) - 1.0
    );
    assert!((stretch / (sec.ea * u * u / (2.0 * l)) - 1.0).abs() < 5e-12);

    // Cantilevers under a small tip load, against P L^3 / (3 E I) (+ P L /
    // (k_s G A)) with the section constants computed here from E = 2e8 Pa
    // (= pN / um^2), nu = 0.3 and the radius, not by the library. The
    // elements are nodally exact in linear theory; the corotational
    // solution differs by the geometric nonlinearity, of the order of the
    // squared tip rotation (about 1e-10 here; measured 1.0e-10 and
    // 3.2e-11): bounds 1e-8 and 1e-9.
    let (e_mod, nu): (f64, f64) = (2e8, 0.3);
    let pi = std::f64::consts::PI;
    let f = run(
        &examples().join("cantilever-euler-bernoulli.json"),
        &dir.join("eb.h5"),
    );
    let (r, l, p): (f64, f64, f64) = (0.1, 10.0, 0.004712388980384691);
    let ei = e_mod * pi * r.powi(4) / 4.0;
    let expected = p * l.powi(3) / (3.0 * ei);
    assert!(
        (expected / 1e-4 - 1.0).abs() < 1e-12,
        "the example's load gives 1e-4 um"
    );
    let d = last_row(&f, "cantilever-euler-bernoulli", "displacement");
    assert!(
        (d[13] / expected - 1.0).abs() < 1e-8,
        "tip {} vs {expected}: {:e}",
        d[13],
        d[13] / expected - 1.0
    );

    let f = run(
        &examples().join("cantilever-timoshenko-thick.json"),
        &dir.join("tim.h5"),
    );
    let (r, l, p): (f64, f64, f64) = (0.25, 1.0, 10.0);
    let (area, inertia) = (pi * r * r, pi * r.powi(4) / 4.0);
    let g_mod = e_mod / (2.0 * (1.0 + nu));
    let k_s = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let expected = p * l.powi(3) / (3.0 * e_mod * inertia) + p * l / (k_s * g_mod * area);
    let d = last_row(&f, "cantilever-timoshenko-thick", "displacement");
    assert!(
        (d[13] / expected - 1.0).abs() < 1e-9,
        "tip {} vs {expected}: {:e}",
        d[13],
        d[13] / expected - 1.0
    );

    // Elastica, alpha = 10, 16 elements: tip within 1e-3 L of the closed form.
    let f = run(&examples().join("elastica.json"), &dir.join("elastica.h5"));
    let (xr, yr, _) = fibernet_core::reference::elastica_tip(10.0);
    let d = last_row(&f, "elastica", "displacement");
    let (x, y) = ((10.0 + d[48]) / 10.0, d[49] / 10.0);
    assert!(
        (x - xr).hypot(y - yr) < 1e-3,
        "tip ({x}, {y}) vs ({xr}, {yr})"
    );

    // Euler buckling: the axial force at the end is P_cr within 2 %.
    let f = run(
        &examples().join("euler-buckling.json"),
        &dir.join("buckling.h5"),
    );
    let sec = spec("euler-buckling.json").material.section();
    let p_cr = std::f64::consts::PI.powi(2) * sec.ei / (4.0 * 100.0);
    let r = last_row(&f, "euler-buckling", "reaction");
    assert!(
        (-r[48] / p_cr - 1.0).abs() < 0.02,
        "P / P_cr = {}",
        -r[48] / p_cr
    );
    let (conv, shape) = f.u32s("scenes/euler-buckling/steps/iterations").unwrap();
    assert_eq!(shape, vec![40]);
    assert!(conv.iter().all(|&i| i > 0));

    // Snap-through: the arch ends inverted, every step converged.
    let f = run(
        &examples().join("snap-through-arch.json"),
        &dir.join("arch.h5"),
    );
    let d = last_row(&f, "snap-through-arch", "displacement");
    assert!(d[31] < -1.0, "apex {}", d[31]);
    let attrs = f.attrs("scenes/snap-through-arch").unwrap();
    assert_eq!(attr_str(&attrs, "status").as_deref(), Some("complete"));
    // Its snap against the limit load: the force path's first limit point
    // (between the last stable state and the one the flow reached) holds
    // the largest apex force of the same arch under displacement control
    // of its apex (0.01 um steps), its snap load (measured 89.52 pN in
    // [89.36, 89.77] pN). The 2e-3 allows for the samples' maximum lying
    // below the true one.
    let before = f
        .f64s("scenes/snap-through-arch/limit_points/load_factor_before")
        .unwrap()
        .0;
    let after = f
        .f64s("scenes/snap-through-arch/limit_points/load_factor")
        .unwrap()
        .0;
    assert!(!before.is_empty(), "the force path crosses a limit point");
    let p_full = 133.0;
    let (p_before, p_after) = (before[0] * p_full, after[0] * p_full);
    let mut dc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(examples().join("snap-through-arch.json")).unwrap(),
    )
    .unwrap();
    dc.as_object_mut().unwrap().remove("forces");
    dc["prescribed"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"node": 10, "uy": -1.25}));
    dc["steps"] = 125.into();
    let dc_path = dir.join("arch-dc.json");
    std::fs::write(&dc_path, dc.to_string()).unwrap();
    let g = run(&dc_path, &dir.join("arch-dc.h5"));
    let apex_force: Vec<f64> = (0..125)
        .map(|k| -g.f64s(&field_path("arch-dc", k, "reaction")).unwrap().0[31])
        .collect();
    let k = (1..apex_force.len())
        .find(|&k| apex_force[k] < apex_force[k - 1])
        .expect("the arch has a limit point under displacement control");
    let p_snap = apex_force[k - 1];
    assert!(
        p_before <= p_snap * (1.0 + 2e-3) && p_snap <= p_after * (1.0 + 2e-3),
        "snap load {p_snap} pN outside the force path's limit point [{p_before}, {p_after}] pN"
    );

    // Random frame: Newton and FIRE agree on the energy (1e-11, two solves;
    // measured 1.3e-15).
    let f = run(
        &examples().join("random-frame.json"),
        &dir.join("rf-newton.h5"),
    );
    let en: f64 = last_row(&f, "random-frame", "energy").iter().sum();
    let mut s = spec("random-frame.json");
    s.solver.method = fibernet_core::params::SolverMethod::Fire;
    let fire_json = dir.join("random-frame.json");
    std::fs::write(&fire_json, serde_json::to_string(&s).unwrap()).unwrap();
    let f = run(&fire_json, &dir.join("rf-fire.h5"));
    let ef: f64 = last_row(&f, "random-frame", "energy").iter().sum();
    println!(
        "random frame: Newton {en}, FIRE {ef}: {:.1e}",
        ef / en - 1.0
    );
    assert!(((en - ef) / en).abs() < 1e-11, "Newton {en} vs FIRE {ef}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn file_layout_has_the_documented_shapes() {
    let dir = scratch("layout");
    let f = run(&examples().join("random-frame.json"), &dir.join("rf.h5"));
    let s = spec("random-frame.json");
    let (n, m, st) = (
        s.nodes.len() as u64,
        s.elements.len() as u64,
        s.steps as u64,
    );
    let sc = "scenes/random-frame";
    for (name, shape) in [
        ("mesh/nodes", vec![n, 2]),
        ("steps/load_factor", vec![st]),
        ("steps/load", vec![st]),
        ("steps/total_energy", vec![st]),
        ("steps/residual", vec![st]),
        ("steps/energy_change", vec![st]),
    ] {
        assert_eq!(f.f64s(&format!("{sc}/{name}")).unwrap().1, shape, "{name}");
    }
    assert_eq!(f.groups(&format!("{sc}/fields")).unwrap().len() as u64, st);
    for k in 0..st as usize {
        for (name, shape) in [
            ("displacement", vec![n, 2]),
            ("theta", vec![n]),
            ("energy", vec![m, 3]),
            ("axial_strain", vec![m]),
            ("reaction", vec![n, 3]),
        ] {
            let p = field_path("random-frame", k, name);
            assert_eq!(f.f64s(&p).unwrap().1, shape, "{p}");
        }
    }
    for (name, shape) in [
        ("mesh/elements", vec![m, 2]),
        ("steps/iterations", vec![st]),
        ("steps/levels", vec![st]),
        ("steps/cuts", vec![st]),
        ("steps/factorizations", vec![st]),
        ("steps/negative_pivots", vec![st]),
        ("steps/final_negative_pivots", vec![st]),
        ("steps/escapes", vec![st]),
    ] {
        assert_eq!(f.u32s(&format!("{sc}/{name}")).unwrap().1, shape, "{name}");
    }
    assert_eq!(
        f.strings(&format!("{sc}/steps/method")).unwrap().len() as u64,
        st
    );
    let (lf, _) = f.f64s(&format!("{sc}/steps/load_factor")).unwrap();
    assert!((lf[0] - 1.0 / 8.0).abs() < 1e-15 && (lf[7] - 1.0).abs() < 1e-15);
    let root = f.attrs("/").unwrap();
    assert_eq!(attr_str(&root, "format").as_deref(), Some("fibernet"));
    assert_eq!(
        root.get("format_version").and_then(|v| v.as_i64()),
        Some(fibernet_store::FORMAT_VERSION)
    );
    assert!(attr_str(&f.attrs("config").unwrap(), "json")
        .unwrap()
        .contains("\"elements\""));
    std::fs::remove_dir_all(dir).ok();
}

/// A solver failure exits with code 3, names the step, the load factor and the
/// residual history, and the file keeps the converged steps with status
/// failed. The failure group is read back and held to itself and to the
/// steps, not to a step number: the failed step follows the last converged
/// one, the converged load factor is that step's to the bit, every cause
/// (`failure/cause_*`) lies between it and the failed step's target, and
/// plain Newton's cause is its first non-positive pivot.
#[test]
fn solver_failure_keeps_converged_steps() {
    use hdf5_pure::AttrValue;
    let dir = scratch("failure");
    let mut s = spec("snap-through-arch.json");
    s.solver.method = fibernet_core::params::SolverMethod::PlainNewton;
    let input = dir.join("arch-plain.json");
    std::fs::write(&input, serde_json::to_string(&s).unwrap()).unwrap();
    let out = dir.join("arch-plain.h5");
    let o = fibernet(&[
        "run",
        "--network",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(o.code, 3, "{}", o.stderr);
    let f = ResultFile::open(&out).unwrap();
    let a = f.attrs("scenes/arch-plain").unwrap();
    assert_eq!(attr_str(&a, "status").as_deref(), Some("failed"));
    assert!(attr_str(&a, "error")
        .unwrap()
        .contains("non-positive pivot"));
    let fa = f.attrs("scenes/arch-plain/failure").unwrap();
    let int = |k: &str| match fa.get(k) {
        Some(AttrValue::I64(v)) => *v as usize,
        other => panic!("failure attribute {k}: {other:?}"),
    };
    let real = |k: &str| match fa.get(k) {
        Some(AttrValue::F64(v)) => *v,
        other => panic!("failure attribute {k}: {other:?}"),
    };
    let (step, steps) = (int("step"), int("steps"));
    let lf = f.f64s("scenes/arch-plain/steps/load_factor").unwrap().0;
    assert_eq!(steps, 10);
    assert_eq!(
        step,
        lf.len() + 1,
        "the failed step follows the converged ones"
    );
    assert!(step > 1, "the arch carries load before it snaps");
    // The message names the scene, the step, the load factors and the
    // residual history (README, exit codes).
    for part in [
        format!("arch-plain: solver failed at step {step} of {steps}"),
        format!(
            "(load factor {:.6}; last converged {:.6}",
            step as f64 / 10.0,
            lf[lf.len() - 1]
        ),
        "residual history [".to_string(),
    ] {
        assert!(o.stderr.contains(&part), "`{part}` not in {}", o.stderr);
    }
    // The converged steps are the path's first ones, each with its fields.
    for (k, &x) in lf.iter().enumerate() {
        assert!(
            (x - (k + 1) as f64 / steps as f64).abs() < 1e-12,
            "step {}: {x}",
            k + 1
        );
    }
    assert_eq!(
        f.groups("scenes/arch-plain/fields").unwrap().len(),
        lf.len()
    );
    assert!(
        o.stderr.contains(&format!("step {step} of {steps}"))
            && o.stderr.contains("residual history"),
        "{}",
        o.stderr
    );
    let (converged, failed) = (real("converged_load_factor"), real("load_factor"));
    assert_eq!(converged.to_bits(), lf.last().unwrap().to_bits());
    let target = step as f64 / steps as f64;
    assert!(
        converged < failed && failed <= target + 1e-12,
        "{converged} < {failed} <= {target}"
    );
    let codes = f
        .strings("scenes/arch-plain/failure/cause_failure")
        .unwrap();
    let methods = f.strings("scenes/arch-plain/failure/cause_method").unwrap();
    let at = f
        .f64s("scenes/arch-plain/failure/cause_load_factor")
        .unwrap()
        .0;
    assert!(!codes.is_empty());
    assert_eq!((methods.len(), at.len()), (codes.len(), codes.len()));
    assert!(codes.iter().all(|c| c == "non_positive_pivot"), "{codes:?}");
    assert!(
        at.iter().all(|&x| converged < x && x <= target + 1e-12),
        "{at:?}"
    );
    let history = f
        .f64s("scenes/arch-plain/failure/residual_history")
        .unwrap()
        .0;
    assert!(!history.is_empty() && history.iter().all(|r| r.is_finite() && *r >= 0.0));
    std::fs::remove_dir_all(dir).ok();
}

/// Every kind of bad input gives exit code 1, a message naming the field and
/// the rule, no panic, and no output file.
#[test]
fn bad_input_is_refused_with_a_clear_error() {
    let dir = scratch("bad");
    let base: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(examples().join("axial-bar.json")).unwrap())
            .unwrap();
    type Edit = fn(&mut serde_json::Value);
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "missing",
            |v| {
                v.as_object_mut().unwrap().remove("steps");
            },
            "missing field `steps`",
        ),
        (
            "unknown",
            |v| {
                v["stepz"] = 3.into();
            },
            "unknown field `stepz`",
        ),
        (
            "range",
            |v| {
                v["elements"][0][1] = 99.into();
            },
            "elements[0][1]: node id must be < 5",
        ),
        (
            "zero-length",
            |v| {
                v["nodes"][1] = serde_json::json!([0.0, 0.0]);
            },
            "elements[0]: has zero length",
        ),
        (
            "duplicate",
            |v| {
                v["elements"]
                    .as_array_mut()
                    .unwrap()
                    .push(serde_json::json!([1, 0]));
            },
            "elements[4]: duplicates",
        ),
        (
            "modulus",
            |v| {
                v["material"]["young_modulus_pa"] = (-1.0).into();
            },
            "material.young_modulus_pa: must lie in [1e-3, 1e15] Pa",
        ),
        (
            "radius",
            |v| {
                v["material"]["radius_um"] = 0.0.into();
            },
            "material.radius_um: must lie in (0, 1000] um",
        ),
        (
            "poisson",
            |v| {
                v["material"]["poisson_ratio"] = 0.5.into();
            },
            "material.poisson_ratio: must lie in (-1, 0.5), got 0.5",
        ),
        (
            "steps",
            |v| {
                v["steps"] = 0.into();
            },
            "steps: must lie in [1, 10000], got 0",
        ),
        (
            "fixed-range",
            |v| {
                v["fixed"] = serde_json::json!([7]);
            },
            "fixed[0]: node id must be < 5",
        ),
        (
            "floppy",
            |v| {
                v["fixed"] = serde_json::json!([]);
                v["prescribed"] = serde_json::json!([{"node": 4, "ux": 0.01}]);
            },
            "floppy structure",
        ),
        (
            "beam",
            |v| {
                v["material"]["beam"] = "bernoulli".into();
            },
            "unknown variant `bernoulli`",
        ),
        (
            "negative-id",
            |v| {
                v["fixed"] = serde_json::json!([-1]);
            },
            "invalid value: integer `-1`",
        ),
    ];
    for (name, edit, expected) in cases {
        let mut v = base.clone();
        edit(&mut v);
        let input = dir.join(format!("{name}.json"));
        std::fs::write(&input, v.to_string()).unwrap();
        let out = dir.join(format!("{name}.h5"));
        let o = fibernet(&[
            "run",
            "--network",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.code, 1, "{name}: {}", o.stderr);
        assert!(
            o.stderr.contains(expected),
            "{name}: expected `{expected}` in: {}",
            o.stderr
        );
        assert!(!o.stderr.contains("panicked"), "{name}: {}", o.stderr);
        assert!(!out.exists(), "{name}: wrote an output file");
    }
    // Not a file at all.
    let o = fibernet(&[
        "run",
        "--network",
        "/nonexistent/x.json",
        "-o",
        dir.join("x.h5").to_str().unwrap(),
    ]);
    assert_eq!(o.code, 1);
    assert!(
        o.stderr.contains("cannot read /nonexistent/x.json"),
        "{}",
        o.stderr
    );
    std::fs::remove_dir_all(dir).ok();
}
