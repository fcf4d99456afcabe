//! `granular trace …` end to end: exit status 0 when the runs agree, 1 on a
//! divergence (report on stdout, JSON with --json), 2 on bad input with a message
//! naming the file and the byte offset or line.

use granular::{Event, Simulation};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"
output = "unused"

[system]
n = 400
rho = 0.25
seed = 3
thermalise = 2.0

[restitution]
model = "momentum_exchange"
r_m = 0.9

[run]
collisions = 6000
"#;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("granular-trace-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn granular(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("trace")
        .args(args)
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn record(d: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let scene = d.join("scene.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = d.join(name);
    let mut args = vec!["record", s(&scene), "-o", s(&out)];
    args.extend_from_slice(extra);
    let o = granular(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("6000 collisions"),
        "{}",
        text(&o.stdout)
    );
    out
}

#[test]
fn record_then_verify_agrees_and_json_says_so() {
    let d = dir("verify");
    let t = record(
        &d,
        "a.trace",
        &[
            "--every-collision",
            "--hash-every",
            "500",
            "--checkpoint-every",
            "4000",
        ],
    );
    let o = granular(&["verify", s(&t)]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(
        text(&o.stdout).contains("the runs agree"),
        "{}",
        text(&o.stdout)
    );
    let o = granular(&["verify", s(&t), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["agree"], true);
    assert_eq!(v["event_records"], 6000);
    // The same run recorded again is the same bytes.
    let t2 = record(
        &d,
        "b.trace",
        &[
            "--every-collision",
            "--hash-every",
            "500",
            "--checkpoint-every",
            "4000",
        ],
    );
    assert_eq!(std::fs::read(&t).unwrap(), std::fs::read(&t2).unwrap());
}

#[test]
fn diff_of_two_precisions_exits_1_with_the_divergence() {
    let d = dir("diff");
    let a = record(&d, "a.trace", &["--every-collision"]);
    let b = record(
        &d,
        "b.trace",
        &["--every-collision", "--precision", "double-double"],
    );
    let o = granular(&["diff", s(&a), s(&b)]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("first divergence at event") && out.contains("last agreeing"),
        "{out}"
    );
    let o = granular(&["diff", s(&a), s(&b), "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["agree"], false);
    assert!(v["divergence"]["event"].as_u64().unwrap() >= 1);
    assert!(v["divergence"]["collision"].as_u64().is_some(), "{v}");
}

#[test]
fn damaged_files_exit_2_naming_the_file_and_offset() {
    let d = dir("bad");
    let t = record(&d, "a.trace", &[]);
    let bytes = std::fs::read(&t).unwrap();
    let flipped = d.join("flipped.trace");
    let mut f = bytes.clone();
    let k = f.len() - 20;
    f[k] ^= 4;
    std::fs::write(&flipped, &f).unwrap();
    let cut = d.join("cut.trace");
    std::fs::write(&cut, &bytes[..bytes.len() - 5]).unwrap();
    let version = d.join("version.trace");
    let mut v = bytes.clone();
    v[8] = 2;
    std::fs::write(&version, &v).unwrap();
    for (file, says) in [
        (&flipped, "corrupt at byte"),
        (&cut, "truncated at byte"),
        (&version, "unsupported trace format version 2"),
    ] {
        let o = granular(&["verify", s(file)]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
        let e = text(&o.stderr);
        assert!(e.contains(s(file)) && e.contains(says), "{e}");
    }
    let o = granular(&["verify", s(&d.join("missing.trace"))]);
    assert_eq!(o.status.code(), Some(2));
    let o = granular(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
}

/// The engine's own collisions as a foreign log agree; a time shifted by 1e-6 at
/// event 100 is a disagreement there; a bad line is bad input naming the line.
#[test]
fn compare_log_and_export_initial() {
    let d = dir("log");
    let t = record(&d, "a.trace", &[]);
    let init = d.join("init.txt");
    let o = granular(&["export-initial", s(&t), "-o", s(&init)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let exported = std::fs::read_to_string(&init).unwrap();
    assert_eq!(exported.lines().count(), 401);
    assert_eq!(exported.lines().next(), Some("400 1e0 1e0"));
    // The engine's run from the trace's initial state, as a log.
    let bytes = std::fs::read(&t).unwrap();
    let mut sim: Simulation = granular::trace::Trace::parse(&bytes)
        .unwrap()
        .initial()
        .unwrap();
    let mut log = Vec::new();
    while log.len() < 2000 {
        if let Some(Event::Collision { a, b }) = sim.step().event {
            log.push((sim.time(), a, b));
        }
    }
    let write = |name: &str, shift: f64| {
        let p = d.join(name);
        let body: String = log
            .iter()
            .enumerate()
            .map(|(k, (t, a, b))| format!("{:e} {a} {b}\n", if k == 100 { t + shift } else { *t }))
            .collect();
        std::fs::write(&p, body).unwrap();
        p
    };
    let same = write("same.log", 0.0);
    let o = granular(&["compare-log", s(&t), s(&same)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("2000 of 2000 logged collisions agree"),
        "{}",
        text(&o.stdout)
    );
    let shifted = write("shifted.log", 1e-6);
    let o = granular(&["compare-log", s(&t), s(&shifted), "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["result"]["event"], 100, "{v}");
    assert_eq!(v["result"]["reason"], "time jump", "{v}");
    let bad = d.join("bad.log");
    std::fs::write(&bad, "# t i j\n0.1 1 2\n0.2 3\n").unwrap();
    let o = granular(&["compare-log", s(&t), s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains(s(&bad)) && e.contains("line 3"), "{e}");
}
