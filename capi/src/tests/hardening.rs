//! What a hostile or careless host can pass: sizes that would exhaust memory, panics
//! that must stay silent, size queries that must not serialise, destroy calls that
//! must keep the message. Each test fails without the mend it names.

use super::support::{message, ok};
use crate::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ptr::null_mut;

/// Counts the bytes this thread allocates, so a test can show that a call
/// allocates nothing large (other tests' threads do not disturb the count), and
/// fails one chosen large allocation of this thread on request, as a system out of
/// memory would.
struct Counting;
thread_local! {
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
    /// (size, k): the k-th allocation from now of at least `size` bytes fails.
    static FAIL: Cell<(usize, usize)> = const { Cell::new((usize::MAX, 0)) };
}
// SAFETY: forwards to the system allocator (or returns NULL, which GlobalAlloc
// allows); the counters are const thread-locals that need no allocation.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCATED.try_with(|a| a.set(a.get() + l.size()));
        let refuse = FAIL
            .try_with(|f| {
                let (size, k) = f.get();
                if l.size() < size || k == 0 {
                    return false;
                }
                f.set((size, k - 1));
                k == 1
            })
            .unwrap_or(false);
        if refuse {
            return null_mut();
        }
        // SAFETY: per GlobalAlloc's contract.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: per GlobalAlloc's contract.
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static COUNTING: Counting = Counting;

fn allocated() -> usize {
    ALLOCATED.with(|a| a.get())
}

struct Sim(*mut GrSimulation);
impl Drop for Sim {
    fn drop(&mut self) {
        // SAFETY: a live handle, released once.
        unsafe { gr_simulation_destroy(self.0) };
    }
}

