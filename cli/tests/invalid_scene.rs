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
    refused_with(name, text, &[])
}

/// As `refused`, with more arguments (relative paths are inside the test's folder).
fn refused_with(name: &str, text: &str, args: &[&str]) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join(name);
    fs::write(&path, text).unwrap();
    fs::write(tmp.path().join("a_file"), "not a folder\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg(&path)
        .arg("--quiet")
        .args(args)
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
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    // Nothing was run: no output folder.
    for folder in ["out", "elsewhere"] {
        assert!(
            !tmp.path().join(folder).exists(),
            "{name}: ran despite the error, or left its folder {folder}"
        );
    }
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
            "restitution.r_m = 0.3: must be 0.5 <= r_M <= 1 (r_M < 0.5 leaves the disks overlapping",
        ),
        (
            "restitution.r",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"contact_velocity\"\nr = 1.5",
            ),
            "restitution.r = 1.5: must be 0 <= r <= 1",
        ),
        (
            "restitution.tc",
            scene(SYSTEM, "[restitution]\ntc = -1.0"),
            "restitution.tc = -1: must be finite, >= 0 (0 switches the TC model off)",
        ),
        (
            "restitution.v0",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"threshold\"\nr = 0.5\nv0 = -0.1",
            ),
            "restitution.v0 = -0.1: must be finite, >= 0 (impacts slower than v0 are elastic)",
        ),
        (
            "restitution.r",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"threshold\"\nr = 2.0\nv0 = 0.1",
            ),
            "restitution.r = 2: must be 0 <= r <= 1 (the restitution of impacts at v_n >= v0)",
        ),
        (
            "restitution.delta",
            scene(
                SYSTEM,
                "[restitution]\nmodel = \"viscoelastic\"\ndelta = -0.05",
            ),
            "restitution.delta = -0.05: must be finite, >= 0 (delta = A kappa^(2/5)",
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
            "system.thermalise = -3: must be in [0, 1e4] (elastic collisions per particle)",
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
            "collision_curves.r_m = 0.4: must be 0.5 <= r_M <= 1",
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
    assert_says(
        &err,
        "restitution.r_m = 0.3: must be 0.5 <= r_M <= 1 (r_M < 0.5 leaves the disks overlapping",
    );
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
    assert_says(
        &err,
        "restitution.model = \"sticky\": unknown; the models are \"elastic\"",
    );
    assert_says(&err, "7 | [restitution]");
    assert_says(&err, "momentum_exchange");
    let err = refused(
        "missing.toml",
        &scene(SYSTEM, "[restitution]\nmodel = \"momentum_exchange\""),
    );
    assert_says(
        &err,
        "restitution.r_m: required by model = \"momentum_exchange\"",
    );
    let err = refused(
        "threshold.toml",
        &scene(SYSTEM, "[restitution]\nmodel = \"threshold\"\nr = 0.5"),
    );
    assert_says(&err, "restitution.v0: required by model = \"threshold\"");
    let err = refused(
        "viscoelastic.toml",
        &scene(SYSTEM, "[restitution]\nmodel = \"viscoelastic\"\nr = 0.5"),
    );
    assert_says(
        &err,
        "restitution.r: not used by model = \"viscoelastic\" (give `delta`)",
    );
    let err = refused(
        "delta.toml",
        &scene(
            SYSTEM,
            "[restitution]\nmodel = \"contact_velocity\"\nr = 0.5\ndelta = 0.1",
        ),
    );
    assert_says(
        &err,
        "restitution.delta: not used by model = \"contact_velocity\" (give `r`)",
    );
    let err = refused("both.toml", &scene("n = 100\nrho = 0.25\nsigma = 0.01", ""));
    assert_says(&err, "give either `rho` or `sigma`, not both");
}

#[test]
fn library_errors_pass_through_with_their_message() {
    // 100 disks of diameter 0.2 cannot sit on a square array in the unit box; the
    // folder checked before the build is removed again.
    let err = refused("dense.toml", &scene("n = 100\nsigma = 0.2", ""));
    assert_says(&err, "scene: disks do not fit on the regular array");
}

