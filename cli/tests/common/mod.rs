//! Helpers shared by the program's integration tests.

use std::path::Path;
use std::process::Command;

/// Runs `granular SCENE --quiet --output OUT`, which must succeed and, being quiet,
/// print nothing on stderr; returns its report (stdout).
pub fn run(scene: &Path, out: &Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg(scene)
        .arg("--quiet")
        .arg("--output")
        .arg(out)
        .output()
        .expect("the binary runs");
    assert!(
        o.status.success(),
        "granular failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        o.stderr.is_empty(),
        "--quiet printed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("utf-8 report")
}
