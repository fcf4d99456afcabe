//! The one state check, through the C ABI: a checkpoint file and the same bytes in
//! memory get one verdict, and a state the engine reached is one it accepts again
//! as a scene (`gr_scene_from_simulation`).

use super::support::{message, ok};
use crate::*;
use std::ffi::CString;
use std::ptr::null_mut;

/// The bytes of a live simulation's checkpoint.
unsafe fn checkpoint(sim: *const GrSimulation) -> Vec<u8> {
    let mut n = 0usize;
    // SAFETY: a live handle; the size query and then a buffer of that size.
    unsafe {
        ok(gr_checkpoint(sim, null_mut(), 0, &mut n));
        let mut b = vec![0u8; n];
        ok(gr_checkpoint(sim, b.as_mut_ptr(), n, &mut n));
        b
    }
}

/// `gr_restore`'s and `gr_restore_from_file`'s statuses and messages for `bytes`.
fn both_verdicts(bytes: &[u8], tag: &str) -> [(i32, String); 2] {
    let path = std::env::temp_dir().join(format!(
        "granular-state-check-{tag}-{}.bin",
        std::process::id()
    ));
    std::fs::write(&path, bytes).unwrap();
    let c = CString::new(path.to_str().unwrap()).unwrap();
    let mut out = null_mut();
    // SAFETY: valid buffers and out-parameters; handles released once.
    let verdicts = unsafe {
        let a = gr_restore(bytes.as_ptr(), bytes.len(), &mut out);
        let am = message();
        gr_simulation_destroy(out);
        let b = gr_restore_from_file(c.as_ptr(), &mut out);
        let bm = message();
        gr_simulation_destroy(out);
        [(a, am), (b, bm)]
    };
    let _ = std::fs::remove_file(&path);
    verdicts
}

#[test]
fn a_checkpoint_file_and_its_bytes_get_one_verdict() {
    let mut scene = null_mut();
    let mut sim = null_mut();
    // SAFETY: out-parameters are writable; handles are live where used.
    let bytes = unsafe {
        ok(gr_scene_new_lattice(50, 0.25, &mut scene));
        ok(gr_simulation_new(scene, &mut sim));
        gr_scene_destroy(scene);
        ok(gr_advance_collisions(sim, 500));
        let b = checkpoint(sim);
        gr_simulation_destroy(sim);
        b
    };
    let [(a, _), (b, _)] = both_verdicts(&bytes, "intact");
    assert_eq!((a, b), (GR_OK, GR_OK));
    // Sixteen trailing bytes: refused both ways, for the same reason.
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0u8; 16]);
    let [(a, am), (b, bm)] = both_verdicts(&longer, "trailing");
    assert_eq!(a, GR_ERR_CHECKPOINT_CORRUPT, "{am}");
    assert_eq!(b, a, "file: {bm}; memory: {am}");
    assert!(
        am.contains("trailing") && bm.contains("trailing"),
        "{am} / {bm}"
    );
    // A cut checkpoint: truncated both ways.
    let [(a, am), (b, bm)] = both_verdicts(&bytes[..bytes.len() - 5], "cut");
    assert_eq!((a, b), (GR_ERR_CHECKPOINT_TRUNCATED, a), "{am} / {bm}");
}

#[test]
fn a_state_the_engine_reached_builds_again_as_a_scene() {
    // One disk bouncing on a hard floor under gravity, and a walled gas: the scene
    // made from the state at many points of the run is always accepted.
    for (n, rho) in [(1usize, 0.01), (40, 0.2)] {
        for seed in 1..=4u64 {
            let mut scene = null_mut();
            let mut sim = null_mut();
            // SAFETY: out-parameters are writable; handles are live where used and
            // released once.
            unsafe {
                ok(gr_scene_new_lattice(n, rho, &mut scene));
                ok(gr_scene_set_seed(scene, seed));
                ok(gr_scene_set_walls(
                    scene,
                    GR_AXIS_Y,
                    GR_WALL_HARD,
                    1.0,
                    GR_WALL_HARD,
                    1.0,
                ));
                ok(gr_scene_set_walls(
                    scene,
                    GR_AXIS_X,
                    GR_WALL_HARD,
                    1.0,
                    GR_WALL_HARD,
                    1.0,
                ));
                ok(gr_scene_set_gravity(scene, 0.0, -1.0));
                ok(gr_simulation_new(scene, &mut sim));
                gr_scene_destroy(scene);
                for stop in 0..40 {
                    let st = gr_advance_collisions_bounded(sim, 50, 5000);
                    assert!(
                        st == GR_OK || st == GR_BUDGET_EXHAUSTED,
                        "status {st}: {}",
                        message()
                    );
                    let mut again = null_mut();
                    ok(gr_scene_from_simulation(sim, &mut again));
                    let mut copy = null_mut();
                    let st = gr_simulation_new(again, &mut copy);
                    assert_eq!(
                        st,
                        GR_OK,
                        "N = {n}, seed {seed}, stop {stop}: {}",
                        message()
                    );
                    gr_simulation_destroy(copy);
                    gr_scene_destroy(again);
                }
                gr_simulation_destroy(sim);
            }
        }
    }
}
