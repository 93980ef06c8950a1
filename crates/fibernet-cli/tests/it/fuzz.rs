//! Hostile numbers in every numeric key of every scene kind (issue 25's
//! property test): each of a scene's numeric leaves, one at a time, set to
//! zero, a negative, NaN, plus and minus infinity, 1e300, 1e-300 and a huge
//! integer; random pairs of leaves with random such values; and random
//! pairs scaled by 0.3 to 3 (inputs that mostly solve). The seed is fixed,
//! so a failure is reproducible; each case is run as `fibernet run`.
//!
//! Every run must end in one of three ways, within a time bound:
//! - exit 1 with a message that names a field (the changed key, or the
//!   whole-scene rule it broke, such as the scene size);
//! - exit 3, a named solver or physical failure;
//! - exit 0, with finite energies and residuals in every stored step.
//!
//! Never a panic (101), an abort (134), a signal, or a run past the bound.

use crate::common;
use common::scratch;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand_chacha::rand_core::{RngCore, SeedableRng};

/// A base scene of each kind: small enough to solve in a fraction of a second.
const BASES: &[(&str, &str)] = &[
    (
        "cell",
        r#"
name = "f"
[domain]
width_um = 40.0
height_um = 40.0
[network]
concentration_mg_ml = 3.0
fiber_length_um = 10.0
seed = 3
n_el = 2
[material]
young_modulus_pa = 2e8
radius_um = 0.125
[cells]
aspect_ratio = 2.0
area_um2 = 50.0
[contraction]
max = 0.1
step = 0.05
[solver.stepping]
path_tolerance = 0.25
"#,
    ),
    (
        "shear",
        r#"
name = "f"
kind = "shear"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 2.0
seed = 1
n_el = 2
[strain]
max = 0.02
first = 0.005
steps = 3
"#,
    ),
    (
        "stretch",
        r#"
name = "f"
kind = "stretch"
[domain]
width_um = 100.0
height_um = 100.0
[network]
concentration_mg_ml = 2.0
seed = 1
n_el = 2
[strain]
max = 0.02
step = 0.01
"#,
    ),
    (
        "fiber",
        r#"
name = "f"
kind = "fiber"
length_um = 4.0
n_el = 8
[strain]
max = 0.2
first = 0.01
steps = 4
"#,
    ),
    (
        "neo_hookean",
        r#"
name = "f"
kind = "neo_hookean"
[domain]
width_um = 40.0
height_um = 40.0
[cells]
aspect_ratio = 1.0
[material]
mu_pa = 975.0
thickness_um = 25.0
[mesh]
h_hole_r0 = 0.5
h_far_r0 = 3.0
[contraction]
max = 0.2
step = 0.1
"#,
    ),
];

/// Wall-clock bound of one run: the bases solve in well under a second,
/// and a refused input takes milliseconds.
const BOUND: Duration = Duration::from_secs(30);

/// Every numeric leaf of `t`, as dotted paths.
fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(s) => leaves(s, &path, out),
            toml::Value::Integer(_) | toml::Value::Float(_) => out.push(path),
            _ => {}
        }
    }
}

fn set(t: &mut toml::Table, path: &str, v: toml::Value) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap();
    let mut cur = t;
    for p in parts {
        cur = cur.get_mut(p).unwrap().as_table_mut().unwrap();
    }
    cur.insert(last.to_string(), v);
}

/// The hostile values for a leaf that holds `like` (integers get integers
/// too, as a user would write them).
fn hostile(like: &toml::Value) -> Vec<toml::Value> {
    let mut v: Vec<toml::Value> = [
        0.0,
        -1.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        1e-300,
    ]
    .into_iter()
    .map(toml::Value::Float)
    .collect();
    if like.is_integer() {
        v.extend([0, -1, 1 << 40].map(toml::Value::Integer));
    }
    v
}

/// How one run ended.
struct Outcome {
    code: Option<i32>,
    stderr: String,
    seconds: f64,
}

fn run(scene: &Path, out: &Path) -> Outcome {
    run_args(&["run", scene.to_str().unwrap()], out)
}

