//! Traces written by libgranular 0.2.0 stay readable and verify with every later
//! version: the fixtures of `tests/fixtures/traces/` (written by
//! `examples/trace_fixtures.rs` from `tests/common/trace_fixtures.rs`) are read,
//! verified and upgraded here, and this build must still write their bytes. Also:
//! a divergence a deliberate trajectory change explains is named as such, replays
//! restart from a recorded checkpoint, and runs of different precisions compare
//! within a tolerance.

#[path = "common/trace_fixtures.rs"]
mod trace_fixtures;

use granular::trace::{self, format, Change, Field, Record, Trace, VerifyOptions};
use std::path::PathBuf;
use trace_fixtures::{fixtures, record};

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/traces")
}

fn read(name: &str) -> Vec<u8> {
    std::fs::read(dir().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_fixture_is_listed_and_every_listed_one_is_committed() {
    let mut on_disk: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = fixtures().iter().map(|f| f.name.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed);
}

#[test]
fn the_fixtures_of_0_2_0_read_and_verify_with_this_build() {
    for f in fixtures() {
        let bytes = read(f.name);
        let t = Trace::parse(&bytes).unwrap_or_else(|e| panic!("{}: {e}", f.name));
        assert_eq!(t.format_version(), 1, "{}", f.name);
        assert_eq!(t.header().library, "0.2.0", "{}", f.name);
        assert_eq!(t.header().detail, f.options.detail, "{}", f.name);
        assert_eq!(
            t.header().precision,
            f.scene.options.precision,
            "{}",
            f.name
        );
        let r = trace::verify(&t).unwrap_or_else(|e| panic!("{}: {e}", f.name));
        // A divergence is allowed only where a deliberate change explains it.
        if let Some(d) = &r.divergence {
            assert!(
                !r.explained.is_empty(),
                "{}: an unexplained divergence of a 0.2.0 trace: {d}",
                f.name
            );
        }
        assert!(
            r.state_hashes >= 1,
            "{}: the end's state hash is compared",
            f.name
        );
    }
}

#[test]
fn this_build_still_writes_the_bytes_0_2_0_wrote() {
    for f in fixtures() {
        let now = record(&f);
        assert!(
            now == read(f.name),
            "{}: the recorder no longer writes the bytes libgranular 0.2.0 wrote for this \
             scene. Either the trace format changed (bump trace::FORMAT_VERSION and keep the \
             reader of format 1 in format::READ_VERSIONS; the fixture stays) or the trajectory \
             did (add the version and its reason to trace::changes::CHANGES and CHANGELOG.md)",
            f.name
        );
    }
}

#[test]
fn an_upgrade_keeps_every_fixture_and_its_verdict() {
    for f in fixtures() {
        let bytes = read(f.name);
        let t = Trace::parse(&bytes).unwrap();
        let u = trace::upgrade(&t, &VerifyOptions::default()).unwrap();
        assert_eq!(u.from, 1);
        // Format 1 is the current one: the upgrade is a byte-identical copy.
        assert!(u.bytes == bytes, "{}", f.name);
        let again = Trace::parse(&u.bytes).unwrap();
        assert_eq!(again.format_version(), trace::FORMAT_VERSION);
        assert_eq!(
            format!("{:?}", trace::verify(&again).unwrap()),
            format!("{:?}", u.verdict),
            "{}",
            f.name
        );
        assert_eq!(u.verdict.divergence, None, "{}", f.name);
    }
}

/// The records of a trace, and the trace written again with `edit` applied.
fn forged(bytes: &[u8], edit: impl FnOnce(&mut trace::Header, &mut Vec<Record<'_>>)) -> Vec<u8> {
    let t = Trace::parse(bytes).unwrap();
    let mut h = t.header().clone();
    let mut recs: Vec<Record<'_>> = t.records().map(|r| r.unwrap().1).collect();
    edit(&mut h, &mut recs);
    format::write_trace(&h, t.initial_checkpoint(), &recs).unwrap()
}

/// An upgrade keeps a divergence too: the same report from the old bytes and the new.
#[test]
fn an_upgrade_keeps_a_divergence() {
    let bytes = read("periodic-f64-collisions.trace");
    let bad = forged(&bytes, |_, recs| {
        let k = recs
            .iter()
            .position(|r| matches!(r, Record::Hash { at, .. } if *at == 1000))
            .unwrap();
        if let Record::Hash { value, .. } = &mut recs[k] {
            *value ^= 1;
        }
    });
    let t = Trace::parse(&bad).unwrap();
    let u = trace::upgrade(&t, &VerifyOptions::default()).unwrap();
    assert_eq!(u.bytes, bad);
    let d = u
        .verdict
        .divergence
        .clone()
        .expect("the tampered hash diverges");
    assert_eq!((d.event, d.field), (1000, Field::TraceHash));
    // (Compared as written out: unknown values are NaN.)
    assert_eq!(
        format!("{:?}", trace::verify(&t).unwrap()),
        format!("{:?}", u.verdict)
    );
}

static CHANGED_IN_0_2_0: &[Change] = &[Change {
    version: "0.2.0",
    affects: "every scene",
    reason: "a test's planted change of the collision times",
}];
static CHANGED_LATER: &[Change] = &[Change {
    version: "0.2.1",
    affects: "every scene",
    reason: "a change after this library",
}];

/// A trace recorded by "0.1.9" whose fifth collision time differs by one bit: a
/// change of trajectory between its library and this one.
fn older_and_moved() -> Vec<u8> {
    forged(&read("periodic-f64-collisions.trace"), |h, recs| {
        h.library = "0.1.9".into();
        let k = recs
            .iter()
            .position(|r| matches!(r, Record::Event { .. }))
            .unwrap()
            + 4;
        if let Record::Event { time, .. } = &mut recs[k] {
            *time = f64::from_bits(time.to_bits() + 1);
        }
    })
}

#[test]
fn a_divergence_a_deliberate_change_explains_is_named_with_its_version_and_reason() {
    let bytes = older_and_moved();
    let t = Trace::parse(&bytes).unwrap();
    let with = |changes| VerifyOptions {
        changes,
        ..VerifyOptions::default()
    };
    let r = trace::verify_with_options(&t, &with(CHANGED_IN_0_2_0)).unwrap();
    let d = r.divergence.as_ref().expect("the moved time diverges");
    assert_eq!(d.field, Field::Time);
    assert_eq!(r.explained, CHANGED_IN_0_2_0.to_vec());
    let e = r.explanation().unwrap();
    assert!(
        e.contains("libgranular 0.2.0 changed every scene: a test's planted change"),
        "{e}"
    );
    // A change after this library, or none, explains nothing.
    for table in [CHANGED_LATER, &[]] {
        let r = trace::verify_with_options(&t, &with(table)).unwrap();
        assert!(r.divergence.is_some());
        assert!(r.explained.is_empty() && r.explanation().is_none());
    }
    // The same trace recorded by this version: its divergence is not explained.
    let own = forged(&bytes, |h, _| h.library = "0.2.0".into());
    let r =
        trace::verify_with_options(&Trace::parse(&own).unwrap(), &with(CHANGED_IN_0_2_0)).unwrap();
    assert!(r.divergence.is_some() && r.explained.is_empty());
    // diff: the two runs' libraries straddle the change.
    let good = read("periodic-f64-collisions.trace");
    let r = trace::diff_with_options(
        &Trace::parse(&bytes).unwrap(),
        &Trace::parse(&good).unwrap(),
        &with(CHANGED_IN_0_2_0),
    )
    .unwrap();
    assert!(r.divergence.is_some());
    assert_eq!(r.explained, CHANGED_IN_0_2_0.to_vec());
    assert!(
        r.notes.iter().any(|n| n.contains("0.1.9 and 0.2.0")),
        "{:?}",
        r.notes
    );
}

#[test]
fn a_replay_restarts_from_a_recorded_checkpoint() {
    let bytes = read("periodic-f64-collisions.trace");
    let t = Trace::parse(&bytes).unwrap();
    let from = |e| VerifyOptions {
        from: Some(e),
        ..VerifyOptions::default()
    };
    let whole = trace::verify(&t).unwrap();
    let part = trace::verify_with_options(&t, &from(2500)).unwrap();
    assert_eq!(part.divergence, None);
    assert_eq!(part.events, whole.events);
    assert!(part.event_records < whole.event_records && part.event_records > 0);
    let e = trace::verify_with_options(&t, &from(2400)).unwrap_err();
    assert!(
        e.to_string().contains(
            "no checkpoint after event 2400 to replay from: its checkpoints are after events 2500"
        ),
        "{e}"
    );
    // A divergence after the checkpoint names it, and the replay from it finds the
    // same divergence.
    let bad = forged(&bytes, |_, recs| {
        let k = recs
            .iter()
            .rposition(|r| matches!(r, Record::Event { .. }))
            .unwrap();
        if let Record::Event { time, .. } = &mut recs[k] {
            *time = f64::from_bits(time.to_bits() ^ 1);
        }
    });
    let t = Trace::parse(&bad).unwrap();
    let r = trace::verify(&t).unwrap();
    let c = r
        .last_agreeing_checkpoint
        .expect("a checkpoint agreed before the end");
    let again = trace::verify_with_options(&t, &from(c)).unwrap();
    assert_eq!(
        format!("{:?}", again.divergence),
        format!("{:?}", r.divergence)
    );
    assert_eq!(again.last_agreeing_checkpoint, Some(c));
}

#[test]
fn initial_states_that_differ_are_reported_as_such_and_disks_carry_no_ulps() {
    let a = read("periodic-f64-collisions.trace");
    let b = read("rough-f64-collisions.trace");
    let r = trace::diff(&Trace::parse(&a).unwrap(), &Trace::parse(&b).unwrap()).unwrap();
    let d = r.divergence.unwrap();
    assert_eq!(d.event, 0);
    let s = d.to_string();
    assert!(
        s.starts_with("the runs differ from the start: their initial states differ in"),
        "{s}"
    );
    assert!(
        !s.contains("last agreeing") && !s.contains("unknown"),
        "{s}"
    );
    assert!(s.contains("expected: the initial state"), "{s}");
    // Pairs that differ: disk numbers, not a quantity with ulps.
    let moved = forged(&a, |_, recs| {
        let k = recs
            .iter()
            .position(|r| matches!(r, Record::Event { .. }))
            .unwrap()
            + 9;
        if let Record::Event {
            event: granular::Event::Collision { a, .. },
            ..
        } = &mut recs[k]
        {
            *a = (*a + 1) % 64;
        }
    });
    let r = trace::verify(&Trace::parse(&moved).unwrap()).unwrap();
    let d = r.divergence.unwrap();
    assert_eq!(d.field, Field::Disks);
    assert_eq!(d.ulps, 0);
    assert!(d.difference.is_nan());
    assert!(!d.to_string().contains("ulp"), "{d}");
}

#[test]
fn runs_of_two_precisions_agree_within_a_tolerance_until_chaos_parts_their_pairs() {
    let a = read("periodic-f64-collisions.trace");
    let b = read("periodic-dd-collisions.trace");
    let (ta, tb) = (Trace::parse(&a).unwrap(), Trace::parse(&b).unwrap());
    let exact = trace::diff(&ta, &tb).unwrap();
    let first = exact.divergence.as_ref().unwrap().collision.unwrap();
    let o = VerifyOptions {
        tolerance: Some(1e-9),
        ..VerifyOptions::default()
    };
    let r = trace::diff_with_options(&ta, &tb, &o).unwrap();
    let t = r.tolerance.as_ref().expect("a tolerance report");
    assert!(
        t.pairs_agreeing > 10 * first,
        "pairs agree for {} collisions, the exact diff stopped at {first}",
        t.pairs_agreeing
    );
    // The difference grows smoothly, as chaos does: no one-collision jump.
    assert!(
        t.largest_step < granular::trace::foreign::JUMP,
        "{}",
        t.largest_step
    );
    let growth: Vec<f64> = t.growth.iter().map(|g| g.1).collect();
    assert!(growth.windows(2).all(|w| w[0] <= w[1]), "{growth:?}");
    // Until the pairs part (or a time leaves the tolerance).
    if let Some(d) = &r.divergence {
        assert!(d.collision.unwrap() > first);
        assert!(matches!(d.field, Field::Disks | Field::Time), "{d}");
    }
    // The same runs with a tolerance too small for f64 rounding stop where the
    // exact comparison does.
    let tight = VerifyOptions {
        tolerance: Some(1e-30),
        ..VerifyOptions::default()
    };
    let r = trace::diff_with_options(&ta, &tb, &tight).unwrap();
    assert_eq!(r.divergence.unwrap().collision, Some(first));
}

#[test]
fn an_export_reads_back_exactly_and_a_run_from_it_has_the_recorded_runs_hash() {
    use granular::trace::foreign::{self, Exported};
    use granular::trace::{Detail, Options, Recorder};
    use granular::{Scene, Simulation};
    // Rough disks: the angular velocities are exported too.
    let bytes = read("rough-f64-collisions.trace");
    let sim = Trace::parse(&bytes).unwrap().initial().unwrap();
    let text = foreign::export_initial(&sim);
    let e = foreign::import_initial(&text).unwrap();
    assert_eq!(e.state.positions, sim.positions());
    assert_eq!(e.state.velocities, sim.velocities());
    assert_eq!(e.spins.as_deref(), Some(&sim.spins()[..]));
    assert_eq!(e.box_size, sim.box_size());
    // A golden recorded from the exported state; the same engine started from that
    // golden's own export, run as long, ends with the recorded state hash.
    let start = foreign::exported_start(&sim).unwrap();
    let o = Options {
        detail: Detail::Hashes,
        hash_every: 100,
        checkpoint_every: 0,
    };
    let mut rec = Recorder::new(start, o, "from the export", Vec::new()).unwrap();
    assert_eq!(
        rec.advance_collisions(1000).unwrap(),
        granular::Outcome::Reached
    );
    let (end, bytes) = rec.finish().unwrap();
    let golden = Trace::parse(&bytes).unwrap();
    let Exported {
        box_size,
        state,
        spins,
    } = foreign::import_initial(&foreign::export_initial(&golden.initial().unwrap())).unwrap();
    let scene = Scene::given(box_size, state)
        .restitution(sim.restitution())
        .roughness(sim.roughness())
        .spins(spins.unwrap());
    let mut again = Simulation::new(&scene).unwrap();
    assert_eq!(again.state_hash(), golden.header().initial_hash);
    assert_eq!(again.advance_collisions(1000), granular::Outcome::Reached);
    assert_eq!(again.state_hash(), end.state_hash());
    // Bad text: the line and what is wrong.
    for (bad, what) in [
        ("", "the state is empty"),
        (
            "2 1e0 1e0\n0.5 0.5 0 0 0.1 1\n",
            "1 disks given, the first line says N = 2",
        ),
        (
            "1 1e0 1e0\n0.5 0.5 0 x 0.1 1\n",
            "line 2: vy \"x\" is not a finite number",
        ),
        ("1 1e0\n", "line 1: expected `N Lx Ly`"),
        (
            "1 1 1\n0.5 0.5 0 0 0.1\n",
            "line 2: expected `x y vx vy sigma m` (and omega), found 5",
        ),
    ] {
        let e = foreign::import_initial(bad).unwrap_err();
        assert!(e.to_string().contains(what), "{e}");
    }
}
