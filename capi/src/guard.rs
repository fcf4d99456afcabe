//! The boundary: panic catching, handle borrowing (the busy flag), pointer checks
//! and the array-output convention.

use super::error::{clear_last_error, set_last_error, Report};
use super::simulation::{GrSimulation, SimState};
use super::status::*;
use std::any::Any;
use std::cell::{Cell, UnsafeCell};
use std::ops::{Deref, DerefMut};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU32, Ordering};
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
/// last error message alone and a host may clean up before it reports. The one
/// exception is a handle another thread is inside a call on: it is not released
/// (that call would go on in freed memory) and the status is `GR_ERR_BUSY`, with
/// its message.
///
/// # Safety
/// `p` must be NULL or a live handle from `Box::into_raw`, not used afterwards.
pub(crate) unsafe fn release<H: Guarded>(p: *mut H) -> i32 {
    if !p.is_null() {
        // SAFETY: live per the contract.
        let state = &unsafe { &*p }.handle().state;
        // Held alone for good: a call starting now sees it busy, not freed memory
        // (a call after the release is the host's use after free, as ever).
        let mut now = state.load(Ordering::Relaxed);
        loop {
            if now & !POISONED != 0 {
                set_last_error(&busy(H::KIND, "handle").message);
                return GR_ERR_BUSY;
            }
            match state.compare_exchange_weak(now, ALONE, Ordering::Acquire, Ordering::Relaxed) {
                Ok(_) => break,
                Err(seen) => now = seen,
            }
        }
        let _inside = Inside::enter();
        silence_boundary_panics();
        // A panic in a destructor (none is known) must still not unwind into C.
        // SAFETY: per the contract, released once, and no call holds it.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(p) })));
    }
    GR_OK
}

/// A handle's value with its use flag, the one place every handle type is borrowed.
///
/// The header forbids using one handle from two threads at once; a host that does
/// anyway gets `GR_ERR_BUSY` from the call that came second (which does nothing),
/// never a torn state. Calls that only read share the handle (any number at
/// once); a call that changes it holds it alone. The flag also carries the poison
/// mark: a call that panicked while holding the handle alone leaves it poisoned.
/// The value sits in an `UnsafeCell` so that no `&mut` to the whole handle is ever
/// made: another thread may read the flag at any time.
pub(crate) struct Handle<T> {
    state: AtomicU32,
    value: UnsafeCell<T>,
}

/// `state`: held alone (by a call that changes the value).
const ALONE: u32 = 1 << 31;
/// `state`: poisoned by a panic while held alone.
const POISONED: u32 = 1 << 30;
/// `state`: the number of calls sharing it (the low bits).
const SHARED: u32 = POISONED - 1;

impl<T> Handle<T> {
    pub(crate) fn new(value: T) -> Handle<T> {
        Handle {
            state: AtomicU32::new(0),
            value: UnsafeCell::new(value),
        }
    }
}

/// A handle type of the ABI: its value and the word its messages use for it.
pub(crate) trait Guarded {
    /// What the handle holds.
    type Value;
    /// The handle's kind in messages ("simulation", "scene", …).
    const KIND: &'static str;
    /// The value with its use flag.
    fn handle(&self) -> &Handle<Self::Value>;
}

fn busy(kind: &str, name: &str) -> Report {
    Report::new(
        GR_ERR_BUSY,
        format!(
            "the {kind} handle `{name}` is in use by another call right now (a handle must              not be used by two threads at once); nothing was done"
        ),
    )
}

pub(crate) fn poisoned(kind: &str) -> Report {
    Report::new(
        GR_ERR_INTERNAL,
        format!("this {kind} handle is poisoned by an earlier internal error; destroy it"),
    )
}

/// The value of a handle shared by calls that only read it.
pub(crate) struct Shared<'a, T> {
    handle: &'a Handle<T>,
}

impl<T> Deref for Shared<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        // SAFETY: while this borrow lives the flag counts it, so no call holds the
        // value alone: only shared references to it exist.
        unsafe { &*self.handle.value.get() }
    }
}

impl<T> Drop for Shared<'_, T> {
    fn drop(&mut self) {
        self.handle.state.fetch_sub(1, Ordering::Release);
    }
}