/// `fibernet <first> -o OUT -q --max-memory-gb 1` within [`BOUND`].
fn run_args(first: &[&str], out: &Path) -> Outcome {
    let start = Instant::now();
    let mut args: Vec<&str> = first.to_vec();
    args.extend(["-o", out.to_str().unwrap(), "-q", "--max-memory-gb", "1"]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut stderr)
                .ok();
            return Outcome {
                code: status.code(),
                stderr,
                seconds: start.elapsed().as_secs_f64(),
            };
        }
        if start.elapsed() > BOUND {
            child.kill().ok();
            child.wait().ok();
            return Outcome {
                code: None,
                stderr: format!("killed after {} s", BOUND.as_secs()),
                seconds: start.elapsed().as_secs_f64(),
            };
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Why `o` (of a run with `changed` keys) is not acceptable, if it is not.
fn judge(o: &Outcome, changed: &[String], out: &Path) -> Option<String> {
    match o.code {
        Some(1) => {
            // A field named: the changed key by its dotted path, its table
            // (a rule between fields of it, such as a square shear box), or
            // a whole-scene rule.
            let named = changed.iter().any(|p| {
                let table = p.split('.').next().unwrap();
                o.stderr.contains(p.as_str()) || o.stderr.contains(&format!("{table}:"))
            }) || ["scene size", "rigid"].iter().any(|w| o.stderr.contains(w));
            (!named).then(|| format!("exit 1 without a named field: {}", o.stderr.trim()))
        }
        Some(3) => (!(o.stderr.contains("solver failed at step")
            || o.stderr.contains("unphysical")))
        .then(|| format!("exit 3 without a named failure: {}", o.stderr.trim())),
        Some(0) => {
            let f = match fibernet_store::ResultFile::open(out) {
                Ok(f) => f,
                Err(e) => return Some(format!("exit 0 but the output cannot be read: {e}")),
            };
            let id = match f.scene_ids().ok().and_then(|ids| ids.into_iter().next()) {
                Some(id) => id,
                None => return Some("exit 0 but no scene in the output".into()),
            };
            let rec = match f.record(&id, false) {
                Ok(r) => r,
                Err(e) => return Some(format!("exit 0 but no record: {e}")),
            };
            let bad = rec
                .steps
                .iter()
                .position(|s| !(s.energy.is_finite() && s.residual.is_finite()));
            bad.map(|k| {
                format!(
                    "exit 0 with a non-finite energy or residual at step {}",
                    k + 1
                )
            })
        }
        Some(c) => Some(format!(
            "exit {c}: {}",
            o.stderr.lines().take(2).collect::<Vec<_>>().join(" | ")
        )),
        None => Some(format!(
            "no exit code (signal or time bound): {}",
            o.stderr.trim()
        )),
    }
}

#[test]
fn hostile_numbers_in_every_key_end_cleanly() {
    let dir = scratch("fuzz", "keys");
    let start = Instant::now();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
    let mut failures = Vec::new();
    let mut runs = 0;
    let (mut refused, mut failed, mut solved) = (0, 0, 0);
    for (kind, base) in BASES {
        let table: toml::Table = base.parse().unwrap();
        let mut paths = Vec::new();
        leaves(&table, "", &mut paths);
        // One key at a time, every hostile value.
        let mut cases: Vec<Vec<(String, toml::Value)>> = Vec::new();
        for p in &paths {
            let like = {
                let mut cur = &table;
                let parts: Vec<&str> = p.split('.').collect();
                for q in &parts[..parts.len() - 1] {
                    cur = cur[*q].as_table().unwrap();
                }
                cur[parts[parts.len() - 1]].clone()
            };
            for v in hostile(&like) {
                cases.push(vec![(p.clone(), v)]);
            }
        }
        // Random pairs of keys with random hostile values.
        for _ in 0..12 {
            let pick = |rng: &mut rand_chacha::ChaCha8Rng| {
                let p = paths[(rng.next_u32() as usize) % paths.len()].clone();
                let vs = hostile(&toml::Value::Float(0.0));
                (p, vs[(rng.next_u32() as usize) % vs.len()].clone())
            };
            let (a, b) = (pick(&mut rng), pick(&mut rng));
            cases.push(vec![a, b]);
        }
        // Random pairs of keys scaled by odd but plausible factors: inputs
        // that mostly pass validation and solve.
        for _ in 0..10 {
            let mut case = Vec::new();
            for _ in 0..2 {
                let p = paths[(rng.next_u32() as usize) % paths.len()].clone();
                let f = [0.3, 0.5, 2.0, 3.0][(rng.next_u32() % 4) as usize];
                let mut cur = &table;
                let parts: Vec<&str> = p.split('.').collect();
                for q in &parts[..parts.len() - 1] {
                    cur = cur[*q].as_table().unwrap();
                }
                let v = match &cur[parts[parts.len() - 1]] {
                    toml::Value::Integer(i) => {
                        toml::Value::Integer(((*i as f64) * f).round() as i64)
                    }
                    toml::Value::Float(x) => toml::Value::Float(x * f),
                    other => other.clone(),
                };
                case.push((p, v));
            }
            cases.push(case);
        }
        for case in cases {
            let mut t = table.clone();
            for (p, v) in &case {
                set(&mut t, p, v.clone());
            }
            let scene = dir.join(format!("{kind}-{runs}.toml"));
            let out = dir.join(format!("{kind}-{runs}.h5"));
            std::fs::write(&scene, toml::to_string(&t).unwrap()).unwrap();
            let o = run(&scene, &out);
            runs += 1;
            match o.code {
                Some(1) => refused += 1,
                Some(3) => failed += 1,
                Some(0) => solved += 1,
                _ => {}
            }
            let changed: Vec<String> = case.iter().map(|(p, _)| p.clone()).collect();
            if let Some(why) = judge(&o, &changed, &out) {
                failures.push(format!(
                    "{kind} {:?} ({:.1} s): {why}",
                    case.iter()
                        .map(|(p, v)| format!(
                            "{p} = {}",
                            v.as_float().map_or(v.to_string(), |x| format!("{x:e}"))
                        ))
                        .collect::<Vec<_>>(),
                    o.seconds
                ));
            }
            std::fs::remove_file(&out).ok();
            std::fs::remove_file(fibernet_store::xdmf::path_for(&out)).ok();
        }
    }
    eprintln!(
        "{runs} runs in {:.0} s: {refused} refused, {failed} named failures, {solved} solved",
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {runs} runs:\n{}",
        failures.len(),
        failures.join("\n")
    );
    std::fs::remove_dir_all(dir).ok();
}

/// Every numeric leaf of a JSON value, as paths of keys and indices.
fn json_leaves(v: &serde_json::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                path.push(k.clone());
                json_leaves(x, path, out);
                path.pop();
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(i.to_string());
                json_leaves(x, path, out);
                path.pop();
            }
        }
        serde_json::Value::Number(_) => out.push(path.clone()),
        _ => {}
    }
}

