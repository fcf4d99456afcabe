//! Build-level guarantees: the core builds without `std`, and trajectories have the
//! same bits whatever the optimisation level.

use std::process::Command;

#[path = "../examples/golden_hash.rs"]
mod golden_hash;

fn cargo(args: &[&str]) -> std::process::Output {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(args);
    if args[0] != "tree" {
        // A separate target directory: the outer `cargo test` holds the main one.
        cmd.args([
            "--target-dir",
            concat!(env!("CARGO_MANIFEST_DIR"), "/target/nested"),
        ]);
    }
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs")
}

#[test]
fn core_builds_without_std() {
    // `cargo build --no-default-features` at the workspace root builds the core, the
    // C ABI and the CLI in one build, whose features unify: the core must come out
    // of it without `std`. The resolution shows that without compiling the CLI ...
    let tree = cargo(&[
        "tree",
        "--no-default-features",
        "-e",
        "features",
        "-i",
        "granular",
    ]);
    let tree_text = String::from_utf8_lossy(&tree.stdout);
    assert!(
        tree.status.success() && tree_text.starts_with("granular v"),
        "cargo tree failed:\n{}",
        String::from_utf8_lossy(&tree.stderr)
    );
    assert!(
        !tree_text.contains("granular feature \"std\""),
        "`cargo build --no-default-features` would build the core with std:\n{tree_text}"
    );
    // ... and the core itself compiles as `no_std` (`#![no_std]` without the feature).
    let out = cargo(&[
        "build",
        "--lib",
        "-p",
        "granular",
        "--no-default-features",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "no_std build failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn same_bits_in_debug_and_release() {
    let here: Vec<String> = golden_hash::golden_scenes()
        .into_iter()
        .map(|(name, scene, k)| {
            let mut s = granular::Simulation::new(&scene).expect("valid scene");
            s.advance_collisions(k);
            format!("{name} {:016x}", s.state_hash())
        })
        .collect();
    for profile in ["dev", "release"] {
        let out = cargo(&[
            "run",
            "--quiet",
            "--example",
            "golden_hash",
            "--profile",
            profile,
        ]);
        assert!(
            out.status.success(),
            "{profile}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines: Vec<String> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(String::from)
            .collect();
        assert_eq!(
            lines, here,
            "profile {profile} computed different bits than the test build"
        );
    }
}
