//! The C ABI called from Rust, as unit tests of this crate (it builds no rlib, so
//! integration tests could not link it). The C, C++ and Fortran hosts that link the
//! built libraries are tested from outside, in the workspace's tests/abi_hosts.rs.

#[path = "../../../tests/common/header.rs"]
mod header;
mod support;

// Panic catching and poisoned handles.
mod boundary;
// Checkpoint restore fed corrupt bytes.
mod fuzz;
// Scenes whose values are in range but whose implied scales overflow.
mod implied;
// Host-supplied sizes, silent panics, size queries, messages kept by destroys.
mod hardening;
// The observables against `granular::observe`.
mod observe;
// Rough disks: bits, spins, bad roughness.
mod rough;
// One verdict per state: checkpoint files and bytes, states made into scenes.
mod state_check;
// Statuses, messages, buffers, and the Rust API's bits for every way to build a scene.
mod rust_api;
// Walls, gravity and the thermostat.
mod surroundings;
// Trace files: record, verify, diff, misuse, damaged files.
mod trace;
