//! The stable C ABI of libgranular (`include/granular.h`, generated from this crate
//! by cbindgen; see `cbindgen.toml`).
//!
//! A crate of its own, named `granular` so that it builds `libgranular.a` and
//! `libgranular.so`: it needs `std` (panics are caught at the boundary, error messages
//! are kept per thread), while the core crate it wraps (`granular_core` here, the
//! package `granular` one directory up) needs only `alloc`.
//!
//! # Conventions
//!
//! - Every function has the `gr_` prefix. Opaque handles (`GrScene`, a scene being
//!   built, and `GrSimulation`, a running simulation) are created through `T **out`
//!   parameters and released by their `*_destroy` function, which accepts NULL.
//! - Every function returns an `int32_t` status (`GR_OK` = 0 on success), except the
//!   three pure queries that cannot fail: `gr_version`, `gr_abi_version` and
//!   `gr_status_string`. Status values are fixed and append-only. Statuses below
//!   `GR_ERROR_BASE` other than `GR_OK` are *outcomes* of a call that ran (e.g. an
//!   inelastic collapse); statuses at or above it are *errors*: the call was refused
//!   and changed nothing (outputs excepted: an `out` handle is set to NULL).
//! - After any status other than `GR_OK`, `gr_last_error_message` copies a message
//!   describing it into a caller-owned buffer. The message is kept per thread and
//!   cleared by the next call that returns `GR_OK` (`gr_last_error_message`,
//!   `gr_status_string`, `gr_version` and `gr_abi_version` leave it alone).
//! - Arrays are caller-owned and flat: positions and velocities are `2N` doubles
//!   `x0, y0, x1, y1, …`; diameters and masses are `N` doubles. A read function takes
//!   `(buf, len, written)`: with `buf == NULL` and `len == 0` it only stores the
//!   required length in `*written`; with `len` too small it stores the required
//!   length, writes nothing and returns `GR_ERR_BUFFER_TOO_SMALL`.
//! - Every pointer argument must be non-NULL unless its documentation says it may be.
//!   `double` arrays must be aligned for `double`.
//! - No Rust panic crosses the boundary: every entry point catches it and returns
//!   `GR_ERR_INTERNAL`. A handle whose changing call panicked is *poisoned*: every
//!   later call on it but its `*_destroy` returns `GR_ERR_INTERNAL`.
//! - Handles are not synchronised: a handle may move between threads but must not be
//!   used by two threads at once. Every handle carries a busy flag (`guard`), so a
//!   call that finds its handle in use by another thread returns `GR_ERR_BUSY` and
//!   does nothing; calls that only read may share a handle. Distinct handles are
//!   independent.
//! - No `bool` and no C `enum` types cross the ABI: choices and flags are `int32_t`
//!   with the `GR_*` constants below.
//!
//! # Layout of this module
//!
//! `status` (status codes and the other constants), `version`, `error` (last-error
//! message, error-to-status mapping), `guard` (panic catching and pointer checks),
//! `scene` (the builder), `simulation` (create, step, advance, the collision law),
//! `state` (getters and state arrays), `checkpoint` (checkpoint and restore),
//! `observe` (the observables and cluster metrics of `granular_core::observe`), and
//! `trace` (golden trajectories: record, verify and diff trace files).

#![warn(missing_docs)]

// The order of these declarations is the order of the header's functions.
mod version;
// Status codes and constants.
mod status;
// The last-error message.
mod error;
// The scene builder.
mod scene;
// Simulation handles, stepping and advancing.
mod simulation;
// Getters and state arrays.
mod state;
// Checkpoint and restore.
mod checkpoint;
// The observables and cluster metrics.
mod observe;
// Golden trajectories: record, verify, diff.
mod trace;
// Panic catching and pointer checks (no entry points).
mod guard;

#[cfg(test)]
mod tests;

pub use checkpoint::*;
pub use error::*;
pub use observe::*;
pub use scene::*;
pub use simulation::*;
pub use state::*;
pub use status::*;
pub use trace::*;
pub use version::*;
