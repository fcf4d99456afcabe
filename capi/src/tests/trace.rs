//! Traces through the C ABI: a recorder handle's file verifies; the divergence
//! struct is filled; misuse gets statuses, never a panic; and damaged files fed to
//! `gr_trace_verify_file` (truncations, byte changes, splices) are fuzzed as
//! checkpoints are in fuzz.rs: never GR_OK, never GR_ERR_INTERNAL, always a
//! message naming the file.

use super::support::{message, ok};
use crate::*;
use std::ffi::CString;
use std::ptr::null_mut;

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("granular-capi-trace-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn c(p: &std::path::Path) -> CString {
    CString::new(p.to_str().unwrap()).unwrap()
}

/// A small run recorded through the ABI into `path`.
fn record(path: &std::path::Path, detail: i32) {
    let mut scene = null_mut();
    ok(unsafe { gr_scene_new_lattice(100, 0.25, &mut scene) });
    ok(unsafe { gr_scene_set_thermalise(scene, 1.0) });
    ok(unsafe { gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.9) });
    let mut sim = null_mut();
    ok(unsafe { gr_simulation_new(scene, &mut sim) });
    unsafe { gr_scene_destroy(scene) };
    let mut rec = null_mut();
    let p = c(path);
    ok(unsafe {
        gr_trace_record_start(
            sim,
            p.as_ptr(),
            detail,
            100,
            1000,
            c"abi".as_ptr(),
            &mut rec,
        )
    });
    ok(unsafe { gr_trace_record_advance_collisions(rec, 800) });
    let mut kind = -1;
    ok(unsafe { gr_trace_record_step(rec, &mut kind) });
    assert!((GR_EVENT_COLLISION..=GR_EVENT_INVALIDATED).contains(&kind));
    ok(unsafe { gr_trace_record_set_restitution(rec, GR_LAW_CONTACT_VELOCITY, 0.7, 0.0) });
    ok(unsafe { gr_trace_record_advance_collisions(rec, 400) });
    let mut events = 0;
    ok(unsafe { gr_trace_record_events(rec, &mut events) });
    assert!(events > 1200);
    let mut last = null_mut();
    ok(unsafe { gr_trace_record_finish(rec, &mut last) });
    let mut n = 0;
    ok(unsafe { gr_collisions(last, &mut n) });
    let mut n0 = 0;
    ok(unsafe { gr_collisions(sim, &mut n0) });
    assert_eq!(n, n0 + 1200 + (kind == GR_EVENT_COLLISION) as u64);
    // Finished: nothing more is recorded.
    assert_eq!(
        unsafe { gr_trace_record_advance_collisions(rec, 1) },
        GR_ERR_INVALID_ARGUMENT
    );
    assert_eq!(
        unsafe { gr_trace_record_finish(rec, null_mut()) },
        GR_ERR_INVALID_ARGUMENT
    );
    unsafe {
        gr_trace_recorder_destroy(rec);
        gr_simulation_destroy(sim);
        gr_simulation_destroy(last);
    }
}

fn verify(path: &std::path::Path) -> (i32, GrDivergence) {
    let p = c(path);
    let mut d = std::mem::MaybeUninit::<GrDivergence>::uninit();
    let st = unsafe { gr_trace_verify_file(p.as_ptr(), d.as_mut_ptr()) };
    assert_ne!(st, GR_ERR_INTERNAL, "verify panicked: {}", message());
    let d = if st == GR_OK || st == GR_DIVERGED {
        unsafe { d.assume_init() }
    } else {
        GrDivergence {
            field: -1,
            ..unsafe { std::mem::zeroed() }
        }
    };
    (st, d)
}

#[test]
fn a_recorded_file_verifies_and_diffs_clean() {
    let d = dir();
    for detail in [GR_TRACE_HASHES, GR_TRACE_COLLISIONS, GR_TRACE_EVENTS] {
        let f = d.join(format!("ok-{detail}.trace"));
        record(&f, detail);
        let (st, div) = verify(&f);
        assert_eq!(st, GR_OK, "{}", message());
        assert_eq!(div.field, GR_FIELD_NONE);
        let mut out = std::mem::MaybeUninit::<GrDivergence>::uninit();
        let p = c(&f);
        ok(unsafe { gr_trace_diff_files(p.as_ptr(), p.as_ptr(), out.as_mut_ptr()) });
    }
}

