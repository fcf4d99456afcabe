//! Status codes and the other integer constants of the ABI.
//!
//! The values are part of the ABI: they are never changed or reused, and new ones
//! are only appended.

use std::ffi::c_char;

/// Success.
pub const GR_OK: i32 = 0;

/// Outcome: an inelastic collapse was detected (the collision rate diverged). The
/// state is consistent; `gr_collapse_info` describes the collapse. The simulation may
/// be inspected, checkpointed or continued (usually into another collapse report);
/// the TC model (`t_c > 0`) lets a run continue through collapses.
pub const GR_COLLAPSE: i32 = 1;
/// Outcome: the call's event budget ran out before its target was reached. The state
/// is consistent and the call may be repeated.
pub const GR_BUDGET_EXHAUSTED: i32 = 2;
/// Outcome: no further collision can happen (e.g. N = 1, all disks at rest, or no
/// collision among very many events). The state is consistent.
pub const GR_NO_COLLISIONS: i32 = 3;
/// Outcome: time stopped progressing without collisions in a way a clock rebase could
/// not cure (a disk so fast that its cell crossings fall below the time resolution).
pub const GR_STALLED: i32 = 4;
/// Outcome: the runs compared by `gr_trace_verify_file` or `gr_trace_diff_files`
/// diverge; the first divergence is in the call's `GrDivergence`.
pub const GR_DIVERGED: i32 = 5;

/// Every error status is at least `GR_ERROR_BASE`; nonzero statuses below it are
/// outcomes of a call that ran. After an error the call has changed nothing.
pub const GR_ERROR_BASE: i32 = 100;
/// Error: a required pointer argument (handle, array or out-parameter) was NULL.
pub const GR_ERR_NULL_POINTER: i32 = 100;
/// Error: an argument is out of range, NaN or infinite, an array has the wrong
/// length, a disk lies outside the box, or the call does not apply to this handle
/// (e.g. a lattice setting on a scene of host-given disks).
pub const GR_ERR_INVALID_ARGUMENT: i32 = 101;
/// Error: two disks overlap, or the disks do not fit on the requested regular array
/// without overlapping.
pub const GR_ERR_OVERLAP: i32 = 102;
/// Error: the caller's buffer is too small. The required length was stored in
/// `*written`; nothing else was written.
pub const GR_ERR_BUFFER_TOO_SMALL: i32 = 103;
/// Error: the checkpoint bytes are corrupt (bad magic bytes, checksum mismatch, or an
/// impossible state inside).
pub const GR_ERR_CHECKPOINT_CORRUPT: i32 = 104;
/// Error: the checkpoint bytes end before the checkpoint does.
pub const GR_ERR_CHECKPOINT_TRUNCATED: i32 = 105;
/// Error: the checkpoint was written in a format version this library cannot read.
pub const GR_ERR_CHECKPOINT_VERSION: i32 = 106;
/// Error: the host was compiled against an ABI version this library does not provide
/// (see `gr_check_abi`).
pub const GR_ERR_ABI_MISMATCH: i32 = 107;
/// Error: an internal error (a Rust panic, caught at the boundary). A simulation
/// handle whose call reported it is poisoned and should be destroyed.
pub const GR_ERR_INTERNAL: i32 = 108;
/// Error: a trace file is corrupt (bad magic bytes, checksum mismatch, an
/// impossible record); the message names the file and the byte offset.
pub const GR_ERR_TRACE_CORRUPT: i32 = 109;
/// Error: a trace file ends before its end record.
pub const GR_ERR_TRACE_TRUNCATED: i32 = 110;
/// Error: a trace file was written in a format version this library cannot read.
pub const GR_ERR_TRACE_VERSION: i32 = 111;
/// Error: a file cannot be created, read or written.
pub const GR_ERR_IO: i32 = 112;
/// Error: the handle is in use by a call on another thread right now (the header
/// forbids using one handle from two threads at once); this call did nothing.
/// Calls that only read may share a handle; a call that changes it, or destroys
/// it, finds it busy while any other call is inside.
pub const GR_ERR_BUSY: i32 = 113;
/// Error: memory for the call's result or state could not be allocated (the sizes
/// were within their limits, but the memory is not there); the call changed
/// nothing and the host keeps running.
pub const GR_ERR_OUT_OF_MEMORY: i32 = 114;

