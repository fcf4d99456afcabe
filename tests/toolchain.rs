//! Build-level guarantees: the core builds without `std`, and trajectories have the
//! same bits whatever the optimisation level.
//!
//! Both checks run nested cargo commands in one target directory that persists
//! across test runs (`target/nested`, or `nested` in `$CARGO_TARGET_DIR`: the outer
//! `cargo test` holds the main one),
//! and build only what they need: `cargo check` of the core without `std`, and the
//! golden-hash program (examples/golden_hash.rs) as a package of its own that
//! depends on the core alone. As an example of the root package it would also build
//! every dev-dependency (criterion, cbindgen, insta…) in both profiles: that cost
//! 331 s of a cold `cargo test`; the core alone costs about a tenth of it.
//!
//! The quick path compares the unoptimised dev profile with this optimised test
//! build. `GRANULAR_EXHAUSTIVE=1` (set by .ci/run) adds the release profile (fat
//! LTO, one codegen unit).

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "../examples/golden_hash.rs"]
mod golden_hash;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `nested` in the outer build's target directory (`$CARGO_TARGET_DIR` when that is
/// set, else `target/`).
fn nested_target() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root().join(dir).join("nested"),
        None => root().join("target/nested"),
    }
}

fn exhaustive() -> bool {
    std::env::var("GRANULAR_EXHAUSTIVE").is_ok_and(|v| v == "1")
}

fn cargo(dir: &Path, args: &[&str]) -> std::process::Output {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(args);
    if args[0] != "tree" {
        cmd.arg("--target-dir").arg(nested_target());
    }
    cmd.current_dir(dir).output().expect("cargo runs")
}

#[test]
fn core_builds_without_std() {
    // `cargo build --no-default-features` at the workspace root builds the core, the
    // C ABI and the CLI in one build, whose features unify: the core must come out
    // of it without `std`. The resolution shows that without compiling the CLI ...
    let tree = cargo(
        root(),
        &[
            "tree",
            "--no-default-features",
            "-e",
            "features",
            "-i",
            "granular",
        ],
    );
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
    // ... and the core itself compiles as `no_std` (`#![no_std]` without the
    // feature): type and name checking is where a use of `std` fails, so `cargo
    // check` proves it without code generation.
    let out = cargo(
        root(),
        &[
            "check",
            "--lib",
            "-p",
            "granular",
            "--no-default-features",
            "--quiet",
        ],
    );
    assert!(
        out.status.success(),
        "no_std check failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The `[profile.NAME]` section of the workspace manifest, verbatim (empty if
/// there is none), so the nested package builds with the workspace's settings.
fn profile_section(manifest: &str, name: &str) -> String {
    let head = format!("[profile.{name}]");
    let Some(start) = manifest.find(&head) else {
        return String::new();
    };
    let rest = &manifest[start + head.len()..];
    let end = rest.find("\n[").map_or(rest.len(), |k| k + 1);
    format!("{head}{}", &rest[..end])
}

/// A package of its own for examples/golden_hash.rs, depending on the core alone,
/// with the workspace's profiles and lock file.
fn golden_package() -> PathBuf {
    let dir = nested_target().join("golden-hash");
    std::fs::create_dir_all(&dir).unwrap();
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let root_path = root().display().to_string().replace('\\', "/");
    let text = format!(
        "# Written by tests/toolchain.rs: the golden-hash program without the dev-dependencies.\n\
         [package]\nname = \"golden-hash\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
         [[bin]]\nname = \"golden_hash\"\npath = \"{root_path}/examples/golden_hash.rs\"\n\n\
         [dependencies]\ngranular = {{ path = \"{root_path}\" }}\n\n\
         [workspace]\n\n{}\n{}\n",
        profile_section(&manifest, "dev"),
        profile_section(&manifest, "release"),
    );
    let path = dir.join("Cargo.toml");
    if std::fs::read_to_string(&path).ok().as_deref() != Some(&text) {
        std::fs::write(&path, text).unwrap();
    }
    // The workspace's versions of the dependencies (cargo drops the unused ones).
    if !dir.join("Cargo.lock").exists() {
        std::fs::copy(root().join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();
    }
    dir
}

#[test]
fn same_bits_in_debug_and_release() {
    let here: Vec<String> = golden_hash::golden_scenes()
        .into_iter()
        .map(|(name, scene, k)| {
            let mut s = granular::Simulation::new(&scene).expect("valid scene");
            assert_eq!(s.advance_collisions(k), granular::Outcome::Reached);
            format!("{name} {:016x}", s.state_hash())
        })
        .collect();
    let package = golden_package();
    let profiles: &[&str] = if exhaustive() {
        &["dev", "release"]
    } else {
        eprintln!("tests/toolchain.rs: the release profile (fat LTO) is compared with GRANULAR_EXHAUSTIVE=1 only");
        &["dev"]
    };
    for profile in profiles {
        let out = cargo(
            &package,
            &[
                "run",
                "--quiet",
                "--bin",
                "golden_hash",
                "--profile",
                profile,
            ],
        );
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

#[test]
fn profile_sections_are_copied_verbatim() {
    let manifest = "[package]\nname = \"x\"\n\n[profile.release]\nlto = \"fat\"\ndebug = 1\n\n[profile.test]\nopt-level = 3\n";
    assert_eq!(
        profile_section(manifest, "release"),
        "[profile.release]\nlto = \"fat\"\ndebug = 1\n\n"
    );
    assert_eq!(
        profile_section(manifest, "test"),
        "[profile.test]\nopt-level = 3\n"
    );
    assert_eq!(profile_section(manifest, "dev"), "");
}