#[test]
fn misuse_gets_statuses() {
    let mut rec = null_mut();
    let p = c(&dir().join("never.trace"));
    assert_eq!(
        unsafe {
            gr_trace_record_start(
                std::ptr::null(),
                p.as_ptr(),
                0,
                1,
                1,
                std::ptr::null(),
                &mut rec,
            )
        },
        GR_ERR_NULL_POINTER
    );
    assert!(rec.is_null());
    let mut d = std::mem::MaybeUninit::<GrDivergence>::uninit();
    assert_eq!(
        unsafe { gr_trace_verify_file(std::ptr::null(), d.as_mut_ptr()) },
        GR_ERR_NULL_POINTER
    );
    let missing = c(&dir().join("missing.trace"));
    assert_eq!(
        unsafe { gr_trace_verify_file(missing.as_ptr(), d.as_mut_ptr()) },
        GR_ERR_IO
    );
    assert!(message().contains("missing.trace"), "{}", message());
    let mut scene = null_mut();
    ok(unsafe { gr_scene_new_lattice(50, 0.2, &mut scene) });
    let mut sim = null_mut();
    ok(unsafe { gr_simulation_new(scene, &mut sim) });
    assert_eq!(
        unsafe { gr_trace_record_start(sim, p.as_ptr(), 7, 1, 1, std::ptr::null(), &mut rec) },
        GR_ERR_INVALID_ARGUMENT
    );
    assert!(rec.is_null());
    unsafe {
        gr_scene_destroy(scene);
        gr_simulation_destroy(sim);
    }
}

/// A small deterministic generator (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[test]
fn damaged_files_are_fuzzed() {
    let d = dir();
    let good = d.join("good.trace");
    record(&good, GR_TRACE_COLLISIONS);
    let bytes = std::fs::read(&good).unwrap();
    let bad = d.join("fuzzed.trace");
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for round in 0..300 {
        let mut b = bytes.clone();
        match round % 3 {
            0 => b.truncate(rng.below(bytes.len())),
            1 => {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            _ => {
                let (i, j) = (rng.below(b.len()), rng.below(b.len()));
                b.truncate(i);
                b.extend_from_slice(&bytes[j..]);
            }
        }
        if b == bytes {
            continue;
        }
        std::fs::write(&bad, &b).unwrap();
        let (st, _) = verify(&bad);
        assert!(
            [
                GR_ERR_TRACE_CORRUPT,
                GR_ERR_TRACE_TRUNCATED,
                GR_ERR_TRACE_VERSION
            ]
            .contains(&st),
            "round {round}: status {st}: {}",
            message()
        );
        let m = message();
        assert!(
            m.contains("fuzzed.trace") && m.contains("byte"),
            "round {round}: {m}"
        );
    }
}

/// `f` on another thread, with an answer required within `secs` seconds.
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(secs))
        .expect("no answer in time")
}

/// Status and message of `gr_trace_verify_file` on `path`, within 20 s.
fn verify_within(path: std::path::PathBuf) -> (i32, String) {
    within(20, move || {
        let (st, _) = verify(&path);
        (st, message())
    })
}

#[test]
fn only_regular_files_are_read() {
    let d = dir();
    let fifo = d.join("no-writer.fifo");
    let _ = std::fs::remove_file(&fifo);
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    // A FIFO without a writer: refused at once (it would block an open for read).
    let (st, m) = verify_within(fifo.clone());
    assert_eq!(st, GR_ERR_IO, "{m}");
    assert!(m.contains("a FIFO, not a regular file"), "{m}");
    let p = c(&fifo);
    let g = c(&d.join("ok-fifo-pair.trace"));
    record(&d.join("ok-fifo-pair.trace"), GR_TRACE_HASHES);
    let (pa, pb) = (p.clone(), g.clone());
    let st = within(20, move || {
        let mut out = std::mem::MaybeUninit::<GrDivergence>::uninit();
        unsafe { gr_trace_diff_files(pb.as_ptr(), pa.as_ptr(), out.as_mut_ptr()) }
    });
    assert_eq!(st, GR_ERR_IO);
    // Devices that never end, and a directory.
    for (path, kind) in [
        ("/dev/zero", "a character device"),
        ("/dev/urandom", "a character device"),
        ("/", "a directory"),
    ] {
        let (st, m) = verify_within(path.into());
        assert_eq!(st, GR_ERR_IO, "{path}: {m}");
        assert!(m.contains(path) && m.contains(kind), "{path}: {m}");
    }
    std::fs::remove_file(&fifo).unwrap();
}