fn sim(n: usize) -> Sim {
    let mut scene = null_mut();
    // SAFETY: `scene` and `sim` are writable out-parameters; handles are live.
    unsafe {
        ok(gr_scene_new_lattice(n, 0.25, &mut scene));
        ok(gr_scene_set_thermalise(scene, 1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(scene, &mut sim));
        ok(gr_scene_destroy(scene));
        Sim(sim)
    }
}

/// An invalid-argument status whose message names `name`, in a short form.
fn refused(st: i32, name: &str) {
    let m = message();
    assert_eq!(st, GR_ERR_INVALID_ARGUMENT, "status {st}: {m}");
    assert!(m.contains(name), "message does not name `{name}`: {m}");
    assert!(m.len() < 240, "message too long: {m}");
    let longest_digits = m
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(longest_digits <= 20, "a number printed in full: {m}");
}

#[test]
fn host_sizes_beyond_their_limits_are_refused_not_aborts() {
    let s = sim(400);
    let (mut w, mut out) = (0usize, 0u64);
    let mut buf = vec![0.0f64; 16];
    let mut counts = vec![0u64; 16];
    for bins in [1usize << 32, usize::MAX, GR_MAX_BINS + 1] {
        // SAFETY: live handle; NULL/0 is the size query; out-parameters writable.
        unsafe {
            refused(
                gr_observe_radial_distribution(s.0, 0.0, 0.01, bins, null_mut(), 0, &mut w),
                "bins",
            );
            refused(
                gr_observe_radial_distribution(s.0, 0.0, 0.01, bins, buf.as_mut_ptr(), 16, &mut w),
                "bins",
            );
            refused(
                gr_observe_speed_histogram(s.0, 5.0, bins, null_mut(), 0, &mut w, &mut out),
                "bins",
            );
            refused(
                gr_observe_speed_histogram(
                    s.0,
                    5.0,
                    bins,
                    counts.as_mut_ptr(),
                    16,
                    &mut w,
                    &mut out,
                ),
                "bins",
            );
        }
    }
    let sb = [0.5 * (0.25f64 / 400.0).sqrt()];
    let (mut p, mut e) = ([0.0f64], [0.0f64]);
    for bullets in [1u64 << 31, u64::MAX, GR_MIN_BULLET_LIMIT + 1] {
        // SAFETY: live handle; one bullet size; outputs of one double each.
        refused(
            unsafe {
                gr_observe_anti_percolation_mc(
                    s.0,
                    sb.as_ptr(),
                    1,
                    bullets,
                    7,
                    p.as_mut_ptr(),
                    e.as_mut_ptr(),
                )
            },
            "bullets",
        );
    }
    for k_max in [1e300, f64::MAX, 1e7] {
        // SAFETY: live handle; size query.
        refused(
            unsafe { gr_observe_structure_factor(s.0, k_max, null_mut(), 0, &mut w) },
            "k_max",
        );
    }
    let mut c = null_mut();
    // SAFETY: live handle; writable out-parameter; the clusters handle is released.
    unsafe {
        ok(gr_clusters_new(s.0, GR_DEFAULT_GAP, &mut c));
        for order in [0, u32::MAX, GR_MAX_MOMENT_ORDER + 1] {
            refused(
                gr_clusters_moments(c, order, null_mut(), 0, &mut w),
                "max_order",
            );
        }
        ok(gr_clusters_moments(
            c,
            GR_MAX_MOMENT_ORDER,
            null_mut(),
            0,
            &mut w,
        ));
        assert_eq!(w, GR_MAX_MOMENT_ORDER as usize);
        gr_clusters_destroy(c);
    }
    // At the limits the calls work.
    // SAFETY: as above.
    unsafe {
        ok(gr_observe_radial_distribution(
            s.0,
            0.0,
            0.01,
            GR_MAX_BINS,
            null_mut(),
            0,
            &mut w,
        ));
        assert_eq!(w, GR_MAX_BINS);
    }
}

#[test]
fn a_radial_distribution_size_query_computes_nothing() {
    let s = sim(20_000);
    let mut w = 0usize;
    let before = allocated();
    // SAFETY: live handle; size query.
    ok(unsafe { gr_observe_radial_distribution(s.0, 0.0, 0.01, 1000, null_mut(), 0, &mut w) });
    assert_eq!(w, 1000);
    // The metric itself would build a cell list over 20000 disks (> 100 kB).
    assert!(
        allocated() - before < 16_384,
        "{} bytes",
        allocated() - before
    );
    // A size query validates all the same.
    // SAFETY: as above.
    refused(
        unsafe { gr_observe_radial_distribution(s.0, 0.0, 0.9, 1000, null_mut(), 0, &mut w) },
        "r_max",
    );
}

#[test]
fn a_checkpoint_size_query_serialises_nothing() {
    let s = sim(20_000);
    let mut w = 0usize;
    let before = allocated();
    // SAFETY: live handle; size query.
    ok(unsafe { gr_checkpoint(s.0, null_mut(), 0, &mut w) });
    let spent = allocated() - before;
    assert!(w > 20_000 * 60, "{w}");
    assert!(
        spent < 4096,
        "the size query allocated {spent} bytes for a {w}-byte checkpoint"
    );
    let mut bytes = vec![0u8; w];
    let mut w2 = 0usize;
    // SAFETY: live handle; `w` writable bytes.
    ok(unsafe { gr_checkpoint(s.0, bytes.as_mut_ptr(), w, &mut w2) });
    assert_eq!(w2, w);
}

#[test]
fn an_unbounded_thermalisation_is_refused() {
    let mut scene = null_mut();
    // SAFETY: writable out-parameter; the scene is released.
    unsafe {
        ok(gr_scene_new_lattice(100, 0.25, &mut scene));
        for t in [1e300, f64::MAX, GR_MAX_THERMALISE * 1.5] {
            refused(gr_scene_set_thermalise(scene, t), "per_particle");
        }
        ok(gr_scene_set_thermalise(scene, GR_MAX_THERMALISE));
        gr_scene_destroy(scene);
    }
}

#[test]
fn destroy_calls_keep_the_last_error_message() {
    let s = sim(16);
    let (mut scene, mut w) = (null_mut(), 0usize);
    // SAFETY: live handles, each released once; writable out-parameters.
    let failed = unsafe {
        ok(gr_scene_new_lattice(16, 0.2, &mut scene));
        refused(
            gr_observe_radial_distribution(s.0, 0.0, 0.01, 0, null_mut(), 0, &mut w),
            "bins",
        );
        let failed = message();
        assert_eq!(gr_scene_destroy(scene), GR_OK);
        assert_eq!(gr_clusters_destroy(null_mut()), GR_OK);
        assert_eq!(gr_simulation_destroy(null_mut()), GR_OK);
        failed
    };
    assert_eq!(message(), failed);
    drop(s); // destroys a live simulation
    assert_eq!(message(), failed);
}

/// A panic inside an entry point must not print to the host's stderr: this test
/// runs itself in a child process, where it makes an entry point panic, and reads
/// the child's stderr.
#[test]
fn panics_inside_entry_points_print_nothing() {
    if std::env::var_os("GRANULAR_PANIC_CHILD").is_some() {
        let st = crate::guard::guard(|| -> Result<(), crate::error::Report> {
            panic!("a planted panic")
        });
        assert_eq!(st, GR_ERR_INTERNAL);
        assert!(message().contains("a planted panic"));
        println!("child done");
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "--exact",
            "tests::hardening::panics_inside_entry_points_print_nothing",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("GRANULAR_PANIC_CHILD", "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "child failed: {stdout}\n{stderr}");
    assert!(
        stdout.contains("child done"),
        "the child did not run: {stdout}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("a planted panic"),
        "a caught panic reached stderr: {stderr}"
    );
}

#[test]
fn the_header_limits_are_the_core_limits() {
    use granular_core::observe;
    assert_eq!(GR_MAX_BINS, observe::MAX_BINS);
    assert_eq!(GR_MAX_WAVE_VECTORS, observe::MAX_WAVE_VECTORS);
    assert_eq!(GR_MAX_MOMENT_ORDER, observe::MAX_MOMENT_ORDER);
    assert_eq!(GR_MIN_BULLET_LIMIT as usize, observe::item_limit(0));
    assert_eq!(GR_MAX_THERMALISE, granular_core::MAX_THERMALISE);
}

#[test]
fn the_simulation_setters_mirror_the_scenes() {
    let s = sim(100);
    let (mut model, mut value, mut tc) = (0i32, 0.0f64, 0.0f64);
    // SAFETY: live handle; writable out-parameters.
    unsafe {
        ok(gr_simulation_set_tc(s.0, 1e-5));
        ok(gr_simulation_set_restitution(
            s.0,
            GR_LAW_MOMENTUM_EXCHANGE,
            0.9,
        ));
        ok(gr_restitution(s.0, &mut model, &mut value, &mut tc));
        assert_eq!((model, value, tc), (GR_LAW_MOMENTUM_EXCHANGE, 0.9, 1e-5));
        refused(
            gr_simulation_set_restitution(s.0, GR_LAW_MOMENTUM_EXCHANGE, 0.3),
            "r_M",
        );
        refused(gr_simulation_set_tc(s.0, -1.0), "tc");
        ok(gr_restitution(s.0, &mut model, &mut value, &mut tc));
        assert_eq!((model, value, tc), (GR_LAW_MOMENTUM_EXCHANGE, 0.9, 1e-5));
    }
    // The same bits as the one call that sets both.
    let t = sim(100);
    // SAFETY: live handles.
    unsafe {
        // (the older call that sets both at once)
        ok(gr_set_restitution(t.0, GR_LAW_MOMENTUM_EXCHANGE, 0.9, 1e-5));
        ok(gr_advance_collisions(s.0, 2000));
        ok(gr_advance_collisions(t.0, 2000));
        let (mut a, mut b) = (0u64, 0u64);
        ok(gr_state_hash(s.0, &mut a));
        ok(gr_state_hash(t.0, &mut b));
        assert_eq!(a, b);
    }
}

/// A checkpoint streamed to a file holds `gr_checkpoint`'s bytes and restores the
/// same state; a missing file or directory is `GR_ERR_IO` with the path, and a
/// damaged file the status `gr_restore` gives its bytes.
#[test]
fn checkpoints_stream_through_files() {
    use granular_core::{Scene, Simulation};
    let dir = std::env::temp_dir().join(format!("granular-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("state.ckpt");
    let path = std::ffi::CString::new(file.to_str().unwrap()).unwrap();
    let mut rust = Simulation::new(&Scene::lattice(300, 0.3).seed(2).thermalise(1.0)).unwrap();
    assert_eq!(
        rust.advance_collisions(2000),
        granular_core::Outcome::Reached
    );
    unsafe {
        let bytes = rust.checkpoint();
        let mut sim = std::ptr::null_mut();
        ok(gr_restore(bytes.as_ptr(), bytes.len(), &mut sim));
        ok(gr_checkpoint_to_file(sim, path.as_ptr()));
        assert_eq!(std::fs::read(&file).unwrap(), bytes);
        let mut back = std::ptr::null_mut();
        ok(gr_restore_from_file(path.as_ptr(), &mut back));
        let mut h = 0u64;
        ok(gr_state_hash(back, &mut h));
        assert_eq!(h, rust.state_hash());
        gr_simulation_destroy(back);
        // Damaged: the same status as the bytes in memory.
        let mut damaged = bytes.clone();
        damaged[100] ^= 4;
        std::fs::write(&file, &damaged).unwrap();
        let mut none = std::ptr::null_mut();
        assert_eq!(
            gr_restore_from_file(path.as_ptr(), &mut none),
            GR_ERR_CHECKPOINT_CORRUPT
        );
        assert!(none.is_null());
        std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
        assert_eq!(
            gr_restore_from_file(path.as_ptr(), &mut none),
            GR_ERR_CHECKPOINT_TRUNCATED
        );
        // Missing.
        let missing = std::ffi::CString::new(dir.join("no/such/dir/x").to_str().unwrap()).unwrap();
        assert_eq!(gr_checkpoint_to_file(sim, missing.as_ptr()), GR_ERR_IO);
        assert!(message().contains("no/such/dir/x"), "{}", message());
        assert_eq!(gr_restore_from_file(missing.as_ptr(), &mut none), GR_ERR_IO);
        assert_eq!(
            gr_restore_from_file(std::ptr::null(), &mut none),
            GR_ERR_NULL_POINTER
        );
        gr_simulation_destroy(sim);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_velocity_dependent_laws_are_set_read_and_refused_with_their_names() {
    let s = sim(100);
    let (mut model, mut p1, mut p2, mut tc) = (0i32, 0.0f64, 0.0f64, 0.0f64);
    // SAFETY: live handle; writable out-parameters.
    unsafe {
        ok(gr_simulation_set_restitution_law(
            s.0,
            GR_LAW_THRESHOLD,
            0.4,
            0.25,
        ));
        ok(gr_restitution_law(
            s.0, &mut model, &mut p1, &mut p2, &mut tc,
        ));
        assert_eq!((model, p1, p2, tc), (GR_LAW_THRESHOLD, 0.4, 0.25, 0.0));
        // The one-value getter gives the first parameter.
        ok(gr_restitution(s.0, &mut model, &mut p1, &mut tc));
        assert_eq!((model, p1), (GR_LAW_THRESHOLD, 0.4));
        // The one-value setters refuse the two-parameter law and name the call to use.
        refused(
            gr_simulation_set_restitution(s.0, GR_LAW_THRESHOLD, 0.4),
            "gr_simulation_set_restitution_law",
        );
        refused(
            gr_simulation_set_restitution_law(s.0, GR_LAW_THRESHOLD, 0.4, -1.0),
            "threshold law v0",
        );
        refused(
            gr_simulation_set_restitution_law(s.0, GR_LAW_THRESHOLD, 1.5, 1.0),
            "threshold law r",
        );
        refused(
            gr_simulation_set_restitution(s.0, GR_LAW_VISCOELASTIC, f64::NAN),
            "viscoelastic delta",
        );
        refused(
            gr_simulation_set_restitution_law(s.0, 9, 0.5, 0.5),
            "GR_LAW_VISCOELASTIC",
        );
        // Nothing changed.
        ok(gr_restitution_law(
            s.0, &mut model, &mut p1, &mut p2, &mut tc,
        ));
        assert_eq!((model, p1, p2), (GR_LAW_THRESHOLD, 0.4, 0.25));
        ok(gr_simulation_set_restitution(s.0, GR_LAW_VISCOELASTIC, 0.2));
        ok(gr_restitution_law(
            s.0, &mut model, &mut p1, &mut p2, &mut tc,
        ));
        assert_eq!((model, p1, p2), (GR_LAW_VISCOELASTIC, 0.2, 0.0));
        ok(gr_advance_collisions(s.0, 500));
    }
    // ε through the ABI is the core's, bit for bit; bad input is refused.
    let mut eps = 0.0;
    // SAFETY: a writable out-parameter, or NULL where that is what is tested.
    unsafe {
        ok(gr_restitution_coefficient(
            GR_LAW_VISCOELASTIC,
            0.05,
            0.0,
            2.0,
            &mut eps,
        ));
        let core = granular_core::Restitution::Viscoelastic { delta: 0.05 }.coefficient(2.0);
        assert_eq!(eps.to_bits(), core.to_bits());
        ok(gr_restitution_coefficient(
            GR_LAW_THRESHOLD,
            0.3,
            1.0,
            0.999,
            &mut eps,
        ));
        assert_eq!(eps, 1.0);
        ok(gr_restitution_coefficient(
            GR_LAW_THRESHOLD,
            0.3,
            1.0,
            1.0,
            &mut eps,
        ));
        assert_eq!(eps, 0.3);
        refused(
            gr_restitution_coefficient(GR_LAW_VISCOELASTIC, 0.05, 0.0, -1.0, &mut eps),
            "v_n",
        );
        refused(
            gr_restitution_coefficient(GR_LAW_VISCOELASTIC, -0.05, 0.0, 1.0, &mut eps),
            "viscoelastic delta",
        );
        assert_eq!(
            gr_restitution_coefficient(GR_LAW_VISCOELASTIC, 0.05, 0.0, 1.0, null_mut()),
            GR_ERR_NULL_POINTER
        );
    }
    // The scene's two-parameter setter gives the Rust scene's bits.
    let mut scene: *mut GrScene = null_mut();
    let mut from_c: *mut GrSimulation = null_mut();
    // SAFETY: out-parameters writable; handles live until destroyed here.
    unsafe {
        ok(gr_scene_new_lattice(200, 0.3, &mut scene));
        refused(
            gr_scene_set_restitution(scene, GR_LAW_THRESHOLD, 0.5),
            "gr_scene_set_restitution_law",
        );
        ok(gr_scene_set_restitution_law(
            scene,
            GR_LAW_THRESHOLD,
            0.5,
            0.8,
        ));
        ok(gr_simulation_new(scene, &mut from_c));
        ok(gr_advance_collisions(from_c, 3000));
        let mut h = 0u64;
        ok(gr_state_hash(from_c, &mut h));
        let mut rust = granular_core::Simulation::new(
            &granular_core::Scene::lattice(200, 0.3)
                .restitution(granular_core::Restitution::Threshold { r: 0.5, v0: 0.8 }),
        )
        .unwrap();
        let _ = rust.advance_collisions(3000);
        assert_eq!(h, rust.state_hash());
        gr_simulation_destroy(from_c);
        gr_scene_destroy(scene);
    }
}

/// Fails the `k`-th allocation of at least `size` bytes this thread makes from now
/// (`k == 0`: none).
fn fail_allocation(size: usize, k: usize) {
    FAIL.with(|f| f.set((size, k)));
}

/// Runs `call` with its first, second, … large allocation failing in turn until it
/// succeeds: each failure must be reported as `GR_ERR_OUT_OF_MEMORY` with a
/// message (an infallible allocation would abort the test process instead).
/// Returns how many allocations were failed.
fn each_allocation_fails(what: &str, mut call: impl FnMut() -> i32) -> usize {
    for k in 1.. {
        fail_allocation(64 << 10, k);
        let st = call();
        let left = FAIL.with(|f| f.get().1);
        fail_allocation(usize::MAX, 0);
        if st == GR_OK {
            assert!(left > 0, "{what}: succeeded although allocation {k} failed");
            return k - 1;
        }
        let m = message();
        assert_eq!(
            st, GR_ERR_OUT_OF_MEMORY,
            "{what}, allocation {k}: status {st}: {m}"
        );
        assert!(m.contains("out of memory"), "{what}: {m}");
    }
    unreachable!()
}

/// Every large allocation of a build, a restore, a clone-free state copy and the
/// observables that copy the state, failed in turn, is `GR_ERR_OUT_OF_MEMORY`
/// (they aborted the host: "memory allocation of … bytes failed").
#[test]
fn failed_allocations_are_out_of_memory_not_aborts() {
    const N: usize = 20_000;
    unsafe {
        let mut scene = null_mut();
        ok(gr_scene_new_lattice(N, 0.25, &mut scene));
        ok(gr_scene_set_thermalise(scene, 0.0));
        let mut built = 0;
        for precision in [
            GR_PRECISION_F64,
            GR_PRECISION_F32,
            GR_PRECISION_DOUBLE_DOUBLE,
        ] {
            ok(gr_scene_set_precision(scene, precision));
            ok(gr_scene_set_tc(
                scene,
                if precision == GR_PRECISION_F32 {
                    1e-6
                } else {
                    0.0
                },
            ));
            let mut sim = null_mut();
            let failed = each_allocation_fails("gr_simulation_new", || {
                let st = gr_simulation_new(scene, &mut sim);
                if st != GR_OK {
                    assert!(sim.is_null());
                }
                st
            });
            assert!(failed >= 5, "only {failed} allocations on the build path");
            built += failed;
            gr_simulation_destroy(sim);
        }
        ok(gr_scene_set_precision(scene, GR_PRECISION_F64));
        ok(gr_scene_set_tc(scene, 0.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(scene, &mut sim));
        gr_scene_destroy(scene);
        let s = Sim(sim);
        let mut n = 0usize;
        ok(gr_checkpoint(s.0, null_mut(), 0, &mut n));
        let mut bytes = vec![0u8; n];
        ok(gr_checkpoint(s.0, bytes.as_mut_ptr(), n, &mut n));
        let mut copy = null_mut();
        let failed =
            each_allocation_fails("gr_restore", || gr_restore(bytes.as_ptr(), n, &mut copy));
        assert!(failed >= 3, "only {failed} allocations on the restore path");
        gr_simulation_destroy(copy);
        // The state copies write straight into the host's buffer.
        let mut buf = vec![0.0f64; 2 * N];
        let mut w = 0usize;
        fail_allocation(64 << 10, 1);
        ok(gr_positions(s.0, buf.as_mut_ptr(), 2 * N, &mut w));
        ok(gr_velocities(s.0, buf.as_mut_ptr(), 2 * N, &mut w));
        ok(gr_diameters(s.0, buf.as_mut_ptr(), N, &mut w));
        ok(gr_masses(s.0, buf.as_mut_ptr(), N, &mut w));
        assert_eq!(FAIL.with(|f| f.get().1), 1, "a state copy allocated");
        fail_allocation(usize::MAX, 0);
        // An observable's copy of the state and its cell list.
        let failed = each_allocation_fails("gr_observe_radial_distribution", || {
            gr_observe_radial_distribution(s.0, 0.0, 0.05, 16, buf.as_mut_ptr(), 16, &mut w)
        });
        assert!(failed >= 2, "only {failed} allocations in g(r)");
        let mut v = 0.0;
        let failed = each_allocation_fails("gr_observe_a2", || gr_observe_a2(s.0, &mut v));
        assert!(failed >= 1, "only {failed} allocations in a2");
        assert!(built > 0);
    }
}

/// A host process under `ulimit -v` that asks for more disks than fit gets
/// `GR_ERR_OUT_OF_MEMORY` and goes on (it was killed: "memory allocation of
/// 449948944 bytes failed", exit 134). This test runs itself again as that host.
#[test]
fn a_host_under_ulimit_gets_out_of_memory() {
    const CHILD: &str = "GRANULAR_TEST_OOM_CHILD";
    if let Ok(n) = std::env::var(CHILD) {
        let n: usize = n.parse().unwrap();
        unsafe {
            let mut scene = null_mut();
            ok(gr_scene_new_lattice(n, 0.25, &mut scene));
            ok(gr_scene_set_thermalise(scene, 0.0));
            let mut sim = null_mut();
            let st = gr_simulation_new(scene, &mut sim);
            println!("status={st} null={} message={}", sim.is_null(), message());
            gr_simulation_destroy(sim);
            gr_scene_destroy(scene);
        }
        return;
    }
    let exe = std::env::current_exe().unwrap();
    // 1 GB of address space: 2·10⁷ disks fail at their first array, 10⁷ further
    // into the engine (the records fit).
    for n in [20_000_000usize, 10_000_000] {
        let out = std::process::Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 1000000 && exec \"$0\" --exact tests::hardening::a_host_under_ulimit_gets_out_of_memory --nocapture --test-threads=1")
            .arg(&exe)
            .env(CHILD, n.to_string())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "N = {n}: the host died ({:?}): {}{}",
            out.status,
            stdout,
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            stdout.contains(&format!(
                "status={GR_ERR_OUT_OF_MEMORY} null=true message=out of memory"
            )),
            "N = {n}: {stdout}"
        );
    }
}

/// A clock rebase that cannot get its room (the cell order's scratch arrays, taken
/// before anything changes) ends the advance with `GR_ERR_OUT_OF_MEMORY` and the
/// state untouched: continued when memory is free, the run has the bits of one that
/// never failed (the rebase's room used to be taken infallibly, aborting the host).
#[test]
fn a_rebase_without_room_is_out_of_memory_and_the_run_continues_with_its_bits() {
    const N: usize = 20_000;
    const COLLISIONS: u64 = 300_000;
    let whole = sim(N);
    let failing = sim(N);
    let counters = |s: &Sim| {
        let (mut c, mut x, mut i, mut r) = (0, 0, 0, 0);
        // SAFETY: a live handle and writable out-parameters.
        unsafe { ok(gr_counters(s.0, &mut c, &mut x, &mut i, &mut r)) };
        (c, r)
    };
    let hash = |s: &Sim| {
        let mut h = 0;
        // SAFETY: as above.
        unsafe { ok(gr_state_hash(s.0, &mut h)) };
        h
    };
    // SAFETY: live handles.
    unsafe {
        ok(gr_advance_collisions(whole.0, COLLISIONS));
        let (_, rebases_before) = counters(&failing);
        let before = hash(&failing);
        fail_allocation(64 << 10, 1);
        let st = gr_advance_collisions(failing.0, COLLISIONS);
        fail_allocation(usize::MAX, 0);
        assert_eq!(st, GR_ERR_OUT_OF_MEMORY, "{}", message());
        assert!(message().contains("out of memory"), "{}", message());
        let (done, rebases) = counters(&failing);
        assert_eq!(rebases, rebases_before, "the failed rebase counted");
        assert!(
            done > 0 && done < COLLISIONS,
            "stopped after {done} collisions"
        );
        assert_ne!(hash(&failing), before);
        ok(gr_advance_collisions(failing.0, COLLISIONS - done));
    }
    assert_eq!(counters(&failing).0, counters(&whole).0);
    assert_eq!(hash(&failing), hash(&whole));
}
