//! The boundary: panic catching, pointer checks and the array-output convention.

use super::error::{clear_last_error, set_last_error, Report};
use super::simulation::GrSimulation;
use super::status::*;
use std::any::Any;
use std::cell::Cell;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    /// How deep this thread is inside entry points (nested calls count once each).
    static INSIDE: Cell<u32> = const { Cell::new(0) };
}

/// Installs, once per process, a panic hook that stays silent for panics inside an
/// entry point (they become `GR_ERR_INTERNAL` with the message in
/// `gr_last_error_message`, never text on the host's stderr) and hands every other
/// panic to the hook that was there before, so a Rust host keeps its own reports.
fn silence_boundary_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if INSIDE.try_with(|d| d.get()).unwrap_or(0) == 0 {
                previous(info);
            }
        }));
    });
}

/// Marks the thread as inside an entry point for as long as it lives.
struct Inside;
impl Inside {
    fn enter() -> Inside {
        let _ = INSIDE.try_with(|d| d.set(d.get() + 1));
        Inside
    }
}
impl Drop for Inside {
    fn drop(&mut self) {
        let _ = INSIDE.try_with(|d| d.set(d.get().saturating_sub(1)));
    }
}

fn panic_text(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "(no message)"
    }
}

/// Runs the body of an entry point: clears the last error, catches any panic, and
/// turns the body's result into a status (setting the message when it is not OK).
pub(crate) fn guard<F: FnOnce() -> Result<(), Report>>(f: F) -> i32 {
    clear_last_error();
    silence_boundary_panics();
    let inside = Inside::enter();
    let result = catch_unwind(AssertUnwindSafe(f));
    drop(inside);
    match result {
        Ok(Ok(())) => GR_OK,
        Ok(Err(r)) => {
            set_last_error(&r.message);
            r.status
        }
        Err(payload) => {
            set_last_error(&format!(
                "internal error in libgranular (a Rust panic was caught at the C boundary): {}",
                panic_text(payload.as_ref())
            ));
            GR_ERR_INTERNAL
        }
    }
}

/// Releases a handle made by `Box::into_raw` (NULL is a no-op). The `*_destroy`
/// calls use it instead of [`guard`]: they cannot fail, so they leave the thread's
/// last error message alone and a host may clean up before it reports.
///
/// # Safety
/// `p` must be NULL or a live handle from `Box::into_raw`, not used afterwards.
pub(crate) unsafe fn release<T>(p: *mut T) -> i32 {
    if !p.is_null() {
        let _inside = Inside::enter();
        silence_boundary_panics();
        // A panic in a destructor (none is known) must still not unwind into C.
        // SAFETY: per the contract, released once.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(p) })));
    }
    GR_OK
}

/// A shared reference to a live, unpoisoned simulation.
///
/// # Safety
/// `p` must be NULL or a handle from this library that has not been destroyed.
pub(crate) unsafe fn sim_ref<'a>(p: *const GrSimulation) -> Result<&'a GrSimulation, Report> {
    // SAFETY: per the contract above.
    let s = unsafe { p.as_ref() }.ok_or_else(|| Report::null("sim"))?;
    if s.poisoned {
        return Err(poisoned());
    }
    Ok(s)
}

pub(crate) fn poisoned() -> Report {
    Report::new(
        GR_ERR_INTERNAL,
        "this simulation handle is poisoned by an earlier internal error; destroy it",
    )
}

/// Runs `f` on a live, unpoisoned simulation; a panic inside poisons the handle.
///
/// # Safety
/// `p` must be NULL or a handle from this library that has not been destroyed, used
/// by no other thread at the same time.
pub(crate) unsafe fn with_sim_mut<F>(p: *mut GrSimulation, f: F) -> i32
where
    F: FnOnce(&mut GrSimulation) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract above.
        let s = unsafe { p.as_mut() }.ok_or_else(|| Report::null("sim"))?;
        if s.poisoned {
            return Err(poisoned());
        }
        match catch_unwind(AssertUnwindSafe(|| f(s))) {
            Ok(r) => r,
            Err(payload) => {
                // SAFETY: `p` is a live handle; the borrow given to `f` has ended.
                unsafe { (*p).poisoned = true };
                resume_unwind(payload)
            }
        }
    })
}

/// Runs `f` on a live, unpoisoned simulation that it only reads.
///
/// # Safety
/// As [`sim_ref`].
pub(crate) unsafe fn with_sim<F>(p: *const GrSimulation, f: F) -> i32
where
    F: FnOnce(&GrSimulation) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract above.
        let s = unsafe { sim_ref(p) }?;
        f(s)
    })
}

/// Stores `value` through a required out-parameter.
///
/// # Safety
/// `p` must be NULL or point to a writable, aligned `T`.
pub(crate) unsafe fn put<T>(p: *mut T, name: &str, value: T) -> Result<(), Report> {
    if p.is_null() {
        return Err(Report::null(name));
    }
    // SAFETY: non-NULL, and writable per the contract.
    unsafe { p.write(value) };
    Ok(())
}

/// Checks that required out-parameters are non-NULL before anything is computed.
pub(crate) fn require<T>(p: *const T, name: &str) -> Result<(), Report> {
    if p.is_null() {
        Err(Report::null(name))
    } else {
        Ok(())
    }
}

fn check_array<T>(p: *const T, len: usize, name: &str) -> Result<(), Report> {
    if p.is_null() {
        return Err(Report::null(name));
    }
    if (p as usize) % std::mem::align_of::<T>() != 0 {
        return Err(Report::invalid(format!(
            "array `{name}` is not aligned for its element type"
        )));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Report::invalid(format!(
            "array `{name}` length {len} is impossibly large"
        )));
    }
    Ok(())
}

/// A caller's input array of `len` elements (NULL is accepted only with `len == 0`).
///
/// # Safety
/// `p` must be NULL or point to `len` readable, initialised elements.
pub(crate) unsafe fn input<'a, T>(p: *const T, len: usize, name: &str) -> Result<&'a [T], Report> {
    if p.is_null() && len == 0 {
        return Ok(&[]);
    }
    check_array(p, len, name)?;
    // SAFETY: non-NULL, aligned, and `len` readable elements per the contract.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// The output convention: `buf == NULL && len == 0` asks for the size; a short buffer
/// gets nothing and `GR_ERR_BUFFER_TOO_SMALL`; otherwise `fill` writes `needed`
/// elements. `*written` always receives `needed`.
///
/// # Safety
/// `buf` must be NULL or point to `len` writable elements; `written` must be NULL or
/// point to a writable `size_t`.
pub(crate) unsafe fn output<T: Copy>(
    buf: *mut T,
    len: usize,
    written: *mut usize,
    name: &str,
    needed: usize,
    fill: impl FnOnce(&mut [T]),
) -> Result<(), Report> {
    require(written, "written")?;
    if !(buf.is_null() && len == 0) {
        check_array(buf.cast_const(), len, name)?;
    }
    // SAFETY: `written` is non-NULL and writable per the contract.
    unsafe { *written = needed };
    if buf.is_null() {
        return Ok(());
    }
    if len < needed {
        return Err(Report::new(
            GR_ERR_BUFFER_TOO_SMALL,
            format!(
                "buffer `{name}` holds {len} elements but {needed} are needed; nothing was \
                 written (the required length is in *written)"
            ),
        ));
    }
    // SAFETY: non-NULL, aligned, with at least `needed` writable elements.
    let out = unsafe { std::slice::from_raw_parts_mut(buf, needed) };
    fill(out);
    Ok(())
}