#[test]
fn a_density_too_high_for_the_square_lattice_suggests_the_triangular_one() {
    // rho* = 1.05 > 1: 100 disks overlap on the 10 x 10 square array.
    let err = refused("dense.toml", &scene("n = 100\nrho = 1.05", ""));
    assert_says(&err, "scene: disks do not fit on the regular array");
    assert_says(&err, "lattice = \"triangular\"");
    // Asked for already, the advice is another density.
    let err = refused(
        "dense.toml",
        &scene("n = 100\nsigma = 0.2\nlattice = \"triangular\"", ""),
    );
    assert_says(&err, "scene: disks do not fit on the regular array");
    assert!(!err.contains("try `lattice"), "{err}");
    assert_says(&err, "lower system.rho");
}

#[test]
fn the_largest_n_is_the_library_s() {
    let max = granular::MAX_DISKS;
    let err = refused(
        "many.toml",
        &scene(&format!("n = {}\nrho = 0.25", max + 1), ""),
    );
    assert_says(
        &err,
        &format!(
            "system.n = {}: must be <= {max} (the library's maximum)",
            max + 1
        ),
    );
    let err = refused("many.toml", &scene("n = 4294967296\nrho = 0.25", ""));
    assert_says(&err, &format!("must be <= {max}"));
}

/// MemAvailable of /proc/meminfo in bytes, where there is one.
fn mem_available() -> Option<u64> {
    let text = fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[test]
fn a_scene_too_large_for_the_memory_is_refused_before_it_is_built() {
    let Some(free) = mem_available() else {
        eprintln!("no /proc/meminfo: the memory check is not made here");
        return;
    };
    // The library's largest N with every sampled output and Fig. 1 runs: three
    // engine copies, about 150 GB.
    let n = granular::MAX_DISKS;
    if (n as u64) * 500 < free {
        eprintln!("{} GB available: too much to test the refusal", free >> 30);
        return;
    }
    let text = scene(
        &format!("n = {n}\nrho = 0.25"),
        "[sampling]\nat_collisions = [500]\n[outputs]\nseries = true\n\
         [outputs.clusters]\n[outputs.pictures]\n\
         [collision_curves]\nr_m = [0.9]\ncollisions = 1000\ntime = 1.0\npoints = 10",
    );
    let err = refused("huge.toml", &text);
    assert_says(&err, &format!("system.n = {n}: this scene needs about"));
    assert_says(&err, "3 copies of the engine");
    assert_says(&err, "available (MemAvailable in /proc/meminfo)");
    assert_says(&err, "--force");
    assert!(!err.contains("memory allocation"), "{err}");
}

#[test]
fn the_output_folder_is_named_in_the_file_or_on_the_command_line() {
    let no_output = "[system]\nn = 100\nrho = 0.25\n[run]\ncollisions = 1000\n";
    let err = refused("nowhere.toml", no_output);
    assert_says(&err, "output: missing");
    assert_says(&err, "--output DIR");
    assert!(!err.contains("missing field"), "{err}");
    // --output naming a file: the message blames --output, not the scene's output.
    let err = refused_with("scene.toml", no_output, &["--output", "a_file"]);
    assert_says(&err, "--output a_file: --output names a file, not a folder");
    let err = refused_with("scene.toml", &scene(SYSTEM, ""), &["--output", "a_file"]);
    assert!(!err.contains("output = "), "{err}");
    assert_says(&err, "--output names a file");
    // The scene's own output naming a file.
    let err = refused(
        "scene.toml",
        &scene(SYSTEM, "").replace("output = \"out\"", "output = \"a_file\""),
    );
    assert_says(&err, "output = \"a_file\": names a file, not a folder");
    // A folder that cannot be made or written into is found before the build.
    if std::path::Path::new("/proc/self").exists() {
        let err = refused_with("scene.toml", no_output, &["--output", "/proc/granular/out"]);
        assert_says(
            &err,
            "--output /proc/granular/out: cannot create the folder",
        );
        let err = refused_with("scene.toml", no_output, &["--output", "/proc"]);
        assert_says(&err, "--output /proc: cannot write into the folder");
    }
}

#[test]
fn a_parse_error_says_which_format_the_file_was_read_as() {
    // TOML in a .json file.
    let err = refused("scene.json", &scene(SYSTEM, ""));
    assert_says(&err, "scene.json (read as JSON, by its .json extension)");
    assert_says(&err, "a TOML scene needs a .toml name");
    // JSON in a .toml file.
    let err = refused(
        "scene.toml",
        r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 10}}"#,
    );
    assert_says(&err, "scene.toml (read as TOML, by its .toml extension)");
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

