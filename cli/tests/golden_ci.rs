//! The golden-trajectory recipe of docs/golden-ci.md, run as a user runs it:
//! `examples/golden_ci/golden.sh` (a plain POSIX shell script) in a copy of the
//! example folder, with the granular program this build made. Record, commit
//! (the files stay), verify (exit 0), a damaged golden (exit 1, GOLDEN TRAJECTORY
//! MISMATCH), an intended change re-blessed with its diff shown first, and the CI
//! job definition runs the same command.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/golden_ci")
}

/// A copy of the example folder (its script and scenes), as a user's project.
fn project() -> PathBuf {
    let d = std::env::temp_dir().join(format!("granular-golden-ci-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("scenes")).unwrap();
    for f in ["golden.sh", "ci.yml"] {
        std::fs::copy(example().join(f), d.join(f)).unwrap();
    }
    for e in std::fs::read_dir(example().join("scenes")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), d.join("scenes").join(e.file_name())).unwrap();
    }
    d
}

fn golden(d: &Path, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("golden.sh")
        .args(args)
        .current_dir(d)
        .env("GRANULAR", env!("CARGO_BIN_EXE_granular"))
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn the_recipe_records_verifies_fails_loudly_and_re_blesses_with_the_diff_first() {
    let d = project();
    // Before anything is recorded: bad input, saying what to do.
    let o = golden(&d, &["verify"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("run ./golden.sh record"),
        "{}",
        text(&o.stderr)
    );

    let o = golden(&d, &["record"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let g = d.join("goldens/cooling.trace");
    assert!(
        text(&o.stdout).contains("20000 collisions"),
        "{}",
        text(&o.stdout)
    );
    let recorded = std::fs::read(&g).unwrap();

    let o = golden(&d, &["verify"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(text(&o.stdout).contains("the runs agree"));
    assert!(text(&o.stdout).contains("all 1 goldens agree with this build"));

    // A golden whose recorded hash is not what this build computes.
    use granular::trace::{format, Record, Trace};
    let t = Trace::parse(&recorded).unwrap();
    let mut recs: Vec<Record<'_>> = t.records().map(|r| r.unwrap().1).collect();
    let k = recs
        .iter()
        .position(|r| matches!(r, Record::Hash { at: 30_000, .. }))
        .expect("a hash after event 30000");
    if let Record::Hash { value, .. } = &mut recs[k] {
        *value ^= 1 << 7;
    }
    std::fs::write(
        &g,
        format::write_trace(t.header(), t.initial_checkpoint(), &recs).unwrap(),
    )
    .unwrap();
    let o = golden(&d, &["verify"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("first divergence by event 30000: trace hash"),
        "{}",
        text(&o.stdout)
    );
    assert!(text(&o.stderr).contains("GOLDEN TRAJECTORY MISMATCH"));

    // A damaged byte is bad input (2), naming the file.
    let mut cut = recorded.clone();
    cut.truncate(recorded.len() - 3);
    std::fs::write(&g, &cut).unwrap();
    let o = golden(&d, &["verify"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("goldens/cooling.trace: truncated at byte"),
        "{}",
        text(&o.stderr)
    );
    std::fs::write(&g, &recorded).unwrap();

    // Bless without a change: the diff says the runs agree, the golden stays.
    let o = golden(&d, &["bless"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("no change"), "{}", text(&o.stdout));
    assert_eq!(std::fs::read(&g).unwrap(), recorded);

    // An intended change (the restitution): the diff is shown first, naming the
    // field and where the runs part, then the golden is replaced.
    let scene = d.join("scenes/cooling.toml");
    let s = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, s.replace("r_m = 0.9", "r_m = 0.8")).unwrap();
    let o = golden(&d, &["bless", "cooling"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let diff_at = out.find("scene restitution.r_m: 0.9 -> 0.8").expect(&out);
    let blessed_at = out.find("blessed goldens/cooling.trace").expect(&out);
    assert!(diff_at < blessed_at, "{out}");
    // The law is part of the initial state: the runs differ from the start.
    assert!(
        out.contains(
            "the runs differ from the start: their initial states differ in collision law"
        ),
        "{out}"
    );
    assert!(!out.contains("ulp"), "{out}");
    assert_ne!(std::fs::read(&g).unwrap(), recorded);
    assert!(!d.join("goldens/.cooling.new.trace").exists());
    let o = golden(&d, &["verify"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));

    // The CI job runs the same command in the example's folder.
    let ci = std::fs::read_to_string(d.join("ci.yml")).unwrap();
    assert!(ci.contains("working-directory: examples/golden_ci"));
    assert!(ci.contains("run: ./golden.sh verify"));
    let _ = std::fs::remove_dir_all(&d);
}
