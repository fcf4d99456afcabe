//! What surrounds the disks: the box's boundaries, the external field and the energy
//! input. A compile-time parameter of the engine, like the species and the scalar.
//!
//! Two kinds of world are compiled:
//! - [`Periodic`]: both axes periodic, no field, no driving (the paper's box). It has
//!   no data, and every `if !W::PLAIN` branch of the engine folds away, so it runs
//!   exactly the code and the bits it always ran.
//! - [`General`]: walls on either axis (each kind in its file under `wall/`), a
//!   constant field (`FIELD`, a const parameter, so a scene without one keeps
//!   straight flights), moving walls (`MOVING`, with `FIELD`), a thermostat,
//!   Lees–Edwards shear. Its features are read from [`Surroundings`] at run time;
//!   each check is a branch on a value fixed for the run.
//!
//! # Adding a boundary, a field or an event kind
//! - A wall kind: one file under `wall/` and its registration in `wall/mod.rs`
//!   (that file's header says what); the hash and the checkpoint walk its
//!   parameter list, the surfaces read it through `Wall`'s accessors.
//! - The boundary's neighbours: [`Surroundings::neighbour`] says which cell lies
//!   beyond an edge and at which periodic image, or that none does (a wall).
//! - The disk's own events that are not pair collisions: `Engine::motion` (in
//!   `engine/world_events.rs`) returns the earliest (a cell crossing, a wall contact,
//!   or where a moving wall's search stopped) from the stored state, so the engine
//!   can recompute it bit for bit when it fires; the engine's `General` branch of
//!   `process` dispatches on the [`Motion`] it names.
//! - Events of the whole system (the thermostat's kicks) use the calendar's extra
//!   slot N; their time is [`Surroundings::next_kick`], rebased with the clock.
//! - State the world owns (random stream, wall impulses, energy input) is written in
//!   checkpoints by `checkpoint.rs` (`write_world`/`read_world`), hashed by
//!   `Surroundings::hash`, and reset at time zero by `restart_clock`.
//! - A parameter's range goes in `rules.rs`, what it implies (speeds, energies,
//!   rates) in `scales.rs`, and what a state must satisfy in `invariants.rs`: every
//!   surface (C ABI, scene files, Python) and every restore then inherit them.
//! - Observation: `Engine::position`/`Engine::velocity` give the state at the
//!   observation time; `observe` refuses walled scenes where periodic images matter.

mod flight;
mod shear;
mod spec;
pub(crate) mod wall;

pub(crate) use flight::{advance, straight_exit, Flight};
pub(crate) use shear::LeesEdwards;
pub(crate) use spec::{check_gravity, check_shear, check_thermostat, check_walls};
pub use spec::{Thermostat, WallPair, Walls};
pub(crate) use wall::wall_name;
pub use wall::{Parameters as WallParameters, Wall, WallForm};

use crate::error::SceneError;
use crate::random::Random;

/// The engine's compile-time view of its world.
pub(crate) trait World: Clone + core::fmt::Debug + Send + Sync {
    /// The paper's box: both axes periodic, nothing else (the original engine).
    const PLAIN: bool;
    /// A constant field acts: flights are parabolas.
    const FIELD: bool;
    /// A wall moves: its contacts are searched for. Its own engine type, so that
    /// scenes with fixed walls never run (or branch on) the search.
    const MOVING: bool;
    /// Checkpoint code of the world.
    const KIND: u32;
    /// The surroundings of a general world; `None` for the plain one.
    fn get(&self) -> Option<&Surroundings>;
    fn get_mut(&mut self) -> Option<&mut Surroundings>;
    fn from_surroundings(s: Option<Surroundings>) -> Self;
}

/// Both axes periodic, no field, no energy input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Periodic;

impl World for Periodic {
    const PLAIN: bool = true;
    const FIELD: bool = false;
    const MOVING: bool = false;
    const KIND: u32 = 0;
    #[inline(always)]
    fn get(&self) -> Option<&Surroundings> {
        None
    }
    #[inline(always)]
    fn get_mut(&mut self) -> Option<&mut Surroundings> {
        None
    }
    fn from_surroundings(_: Option<Surroundings>) -> Self {
        Periodic
    }
}

/// Walls, a field (`FIELD`), moving walls (`MOVING`, always with `FIELD`) and
/// driving, as [`Surroundings`] says.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct General<const FIELD: bool, const MOVING: bool = false>(pub Surroundings);