/// `granular --help | head -1`: a reader that closes the pipe early ends the
/// output quietly (exit 0, nothing on stderr), not with a panic.
#[test]
fn a_closed_stdout_is_no_panic() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader); // closed before the program writes a byte
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("--help")
        .stdout(writer)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{:?}: {stderr}", o.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Walls, gravity, shear and the thermostat: every value checked, naming the field
/// and the range, and every combination the library cannot run refused.
#[test]
fn scene_surroundings_name_the_field_and_the_range() {
    let floor = "[walls.y]\nlower = { kind = \"thermal\", kt = 2.0 }\nupper = { kind = \"hard\", restitution = 1.0 }";
    let cases: &[(&str, String, &str)] = &[
        (
            "hard restitution",
            scene(
                SYSTEM,
                "[walls.y]\nlower = { kind = \"hard\", restitution = 1.5 }\nupper = { kind = \"hard\", restitution = 1.0 }",
            ),
            "walls.y.lower: restitution = 1.5: must be in [0, 1] (a hard wall's normal restitution)",
        ),
        (
            "thermal kt",
            scene(
                SYSTEM,
                "[walls.x]\nlower = { kind = \"hard\", restitution = 1.0 }\nupper = { kind = \"thermal\", kt = -1.0 }",
            ),
            "walls.x.upper: kt = -1: must be finite, > 0 (a thermal wall's kT)",
        ),
        (
            "hard without restitution",
            scene(
                SYSTEM,
                "[walls.y]\nlower = { kind = \"hard\" }\nupper = { kind = \"hard\", restitution = 1.0 }",
            ),
            "walls.y.lower: restitution: required by kind = \"hard\"",
        ),
        (
            "thermal with restitution",
            scene(
                SYSTEM,
                "[walls.y]\nlower = { kind = \"thermal\", kt = 1.0, restitution = 0.5 }\nupper = { kind = \"hard\", restitution = 1.0 }",
            ),
            "walls.y.lower: restitution: not used by kind = \"thermal\" (it takes `kt`)",
        ),
        (
            "hard wall with a speed",
            scene(
                SYSTEM,
                "[walls.y]\nlower = { kind = \"hard\", restitution = 1.0, speed = 2.0 }\nupper = { kind = \"hard\", restitution = 1.0 }",
            ),
            "walls.y.lower: speed: not used by kind = \"hard\" (it takes `restitution`)",
        ),
        (
            "sliding wall with an infinite speed",
            scene(
                SYSTEM,
                "[walls.y]\nlower = { kind = \"thermal\", kt = 1.0 }\nupper = { kind = \"thermal\", kt = 1.0, speed = inf }",
            ),
            "walls.y.upper: speed = inf: must be finite (a sliding wall's speed)",
        ),
        (
            "empty walls",
            scene(SYSTEM, "[walls]"),
            "walls: give `x` and/or `y`",
        ),
        (
            "gravity along a periodic axis",
            scene(&format!("{SYSTEM}\ngravity = [-1.0, 0.0]"), floor),
            "system.gravity[0] = -1: must be 0 unless [walls.x] bounds x",
        ),
        (
            "gravity not finite",
            scene(&format!("{SYSTEM}\ngravity = [0.0, nan]"), floor),
            "system.gravity[1] = NaN: must be finite",
        ),
        (
            "shear with walls",
            scene(&format!("{SYSTEM}\nshear_rate = 0.5"), floor),
            "system.shear_rate = 0.5: must be 0 in a scene with [walls]",
        ),
        (
            "shear not finite",
            scene(&format!("{SYSTEM}\nshear_rate = inf"), ""),
            "system.shear_rate = inf: must be finite",
        ),
        (
            "thermostat rate",
            scene(SYSTEM, "[thermostat]\nrate = 0.0\nstrength = 1.0"),
            "thermostat.rate = 0: must be finite, > 0 kicks per disk per unit time",
        ),
        (
            "thermostat strength",
            scene(SYSTEM, "[thermostat]\nrate = 1.0\nstrength = -0.1"),
            "thermostat.strength = -0.1: must be finite, > 0",
        ),
        (
            "profile bins",
            scene(SYSTEM, "[outputs.profiles]\nbins = 1"),
            "outputs.profiles.bins = 1: must be in [2, 10000]",
        ),
        (
            "profile from",
            scene(SYSTEM, "[outputs.profiles]\nfrom = 1000"),
            "outputs.profiles.from = 1000: must be < run.collisions = 1000",
        ),
        (
            "profile every",
            scene(SYSTEM, "[outputs.profiles]\nfrom = 500\nevery = 600"),
            "outputs.profiles.every = 600: must be in [1, run.collisions - from = 500]",
        ),
    ];
    for (what, text, expected) in cases {
        let err = refused("scene.toml", text);
        assert!(
            err.contains(expected),
            "{what}: expected {expected:?} in:\n{err}"
        );
    }
    let err = refused(
        "kind.toml",
        &scene(
            SYSTEM,
            "[walls.y]\nlower = { kind = \"sticky\" }\nupper = { kind = \"hard\", restitution = 1.0 }",
        ),
    );
    assert_says(
        &err,
        "walls.y.lower: kind = \"sticky\": unknown; the kinds are \"hard\", \"thermal\"",
    );
    // The TOML reader points at the wall's line too.
    assert_says(&err, "line 8");
    assert_says(&err, "lower = { kind = \"sticky\" }");
    let err = refused(
        "typo.toml",
        &scene(SYSTEM, "[thermostat]\nrate = 1.0\nstrength = 1.0\nseed = 3"),
    );
    assert_says(&err, "unknown field `seed`");
}

