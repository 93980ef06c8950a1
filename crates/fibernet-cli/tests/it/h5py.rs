//! The h5py round trip of the file layout (`tests/h5py_roundtrip.py`) from
//! `cargo test`: ignored by default, since the README's test command runs
//! on a machine with only Rust; `.ci/run` runs the script itself in a
//! virtualenv it makes. Run it here with
//! `FIBERNET_PYTHON=.venv/bin/python cargo test --release -p fibernet-cli --test it h5py -- --ignored`:
//! a Python without h5py, numpy or meshio then fails it, never skips it.

use std::path::Path;
use std::process::Command;

#[test]
#[ignore = "needs a Python with h5py, numpy and meshio; .ci/run runs tests/h5py_roundtrip.py itself"]
fn h5py_round_trip() {
    let python = std::env::var("FIBERNET_PYTHON").unwrap_or_else(|_| "python3".into());
    let have = Command::new(&python)
        .args(["-c", "import h5py, numpy, meshio"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        have,
        "{python} cannot import h5py, numpy and meshio: set FIBERNET_PYTHON to one that can"
    );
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
