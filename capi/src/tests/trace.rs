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
