//! Build-level guarantees: the core builds without `std`, and trajectories have the
//! same bits whatever the optimisation level.

use std::process::Command;

#[path = "../examples/golden_hash.rs"]
mod golden_hash;

fn cargo(args: &[&str]) -> std::process::Output {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // A separate target directory: the outer `cargo test` holds the main one.
    Command::new(cargo)
        .args(args)
        .args([
            "--target-dir",
            concat!(env!("CARGO_MANIFEST_DIR"), "/target/nested"),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs")
}

#[test]
fn core_builds_without_std() {
    // rlib only: a no_std staticlib/cdylib would need a panic handler and allocator.
    let out = cargo(&[
        "rustc",
        "--lib",
        "--no-default-features",
        "--crate-type",
        "rlib",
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