impl<const FIELD: bool, const MOVING: bool> World for General<FIELD, MOVING> {
    const PLAIN: bool = false;
    const FIELD: bool = FIELD;
    const MOVING: bool = MOVING;
    const KIND: u32 = if MOVING { 3 } else { 1 + FIELD as u32 };
    #[inline(always)]
    fn get(&self) -> Option<&Surroundings> {
        Some(&self.0)
    }
    #[inline(always)]
    fn get_mut(&mut self) -> Option<&mut Surroundings> {
        Some(&mut self.0)
    }
    fn from_surroundings(s: Option<Surroundings>) -> Self {
        General(s.expect("a general world has surroundings"))
    }
}

/// The surroundings as the engine uses them: the scene's choices and the state
/// they carry through a run.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Surroundings {
    pub walls: Walls,
    pub gravity: [f64; 2],
    pub thermostat: Option<Thermostat>,
    /// Lees–Edwards shear flow, if any.
    pub shear: Option<LeesEdwards>,
    /// The stream of thermal walls and kicks, consumed in event order.
    pub random: Random,
    /// Local time of the next thermostat kick (+∞ without one), in f64: general
    /// worlds run f64 states.
    pub next_kick: f64,
    /// Normal momentum given to each wall since time zero, `[axis][0 lower, 1 upper]`
    /// (always ≥ 0: the push of the disks on the wall).
    pub impulse: [[f64; 2]; 2],
    /// Energy put in by thermal walls and kicks since time zero (negative when a
    /// thermal wall takes more than it gives).
    pub injected: f64,
    /// Of it, what each thermal wall gave, `[axis][0 lower, 1 upper]`: the heat flux
    /// through the gas, from a hot wall to a cold one.
    pub heat: [[f64; 2]; 2],
    /// The collision stress Σ r_ij ⊗ Δp_i since time zero: (xx, xy, yy).
    pub stress: [f64; 3],
    /// Tangential momentum given to each wall since time zero, `[axis][0 lower,
    /// 1 upper]` (the drag of the gas on it, along the wall), kept only when a wall
    /// slides: other scenes carry, hash and checkpoint nothing for it.
    pub traction: Option<[[f64; 2]; 2]>,
}

/// What a disk does next, other than colliding with another disk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Motion {
    /// It leaves its cell along `axis` (0 = x), upwards if `up`.
    Cross { axis: usize, up: bool },
    /// It touches the wall of `axis` at its upper end if `upper`.
    Wall { axis: usize, upper: bool },
    /// The search for its contact with that moving wall stopped here without one
    /// (a grazing flight); it resumes from here.
    Near { axis: usize, upper: bool },
}

impl Surroundings {
    pub fn new(
        walls: Walls,
        gravity: [f64; 2],
        thermostat: Option<Thermostat>,
        seed: u64,
    ) -> Surroundings {
        let slides = [walls.x, walls.y]
            .into_iter()
            .flatten()
            .any(|p| p.lower.speed().is_some() || p.upper.speed().is_some());
        Surroundings {
            walls,
            gravity,
            thermostat,
            shear: None,
            random: Random::new(seed),
            next_kick: f64::INFINITY,
            impulse: [[0.0; 2]; 2],
            injected: 0.0,
            heat: [[0.0; 2]; 2],
            stress: [0.0; 3],
            traction: slides.then_some([[0.0; 2]; 2]),
        }
    }

    /// The wait until the next kick of a thermostat driving `n` disks: exponential,
    /// of mean 1/(n λ), from the stream.
    pub fn kick_interval(&mut self, th: Thermostat, n: usize) -> f64 {
        -libm::log(self.random.uniform()) / (th.rate * n as f64)
    }

    /// Local time of the next system event: a kick or a Lees–Edwards window, and
    /// whether it is the window (ties go to the window).
    pub fn next_system(&self, wx: f64) -> (f64, bool) {
        let window = self.shear.map_or(f64::INFINITY, |le| le.next_window(wx));
        if window <= self.next_kick {
            (window, true)
        } else {
            (self.next_kick, false)
        }
    }