/// The value of a handle held alone by a call that changes it.
pub(crate) struct Alone<'a, T> {
    handle: &'a Handle<T>,
}

impl<T> Deref for Alone<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        // SAFETY: the flag says this borrow is the only one.
        unsafe { &*self.handle.value.get() }
    }
}

impl<T> DerefMut for Alone<'_, T> {
    fn deref_mut(&mut self) -> &mut T {
        // SAFETY: the flag says this borrow is the only one.
        unsafe { &mut *self.handle.value.get() }
    }
}

impl<T> Drop for Alone<'_, T> {
    fn drop(&mut self) {
        // A panic that unwinds through a change may have left the value half done.
        let after = if std::thread::panicking() {
            POISONED
        } else {
            0
        };
        self.handle.state.store(after, Ordering::Release);
    }
}

/// Borrows a live, unpoisoned handle for reading, shared with other readers;
/// `GR_ERR_BUSY` while a call holds it alone.
///
/// # Safety
/// `p` must be NULL or a live handle of this library (not destroyed).
pub(crate) unsafe fn shared<'a, H: Guarded + 'a>(
    p: *const H,
    name: &str,
) -> Result<Shared<'a, H::Value>, Report>
where
    H::Value: Sync,
{
    // SAFETY: per the contract; a shared reference to the handle itself is sound at
    // any time (its value is behind the UnsafeCell).
    let handle = unsafe { p.as_ref() }
        .ok_or_else(|| Report::null(name))?
        .handle();
    let mut now = handle.state.load(Ordering::Relaxed);
    loop {
        if now & POISONED != 0 {
            return Err(poisoned(H::KIND));
        }
        if now & ALONE != 0 || now & SHARED == SHARED {
            return Err(busy(H::KIND, name));
        }
        match handle
            .state
            .compare_exchange_weak(now, now + 1, Ordering::Acquire, Ordering::Relaxed)
        {
            Ok(_) => return Ok(Shared { handle }),
            Err(seen) => now = seen,
        }
    }
}

/// Borrows a live, unpoisoned handle alone, for a call that changes it;
/// `GR_ERR_BUSY` while any other call uses it. A panic while it is held poisons it.
///
/// # Safety
/// As [`shared`].
pub(crate) unsafe fn alone<'a, H: Guarded + 'a>(
    p: *const H,
    name: &str,
) -> Result<Alone<'a, H::Value>, Report> {
    // SAFETY: per the contract, as in `shared`.
    let handle = unsafe { p.as_ref() }
        .ok_or_else(|| Report::null(name))?
        .handle();
    match handle
        .state
        .compare_exchange(0, ALONE, Ordering::Acquire, Ordering::Relaxed)
    {
        Ok(_) => Ok(Alone { handle }),
        Err(seen) if seen & POISONED != 0 => Err(poisoned(H::KIND)),
        Err(_) => Err(busy(H::KIND, name)),
    }
}

/// A live, unpoisoned simulation, shared for reading.
///
/// # Safety
/// `p` must be NULL or a handle from this library that has not been destroyed.
pub(crate) unsafe fn sim_ref<'a>(p: *const GrSimulation) -> Result<Shared<'a, SimState>, Report> {
    // SAFETY: per the contract above.
    unsafe { shared(p, "sim") }
}

/// Runs `f` on a live, unpoisoned simulation held alone; a panic inside poisons
/// the handle.
///
/// # Safety
/// `p` must be NULL or a handle from this library that has not been destroyed.
pub(crate) unsafe fn with_sim_mut<F>(p: *mut GrSimulation, f: F) -> i32
where
    F: FnOnce(&mut SimState) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract above.
        let mut s = unsafe { alone(p.cast_const(), "sim") }?;
        f(&mut s)
    })
}

/// Runs `f` on a live, unpoisoned simulation that it only reads.
///
/// # Safety
/// As [`sim_ref`].
pub(crate) unsafe fn with_sim<F>(p: *const GrSimulation, f: F) -> i32
where
    F: FnOnce(&SimState) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract above.
        let s = unsafe { sim_ref(p) }?;
        f(&s)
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