/// The same for a network in the JSON format (`run --network`): every
/// numeric leaf of the snap-through arch example (node coordinates,
/// element and node indices, material, loads, steps) set to 0, -1, 1e300,
/// 1e-300, 0.5 and a huge integer (JSON has no NaN or infinity). A refusal
/// must name the table or list the value sits in.
#[test]
fn hostile_numbers_in_a_json_network_end_cleanly() {
    let dir = scratch("fuzz", "json");
    let start = Instant::now();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/snap-through-arch.json"
    ))
    .unwrap();
    let base: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut paths = Vec::new();
    json_leaves(&base, &mut Vec::new(), &mut paths);
    let values = [
        serde_json::json!(0),
        serde_json::json!(-1),
        serde_json::json!(1e300),
        serde_json::json!(1e-300),
        serde_json::json!(0.5),
        serde_json::json!(1u64 << 40),
    ];
    let mut failures = Vec::new();
    let mut runs = 0;
    for p in &paths {
        for v in &values {
            let mut j = base.clone();
            let mut cur = &mut j;
            for k in p {
                cur = match cur {
                    serde_json::Value::Object(m) => m.get_mut(k).unwrap(),
                    serde_json::Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
                    _ => unreachable!(),
                };
            }
            *cur = v.clone();
            let net = dir.join(format!("n{runs}.json"));
            let out = dir.join(format!("n{runs}.h5"));
            std::fs::write(&net, j.to_string()).unwrap();
            let o = run_args(&["run", "--network", net.to_str().unwrap()], &out);
            runs += 1;
            let table = p[0].clone();
            let why = match o.code {
                // The list or table named, or the structure's own rule (a
                // part of the frame free to move rigidly names its nodes).
                Some(1) => (!(o.stderr.contains(&table) || o.stderr.contains("floppy structure")))
                    .then(|| format!("exit 1 without naming {table}: {}", o.stderr.trim())),
                _ => judge(&o, &[table], &out),
            };
            if let Some(why) = why {
                failures.push(format!("{} = {v}: {why}", p.join(".")));
            }
            std::fs::remove_file(&out).ok();
            std::fs::remove_file(fibernet_store::xdmf::path_for(&out)).ok();
        }
    }
    eprintln!("{runs} JSON runs in {:.0} s", start.elapsed().as_secs_f64());
    assert!(
        failures.is_empty(),
        "{} of {runs} runs:\n{}",
        failures.len(),
        failures.join("\n")
    );
    std::fs::remove_dir_all(dir).ok();
}
