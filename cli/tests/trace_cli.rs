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
    // The engine's run from the exported state (read back to its bits), as a log.
    let granular::trace::foreign::Exported {
        box_size: size,
        state,
        spins,
    } = granular::trace::foreign::import_initial(&exported).unwrap();
    assert_eq!(spins, None);
    let bytes = std::fs::read(&t).unwrap();
    let recorded: Simulation = granular::trace::Trace::parse(&bytes)
        .unwrap()
        .initial()
        .unwrap();
    assert_eq!(state.positions, recorded.positions());
    assert_eq!(state.velocities, recorded.velocities());
    let scene = granular::Scene::given(size, state).restitution(recorded.restitution());
    let mut sim = Simulation::new(&scene).unwrap();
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
    let o = granular(&["compare-log", s(&t), s(&same), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["start"], "exported", "{v}");
    // The engine's run from the trace's own state (its predictions computed during
    // thermalisation, not from the exported numbers) agrees from that state.
    let mut own = recorded.clone();
    let mut own_log = String::new();
    let mut k = 0;
    while k < 2000 {
        if let Some(Event::Collision { a, b }) = own.step().event {
            own_log += &format!("{:e} {a} {b}\n", own.time());
            k += 1;
        }
    }
    let p = d.join("own.log");
    std::fs::write(&p, own_log).unwrap();
    let o = granular(&["compare-log", s(&t), s(&p), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["result"]["verdict"], "agree", "{v}");
    assert_eq!(v["start"], "recorded", "{v}");
    let bad = d.join("bad.log");
    std::fs::write(&bad, "# t i j\n0.1 1 2\n0.2 3\n").unwrap();
    let o = granular(&["compare-log", s(&t), s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains(s(&bad)) && e.contains("line 3"), "{e}");
}

/// `granular trace ARGS…`, killed (and failing the test) after `secs` seconds.
fn granular_within(secs: u64, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg("trace")
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("granular trace {args:?} gave no answer in {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn help_and_info() {
    let o = granular(&["--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("granular trace info FILE"));
    let d = dir("info");
    let t = record(&d, "a.trace", &["--every-collision"]);
    let o = granular(&["info", s(&t)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    for part in [
        "recorded by libgranular 0.2.0 (trace format 1)",
        "precision f64, N = 400",
        "detail: every collision; trace hash every 1000 events, checkpoint every 1000000 events",
        "(6000 collision records)",
        "r_m = 0.9",
    ] {
        assert!(out.contains(part), "{part:?} in {out}");
    }
    let o = granular(&["info", s(&t), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (v["n"].as_u64(), v["collision_records"].as_u64()),
        (Some(400), Some(6000)),
        "{v}"
    );
    assert_eq!(
        v["bytes"].as_u64(),
        Some(std::fs::metadata(&t).unwrap().len())
    );
}

#[test]
fn verify_refuses_what_is_not_a_regular_file_at_once() {
    let d = dir("fifo");
    let fifo = d.join("no-writer");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for (path, other) in [
        (s(&fifo), "/dev/null"),
        ("/dev/zero", "/dev/null"),
        ("/dev/urandom", "/dev/null"),
    ] {
        for args in [
            vec!["verify", path],
            vec!["diff", path, other],
            vec!["info", path],
        ] {
            let o = granular_within(20, &args);
            assert_eq!(o.status.code(), Some(2), "{args:?}");
            let e = text(&o.stderr);
            assert!(
                e.contains(path) && e.contains("not a regular file"),
                "{args:?}: {e}"
            );
        }
    }
}

#[test]
fn a_claim_the_records_cannot_prove_needs_max_events() {
    let d = dir("max-events");
    let t = record(
        &d,
        "bare.trace",
        &["--hash-every", "0", "--checkpoint-every", "0"],
    );
    let o = granular_within(120, &["verify", s(&t)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    let e = text(&o.stderr);
    assert!(
        e.contains("bare.trace") && e.contains("claims") && e.contains("no hashes or checkpoints"),
        "{e}"
    );
    let bytes = std::fs::read(&t).unwrap();
    let events = granular::trace::Trace::parse(&bytes).unwrap().events();
    let n = events.to_string();
    let o = granular_within(120, &["verify", s(&t), "--max-events", &n]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let fewer = (events - 1).to_string();
    let o = granular_within(120, &["verify", s(&t), "--max-events", &fewer]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains(&format!("the limit given is {fewer} events")));
}

#[test]
fn diff_of_a_trace_with_an_extra_law_change_does_not_agree() {
    use granular::trace::{format, Record, Trace};
    use granular::Restitution;
    let d = dir("extra-law");
    let a = record(&d, "a.trace", &[]);
    let bytes = std::fs::read(&a).unwrap();
    let t = Trace::parse(&bytes).unwrap();
    let mut recs: Vec<_> = t.records().map(|r| r.unwrap().1).collect();
    let at = recs[4].at();
    recs.insert(
        5,
        Record::Law {
            at,
            restitution: Restitution::MomentumExchange(0.8),
            tc: 0.0,
        },
    );
    let b = d.join("b.trace");
    std::fs::write(
        &b,
        format::write_trace(t.header(), t.initial_checkpoint(), &recs).unwrap(),
    )
    .unwrap();
    let o = granular(&["diff", s(&a), s(&b)]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    let out = text(&o.stdout);
    assert!(
        out.contains(&format!(
            "first divergence at event {}: collision law",
            at + 1
        )),
        "{out}"
    );
    // The same law with NaN: refused by diff as by verify, naming b.
    recs[5] = Record::Law {
        at,
        restitution: Restitution::MomentumExchange(f64::NAN),
        tc: 0.0,
    };
    std::fs::write(
        &b,
        format::write_trace(t.header(), t.initial_checkpoint(), &recs).unwrap(),
    )
    .unwrap();
    for args in [vec!["diff", s(&a), s(&b)], vec!["verify", s(&b)]] {
        let o = granular(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = text(&o.stderr);
        assert!(
            e.contains("b.trace") && e.contains("the law change at byte"),
            "{e}"
        );
    }
}

#[test]
fn export_log_is_read_back_by_compare_log_and_an_empty_log_is_an_error() {
    let d = dir("export-log");
    let t = record(&d, "a.trace", &["--every-collision"]);
    let log = d.join("a.log");
    let o = granular(&["export-log", s(&t), "-o", s(&log)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("6000 collisions"));
    let o = granular(&["compare-log", s(&t), s(&log)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("6000 of 6000 logged collisions agree"),
        "{}",
        text(&o.stdout)
    );
    let empty = d.join("empty.log");
    std::fs::write(&empty, "# t i j\n\n").unwrap();
    let o = granular(&["compare-log", s(&t), s(&empty)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    let e = text(&o.stderr);
    assert!(
        e.contains("empty.log") && e.contains("no collisions"),
        "{e}"
    );
    let h = record(&d, "h.trace", &[]);
    let o = granular(&["export-log", s(&h), "-o", s(&log)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("hashes only"));
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/traces")
        .join(name)
}

#[test]
fn the_0_2_0_fixtures_verify_and_upgrade_through_the_command_line() {
    let d = dir("fixtures");
    for name in [
        "periodic-f64-hashes.trace",
        "walls-gravity-f64-events.trace",
        "periodic-dd-collisions.trace",
    ] {
        let f = fixture(name);
        let o = granular(&["verify", s(&f)]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", text(&o.stderr));
        assert!(
            text(&o.stdout).contains("the runs agree"),
            "{}",
            text(&o.stdout)
        );
        let o = granular(&["info", s(&f)]);
        assert!(
            text(&o.stdout).contains("recorded by libgranular 0.2.0 (trace format 1)"),
            "{}",
            text(&o.stdout)
        );
        let up = d.join(name);
        let o = granular(&["upgrade", s(&f), "-o", s(&up)]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", text(&o.stderr));
        let said = text(&o.stdout);
        assert!(
            said.contains("trace format 1 (already in it: the copy is byte for byte the same)")
                && said.contains("verdict kept: the runs agree"),
            "{said}"
        );
        assert_eq!(std::fs::read(&up).unwrap(), std::fs::read(&f).unwrap());
        let o = granular(&["verify", s(&up)]);
        assert_eq!(o.status.code(), Some(0));
    }
    // A file that is not a trace is refused, and nothing is written.
    let not = d.join("not.trace");
    std::fs::write(&not, b"not a trace").unwrap();
    let out = d.join("out.trace");
    let o = granular(&["upgrade", s(&not), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("not.trace"), "{}", text(&o.stderr));
    assert!(!out.exists());
}

#[test]
fn a_divergence_names_the_last_agreeing_checkpoint_and_the_command_that_replays_from_it() {
    use granular::trace::{format, Record, Trace};
    let d = dir("from");
    let bytes = std::fs::read(fixture("periodic-f64-collisions.trace")).unwrap();
    let t = Trace::parse(&bytes).unwrap();
    let mut recs: Vec<Record<'_>> = t.records().map(|r| r.unwrap().1).collect();
    let k = recs
        .iter()
        .rposition(|r| matches!(r, Record::Event { .. }))
        .unwrap();
    if let Record::Event { time, .. } = &mut recs[k] {
        *time = f64::from_bits(time.to_bits() ^ 1);
    }
    let bad = d.join("bad.trace");
    std::fs::write(
        &bad,
        format::write_trace(t.header(), t.initial_checkpoint(), &recs).unwrap(),
    )
    .unwrap();
    let o = granular(&["verify", s(&bad)]);
    assert_eq!(o.status.code(), Some(1));
    let out = text(&o.stdout);
    let cmd = format!("granular trace verify {} --from 2500", s(&bad));
    assert!(
        out.contains("last agreeing checkpoint: after event 2500; replay from it:")
            && out.contains(&cmd),
        "{out}"
    );
    // The command, run, finds the same divergence.
    let o = granular(&["verify", s(&bad), "--from", "2500"]);
    assert_eq!(o.status.code(), Some(1));
    let again = text(&o.stdout);
    let first = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("first divergence"))
            .map(str::to_string)
    };
    assert_eq!(first(&again), first(&out));
    assert!(first(&out).is_some(), "{out}");
    let o = granular(&["verify", s(&bad), "--from", "7"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("no checkpoint after event 7 to replay from"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn diff_across_precisions_within_a_tolerance_says_how_far_the_pairs_agree() {
    let (a, b) = (
        fixture("periodic-f64-collisions.trace"),
        fixture("periodic-dd-collisions.trace"),
    );
    let o = granular(&["diff", s(&a), s(&b), "--tolerance", "1e-9"]);
    let out = text(&o.stdout);
    assert!(out.contains("with tolerance 1e-9: "), "{out}");
    let pairs: u64 = out
        .split("with tolerance 1e-9: ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    assert!(pairs > 100, "{out}");
    assert!(out.contains("(smooth, as chaos grows)"), "{out}");
    let o = granular(&["diff", s(&a), s(&b), "--tolerance", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--tolerance \"-1\""),
        "{}",
        text(&o.stderr)
    );
    // compare-log of an f32 log: the pairs are counted whatever the times do.
    let d = dir("tolerance");
    let log = d.join("f32.log");
    let f32 = fixture("periodic-f32-collisions.trace");
    assert_eq!(
        granular(&["export-log", s(&f32), "-o", s(&log)])
            .status
            .code(),
        Some(0)
    );
    let o = granular(&["compare-log", s(&a), s(&log), "--tolerance", "1e-6"]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    let agreeing: u64 = out.split(' ').next().unwrap().parse().unwrap();
    assert!(agreeing > 100, "{out}");
    assert!(
        out.contains("verdict: consistent with rounding chaos"),
        "{out}"
    );
}