/// A vibrating wall is read and checked by the library's wall schema: a bad value,
/// a missing or foreign parameter and an unknown key are refused, naming the wall
/// (`walls.y.lower: …`, or, for a key the schema does not know, the key on the
/// line the TOML reader points at).
#[test]
fn bad_vibrating_walls_name_the_wall_and_the_parameter() {
    let lid = "upper = { kind = \"hard\", restitution = 1.0 }";
    let floor = |lower: &str| scene(SYSTEM, &format!("[walls.y]\nlower = {lower}\n{lid}"));
    let cases: &[(&str, String, &[&str])] = &[
        (
            "negative amplitude",
            floor("{ kind = \"vibrating\", restitution = 1.0, amplitude = -1.0, frequency = 20.0 }"),
            &["walls.y.lower: amplitude = -1: must be finite, > 0 (a vibrating wall's amplitude A)", "line 8"],
        ),
        (
            "zero frequency",
            floor("{ kind = \"vibrating\", restitution = 1.0, amplitude = 0.1, frequency = 0.0 }"),
            &["walls.y.lower: frequency = 0: must be finite, > 0 (a vibrating wall's angular frequency)"],
        ),
        (
            "restitution above 1",
            floor("{ kind = \"vibrating\", restitution = 1.5, amplitude = 0.1, frequency = 20.0 }"),
            &["walls.y.lower: restitution = 1.5: must be in [0, 1]"],
        ),
        (
            "missing frequency",
            floor("{ kind = \"vibrating\", restitution = 1.0, amplitude = 0.1 }"),
            &["walls.y.lower: frequency: required by kind = \"vibrating\""],
        ),
        (
            "a thermal wall's kt",
            floor("{ kind = \"vibrating\", restitution = 1.0, amplitude = 0.1, frequency = 20.0, kt = 1.0 }"),
            &["walls.y.lower: kt: not used by kind = \"vibrating\" (it takes `restitution`, `amplitude` and `frequency`)"],
        ),
        (
            "unknown key",
            floor("{ kind = \"vibrating\", restitution = 1.0, amplitude = 0.1, frequency = 20.0, phase = 1.0 }"),
            &["unknown field `phase`, expected one of `kind`", "line 8", "lower = { kind = \"vibrating\""],
        ),
        (
            "as an array",
            floor("[\"vibrating\", 1.0, 0.1, 20.0]"),
            &["invalid type: sequence, expected a table", "line 8"],
        ),
        (
            "as a table of its own",
            scene(
                SYSTEM,
                "[walls.x.upper]\nkind = \"vibrating\"\nrestitution = 1.0\namplitude = 0.1\n\
                 [walls.x.lower]\nkind = \"hard\"\nrestitution = 1.0",
            ),
            &["walls.x.upper: frequency: required by kind = \"vibrating\""],
        ),
    ];
    for (what, text, expected) in cases {
        let err = refused("scene.toml", text);
        for e in *expected {
            assert!(err.contains(e), "{what}: expected {e:?} in:\n{err}");
        }
    }
    let json = |lower: &str| {
        format!(
            r#"{{"output": "out", "system": {{"n": 100, "rho": 0.25}}, "run": {{"collisions": 1000}},
                "walls": {{"y": {{"lower": {{"kind": "hard", "restitution": 1.0}}, "upper": {lower}}}}}}}"#
        )
    };
    let err = refused(
        "scene.json",
        &json(r#"{"kind": "vibrating", "restitution": 1.0, "amplitude": -1, "frequency": 20}"#),
    );
    assert_says(&err, "walls.y.upper: amplitude = -1: must be finite, > 0");
    let err = refused(
        "scene.json",
        &json(r#"{"kind": "vibrating", "restitution": 1.0, "amplitude": 0.1}"#),
    );
    assert_says(
        &err,
        "walls.y.upper: frequency: required by kind = \"vibrating\"",
    );
    let err = refused(
        "scene.json",
        &json(
            r#"{"kind": "vibrating", "restitution": 1.0, "amplitude": 0.1, "frequency": 20, "phase": 1}"#,
        ),
    );
    assert_says(&err, "unknown field `phase`, expected one of `kind`");
    assert_says(&err, "at line 2 column");
    // A stroke that leaves no room between the walls: the library's refusal as
    // the scene is built, naming the wall.
    let err = refused(
        "stroke.toml",
        &scene(
            "n = 100\nsigma = 1.0\nbox = [30.0, 20.0]\ngravity = [0.0, -1.0]",
            &format!(
                "[walls.y]\nlower = {{ kind = \"vibrating\", restitution = 1.0, amplitude = 10.0, \
                 frequency = 1.0 }}\n{lid}"
            ),
        ),
    );
    assert_says(
        &err,
        "walls.y.lower.amplitude = 10: must be an amplitude that leaves room for a disk between the walls",
    );
}

/// The exact P(σ_B), an area integrated over the plain torus, is refused at
/// validation, before anything runs, with a sliding boundary or walls (clusters,
/// neighbourhoods and the Monte Carlo P(σ_B) take both: tests/scenes.rs).
#[test]
fn periodic_only_outputs_are_refused_with_walls_or_shear() {
    let walls = "[walls.y]\nlower = { kind = \"hard\", restitution = 1.0 }\nupper = { kind = \"hard\", restitution = 1.0 }";
    let err = refused(
        "shear.toml",
        &scene(
            &format!("{SYSTEM}\nshear_rate = 1.0"),
            "[outputs.anti_percolation]",
        ),
    );
    assert_says(
        &err,
        "outputs.anti_percolation.exact: not available in a scene with Lees-Edwards shear",
    );
    assert_says(&err, "which takes a sliding boundary");
    let err = refused(
        "walls.toml",
        &scene(SYSTEM, &format!("{walls}\n[outputs.anti_percolation]")),
    );
    assert_says(
        &err,
        "outputs.anti_percolation.exact: not available in a scene with walls",
    );
}

/// `[roughness]`: beta and q checked, naming the field and the range; a missing
/// beta or an unknown key refused; and the spin colouring refused for smooth disks
/// (no roughness, or beta = -1), in the pictures and in the animation.
#[test]
fn roughness_names_the_field_and_the_range() {
    let cases: &[(&str, String, &str)] = &[
        (
            "beta above 1",
            scene(SYSTEM, "[roughness]\nbeta = 1.5"),
            "roughness.beta = 1.5: must be -1 <= beta <= 1 (-1 smooth, +1 perfectly rough)",
        ),
        (
            "beta not a number",
            scene(SYSTEM, "[roughness]\nbeta = nan"),
            "roughness.beta = NaN: must be -1 <= beta <= 1",
        ),
        (
            "q zero",
            scene(SYSTEM, "[roughness]\nbeta = 0.5\nq = 0.0"),
            "roughness.q = 0: must be 0 < q <= 1 (I = q m (sigma/2)^2",
        ),
        (
            "q above 1",
            scene(SYSTEM, "[roughness]\nbeta = 0.5\nq = 2.0"),
            "roughness.q = 2: must be 0 < q <= 1",
        ),
        (
            "q above 1 on smooth disks",
            scene(SYSTEM, "[roughness]\nbeta = -1.0\nq = 2.0"),
            "roughness.q = 2: must be 0 < q <= 1",
        ),
        (
            "no beta",
            scene(SYSTEM, "[roughness]\nq = 0.4"),
            "missing field `beta`",
        ),
        (
            "unknown key",
            scene(SYSTEM, "[roughness]\nbeta = 0.5\ngamma = 1.0"),
            "unknown field `gamma`",
        ),
        (
            "spin pictures of smooth disks",
            scene(SYSTEM, "[outputs.pictures]\ncolour = \"spin\""),
            "outputs.pictures.colour = \"spin\": must be \"density\" or \"speed\" here: the disks are smooth and do not spin",
        ),
        (
            "spin animation of smooth disks",
            scene(SYSTEM, "[outputs.animation]\ncolour = \"spin\""),
            "outputs.animation.colour = \"spin\": must be \"density\" or \"speed\" here: the disks are smooth",
        ),
        (
            "spin pictures at beta = -1",
            scene(
                SYSTEM,
                "[roughness]\nbeta = -1.0\n[outputs.pictures]\ncolour = \"spin\"",
            ),
            "the disks are smooth (roughness.beta = -1) and do not spin",
        ),
    ];
    for (what, text, expected) in cases {
        let err = refused("scene.toml", text);
        assert!(
            err.contains(expected),
            "{what}: expected {expected:?} in:\n{err}"
        );
    }
    // The same in a JSON scene.
    let err = refused(
        "scene.json",
        r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 1000},
            "roughness": {"beta": -2}}"#,
    );
    assert_says(&err, "roughness.beta = -2: must be -1 <= beta <= 1");
}