    /// Whether the moving walls leave room and stay within their end cells: a disk
    /// fits between an axis' walls at their closest, and a disk filed in the cell
    /// next to an end cell never reaches a moving wall (so only the end cells
    /// search for its contact). The build widens the cells until they fit.
    pub fn check_strokes(&self, g: &crate::grid::Grid, dmax: f64) -> Result<(), SceneError> {
        const AMPLITUDE: [[&str; 2]; 2] = [
            ["walls.x.lower.amplitude", "walls.x.upper.amplitude"],
            ["walls.y.lower.amplitude", "walls.y.upper.amplitude"],
        ];
        for (axis, names) in AMPLITUDE.iter().enumerate() {
            let Some(p) = self.walls_of(axis) else {
                continue;
            };
            let (l, m, w, skin) = if axis == 0 {
                (g.lx, g.mx, g.wx, g.skin_x)
            } else {
                (g.ly, g.my, g.wy, g.skin_y)
            };
            let reach = |wall: Wall| wall.stroke().map_or(0.0, |s| s.reach());
            for (end, wall) in [(0, p.lower), (1, p.upper)] {
                let Some(stroke) = wall.stroke() else {
                    continue;
                };
                let room = reach(p.lower) + reach(p.upper) + dmax < l;
                let in_cell = m == 1 || stroke.reach() + 0.5 * dmax < w - skin;
                if !(room && in_cell) {
                    return Err(SceneError::InvalidParameter {
                        name: names[end],
                        value: stroke.amplitude,
                        allowed: if room {
                            "an amplitude A whose stroke 2A stays within the wall's end cell (cells at least 4A + sigma wide)"
                        } else {
                            "an amplitude that leaves room for a disk between the walls at their closest (2A + 2A' + sigma < L)"
                        },
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether a wall moves (its contacts are searched for, not solved; such a
    /// scene runs the `MOVING` engine).
    pub fn moving_walls(&self) -> bool {
        self.largest_amplitude() > 0.0
    }

    /// The largest amplitude of a moving wall (0 without one).
    pub fn largest_amplitude(&self) -> f64 {
        [self.walls.x, self.walls.y]
            .into_iter()
            .flatten()
            .flat_map(|p| [p.lower, p.upper])
            .filter_map(|w| w.stroke())
            .fold(0.0, |a, s| a.max(s.amplitude))
    }

    /// The walls of an axis, `None` if it is periodic.
    #[inline(always)]
    pub fn walls_of(&self, axis: usize) -> Option<&WallPair> {
        if axis == 0 {
            self.walls.x.as_ref()
        } else {
            self.walls.y.as_ref()
        }
    }

    /// The cell index `c` ∈ [−1, m] along `axis` (of `m` cells) wrapped into the
    /// grid with its image shift, or `None` beyond a wall.
    #[inline(always)]
    pub fn neighbour(&self, axis: usize, c: i32, m: u32) -> Option<(u32, i32)> {
        let walled = self.walls_of(axis).is_some();
        if c < 0 {
            if walled {
                None
            } else {
                Some((m - 1, -1))
            }
        } else if c as u32 >= m {
            if walled {
                None
            } else {
                Some((0, 1))
            }
        } else {
            Some((c as u32, 0))
        }
    }

    /// Feeds every bit of the surroundings and their state to a state hash.
    pub fn hash(&self, h: &mut crate::hash::StateHasher) {
        for p in [self.walls.x, self.walls.y] {
            match p {
                None => h.u64(0),
                Some(p) => {
                    h.u64(1);
                    for wall in [p.lower, p.upper] {
                        h.u64(wall.code() as u64);
                        for &v in wall.parameters().values() {
                            h.f64(v);
                        }
                    }
                }
            }
        }
        h.f64(self.gravity[0]);
        h.f64(self.gravity[1]);
        match self.thermostat {
            None => h.u64(0),
            Some(t) => {
                h.u64(1);
                h.f64(t.rate);
                h.f64(t.strength);
            }
        }
        let (seed, word) = self.random.position();
        for c in seed.chunks_exact(8) {
            h.u64(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
        }
        h.u64(word as u64);
        h.u64((word >> 64) as u64);
        h.f64(self.next_kick);
        for x in self.impulse.iter().flatten() {
            h.f64(*x);
        }
        h.f64(self.injected);
        for x in self.heat.iter().flatten() {
            h.f64(*x);
        }
        if let Some(le) = self.shear {
            h.f64(le.rate);
            h.f64(le.offset0);
            h.u64(le.window as u64);
        }
        for x in self.stress {
            h.f64(x);
        }
        for x in self.traction.iter().flatten().flatten() {
            h.f64(*x);
        }
    }

    /// The same surroundings with every wall hard and elastic and no thermostat: the
    /// elastic thermalisation before time zero.
    pub fn elastic(&self) -> Surroundings {
        let hard = |p: &Option<WallPair>| p.map(|_| WallPair::hard(1.0));
        let mut s = self.clone();
        s.walls = Walls {
            x: hard(&self.walls.x),
            y: hard(&self.walls.y),
        };
        s.thermostat = None;
        s.shear = None;
        s
    }
}
