//! The boundary machinery: panics caught and turned into statuses, poisoned handles,
//! handles used from two threads at once (busy, never torn).

use super::support::{message, ok};
use crate::error::Report;
use crate::guard::{guard, with_sim_mut};
use crate::simulation::{into_handle, GrSimulation};
use crate::*;
use granular_core::{Scene, Simulation};
use std::ptr::null_mut;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Barrier;
use std::time::{Duration, Instant};

#[test]
fn a_panic_becomes_an_internal_error_with_a_message() {
    let st = guard(|| -> Result<(), Report> { panic!("boom {}", 42) });
    assert_eq!(st, GR_ERR_INTERNAL);
    assert!(message().contains("boom 42"), "{}", message());
    assert_eq!(guard(|| Ok(())), GR_OK);
    assert_eq!(message(), "");
}

#[test]
fn a_panic_on_a_handle_poisons_it() {
    let sim = Simulation::new(&Scene::lattice(16, 0.2).seed(1)).unwrap();
    let h = into_handle(GrSimulation::new(sim));
    // SAFETY: `h` is a live handle.
    let st = unsafe { with_sim_mut(h, |_| panic!("inside")) };
    assert_eq!(st, GR_ERR_INTERNAL);
    let mut n = 0usize;
    // SAFETY: `h` is live (poisoned); `n` is writable.
    assert_eq!(unsafe { gr_n(h, &mut n) }, GR_ERR_INTERNAL);
    assert!(message().contains("poisoned"));
    // SAFETY: `h` is live and released once.
    assert_eq!(unsafe { gr_simulation_destroy(h) }, GR_OK);
}

/// Owns a simulation handle made from a lattice scene.
fn lattice_handle(n: usize, seed: u64) -> *mut GrSimulation {
    let sim = Simulation::new(&Scene::lattice(n, 0.25).seed(seed).thermalise(0.5)).unwrap();
    into_handle(GrSimulation::new(sim))
}

/// Runs `a` and `b` on two threads at once, each until either has seen a call
/// refused as busy (or 20 s have passed), and returns how many each refused.
fn hammer(a: impl Fn() -> i32 + Sync, b: impl Fn() -> i32 + Sync) -> (u64, u64) {
    let start = Barrier::new(2);
    let seen = AtomicBool::new(false);
    let until = Instant::now() + Duration::from_secs(20);
    let run = |f: &(dyn Fn() -> i32 + Sync)| {
        start.wait();
        let (mut busy, mut done) = (0, 0);
        // More calls after the first refusal keep both threads overlapping, until
        // this one has also had calls that ran.
        let mut extra = 200;
        while (extra > 0 || done < 20) && Instant::now() < until {
            let st = f();
            assert!(
                st == GR_OK || st == GR_ERR_BUSY || (0..GR_ERROR_BASE).contains(&st),
                "status {st}: {}",
                message()
            );
            if st == GR_ERR_BUSY {
                assert!(
                    message().contains("in use by another call"),
                    "{}",
                    message()
                );
                busy += 1;
                seen.store(true, Ordering::Relaxed);
            } else {
                done += 1;
            }
            if seen.load(Ordering::Relaxed) && extra > 0 {
                extra -= 1;
            }
        }
        busy
    };
    std::thread::scope(|s| {
        let x = s.spawn(|| run(&a));
        let y = s.spawn(|| run(&b));
        (x.join().unwrap(), y.join().unwrap())
    })
}

/// A raw handle shared by test threads: what the header forbids, and what the busy
/// flag makes safe (these tests check that it does).
#[derive(Clone, Copy)]
struct Raw<T>(*mut T);
// SAFETY: only passed to entry points, which borrow through the busy flag.
unsafe impl<T> Send for Raw<T> {}
// SAFETY: as above.
unsafe impl<T> Sync for Raw<T> {}
impl<T> Raw<T> {
    fn p(&self) -> *mut T {
        self.0
    }
}