/// XYZ files of more than 10⁷ disks (about 100 bytes a disk, per sample) are written
/// only when asked for with `outputs.xyz_large`; refused before anything is built.
#[test]
fn huge_xyz_files_are_refused_unless_asked_for() {
    let text = scene(
        "n = 20000000\nrho = 0.25",
        "[sampling]\nat_collisions = [1000]\n[outputs]\nxyz = true",
    );
    let err = refused("huge_xyz.toml", &text);
    assert!(
        err.contains("outputs.xyz: 20000000 disks make XYZ files of about 2.0 GB each")
            && err.contains("outputs.xyz_large = true"),
        "{err}"
    );
}

/// `render`: one of "disks", "binned", "auto", in the pictures and the animation;
/// "binned" refused for disks wider than 8 pixels, naming the field and the width.
#[test]
fn render_names_the_field_and_its_range() {
    let err = refused(
        "render.toml",
        &scene(SYSTEM, "[outputs.pictures]\nrender = \"pixels\""),
    );
    assert_says(&err, "render = \"pixels\"");
    assert_says(
        &err,
        "unknown variant `pixels`, expected one of `disks`, `binned`, `auto`",
    );
    // 100 disks at rho* = 0.25 in 1000 pixels are 50 pixels wide.
    let err = refused(
        "wide.toml",
        &scene(
            SYSTEM,
            "[outputs.pictures]\npixels = 1000\nrender = \"binned\"",
        ),
    );
    assert_says(
        &err,
        "outputs.pictures.render = \"binned\": must be \"disks\" or \"auto\" here: the disks are 50.0 pixels wide",
    );
    assert_says(&err, "takes disks at most 8 pixels wide");
    let err = refused(
        "wide.toml",
        &scene(
            "n = 10000\nrho = 0.25",
            "[outputs.animation]\npixels = 2048\nrender = \"binned\"",
        ),
    );
    assert_says(
        &err,
        "outputs.animation.render = \"binned\": must be \"disks\" or \"auto\" here: the disks are 10.2 pixels wide",
    );
    let err = refused(
        "render.json",
        r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 1000},
            "outputs": {"animation": {"render": "binned"}}}"#,
    );
    assert_says(&err, "outputs.animation.render = \"binned\": must be");
}