/// Restitution model: elastic collisions (r = 1); the value argument is ignored.
pub const GR_LAW_ELASTIC: i32 = 0;
/// Restitution model: contact-velocity model with coefficient r in [0, 1].
pub const GR_LAW_CONTACT_VELOCITY: i32 = 1;
/// Restitution model: momentum-exchange model with r_M in [0.5, 1] (r = 2 r_M - 1).
pub const GR_LAW_MOMENTUM_EXCHANGE: i32 = 2;
/// Restitution model: the threshold law, two parameters (set it with the
/// `*_restitution_law` calls): r in [0, 1] for impacts at a normal speed
/// v_n >= v0, elastic for slower ones; v0 finite and >= 0.
pub const GR_LAW_THRESHOLD: i32 = 3;
/// Restitution model: viscoelastic disks (Brilliantov et al. 1996), with
/// eps(v_n) = 1 - C1 delta v_n^(1/5) + C2 delta^2 v_n^(2/5), held at its minimum
/// 7/12 beyond delta v_n^(1/5) = 0.7225; one parameter delta = A kappa^(2/5),
/// finite and >= 0, in units of velocity^(-1/5).
pub const GR_LAW_VISCOELASTIC: i32 = 4;

/// Precision of the state: IEEE binary32 (fast to move, ~6e-8 relative).
pub const GR_PRECISION_F32: i32 = 32;
/// Precision of the state: IEEE binary64 (the default).
pub const GR_PRECISION_F64: i32 = 64;
/// Precision of the state: double-double (~106 bits), the high-precision reference.
pub const GR_PRECISION_DOUBLE_DOUBLE: i32 = 128;

/// Lattice start on a square array (the paper's; area fractions up to 0.785).
pub const GR_ARRAY_SQUARE: i32 = 0;
/// Lattice start on a triangular (hexagonal) array (dense starts up to about 0.9).
pub const GR_ARRAY_TRIANGULAR: i32 = 1;

/// Event kind reported by `gr_step`: no event was processed.
pub const GR_EVENT_NONE: i32 = 0;
/// Event kind: two disks collided.
pub const GR_EVENT_COLLISION: i32 = 1;
/// Event kind: a disk moved into a neighbouring cell.
pub const GR_EVENT_CELL_CROSSING: i32 = 2;
/// Event kind: a disk's predicted collision was stale and was predicted afresh.
pub const GR_EVENT_INVALIDATED: i32 = 3;
/// Event kind: a disk touched a wall.
pub const GR_EVENT_WALL: i32 = 4;
/// Event kind: the thermostat kicked a disk.
pub const GR_EVENT_KICK: i32 = 5;
/// Event kind: the Lees–Edwards offset moved a cell width (no disk).
pub const GR_EVENT_SHEAR_WINDOW: i32 = 6;

/// Axis x, for `gr_scene_set_walls`.
pub const GR_AXIS_X: i32 = 0;
/// Axis y.
pub const GR_AXIS_Y: i32 = 1;
/// No wall: the axis is periodic (both ends must say so).
pub const GR_WALL_NONE: i32 = 0;
/// A hard wall; its value is the normal restitution, in [0, 1].
pub const GR_WALL_HARD: i32 = 1;
/// A thermal wall; its value is the wall temperature kT, > 0.
pub const GR_WALL_THERMAL: i32 = 2;

/// Trace detail: the trace hash every K events, checkpoints and the end only.
pub const GR_TRACE_HASHES: i32 = 0;
/// Trace detail: every collision (number, time bits, pair) too.
pub const GR_TRACE_COLLISIONS: i32 = 1;
/// Trace detail: every event too.
pub const GR_TRACE_EVENTS: i32 = 2;