/// A checkpoint taken while another thread advances the same handle is either
/// refused as busy or whole: it restores to a simulation whose hash it names. (It
/// returned GR_OK with bytes gr_restore refused.)
#[test]
fn a_checkpoint_racing_an_advance_is_busy_or_whole() {
    let h = Raw(lattice_handle(2000, 3));
    let restored = AtomicU64::new(0);
    let (busy_advance, busy_checkpoint) = hammer(
        || unsafe { gr_advance_collisions(h.p(), 50) },
        || unsafe {
            let mut n = 0usize;
            let st = gr_checkpoint(h.p(), null_mut(), 0, &mut n);
            if st != GR_OK {
                return st;
            }
            let mut buf = vec![0u8; n];
            let st = gr_checkpoint(h.p(), buf.as_mut_ptr(), n, &mut n);
            if st != GR_OK {
                return st;
            }
            let mut copy = null_mut();
            let r = gr_restore(buf.as_ptr(), n, &mut copy);
            assert_eq!(
                r,
                GR_OK,
                "a checkpoint taken as GR_OK restores: {}",
                message()
            );
            gr_simulation_destroy(copy);
            restored.fetch_add(1, Ordering::Relaxed);
            GR_OK
        },
    );
    assert!(
        busy_advance + busy_checkpoint > 0,
        "no call ever overlapped"
    );
    assert!(
        restored.load(Ordering::Relaxed) > 0,
        "no checkpoint was taken"
    );
    // SAFETY: live, released once, no other thread left.
    assert_eq!(unsafe { gr_simulation_destroy(h.0) }, GR_OK);
}

/// Two threads stepping one trace recorder: one is refused, neither crashes (it
/// was a SIGSEGV), and the trace that results verifies.
#[test]
fn two_threads_on_one_trace_recorder_get_busy_not_a_crash() {
    let sim = lattice_handle(500, 4);
    let path = std::env::temp_dir().join(format!("granular-busy-{}.trace", std::process::id()));
    let cpath = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    let mut rec = null_mut();
    unsafe {
        ok(gr_trace_record_start(
            sim,
            cpath.as_ptr(),
            GR_TRACE_EVENTS,
            100,
            1000,
            std::ptr::null(),
            &mut rec,
        ));
    }
    let r = Raw(rec);
    let (x, y) = hammer(
        || unsafe { gr_trace_record_step(r.p(), null_mut()) },
        || unsafe { gr_trace_record_advance_collisions(r.p(), 5) },
    );
    assert!(x + y > 0, "no call ever overlapped");
    unsafe {
        ok(gr_trace_record_finish(rec, null_mut()));
        ok(gr_trace_recorder_destroy(rec));
        let mut d = std::mem::zeroed::<GrDivergence>();
        ok(gr_trace_verify_file(cpath.as_ptr(), &mut d));
        gr_simulation_destroy(sim);
    }
    let _ = std::fs::remove_file(path);
}

/// Held alone by a call on one thread, a handle is busy for every call of another
/// thread, a read or a destroy included (nothing is released); reads share it; the
/// flag is released when the call ends.
#[test]
fn a_handle_held_by_a_call_is_busy_for_other_threads() {
    let h = Raw(lattice_handle(64, 5));
    let other = |f: &(dyn Fn() -> i32 + Sync)| std::thread::scope(|s| s.spawn(f).join().unwrap());
    unsafe {
        let held = crate::guard::alone(h.0.cast_const(), "sim").unwrap();
        let mut n = 0usize;
        assert_eq!(
            other(&|| gr_step(h.p(), null_mut(), null_mut(), null_mut())),
            GR_ERR_BUSY
        );
        assert_eq!(other(&|| gr_n(h.p(), &mut 0)), GR_ERR_BUSY);
        assert_eq!(other(&|| gr_simulation_destroy(h.p())), GR_ERR_BUSY);
        drop(held);
        ok(gr_n(h.0, &mut n));
        assert_eq!(n, 64);
        let read = crate::guard::shared(h.0.cast_const(), "sim").unwrap();
        assert_eq!(
            other(&|| gr_n(h.p(), &mut 0)),
            GR_OK,
            "reads share a handle"
        );
        assert_eq!(other(&|| gr_advance_collisions(h.p(), 1)), GR_ERR_BUSY);
        drop(read);
        ok(gr_advance_collisions(h.0, 1));
        assert_eq!(gr_simulation_destroy(h.0), GR_OK);
    }
}
