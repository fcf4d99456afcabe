//! Checkpoint to a caller's byte buffer and restore from one.

use super::error::{checkpoint_error, Report};
use super::guard::{guard, input, output, with_sim};
use super::scene::clear_out;
use super::simulation::{into_handle, GrSimulation};
use granular_core::Simulation;

/// Writes the whole state as checkpoint bytes (versioned, little-endian,
/// checksummed) into `buf`; `gr_restore` rebuilds a simulation that continues
/// bit-identically.
///
/// Size convention: `*written` receives the checkpoint's size in bytes; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing. The size is computed, not
/// produced: a size query allocates nothing. It depends on N, the species (one
/// diameter and mass for all disks, or per disk), the precision (double-double
/// values take two 64-bit words, f32 and f64 one) and whether the TC model is on;
/// it does not change as the simulation runs.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable bytes; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_checkpoint(
    sim: *const GrSimulation,
    buf: *mut u8,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            let size = g.sim.checkpoint_size();
            output(buf, len, written, "buf", size, |out| {
                out.copy_from_slice(&g.sim.checkpoint())
            })
        })
    }
}

/// Rebuilds a simulation from `len` checkpoint bytes at `buf` (copied; the buffer may
/// be released afterwards) into a new handle in `*out`.
///
/// Every field is validated and checksummed: corrupt bytes are never accepted.
/// Returns `GR_ERR_CHECKPOINT_TRUNCATED` (the bytes end early),
/// `GR_ERR_CHECKPOINT_VERSION` (another format version), `GR_ERR_CHECKPOINT_CORRUPT`
/// (bad magic bytes, checksum mismatch, impossible state, trailing bytes) or
/// `GR_ERR_NULL_POINTER` (`buf` NULL with `len > 0`, or `out` NULL); `*out` is then
/// NULL.
///
/// # Safety
/// `buf` must be NULL (with `len == 0`) or point to `len` readable bytes; `out` must
/// point to a writable `GrSimulation *`.
#[no_mangle]
pub unsafe extern "C" fn gr_restore(
    buf: *const u8,
    len: usize,
    out: *mut *mut GrSimulation,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: `buf` per the contract.
        let bytes = unsafe { input(buf, len, "buf") }?;
        let sim = Simulation::restore(bytes).map_err(|e| checkpoint_error(&e))?;
        // SAFETY: `out` is non-NULL.
        unsafe { *out = into_handle(GrSimulation::new(sim)) };
        Ok::<(), Report>(())
    })
}