/// A table written as an array (serde's sequence form of a struct) is refused:
/// `roughness = [0.5, 0.5, "junk", {a = 1}]` is not beta = 0.5, q = 0.5, and
/// `animation = []` is not the defaults.
#[test]
fn tables_written_as_arrays_are_refused() {
    let cases: &[(&str, String)] = &[
        (
            "roughness.toml",
            format!(
                "output = \"out\"\nroughness = [0.5, 0.5, \"junk\", {{a = 1}}]\n{}",
                scene(SYSTEM, "").trim_start_matches("output = \"out\"\n")
            ),
        ),
        (
            "animation.toml",
            scene(SYSTEM, "[outputs]\nanimation = []"),
        ),
        (
            "walls.toml",
            scene(
                "n = 100\nsigma = 0.01",
                "[walls.y]\nlower = [\"hard\", 1.0]\nupper = { kind = \"hard\", restitution = 1.0 }",
            ),
        ),
        (
            "system.json",
            r#"{"output": "out", "system": [100, 0.25], "run": {"collisions": 1000}}"#.into(),
        ),
        (
            "outputs.json",
            r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 1000},
                "outputs": {"pictures": []}}"#
                .into(),
        ),
        ("whole.json", r#"["out", {"n": 100, "rho": 0.25}]"#.into()),
    ];
    for (name, text) in cases {
        let err = refused(name, text);
        assert!(
            err.contains("invalid type: sequence, expected a table"),
            "{name}:\n{err}"
        );
    }
    // JSON null stays an absent table.
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("null.json");
    fs::write(
        &path,
        r#"{"output": "out", "system": {"n": 100, "rho": 0.25}, "run": {"collisions": 100},
            "roughness": null, "outputs": {"series": true}}"#,
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg(&path)
        .arg("--quiet")
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// alpha = 1e-300 is in (0, half the box) but its densities, counts over
/// pi alpha^2, are infinite: refused by name, with the smallest usable alpha.
#[test]
fn an_alpha_whose_densities_are_infinite_is_refused() {
    for (field, list) in [
        ("alpha", "alpha = [4.0, 1e-300]"),
        (
            "homogeneous_alpha",
            "alpha = [4.0]\nhomogeneous_alpha = [1e-160]",
        ),
    ] {
        let err = refused(
            "alpha.toml",
            &scene(SYSTEM, &format!("[outputs.neighbourhood]\n{list}")),
        );
        assert_says(&err, &format!("outputs.neighbourhood.{field} = 1e-"));
        assert_says(&err, "must be larger than about 4.2e-154");
        assert_says(&err, "stay finite");
    }
}

