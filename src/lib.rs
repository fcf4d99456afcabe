//! # libgranular
//!
//! A deterministic, event-driven simulation engine for two-dimensional granular
//! gases: N inelastic hard disks in a doubly periodic box, free flight between
//! strictly binary collisions, processed exactly in time order (Chrzanowska,
//! Traczuk & Fornal 2007, Sections 2–2.2).
//!
//! ```
//! use granular::{Restitution, Scene, Simulation, Outcome};
//! let scene = Scene::lattice(400, 0.25).seed(7).thermalise(5.0)
//!     .restitution(Restitution::MomentumExchange(0.9));
//! let mut sim = Simulation::new(&scene).unwrap();
//! assert_eq!(sim.advance_collisions(2000), Outcome::Reached);
//! assert!(sim.kinetic_energy() < sim.initial_energy());
//! ```
//!
//! Architecture (one concern per file):
//! - [`scene`](crate::Scene): what to simulate; `build`: validation and the initial state;
//! - `species`: mono/polydisperse disks, a compile-time parameter of the engine;
//! - `law`: restitution models and the TC model;
//! - `grid`: the periodic box and its cells; `predict`: when two disks touch;
//! - `calendar`: the event queue; `engine`: the event loop and its invariants;
//! - [`Simulation`]: the public handle; `checkpoint`, `hash`: persistence and golden tests;
//! - `real`: the state's scalar (f64, f32 or double-double), a compile-time parameter;
//! - `random`, `math`: the only sources of randomness and floating-point functions.
//!
//! The C ABI (`libgranular.a`, `libgranular.so`, `include/granular.h`) is the
//! workspace crate `capi/`, which wraps this one; the main job is `cli/`.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]
// `!(x < y)` is deliberate where a NaN must take the "no" branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

// Unit tests share the integration tests' helpers (`tests/common`), which name the
// crate `granular`.
#[cfg(test)]
extern crate self as granular;
#[cfg(test)]
#[path = "../tests/common/mod.rs"]
mod test_common;

extern crate alloc;

mod build;
mod calendar;
mod checkpoint;
mod engine;
mod error;
mod grid;
mod hash;
mod law;
mod math;
mod predict;
mod random;
mod real;
mod scene;
mod simulation;
mod slots;
mod species;

pub mod observe;

pub use checkpoint::FORMAT_VERSION as CHECKPOINT_VERSION;
pub use engine::{CollapseInfo, Counters, Event, Outcome, MAX_DISKS};
pub use error::{AdvanceError, CheckpointError, SceneError};
pub use law::Restitution;
pub use real::Precision;
pub use scene::{Arrangement, EngineOptions, Initial, Scene, Sizes, State};
pub use simulation::{Simulation, Step};
