//! The h5py round trip of the file layout (`tests/h5py_roundtrip.py`) from
//! `cargo test`, when a Python with h5py, numpy and meshio is on the PATH
//! (`.ci/run` always runs it in a virtualenv of its own). `FIBERNET_PYTHON`
//! names another interpreter.

use std::path::Path;
use std::process::Command;

#[test]
fn h5py_round_trip_when_python_has_h5py() {
    let python = std::env::var("FIBERNET_PYTHON").unwrap_or_else(|_| "python3".into());
    let have = Command::new(&python)
        .args(["-c", "import h5py, numpy, meshio"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !have {
        eprintln!("skipped: {python} with h5py, numpy and meshio not found (set FIBERNET_PYTHON)");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/h5py_roundtrip.py");
    let o = Command::new(&python)
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_fibernet"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains(" passed, 0 failed"), "{out}");
}
