//! The thread-local last-error message and the mapping of Rust errors to statuses.

use super::status::*;
use granular_core::{CheckpointError, CollapseInfo, Outcome, SceneError, Short};
use std::cell::RefCell;
use std::ffi::c_char;

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A non-`GR_OK` status and the message that explains it.
#[derive(Debug)]
pub(crate) struct Report {
    pub status: i32,
    pub message: String,
}

impl Report {
    pub fn new(status: i32, message: impl Into<String>) -> Report {
        Report {
            status,
            message: message.into(),
        }
    }
    pub fn null(name: &str) -> Report {
        Report::new(GR_ERR_NULL_POINTER, format!("argument `{name}` is NULL"))
    }
    pub fn invalid(message: impl Into<String>) -> Report {
        Report::new(GR_ERR_INVALID_ARGUMENT, message)
    }
}

pub(crate) fn set_last_error(message: &str) {
    // Messages never contain NUL (they are copied out as C strings).
    let message = message.replace('\0', " ");
    let _ = LAST_ERROR.try_with(|m| {
        if let Ok(mut m) = m.try_borrow_mut() {
            *m = message;
        }
    });
}

pub(crate) fn clear_last_error() {
    let _ = LAST_ERROR.try_with(|m| {
        if let Ok(mut m) = m.try_borrow_mut() {
            m.clear();
        }
    });
}

fn last_error() -> String {
    LAST_ERROR
        .try_with(|m| m.try_borrow().map(|m| m.clone()).unwrap_or_default())
        .unwrap_or_default()
}

/// Copies the calling thread's last error message (of the most recent call that did
/// not return `GR_OK`; empty after a call that did) into `buf` as a NUL-terminated
/// string.
///
/// `*written` receives the message's size in bytes *including* the terminating NUL.
/// With `buf == NULL` and `len == 0` the call only stores that size. With `len`
/// smaller than it the call writes nothing to `buf` and returns
/// `GR_ERR_BUFFER_TOO_SMALL`. This function never changes the stored message.
///
/// # Safety
/// `buf` must be NULL or point to `len` writable bytes; `written` must point to a
/// writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_last_error_message(
    buf: *mut c_char,
    len: usize,
    written: *mut usize,
) -> i32 {
    let r = std::panic::catch_unwind(|| {
        if written.is_null() {
            return GR_ERR_NULL_POINTER;
        }
        let msg = last_error();
        let needed = msg.len() + 1;
        // SAFETY: `written` is non-NULL and the caller promises it is writable.
        unsafe { *written = needed };
        if buf.is_null() {
            return if len == 0 { GR_OK } else { GR_ERR_NULL_POINTER };
        }
        if len < needed {
            return GR_ERR_BUFFER_TOO_SMALL;
        }
        // SAFETY: `buf` holds at least `len >= needed` writable bytes.
        unsafe {
            std::ptr::copy_nonoverlapping(msg.as_ptr(), buf.cast::<u8>(), msg.len());
            *buf.add(msg.len()) = 0;
        }
        GR_OK
    });
    r.unwrap_or(GR_ERR_INTERNAL)
}

/// The status for a rejected scene or state.
pub(crate) fn scene_error(e: &SceneError) -> Report {
    let status = match e {
        SceneError::Overlap { .. } | SceneError::TooDenseForLattice { .. } => GR_ERR_OVERLAP,
        SceneError::OutOfMemory { .. } => GR_ERR_OUT_OF_MEMORY,
        _ => GR_ERR_INVALID_ARGUMENT,
    };
    Report::new(status, e.to_string())
}

/// The status for a rejected checkpoint.
pub(crate) fn checkpoint_error(e: &CheckpointError) -> Report {
    let status = match e {
        CheckpointError::Truncated => GR_ERR_CHECKPOINT_TRUNCATED,
        CheckpointError::UnsupportedVersion(_) => GR_ERR_CHECKPOINT_VERSION,
        CheckpointError::Read(_) => GR_ERR_IO,
        CheckpointError::OutOfMemory { .. }
        | CheckpointError::Scene(SceneError::OutOfMemory { .. }) => GR_ERR_OUT_OF_MEMORY,
        _ => GR_ERR_CHECKPOINT_CORRUPT,
    };
    Report::new(status, e.to_string())
}

/// The status for the outcome of a call that moved the simulation.
pub(crate) fn outcome(o: Outcome) -> Result<(), Report> {
    match o {
        Outcome::Reached => Ok(()),
        Outcome::Collapse(c) => Err(Report::new(GR_COLLAPSE, collapse_message(&c))),
        Outcome::BudgetExhausted => Err(Report::new(
            GR_BUDGET_EXHAUSTED,
            "the event budget ran out before the target was reached; the state is \
             consistent and the call may be repeated",
        )),
        Outcome::NoCollisions { events } => Err(Report::new(
            GR_NO_COLLISIONS,
            format!(
                "no further collision can happen ({events} events in this call without a \
                 collision)"
            ),
        )),
        Outcome::Stalled => Err(Report::new(
            GR_STALLED,
            "time stopped progressing without collisions (a disk's cell crossings fell \
             below the time resolution)",
        )),
        Outcome::OutOfMemory => Err(Report::new(
            GR_ERR_OUT_OF_MEMORY,
            "out of memory: the clock's rebase could not get its room (about 4 bytes a \
             disk and a cell); the state is unchanged and the call may be repeated",
        )),
        // `Outcome` is non-exhaustive: one added to the core without a status here
        // is reported as such, never as success.
        other => Err(Report::new(
            GR_ERR_INTERNAL,
            format!("the outcome {other:?} has no status in this ABI"),
        )),
    }
}

fn collapse_message(c: &CollapseInfo) -> String {
    format!(
        "inelastic collapse detected at t = {} in the collision of disks {} and {}: {} \
         consecutive collision intervals below the stall threshold {}; the state is \
         consistent (see gr_collapse_info)",
        Short(c.time),
        c.disks.0,
        c.disks.1,
        c.burst,
        Short(c.stall_dt)
    )
}
