//! Invalid scene files are refused before anything runs, with a message that names
//! the field and its allowed range (or the library's own message for a scene the
//! engine rejects), and a nonzero exit code.

use std::fs;
use std::process::Command;

/// A valid minimal scene with `patch` appended to (or replacing) its tables.
fn scene(system: &str, rest: &str) -> String {
    format!("output = \"out\"\n[system]\n{system}\n[run]\ncollisions = 1000\n{rest}\n")
}

const SYSTEM: &str = "n = 100\nrho = 0.25";

/// Runs the binary on `text` saved as `name`; returns stderr, asserting failure.
fn refused(name: &str, text: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join(name);
    fs::write(&path, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg(&path)
        .arg("--quiet")
        .current_dir(tmp.path())
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "{name} was accepted:\n{text}");
    assert_ne!(o.status.code(), Some(0));
    assert!(
        !err.contains("panicked"),
        "panic instead of an error: {err}"
    );
    // Nothing was run: no output folder.
    assert!(
        !tmp.path().join("out").exists(),
        "{name}: ran despite the error"
    );
    err
}

fn assert_says(err: &str, expected: &str) {
    assert!(err.contains(expected), "expected {expected:?} in:\n{err}");
}

#[test]
fn out_of_range_values_name_the_field_and_the_range() {
    let cases: &[(&str, String, &str)] = &[
        (
            "restitution.r_m",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"momentum_exchange\"\nr_m = 0.3",
            ),
            "restitution.r_m = 0.3: must be in [0.5, 1]",
        ),
        (
            "restitution.r",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"contact_velocity\"\nr = 1.5",
            ),
            "restitution.r = 1.5: must be in [0, 1]",
        ),
        (
            "restitution.tc",
            scene(SYSTEM, "[restitution]\ntc = -1.0"),
            "restitution.tc = -1: must be finite and >= 0",
        ),
        (
            "system.n",
            scene("n = 1\nrho = 0.25", ""),
            "system.n = 1: must be >= 2",
        ),
        (
            "system.rho",
            scene("n = 100\nrho = 2.0", ""),
            "system.rho = 2: must be in (0, 1.1547)",
        ),
        (
            "system.kt",
            scene("n = 100\nrho = 0.25\nkt = 0.0", ""),
            "system.kt = 0: must be finite and > 0",
        ),
        (
            "system.thermalise",
            scene("n = 100\nrho = 0.25\nthermalise = -3.0", ""),
            "system.thermalise = -3: must be finite and >= 0",
        ),
        (
            "sampling.at_collisions",
            scene(SYSTEM, "[sampling]\nat_collisions = [20000]"),
            "sampling.at_collisions = 20000: must be in [1, run.collisions = 1000]",
        ),
        (
            "outputs.neighbourhood.alpha",
            // σ = 0.05: R = 100σ would meet its own periodic images.
            scene(SYSTEM, "[outputs.neighbourhood]\nalpha = [100.0]"),
            "outputs.neighbourhood.alpha = 100: must be in (0, 10.0000)",
        ),
        (
            "outputs.anti_percolation.max",
            scene(SYSTEM, "[outputs.anti_percolation]\nmax = 50.0"),
            "outputs.anti_percolation.max = 50: must be in [step = 0.2, 9.0000)",
        ),
        (
            "outputs.pictures.pixels",
            scene(SYSTEM, "[outputs.pictures]\npixels = 10"),
            "outputs.pictures.pixels = 10: must be in [64, 8192]",
        ),
        (
            "collision_curves.r_m",
            scene(
                SYSTEM,
                "[collision_curves]\nr_m = [0.9, 0.4]\ncollisions = 100\ntime = 1.0\npoints = 10",
            ),
            "collision_curves.r_m = 0.4: must be in [0.5, 1]",
        ),
    ];
    for (field, text, expected) in cases {
        let err = refused("bad.toml", text);
        assert_says(&err, field);
        assert_says(&err, expected);
    }
}

#[test]
fn json_scenes_get_the_same_messages() {
    let err = refused(
        "bad.json",
        r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 10},
            "restitution": {"model": "momentum_exchange", "r_m": 0.3}}"#,
    );
    assert_says(&err, "restitution.r_m = 0.3: must be in [0.5, 1]");
}

#[test]
fn unknown_fields_and_values_are_errors() {
    let err = refused("typo.toml", &scene("n = 100\nrho = 0.25\ncolour = 3", ""));
    assert_says(&err, "unknown field `colour`");
    let err = refused(
        "typo.toml",
        &scene(SYSTEM, "[outputs]\nseries = true\nfigure = true"),
    );
    assert_says(&err, "unknown field `figure`");
    let err = refused(
        "model.toml",
        &scene(SYSTEM, "[restitution]\nmodel = \"sticky\""),
    );
    assert_says(&err, "unknown variant `sticky`");
    assert_says(&err, "momentum_exchange");
    let err = refused(
        "missing.toml",
        &scene(SYSTEM, "[restitution]\nmodel = \"momentum_exchange\""),
    );
    assert_says(
        &err,
        "restitution.r_m: required by model = \"momentum_exchange\"",
    );
    let err = refused("both.toml", &scene("n = 100\nrho = 0.25\nsigma = 0.01", ""));
    assert_says(&err, "give either `rho` or `sigma`, not both");
}

#[test]
fn library_errors_pass_through_with_their_message() {
    // 100 disks of diameter 0.2 cannot sit on a square array in the unit box.
    let err = refused("dense.toml", &scene("n = 100\nsigma = 0.2", ""));
    assert_says(&err, "scene: disks do not fit on the regular array");
}

#[test]
fn bad_files_are_reported() {
    let err = refused("scene.yaml", &scene(SYSTEM, ""));
    assert_says(&err, "must end in .toml or .json");
    let err = refused("broken.toml", "output = \"out\"\n[system\n");
    assert_says(&err, "broken.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("/nonexistent/scene.toml")
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert_says(&String::from_utf8_lossy(&o.stderr), "cannot read");
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("--bogus")
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert_says(
        &String::from_utf8_lossy(&o.stderr),
        "unknown option --bogus",
    );
}