/// Divergence field: none (the runs agree).
pub const GR_FIELD_NONE: i32 = 0;
/// Divergence field: the kind of event.
pub const GR_FIELD_KIND: i32 = 1;
/// Divergence field: the disks of the event.
pub const GR_FIELD_DISKS: i32 = 2;
/// Divergence field: the time after the event.
pub const GR_FIELD_TIME: i32 = 3;
/// Divergence field: a velocity component of one disk.
pub const GR_FIELD_VELOCITY: i32 = 4;
/// Divergence field: a position component of one disk.
pub const GR_FIELD_POSITION: i32 = 5;
/// Divergence field: the collision law.
pub const GR_FIELD_LAW: i32 = 6;
/// Divergence field: the precision of the state.
pub const GR_FIELD_PRECISION: i32 = 7;
/// Divergence field: the trace hash (the events in between were not recorded).
pub const GR_FIELD_TRACE_HASH: i32 = 8;
/// Divergence field: the state hash, over fields not reported separately.
pub const GR_FIELD_STATE_HASH: i32 = 9;
/// Divergence field: the collision count.
pub const GR_FIELD_COLLISIONS: i32 = 10;
/// Divergence field: one run ended there.
pub const GR_FIELD_ENDED: i32 = 11;

/// Disk index meaning "no disk" (`SIZE_MAX`), e.g. the partner of a cell crossing.
/// (cbindgen cannot spell `usize::MAX`: the header's `#define GR_NO_DISK SIZE_MAX`
/// comes from `after_includes` in cbindgen.toml.)
pub const GR_NO_DISK: usize = usize::MAX;

/// The name and a one-line description of a status, as a static NUL-terminated
/// string (never NULL; unknown values give a string saying so). The string is owned
/// by the library and must not be freed.
#[no_mangle]
pub extern "C" fn gr_status_string(status: i32) -> *const c_char {
    status_str(status).as_ptr()
}

pub(crate) fn status_str(status: i32) -> &'static std::ffi::CStr {
    match status {
        GR_OK => c"GR_OK: success",
        GR_COLLAPSE => c"GR_COLLAPSE: inelastic collapse detected (state consistent)",
        GR_BUDGET_EXHAUSTED => {
            c"GR_BUDGET_EXHAUSTED: the event budget ran out before the target (state consistent)"
        }
        GR_NO_COLLISIONS => c"GR_NO_COLLISIONS: no further collision can happen (state consistent)",
        GR_STALLED => c"GR_STALLED: time stopped progressing (state consistent)",
        GR_DIVERGED => c"GR_DIVERGED: the runs compared diverge (see the GrDivergence)",
        GR_ERR_NULL_POINTER => c"GR_ERR_NULL_POINTER: a required pointer argument was NULL",
        GR_ERR_INVALID_ARGUMENT => c"GR_ERR_INVALID_ARGUMENT: an argument is invalid",
        GR_ERR_OVERLAP => c"GR_ERR_OVERLAP: disks overlap",
        GR_ERR_BUFFER_TOO_SMALL => c"GR_ERR_BUFFER_TOO_SMALL: the buffer is too small",
        GR_ERR_CHECKPOINT_CORRUPT => c"GR_ERR_CHECKPOINT_CORRUPT: the checkpoint is corrupt",
        GR_ERR_CHECKPOINT_TRUNCATED => c"GR_ERR_CHECKPOINT_TRUNCATED: the checkpoint is truncated",
        GR_ERR_CHECKPOINT_VERSION => {
            c"GR_ERR_CHECKPOINT_VERSION: unsupported checkpoint format version"
        }
        GR_ERR_ABI_MISMATCH => c"GR_ERR_ABI_MISMATCH: the host expects another ABI version",
        GR_ERR_INTERNAL => c"GR_ERR_INTERNAL: internal error (a panic was caught)",
        GR_ERR_TRACE_CORRUPT => c"GR_ERR_TRACE_CORRUPT: the trace file is corrupt",
        GR_ERR_TRACE_TRUNCATED => c"GR_ERR_TRACE_TRUNCATED: the trace file is truncated",
        GR_ERR_TRACE_VERSION => c"GR_ERR_TRACE_VERSION: unsupported trace format version",
        GR_ERR_IO => c"GR_ERR_IO: a file cannot be created, read or written",
        GR_ERR_BUSY => c"GR_ERR_BUSY: the handle is in use by another thread",
        GR_ERR_OUT_OF_MEMORY => c"GR_ERR_OUT_OF_MEMORY: memory could not be allocated",
        _ => c"unknown libgranular status",
    }
}