/// A trace file rewritten from its parts with `edit` (every checksum good).
fn forged(
    good: &std::path::Path,
    name: &str,
    edit: impl FnOnce(&mut Vec<granular_core::trace::Record<'_>>),
) -> std::path::PathBuf {
    use granular_core::trace::{format, Trace};
    let bytes = std::fs::read(good).unwrap();
    let t = Trace::parse(&bytes).unwrap();
    let mut recs: Vec<_> = t.records().map(|r| r.unwrap().1).collect();
    edit(&mut recs);
    let out = format::write_trace(t.header(), t.initial_checkpoint(), &recs).unwrap();
    let p = dir().join(name);
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn a_forged_length_is_refused_and_a_limit_is_kept() {
    use granular_core::trace::Record;
    let good = dir().join("limit-good.trace");
    record(&good, GR_TRACE_HASHES);
    let bad = forged(&good, "limit-forged.trace", |recs| {
        if let Some(Record::End { at, .. }) = recs.last_mut() {
            *at = 1 << 40;
        }
    });
    let (st, m) = verify_within(bad.clone());
    assert_eq!(st, GR_ERR_TRACE_CORRUPT, "{m}");
    assert!(
        m.contains("limit-forged.trace") && m.contains("claims 1099511627776 events"),
        "{m}"
    );
    let bytes = std::fs::read(&good).unwrap();
    let events = granular_core::trace::Trace::parse(&bytes).unwrap().events();
    let run = |p: &std::path::Path, n: u64| {
        let p = c(p);
        let mut d = std::mem::MaybeUninit::<GrDivergence>::uninit();
        unsafe { gr_trace_verify_file_limited(p.as_ptr(), n, d.as_mut_ptr()) }
    };
    assert_eq!(run(&good, events), GR_OK, "{}", message());
    assert_eq!(run(&good, events - 1), GR_ERR_TRACE_CORRUPT);
    assert!(message().contains("the limit given is"), "{}", message());
    assert_eq!(run(&bad, 1000), GR_ERR_TRACE_CORRUPT);
}

#[test]
fn diff_refuses_what_verify_refuses_naming_the_file() {
    use granular_core::trace::Record;
    use granular_core::Restitution;
    let good = dir().join("diff-good.trace");
    record(&good, GR_TRACE_HASHES);
    let bad = forged(&good, "diff-nan-law.trace", |recs| {
        let at = recs[1].at();
        recs.insert(
            2,
            Record::Law {
                at,
                restitution: Restitution::MomentumExchange(f64::NAN),
                tc: 0.0,
            },
        );
    });
    let (pa, pb) = (c(&good), c(&bad));
    let mut out = std::mem::MaybeUninit::<GrDivergence>::uninit();
    let st = unsafe { gr_trace_diff_files(pa.as_ptr(), pb.as_ptr(), out.as_mut_ptr()) };
    assert!(
        st >= GR_ERROR_BASE && st != GR_ERR_INTERNAL,
        "{st}: {}",
        message()
    );
    let m = message();
    assert!(
        m.contains("diff-nan-law.trace") && m.contains("the law change at byte"),
        "{m}"
    );
    let (vst, _) = verify(&bad);
    assert_eq!(vst, st, "verify and diff refuse alike");
}

fn fixture(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/traces")
        .join(name)
}

#[test]
fn a_0_2_0_fixture_verifies_and_upgrades_to_the_same_bytes() {
    let d = dir();
    for name in ["periodic-f64-collisions.trace", "sheared-f64-events.trace"] {
        let f = fixture(name);
        let (st, div) = verify(&f);
        assert_eq!(st, GR_OK, "{name}: {}", message());
        assert_eq!(div.field, GR_FIELD_NONE);
        let out = d.join(format!("up-{name}"));
        let (i, o) = (c(&f), c(&out));
        ok(unsafe { gr_trace_upgrade_file(i.as_ptr(), o.as_ptr()) });
        assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&f).unwrap());
        assert_eq!(verify(&out).0, GR_OK);
    }
    // Bad input: statuses and messages naming the file, nothing written.
    let bad = d.join("up-bad.trace");
    std::fs::write(&bad, b"GRTRACE\0\x02\0\0\0").unwrap();
    let out = d.join("up-none.trace");
    let (i, o) = (c(&bad), c(&out));
    assert_eq!(
        unsafe { gr_trace_upgrade_file(i.as_ptr(), o.as_ptr()) },
        GR_ERR_TRACE_VERSION
    );
    let m = message();
    assert!(
        m.contains("up-bad.trace") && m.contains("format version 2"),
        "{m}"
    );
    assert!(!out.exists());
    assert_eq!(
        unsafe { gr_trace_upgrade_file(std::ptr::null(), o.as_ptr()) },
        GR_ERR_NULL_POINTER
    );
    // Only a regular file is replaced.
    let f = c(&fixture("periodic-f64-hashes.trace"));
    let dirp = c(&d);
    assert_eq!(
        unsafe { gr_trace_upgrade_file(f.as_ptr(), dirp.as_ptr()) },
        GR_ERR_IO
    );
}

#[test]
fn a_diff_across_precisions_within_a_tolerance_goes_past_the_first_collision() {
    let (a, b) = (
        c(&fixture("periodic-f64-collisions.trace")),
        c(&fixture("periodic-dd-collisions.trace")),
    );
    let mut out = std::mem::MaybeUninit::<GrDivergence>::uninit();
    let st = unsafe { gr_trace_diff_files(a.as_ptr(), b.as_ptr(), out.as_mut_ptr()) };
    assert_eq!(st, GR_DIVERGED);
    let exact = unsafe { out.assume_init() }.collision;
    let st =
        unsafe { gr_trace_diff_files_tolerance(a.as_ptr(), b.as_ptr(), 0, 1e-9, out.as_mut_ptr()) };
    let m = message();
    assert_eq!(st, GR_DIVERGED, "{m}");
    let within = unsafe { out.assume_init() };
    assert!(
        within.collision > 10 * exact,
        "{} vs {exact}",
        within.collision
    );
    assert!(m.contains("leading collisions have the same pairs"), "{m}");
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let st = unsafe {
            gr_trace_diff_files_tolerance(a.as_ptr(), b.as_ptr(), 0, bad, out.as_mut_ptr())
        };
        assert_eq!(st, GR_ERR_INVALID_ARGUMENT);
        assert!(message().contains("tolerance"), "{}", message());
    }
}