/// A scene file above 1 MiB is refused before it is parsed (a 50-million-element
/// array under an unknown key made the parser abort on its memory).
#[test]
fn a_scene_file_above_the_size_limit_is_refused_unread() {
    let mut text = scene(SYSTEM, "");
    text.insert_str(0, &format!("junk = [{}]\n", "1,".repeat(600_000)));
    let err = refused("big.toml", &text);
    assert_says(&err, &format!("big.toml: {} bytes", text.len()));
    assert_says(&err, "a scene file holds at most 1048576 bytes (1 MiB)");
    assert!(!err.contains("unknown field"), "parsed: {err}");
    // The same text just under the limit is parsed (and its key refused).
    let small = format!("junk = [{}]\n{}", "1,".repeat(1000), scene(SYSTEM, ""));
    assert_says(&refused("small.toml", &small), "unknown field `junk`");
}

/// Long boxes with pictures or an animation: the sizes are checked, with or
/// without --force, and named (no overflow panic, no allocation abort).
#[test]
fn pictures_of_long_boxes_are_refused_by_size_not_by_a_crash() {
    for box_size in ["[28.28, 1e12]", "[28.28, 9223372036854775807]"] {
        for (table, field, what) in [
            ("animation", "outputs.animation.pixels = 480", "the frames"),
            ("pictures", "outputs.pictures.pixels = 1000", "the pictures"),
        ] {
            let text = scene(
                &format!("n = 100\nsigma = 1.0\nbox = {box_size}"),
                &format!("[sampling]\nat_collisions = [10]\n[outputs.{table}]\ncolour = \"speed\""),
            );
            for args in [&[][..], &["--force"][..]] {
                let err = refused_with("long.toml", &text, args);
                assert_says(&err, field);
                assert_says(&err, &format!("{what} are at most 65535 pixels tall"));
            }
        }
    }
    // Wide boxes are drawn 16 pixels tall at least: they run (quickly, the
    // event budget stops a gas that barely collides).
    for box_size in ["[1e12, 28.28]", "[9223372036854775807, 28.28]"] {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("wide.toml");
        fs::write(
            &path,
            scene(
                &format!("n = 100\nsigma = 1.0\nbox = {box_size}"),
                "[outputs.animation]\nframes = 2\npixels = 64",
            ),
        )
        .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_granular"))
            .arg(&path)
            .arg("--quiet")
            .current_dir(tmp.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{box_size}: {err}");
        assert!(tmp.path().join("out/cooling.gif").is_file(), "{box_size}");
    }
}

/// `trace record --precision f32` on a walled scene names the option as typed
/// and why, not the core's `precision = 24`.
#[test]
fn a_precision_the_scene_cannot_take_is_named_as_typed() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("walled.toml");
    fs::write(
        &path,
        scene(
            "n = 100\nsigma = 0.01",
            "[walls.y]\nlower = { kind = \"hard\", restitution = 1.0 }\n\
             upper = { kind = \"hard\", restitution = 1.0 }",
        ),
    )
    .unwrap();
    for (p, shown) in [("f32", "f32"), ("dd", "double-double")] {
        let o = Command::new(env!("CARGO_BIN_EXE_granular"))
            .args(["trace", "record"])
            .arg(&path)
            .args(["-o", "t.trace", "--precision", p])
            .current_dir(tmp.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_says(
            &err,
            &format!("--precision {shown}: must be f64 (53 bits) for scenes with walls"),
        );
        assert!(!err.contains("= 24") && !err.contains("= 106"), "{err}");
        assert!(!tmp.path().join("t.trace").exists());
    }
}

#[test]
fn version_and_help_list_what_the_docs_list() {
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("--version")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        format!("granular {}\n", env!("CARGO_PKG_VERSION"))
    );
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "-q, --quiet",
        "-o, --output DIR",
        "--force",
        "-h, --help",
        "--version",
    ] {
        assert_says(&help, flag);
    }
    // What docs/cli.md's table of options lists, --help lists.
    let docs = fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/cli.md")).unwrap();
    for row in docs.lines().filter(|l| l.starts_with("| `-")) {
        let cell = row.split('|').nth(1).unwrap();
        for flag in cell.split(", ") {
            let flag = flag.trim().trim_matches('`');
            let flag = flag.split_whitespace().next().unwrap();
            assert_says(&help, flag);
        }
    }
}

/// With no scene file, --quiet or not, one line on stderr says that the paper's
/// study starts, and where, before anything else happens.
#[test]
fn the_paper_study_is_announced_even_when_quiet() {
    let tmp = tempfile::tempdir().unwrap();
    // An output folder that cannot be made: the program stops right after the
    // announcement.
    fs::write(tmp.path().join("a_file"), "").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .args(["--quiet", "--output", "a_file/paper"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let first = err.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("no scene file given: running the paper's study")
            && first.contains("scenes/paper.toml")
            && first.ends_with("into a_file/paper"),
        "{err}"
    );
}
