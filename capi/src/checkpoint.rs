//! Checkpoint to a caller's byte buffer and restore from one, or stream either
//! through a file.

use super::error::{checkpoint_error, Report};
use super::guard::{guard, input, output, with_sim};
use super::scene::clear_out;
use super::simulation::{into_handle, GrSimulation};
use super::status::GR_ERR_IO;
use super::trace::text;
use granular_core::Simulation;
use std::ffi::c_char;
use std::io::{BufReader, BufWriter, Read, Write};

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

/// Writes the checkpoint to the file at `path` (created or truncated), streaming it:
/// no copy of the state is made in memory, for states too large to hold twice. The
/// file holds exactly `gr_checkpoint`'s bytes. Returns `GR_ERR_IO` (the file cannot
/// be created or written, with the system's reason) or `GR_ERR_NULL_POINTER`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `path` a NUL-terminated UTF-8
/// string.
#[no_mangle]
pub unsafe extern "C" fn gr_checkpoint_to_file(
    sim: *const GrSimulation,
    path: *const c_char,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            let path = text(path, "path")?;
            let io = |e: std::io::Error| {
                Report::new(
                    GR_ERR_IO,
                    format!("{path}: cannot write the checkpoint: {e}"),
                )
            };
            let mut file = BufWriter::new(std::fs::File::create(path).map_err(io)?);
            let mut err = None;
            g.sim.checkpoint_with(&mut |b| match file.write_all(b) {
                Ok(()) => true,
                Err(e) => {
                    err = Some(e);
                    false
                }
            });
            match err {
                Some(e) => Err(io(e)),
                None => file.flush().map_err(io),
            }
        })
    }
}

/// Restores a simulation from a checkpoint file written by `gr_checkpoint_to_file`
/// (or `gr_checkpoint`'s bytes saved as a file), streaming it: no copy of the bytes
/// is kept. The same validation and statuses as `gr_restore`, and `GR_ERR_IO` when the
/// file cannot be opened or read; `*out` is NULL on any error.
///
/// # Safety
/// `path` must be a NUL-terminated UTF-8 string; `out` must point to a writable
/// `GrSimulation *`.
#[no_mangle]
pub unsafe extern "C" fn gr_restore_from_file(
    path: *const c_char,
    out: *mut *mut GrSimulation,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: `path` per the contract.
        let path = unsafe { text(path, "path") }?;
        // Regular files only (a FIFO or a device is refused before a read), and the
        // whole file is the checkpoint: the verdict of `gr_restore` on its bytes.
        let (file, _) = super::trace::open_regular(path)?;
        let mut file = BufReader::new(file);
        let sim = Simulation::restore_whole_with(&mut |b| loop {
            match file.read(b) {
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                r => return r.map_err(|e| e.to_string()),
            }
        })
        .map_err(|e| {
            let r = checkpoint_error(&e);
            Report::new(r.status, format!("{path}: {e}"))
        })?;
        // SAFETY: `out` is non-NULL.
        unsafe { *out = into_handle(GrSimulation::new(sim)) };
        Ok::<(), Report>(())
    })
}
