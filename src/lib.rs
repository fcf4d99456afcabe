//! # libgranular
//!
//! An event-driven simulation engine for two-dimensional granular gases: N inelastic
//! hard disks in a doubly periodic box, in free flight between strictly binary
//! collisions processed exactly in time order. It follows Chrzanowska, Traczuk &
//! Fornal, *Clusterization in two-dimensional system of hard spheres* (2007): the
//! contact-velocity and momentum-exchange laws, a thermalised lattice start, free
//! cooling into clusters, and inelastic collapse detected and reported, with the TC
//! model as its cure; beyond the paper, restitution that depends on the impact speed
//! (a threshold law and viscoelastic disks, [`Restitution`]), the physical cure. Runs are bit-reproducible: the same [`Scene`] gives the same bits
//! however the run is chunked, whenever it is observed, across checkpoint and restore,
//! and in debug or release builds.
//!
//! The repository's `docs/` folder has the physics (`physics.md`), every check against
//! theory with its tolerance (`validation.md`), the measured speed (`performance.md`)
//! and the engine's map (`architecture.md`).
//!
//! # A first run
//!
//! ```
//! use granular::{Outcome, Restitution, Scene, Simulation};
//!
//! let scene = Scene::lattice(1000, 0.25)                   // N disks at ρ* = Nσ²/A = 0.25, unit box
//!     .seed(42)
//!     .thermalise(10.0)                                    // elastic collisions per particle first
//!     .restitution(Restitution::MomentumExchange(0.9));    // r_M = 0.9, i.e. r = 0.8
//! let mut sim = Simulation::new(&scene)?;                  // a typed SceneError on bad input
//! match sim.advance_collisions(100_000) {
//!     Outcome::Reached => println!("E/E0 = {}", sim.kinetic_energy() / sim.initial_energy()),
//!     Outcome::Collapse(c) => println!("inelastic collapse at t = {}", c.time),
//!     other => println!("stopped early: {other:?}"),
//! }
//! # Ok::<(), granular::SceneError>(())
//! ```
//!
//! # Building a scene
//!
//! [`Scene::lattice`] is the paper's start: a square (or [`Arrangement::Triangular`])
//! array, Maxwellian velocities with zero total momentum rescaled to kT, then an
//! elastic thermalisation of the given number of collisions per particle; the end of
//! it is time zero. [`Scene::given`] takes the host's own state. Every invalid value is
//! a [`SceneError`] naming the field or the disk.
//!
//! ```
//! use granular::{Outcome, Restitution, Scene, SceneError, Simulation, State};
//!
//! // Two disks of diameter 1 in a 10 × 10 box, approaching head on.
//! let state = State {
//!     positions: vec![[2.0, 5.0], [5.0, 5.0]],
//!     velocities: vec![[1.0, 0.0], [-1.0, 0.0]],
//!     diameters: None, // all alike: `diameter` and `mass` below
//!     masses: None,
//!     diameter: 1.0,
//!     mass: 1.0,
//! };
//! let scene = Scene::given([10.0, 10.0], state).restitution(Restitution::ContactVelocity(0.5));
//! let mut sim = Simulation::new(&scene)?;
//! assert_eq!(sim.advance_collisions(1), Outcome::Reached);
//! assert_eq!(sim.time(), 1.0); // they touch when the gap of 2 has closed at speed 2
//! assert_eq!(sim.velocities(), vec![[-0.5, 0.0], [0.5, 0.0]]); // k·g' = −r k·g
//!
//! // r_M below 0.5 would leave the disks overlapping: refused.
//! let bad = Scene::lattice(100, 0.25).restitution(Restitution::MomentumExchange(0.4));
//! assert!(matches!(Simulation::new(&bad), Err(SceneError::InvalidParameter { .. })));
//! # Ok::<(), SceneError>(())
//! ```
//!
//! # Walls, gravity, shear and driving
//!
//! An axis may be bounded by walls (hard, or thermal at a temperature), a field may
//! act along walled axes, the gas may be sheared through Lees–Edwards boundaries
//! and driven by white-noise kicks. A scene that asks for none of them runs the
//! periodic engine unchanged.
//!
//! ```
//! use granular::{Outcome, Restitution, Scene, Simulation, Wall, WallPair};
//!
//! // A column on a thermal floor under an elastic lid, with gravity along −y.
//! let column = Scene::lattice(400, 0.2)
//!     .walls_y(Some(WallPair { lower: Wall::Thermal { kt: 2.0 }, upper: Wall::Hard { restitution: 1.0 } }))
//!     .gravity([0.0, -1.0])
//!     .restitution(Restitution::ContactVelocity(0.9))
//!     .seed(1)
//!     .drive_seed(2);
//! let mut sim = Simulation::new(&column)?;
//! assert_eq!(sim.advance_collisions(20_000), Outcome::Reached);
//! let [[_, _], [floor, lid]] = sim.wall_impulse(); // momentum given to the y walls
//! assert!(floor > lid); // the floor carries the weight
//! assert!(sim.energy_injected() != 0.0); // the thermal floor exchanges heat
//!
//! // Uniform shear flow at rate 2: the stress tensor over a window.
//! let mut shear = Simulation::new(&Scene::lattice(400, 0.2).shear_rate(2.0))?;
//! let w0 = shear.collision_stress();
//! assert_eq!(shear.advance_collisions(20_000), Outcome::Reached);
//! let flow = granular::observe::sim::peculiar(&shear).unwrap();
//! assert!(flow.kt > 0.0 && shear.collision_stress()[1] < w0[1]); // P_xy < 0 for γ̇ > 0
//! # Ok::<(), granular::SceneError>(())
//! ```
//!
//! # Driving a run and reading its outcome
//!
//! [`Simulation::step`] processes one event, [`Simulation::advance_to`] every event up to
//! a time (leaving the state observable at exactly that time), and
//! [`Simulation::advance_collisions`] a number of collisions; the `*_bounded` variants
//! take an event budget. No call hangs: each returns an [`Outcome`]. A dense, strongly
//! inelastic gas collapses; the state stays consistent, and the TC model set on the
//! running simulation cures it.
//!
//! ```
//! use granular::{Outcome, Restitution, Scene, Simulation};
//!
//! let dense = Scene::lattice(400, 0.7).seed(1).thermalise(5.0)
//!     .restitution(Restitution::ContactVelocity(0.0));
//! let mut sim = Simulation::new(&dense)?;
//! match sim.advance_collisions_bounded(1_000_000, 10_000_000) {
//!     Outcome::Collapse(c) => {
//!         assert_eq!(c.time, sim.time());
//!         assert!(c.burst >= 1000); // consecutive collisions faster than c.stall_dt
//!     }
//!     other => panic!("expected an inelastic collapse, got {other:?}"),
//! }
//! // Collisions of disks that collided less than t_c ago are elastic from now on.
//! sim.set_restitution(Restitution::ContactVelocity(0.0), 1e-6)?;
//! assert_eq!(sim.advance_collisions(10_000), Outcome::Reached);
//!
//! // advance_to stops at exactly the target time.
//! let t = sim.time() + 1e-3;
//! assert_eq!(sim.advance_to(t), Ok(Outcome::Reached));
//! assert_eq!(sim.time(), t);
//! # Ok::<(), granular::SceneError>(())
//! ```
//!
//! # Checkpoint and restore
//!
//! [`Simulation::checkpoint`] writes versioned, checksummed bytes;
//! [`Simulation::restore`] validates them and continues bit for bit.
//!
//! ```
//! use granular::{Restitution, Scene, Simulation};
//!
//! let scene = Scene::lattice(500, 0.25).seed(3).thermalise(2.0)
//!     .restitution(Restitution::MomentumExchange(0.9));
//! let mut sim = Simulation::new(&scene).unwrap();
//! let _ = sim.advance_collisions(2_000);
//! let bytes = sim.checkpoint();
//! let mut again = Simulation::restore(&bytes).unwrap();
//! assert_eq!(again.state_hash(), sim.state_hash());
//! let _ = (sim.advance_collisions(5_000), again.advance_collisions(5_000));
//! assert_eq!(again.state_hash(), sim.state_hash()); // the same bits from here on
//! assert!(Simulation::restore(&bytes[..bytes.len() - 1]).is_err());
//! ```
//!
//! # Observables
//!
//! [`observe`] measures the paper's quantities on plain data, or on a running
//! simulation through [`observe::sim`], never changing the trajectory.
//!
//! ```
//! use granular::observe::{self, sim::Snapshot, CentralDisk, TauConvention};
//! use granular::{Scene, Simulation};
//!
//! let mut sim = Simulation::new(&Scene::lattice(1000, 0.25).seed(1).thermalise(2.0)).unwrap();
//! let _ = sim.advance_collisions(1000);
//! let before = sim.state_hash();
//! let snap = Snapshot::of(&sim);
//! let disks = snap.disks().unwrap();
//! // Clusters (the paper's Eq. 1): bonds for a surface gap below 0.1 σ.
//! let c = observe::clusters(&disks, observe::DEFAULT_GAP).unwrap();
//! assert_eq!(c.sizes.iter().sum::<u32>(), 1000);
//! assert!(c.moment(1) >= 1.0);
//! // Anti-percolation: the exact P(σ_B) is 1 − ν at σ_B = 0, and falls with σ_B.
//! let sigma = snap.diameters[0];
//! let p0 = observe::anti_percolation(&disks, 0.0).unwrap();
//! assert!((p0 - (1.0 - disks.area_fraction())).abs() < 1e-12);
//! assert!(observe::anti_percolation(&disks, sigma).unwrap() < p0);
//! // Nearest-neighbourhood density within R = 4σ, and the dimensionless time τ.
//! let n = observe::neighbourhood(&disks, 4.0, CentralDisk::Counted).unwrap();
//! assert!(n.mean_density() > 0.2 && n.mean_density() < 0.3);
//! assert!(observe::sim::tau(&sim, TauConvention::InitialEnergy).unwrap() > 0.0);
//! assert_eq!(sim.state_hash(), before); // observing changed nothing
//! ```
//!
//! # Precision and the C ABI
//!
//! The state is f64 by default; [`Scene::precision`] selects [`Precision::F32`] or
//! [`Precision::DoubleDouble`] (about 106 bits, the reference f64 is checked against),
//! each a separately compiled engine. The C ABI (`libgranular.a`, `libgranular.so`,
//! `include/granular.h`) is the workspace crate `capi/`, which wraps this one, with
//! C++ and Fortran bindings in `bindings/`; the main job is the `granular` program of
//! `cli/`. This crate is `no_std` (with `alloc`) without its default `std` feature.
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
mod invariants;
mod law;
mod law_form;
mod math;
mod pages;
mod predict;
mod random;
mod real;
mod rough;
pub mod rules;
mod scales;
mod scene;
mod simulation;
mod slots;
mod species;
mod thermal;
mod world;

pub mod observe;
pub mod trace;

pub use build::MAX_THERMALISE;
pub use checkpoint::FORMAT_VERSION as CHECKPOINT_VERSION;
pub use engine::{CollapseInfo, Counters, Event, Outcome, MAX_DISKS};
pub use error::{AdvanceError, CheckpointError, SceneError};
pub use law::{fifth_root, Restitution, VISCOELASTIC_BETA_MAX, VISCOELASTIC_C1, VISCOELASTIC_C2};
pub use law_form::{LawForm, LawFormError};
pub use math::Short;
pub use real::Precision;
pub use rough::Roughness;
pub use scales::SCALE_LIMIT;
pub use scene::{Arrangement, EngineOptions, Initial, Scene, Sizes, State};
pub use simulation::{DiskState, Simulation, Step};
pub use world::{Thermostat, Wall, WallForm, WallPair, WallParameters, Walls};
