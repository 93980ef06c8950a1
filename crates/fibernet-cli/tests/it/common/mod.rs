//! Helpers shared by the end-to-end tests of the binary.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// A fresh scratch folder for one test.
pub fn scratch(prefix: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fibernet-{prefix}-{}-{name}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run the binary: exit code and standard error.
pub fn fibernet(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `fibernet CMD INPUT -o OUT -q` (run, sweep): exit code and standard error.
pub fn quiet(cmd: &str, input: &str, out: &str) -> (i32, String) {
    fibernet(&[cmd, input, "-o", out, "-q"])
}

/// `fibernet info FILE`: its standard output, after checking it succeeded.
pub fn info(file: &std::path::Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_fibernet"))
        .args(["info", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The path of the field `name` of stored step `step` (0-based) of `scene`.
pub fn field_path(scene: &str, step: usize, name: &str) -> String {
    format!(
        "scenes/{scene}/fields/{}/{name}",
        fibernet_store::keys::field_group(step)
    )
}
