//! The event loop: lazy disk states, one prediction per disk, a cell list and the
//! calendar, processed in exact time order. Generic over the species `S` (mono- or
//! polydisperse), the scalar `R` of the state (f64, f32 or double-double) and the
//! world `W` (the periodic box, or walls, a field, driving and shear: `world/`),
//! each combination compiled on its own. The periodic box's paths are the ones under
//! `W::PLAIN`; a general world's additions sit behind `!W::PLAIN` (and `W::FIELD` for
//! parabolic flights) in `event_key`/`motion` (wall contacts), `test_pair` and
//! `collide` (images across a sliding boundary), `scan_all` and `cross_general` (cells
//! beyond walls and across the sliding boundary), `hit_wall`, `kick` and
//! `shear_window` (the new events), and `rebase` (the offset and the kick time). The
//! map of what a new boundary, field or event kind implements is in `world/mod.rs`.
//!
//! Invariants (each one is what makes a rule below safe):
//! - A disk's stored state (x, v) is valid at its own time `t`, the time of its last
//!   event; its position at time T is x + v (T − t). A disk is moved only when it
//!   takes part in an event (Lubachevsky 1991).
//! - Every change of a disk's velocity or cell is followed by a new prediction for
//!   that disk, made from its stored state; so its crossing direction can always be
//!   recomputed from the stored state, bit for bit.
//! - A prediction stores its partner's collision stamp. A partner that has collided
//!   since makes the prediction stale; a stale prediction still fires no later than
//!   the disk's true next event (it was the minimum over all candidates), and then
//!   the disk is predicted afresh.
//! - A disk stays within its cell's extent widened by the grid's skin (up to half
//!   the grid's rounding margin): it crosses into the neighbour only at skin beyond
//!   the extent. So disks in non-adjacent cells are more than a diameter apart, and
//!   every possible partner lies in the 3×3 block. The local clock is rebased before
//!   rounding event times could move a disk past that bound (`clock_limit`).
//! - For every pair that will touch next, at least one of the two holds an event no
//!   later than that contact: whoever changed velocity rescans all 3×3 cells,
//!   whoever entered new cells scans those and keeps its still-valid collision.
//! - The pair that has just collided recedes and cannot meet again in free flight, so
//!   it is excluded from the two re-predictions that follow the collision: rounding
//!   can never make it collide again at zero time.

mod clock;
mod world_events;

use crate::calendar::Calendar;
use crate::grid::{pack_cell, unpack_cell, Grid, THROUGH_X};
use crate::law::{Law, Restitution, Speed};
use crate::math::two_sum;
use crate::pages::OutOfMemory;
use crate::predict::collision_time;
use crate::real::Real;
use crate::rough::Rough;
use crate::slots::permute_in_place;
use crate::species::Species;
use crate::world::{self, Motion, Periodic, World};
use alloc::vec;
use alloc::vec::Vec;

pub(crate) const NONE: u32 = u32::MAX;
/// The most disks a scene may hold: disk indices share a u32 with a 4-bit
/// periodic-image code.
pub const MAX_DISKS: usize = (1 << 28) - 2;

/// Everything the event loop reads of a disk, in one 64-byte cache line: the lazy
/// state (position and velocity valid at time `t`), its prediction, its collision
/// stamp and its cell-list link. A neighbour scan touches one line per neighbour.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct Disk<R: Real> {
    pub x: R,
    pub y: R,
    pub vx: R,
    pub vy: R,
    pub t: R,
    pub pred: Prediction<R>,
    /// Stamp, bumped by each collision of the disk and each wrap around the box:
    /// predictions made against this disk remember it, and are stale once it changed.
    pub stamp: u32,
    /// Next disk in the same cell, or `NONE`.
    pub next: u32,
    /// Aligns the record: one cache line for f64, its natural 40 bytes for f32.
    pub _align: [R::Align; 0],
}

impl<R: Real> Disk<R> {
    pub fn at_rest(x: R, y: R, vx: R, vy: R) -> Disk<R> {
        Disk {
            x,
            y,
            vx,
            vy,
            t: R::ZERO,
            pred: Prediction::NONE,
            stamp: 0,
            next: NONE,
            _align: [],
        }
    }
}

/// A disk's earliest predicted collision (its crossing is recomputed when needed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Prediction<R> {
    /// Local time of the collision, +∞ for none.
    pub time: R,
    /// `(partner << 4) | image`, or `NONE`.
    pub partner: u32,
    /// The partner's collision stamp when this prediction was made.
    pub stamp: u32,
}

impl<R: Real> Prediction<R> {
    pub const NONE: Prediction<R> = Prediction {
        time: R::INFINITY,
        partner: NONE,
        stamp: 0,
    };
}

/// Packs a partner index with the periodic image (sx, sy ∈ {−1, 0, 1}) it is seen at:
/// the partner's position as seen is its stored position + (sx·Lx, sy·Ly).
#[inline(always)]
pub(crate) fn pack_partner(j: u32, sx: i32, sy: i32) -> u32 {
    (j << 4) | ((sx + 1) + 3 * (sy + 1)) as u32
}
#[inline(always)]
pub(crate) fn unpack_partner(p: u32) -> (usize, i32, i32) {
    let img = (p & 15) as i32;
    ((p >> 4) as usize, img % 3 - 1, img / 3 - 1)
}

/// What one processed event was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Event {
    /// Disks `a` and `b` collided.
    Collision {
        /// The disk whose prediction fired.
        a: usize,
        /// Its partner.
        b: usize,
    },
    /// A disk moved into a neighbouring cell.
    CellCrossing {
        /// The disk.
        disk: usize,
    },
    /// A disk's predicted event was not one: its collision was stale (its partner
    /// had collided since), or the search for its contact with a moving wall
    /// stopped short of one. It was predicted afresh.
    Invalidated {
        /// The disk.
        disk: usize,
    },
    /// A disk touched a wall.
    Wall {
        /// The disk.
        disk: usize,
    },
    /// The thermostat kicked a disk.
    Kick {
        /// The disk.
        disk: usize,
    },
    /// The Lees–Edwards offset moved by a cell width: the two rows along the
    /// sliding boundary were predicted afresh.
    ShearWindow,
}

/// Event counts since the simulation was created (or since thermalisation ended).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Collisions processed.
    pub collisions: u64,
    /// Cell crossings processed.
    pub crossings: u64,
    /// Stale predictions popped and renewed.
    pub invalidated: u64,
    /// Clock rebases done.
    pub rebases: u64,
    /// Wall contacts processed.
    pub walls: u64,
    /// Thermostat kicks processed.
    pub kicks: u64,
    /// Lees–Edwards window events processed.
    pub shear_windows: u64,
}

/// Diagnostics of a detected inelastic collapse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollapseInfo {
    /// Absolute time of the collision that triggered the detection.
    pub time: f64,
    /// The two disks of that collision.
    pub disks: (usize, usize),
    /// Consecutive collisions of the burst's disk whose intervals were below the
    /// stall threshold.
    pub burst: u32,
    /// The stall threshold in time units at detection.
    pub stall_dt: f64,
}

/// Why an advance call stopped. A run that ignores it may miss a collapse or an
/// exhausted budget, hence `#[must_use]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
#[must_use = "an advance call can end early (collapse, budget, no collisions): check the outcome"]
pub enum Outcome {
    /// The requested time or number of collisions was reached.
    Reached,
    /// Inelastic collapse: the collision rate diverged. The state is consistent and
    /// may be continued (usually into another collapse report) or inspected.
    Collapse(CollapseInfo),
    /// The call's event budget ran out first.
    BudgetExhausted,
    /// No further collision can happen (e.g. N = 1, or all disks at rest, or no
    /// collision among the last `events` events).
    NoCollisions {
        /// Events processed in this call without a collision.
        events: u64,
    },
    /// Time stopped progressing without collisions in a way a clock rebase could
    /// not cure (a disk so fast that cell crossings fall below time resolution).
    Stalled,
    /// The room a clock rebase needs (about 4 bytes a disk and a cell, for a
    /// moment) could not be allocated. Nothing changed: the state is consistent,
    /// and continuing when memory is free gives the same trajectory.
    OutOfMemory,
}

/// What an advance call aims at.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Until {
    /// Every event up to (and including) this absolute time.
    Time(f64),
    /// This many more collisions.
    Collisions(u64),
    /// Exactly one event.
    OneEvent,
}

/// Collapse detector settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CollapseRule {
    /// A collision interval is a stall when below `rel` × the gas's mean collision interval.
    pub rel: f64,
    /// Consecutive stalls of one disk that make a collapse.
    pub limit: u16,
}

#[derive(Clone, Debug)]
pub(crate) struct Engine<S: Species, R: Real, W: World = Periodic> {
    pub species: S,
    /// Boundaries, field and driving (nothing for the periodic box).
    pub world: W,
    pub law: Law,
    pub grid: Grid,
    pub disks: Vec<Disk<R>>,
    /// Consecutive stalled collisions of each disk (collapse detector).
    pub burst: Vec<u16>,
    /// Local time of each disk's last collision; allocated only when the TC model is on.
    pub last_collision: Vec<R>,
    /// Rough disks' tangential law (`None`: smooth, and `spin` is empty).
    pub rough: Option<Rough>,
    /// Each rough disk's angular velocity ω (kept apart from the 64-byte records, which
    /// a neighbour scan reads: predictions never need it). Empty for smooth disks.
    pub spin: Vec<R>,
    /// Packed cell of each disk.
    pub cell: Vec<u32>,
    /// The host's number of the disk in each slot.
    pub ids: Vec<u32>,
    /// Intrusive cell lists: `head[cell]` → first disk, `Disk::next` → following disk.
    pub head: Vec<u32>,
    pub calendar: Calendar<R>,
    /// Local time of the last processed event (the clock's present).
    pub now: R,
    /// Local time at which the state is observed (≥ `now`).
    pub obs: R,
    /// The same, absolute: exactly the host's target after `advance_to`.
    pub obs_abs: f64,
    /// Absolute time of local zero, as a double-double.
    pub base: (f64, f64),
    pub events_since_rebase: u64,
    pub rebase_every: u64,
    /// The local time past which the next rebase comes early (see `clock_limit`).
    pub rebase_before: R,
    pub counters: Counters,
    /// Σ r_ij · Δp_i over all collisions since time zero (the collision virial).
    pub virial: f64,
    pub collapse: CollapseRule,
    /// Mean time between two collisions of one disk, measured over the last rebase window.
    pub t_scale: f64,
    /// Collision count at the last rebase.
    pub window_start: u64,
    /// Cell crossings at one identical time (zero-progress guard).
    pub same_time_events: u64,
    /// Where the disk records were when their arrays were last put on huge pages
    /// (`pages.rs`): a clone or a restored engine has moved, and advises again.
    pub advised: usize,
}

/// The engine's state minus everything derivable (cell lists, calendar).
pub(crate) struct Parts<S, R: Real, W = Periodic> {
    pub species: S,
    pub world: W,
    pub law: Law,
    pub grid: Grid,
    /// Disks; with `fresh`, their predictions are computed here.
    pub disks: Vec<Disk<R>>,
    pub fresh: bool,
    pub burst: Vec<u16>,
    pub last_collision: Vec<R>,
    pub rough: Option<Rough>,
    pub spin: Vec<R>,
    pub cell: Option<Vec<u32>>,
    pub ids: Vec<u32>,
    pub now: R,
    pub obs: R,
    pub obs_abs: f64,
    pub base: (f64, f64),
    pub events_since_rebase: u64,
    /// The clock limit of the last rebase; `None` for a fresh scene (computed here).
    pub rebase_before: Option<R>,
    pub counters: Counters,
    pub virial: f64,
    pub collapse: CollapseRule,
    pub t_scale: f64,
    pub window_start: u64,
    pub same_time_events: u64,
}

impl<S: Species, R: Real, W: World> Engine<S, R, W> {
    /// Assembles an engine. Without stored predictions and cells (a fresh scene), all
    /// disks must be at time `now`; they are placed in cells and predicted. Its
    /// arrays (cells, heads, calendar) are allocated fallibly.
    pub fn assemble(p: Parts<S, R, W>) -> Result<Engine<S, R, W>, OutOfMemory> {
        Self::assemble_checked(p, |_| Ok::<(), OutOfMemory>(()))
    }

    /// [`assemble`](Self::assemble), with `check` run on the linked cell lists before
    /// any prediction: a state it refuses costs no scan (an overlapping heap of disks
    /// in one cell would cost O(N²)).
    pub fn assemble_checked<E: From<OutOfMemory>>(
        p: Parts<S, R, W>,
        check: impl FnOnce(&Self) -> Result<(), E>,
    ) -> Result<Engine<S, R, W>, E> {
        let n = p.disks.len();
        let fresh = p.fresh;
        let grid = p.grid;
        // A general world's system events (the thermostat's kicks) take slot N.
        let slots = n + !W::PLAIN as usize;
        let cell = match p.cell {
            Some(c) => c,
            None => crate::pages::huge_collect(
                n,
                p.disks
                    .iter()
                    .map(|d| pack_cell(grid.column(d.x), grid.row(d.y))),
            )?,
        };
        let mut e = Engine {
            species: p.species,
            world: p.world,
            law: p.law,
            head: crate::pages::huge_filled(grid.cells(), NONE)?,
            grid,
            disks: p.disks,
            burst: p.burst,
            last_collision: p.last_collision,
            rough: p.rough,
            spin: p.spin,
            cell,
            ids: p.ids,
            calendar: Calendar::new(slots)?,
            now: p.now,
            obs: p.obs,
            obs_abs: p.obs_abs,
            base: p.base,
            events_since_rebase: p.events_since_rebase,
            rebase_every: (8 * n as u64).max(8192),
            rebase_before: p.rebase_before.unwrap_or(R::INFINITY),
            counters: p.counters,
            virial: p.virial,
            collapse: p.collapse,
            t_scale: p.t_scale,
            window_start: p.window_start,
            same_time_events: p.same_time_events,
            advised: 0,
        };
        // Cell lists in index order; list order never affects results (ties are
        // broken by index), so a restored engine continues bit-identically.
        for i in (0..n).rev() {
            e.link(i);
        }
        check(&e)?;
        // A disk's key needs only its own state and prediction: one pass makes both.
        for i in 0..n {
            if fresh {
                e.disks[i].pred = e.scan_all(i, NONE);
            }
            let k = e.event_key(i);
            e.calendar.set_key_only(i, k);
        }
        if p.rebase_before.is_none() {
            e.rebase_before = e.clock_limit();
        }
        e.key_system_slot();
        let origin = e.now.to_f64();
        e.calendar.rebuild(origin);
        Ok(e)
    }

    pub fn n(&self) -> usize {
        self.disks.len()
    }

    // ---- cell lists -------------------------------------------------------------

    fn link(&mut self, i: usize) {
        let (cx, cy) = unpack_cell(self.cell[i]);
        let c = self.grid.index(cx, cy);
        self.disks[i].next = self.head[c];
        self.head[c] = i as u32;
    }

    // Inlined by hand, as `cross`.
    #[inline(always)]
    fn unlink(&mut self, i: usize) {
        let (cx, cy) = unpack_cell(self.cell[i]);
        let c = self.grid.index(cx, cy);
        let me = i as u32;
        if self.head[c] == me {
            self.head[c] = self.disks[i].next;
            return;
        }
        let mut k = self.head[c];
        while k != NONE {
            let nk = self.disks[k as usize].next;
            if nk == me {
                self.disks[k as usize].next = self.disks[i].next;
                return;
            }
            k = nk;
        }
        debug_assert!(false, "disk {i} missing from its cell list");
    }

    // ---- prediction ---------------------------------------------------------------

    #[inline(always)]
    fn move_to(&mut self, i: usize, t: R) {
        let a = self.acceleration();
        let d = &mut self.disks[i];
        let dt = t - d.t;
        if W::FIELD {
            world::advance(&mut d.x, &mut d.vx, a.0, dt);
            world::advance(&mut d.y, &mut d.vy, a.1, dt);
        } else {
            d.x += d.vx * dt;
            d.y += d.vy * dt;
        }
        d.t = t;
    }

    /// The field's acceleration in the state's arithmetic ((0, 0) without a field).
    #[inline(always)]
    fn acceleration(&self) -> (R, R) {
        match self.world.get() {
            Some(w) if W::FIELD => (R::from_f64(w.gravity[0]), R::from_f64(w.gravity[1])),
            _ => (R::ZERO, R::ZERO),
        }
    }

    /// Disk i's position and velocity at time `t` (no change to it).
    #[inline(always)]
    pub(crate) fn state_at(&self, d: &Disk<R>, t: R) -> (R, R, R, R) {
        let dt = t - d.t;
        if W::FIELD {
            let a = self.acceleration();
            let (x, vx) = world::Flight::new(d.x, d.vx, a.0).at(dt);
            let (y, vy) = world::Flight::new(d.y, d.vy, a.1).at(dt);
            (x, y, vx, vy)
        } else {
            (d.x + d.vx * dt, d.y + d.vy * dt, d.vx, d.vy)
        }
    }

    /// Time from the disk's own time `t` until it leaves its cell (its extent widened
    /// by the skin), and whether it leaves through a vertical (x) boundary. Ties go
    /// to x. Written as selects, not branches: the signs of the velocity are a coin
    /// toss for the branch predictor.
    #[inline(always)]
    fn crossing(&self, i: usize) -> (R, bool) {
        let d = &self.disks[i];
        let (cx, cy) = unpack_cell(self.cell[i]);
        let g = &self.grid;
        let tx = world::straight_exit(d.x, d.vx, g.lo_x(cx), g.hi_x(cx), R::from_f64(g.skin_x));
        let ty = world::straight_exit(d.y, d.vy, g.lo_y(cy), g.hi_y(cy), R::from_f64(g.skin_y));
        let through_x = tx <= ty;
        (if through_x { tx } else { ty }, through_x)
    }

    /// The calendar key of disk i: its collision, or its crossing if earlier. Records
    /// the crossing's direction in the cell word, for when the crossing fires.
    #[inline(always)]
    fn event_key(&mut self, i: usize) -> R {
        if !W::PLAIN && !self.moves_as_periodic(self.cell[i]) {
            let (dt, _) = self.motion(i);
            let cross = self.disks[i].t + dt;
            let coll = self.disks[i].pred.time;
            return if coll <= cross { coll } else { cross };
        }
        let (dt, through_x) = self.crossing(i);
        self.cell[i] = (self.cell[i] & !THROUGH_X) | (through_x as u32 * THROUGH_X);
        let cross = self.disks[i].t + dt;
        let coll = self.disks[i].pred.time;
        if coll <= cross {
            coll
        } else {
            cross
        }
    }

    /// Whether a disk filed in `cell` moves as in the periodic box: straight, and not
    /// in a cell at a walled end of an axis (where it may touch a wall). Its crossing
    /// is then keyed and fired by the periodic box's code (`crossing`, `THROUGH_X`).
    #[inline(always)]
    fn moves_as_periodic(&self, cell: u32) -> bool {
        !W::FIELD && !self.by_a_wall(cell)
    }

    /// Tests disk i (state `me`) against disk j seen at image shift (sx, sy), and
    /// keeps the earlier collision in `best` (ties to the lower partner code, so the
    /// result never depends on the order in which candidates are tested).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn test_pair<const SHIFTED: bool>(
        &self,
        me: &Disk<R>,
        i: usize,
        j: u32,
        sx: i32,
        sy: i32,
        exclude: u32,
        best: &mut Prediction<R>,
    ) {
        let t = me.t;
        let o = &self.disks[j as usize];
        let (mut xj, mut yj, mut vxj, vyj) = if W::FIELD {
            self.state_at(o, t)
        } else {
            let dtj = t - o.t;
            (o.x + o.vx * dtj, o.y + o.vy * dtj, o.vx, o.vy)
        };
        if SHIFTED {
            xj += R::from_f64(sx as f64 * self.grid.lx);
            yj += R::from_f64(sy as f64 * self.grid.ly);
            if !W::PLAIN && sy != 0 {
                if let Some(le) = self.world.get().and_then(|w| w.shear) {
                    // The image across the sliding boundary: offset and faster by ±u.
                    let s = R::from_f64(sy as f64);
                    xj += s * le.offset(t);
                    vxj += s * R::from_f64(le.u);
                }
            }
        }
        let dt = collision_time(
            me.x - xj,
            me.y - yj,
            me.vx - vxj,
            me.vy - vyj,
            self.species.contact2(i, j as usize),
        );
        if dt < R::INFINITY {
            let tc = t + dt;
            let code = pack_partner(j, sx, sy);
            if (tc < best.time || (tc == best.time && code < best.partner)) && code != exclude {
                *best = Prediction {
                    time: tc,
                    partner: code,
                    stamp: o.stamp,
                };
            }
        }
    }

    /// Scans one cell (seen at image shift sx, sy) for disk i's earliest collision.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan_cell<const SHIFTED: bool>(
        &self,
        me: &Disk<R>,
        i: usize,
        c: usize,
        sx: i32,
        sy: i32,
        exclude: u32,
        best: &mut Prediction<R>,
    ) {
        self.scan_list::<SHIFTED>(me, i, self.head[c], sx, sy, exclude, best);
    }

    /// Tests disk i against disk j and the disks after it in its cell's list.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan_list<const SHIFTED: bool>(
        &self,
        me: &Disk<R>,
        i: usize,
        mut j: u32,
        sx: i32,
        sy: i32,
        exclude: u32,
        best: &mut Prediction<R>,
    ) {
        while j != NONE {
            self.test_pair::<SHIFTED>(me, i, j, sx, sy, exclude, best);
            j = self.disks[j as usize].next;
        }
    }

    /// Scans interior cells (no periodic images) for disk i's earliest collision, as
    /// one loop over their disks rather than a loop per cell: most cells hold no
    /// disk or one, and whether a cell is empty is a coin toss for the branch
    /// predictor. The cells' first disks are collected without a branch; a tested
    /// disk's successor in its cell (rare) joins the queue as it is met.
    #[inline(always)]
    fn scan_block<const K: usize>(
        &self,
        me: &Disk<R>,
        i: usize,
        cells: [usize; K],
        exclude: u32,
        best: &mut Prediction<R>,
    ) {
        const CAP: usize = 16;
        let mut queue = [NONE; CAP];
        let mut n = 0;
        for c in cells {
            let j = self.head[c];
            queue[n] = j;
            n += (j != NONE) as usize;
        }
        let mut k = 0;
        while k < n {
            let j = queue[k];
            self.test_pair::<false>(me, i, j, 0, 0, exclude, best);
            let next = self.disks[j as usize].next;
            if next != NONE {
                if n < CAP {
                    queue[n] = next;
                    n += 1;
                } else {
                    // A crowded block (small disks of a mixture): the rest of this
                    // cell's list directly.
                    self.scan_list::<false>(me, i, next, 0, 0, exclude, best);
                }
            }
            k += 1;
        }
    }

    /// Disk i's earliest collision over its 3×3 block of cells, from its stored state.
    fn scan_all(&self, i: usize, exclude: u32) -> Prediction<R> {
        let me = self.disks[i];
        let (cx, cy) = unpack_cell(self.cell[i]);
        let mut best = Prediction::NONE;
        let g = &self.grid;
        if g.is_interior(cx, cy) {
            // Interior cell: no periodic images, plain index arithmetic.
            let mx = g.mx as usize;
            let centre = g.index(cx, cy);
            let (a, b) = (centre - mx, centre + mx);
            let block = [
                a - 1,
                a,
                a + 1,
                centre - 1,
                centre,
                centre + 1,
                b - 1,
                b,
                b + 1,
            ];
            self.scan_block(&me, i, block, exclude, &mut best);
            return best;
        }
        if let Some(w) = self.world.get() {
            for oy in -1..=1 {
                let Some((ny, sy)) = w.neighbour(1, cy as i32 + oy, g.my) else {
                    continue;
                };
                if sy != 0 {
                    if let Some(le) = w.shear {
                        // Across the sliding boundary: the four columns it faces.
                        for (nx, sx) in le.facing(cx, sy, g.mx) {
                            self.scan_cell::<true>(
                                &me,
                                i,
                                g.index(nx, ny),
                                sx,
                                sy,
                                exclude,
                                &mut best,
                            );
                        }
                        continue;
                    }
                }
                for ox in -1..=1 {
                    if let Some((nx, sx)) = w.neighbour(0, cx as i32 + ox, g.mx) {
                        self.scan_cell::<true>(&me, i, g.index(nx, ny), sx, sy, exclude, &mut best);
                    }
                }
            }
            return best;
        }
        for oy in -1..=1 {
            let (ny, sy) = self.grid.wrap_y(cy as i32 + oy);
            for ox in -1..=1 {
                let (nx, sx) = self.grid.wrap_x(cx as i32 + ox);
                self.scan_cell::<true>(&me, i, self.grid.index(nx, ny), sx, sy, exclude, &mut best);
            }
        }
        best
    }

    /// Full prediction for disk i (stored at the current time), then reschedule.
    /// `POPPED`: i is the disk whose event is being processed (the calendar's first).
    fn predict<const POPPED: bool>(&mut self, i: usize, exclude: u32) {
        self.disks[i].pred = self.scan_all(i, exclude);
        let k = self.event_key(i);
        if POPPED {
            self.calendar.reschedule_first(i, k);
        } else {
            self.calendar.schedule(i, k);
        }
    }

    // ---- events -------------------------------------------------------------------

    /// A collision of disk i with its predicted partner `code` at time t.
    /// `SPECIAL` (the TC model, a velocity-dependent law or rough disks: see
    /// `advance`) selects a compile-time copy of the event loop; the other copy's
    /// collision is the smooth constant-law collision exactly.
    fn collide<const SPECIAL: bool>(&mut self, i: usize, code: u32, t: R) -> Option<CollapseInfo> {
        let (j, sx, sy) = unpack_partner(code);
        let dti = t - self.disks[i].t;
        let dtj = t - self.disks[j].t;
        self.move_to(i, t);
        self.move_to(j, t);
        let (a, b) = (self.disks[i], self.disks[j]);
        let (mut bx, mut bvx) = (b.x + R::from_f64(sx as f64 * self.grid.lx), b.vx);
        if !W::PLAIN && sy != 0 {
            if let Some(le) = self.world.get().and_then(|w| w.shear) {
                let s = R::from_f64(sy as f64);
                bx += s * le.offset(t);
                bvx += s * R::from_f64(le.u);
            }
        }
        let dx = a.x - bx;
        let dy = a.y - (b.y + R::from_f64(sy as f64 * self.grid.ly));
        let gx = a.vx - bvx;
        let gy = a.vy - b.vy;
        let rg = dx * gx + dy * gy;
        let mut alpha = R::from_f64(self.law.alpha);
        // Made elastic by the TC rule (then smooth too, for rough disks: it conserves
        // energy).
        let mut elastic = false;
        if SPECIAL {
            if self.law.tc > 0.0 {
                let tc = R::from_f64(self.law.tc);
                elastic = t - self.last_collision[i] < tc || t - self.last_collision[j] < tc;
                self.last_collision[i] = t;
                self.last_collision[j] = t;
            }
            if elastic {
                alpha = R::from_f64(1.0);
            } else if self.law.speed == Speed::Dependent && rg < R::ZERO {
                alpha = alpha_at_impact(self.law.restitution, dx, dy, rg);
            }
        }
        // A pair found receding at contact (a grazing touch, by rounding) exchanges nothing.
        if rg < R::ZERO {
            let r2 = dx * dx + dy * dy;
            let f = alpha * (rg / r2);
            let (fi, fj) = if S::EQUAL_MASSES {
                (f, f)
            } else {
                let (wi, wj) = self.species.weights(i, j);
                (f * R::from_f64(wi), f * R::from_f64(wj))
            };
            // Collision virial: r_ij · Δp_i = −m_i f_i r², accumulated for the pressure.
            self.virial -= (R::from_f64(self.species.mass(i)) * fi * r2).to_f64();
            if let Some(w) = self.world.get_mut() {
                // And its tensor r_ij ⊗ Δp_i (xx, xy, yy), for the shear stress.
                let mf = R::from_f64(self.species.mass(i)) * fi;
                w.stress[0] -= (mf * dx * dx).to_f64();
                w.stress[1] -= (mf * dx * dy).to_f64();
                w.stress[2] -= (mf * dy * dy).to_f64();
            }
            let di = &mut self.disks[i];
            di.vx -= fi * dx;
            di.vy -= fi * dy;
            let dj = &mut self.disks[j];
            dj.vx += fj * dx;
            dj.vy += fj * dy;
            if SPECIAL && !elastic {
                if let Some(rough) = self.rough {
                    self.tangential(i, j, rough, [dx, dy], [gx, gy], r2);
                }
            }
        }
        self.disks[i].stamp = self.disks[i].stamp.wrapping_add(1);
        self.disks[j].stamp = self.disks[j].stamp.wrapping_add(1);
        self.counters.collisions += 1;

        let collapse = self.detect_collapse(i, j, dti, dtj, t);

        self.predict::<true>(i, code);
        self.predict::<false>(j, pack_partner(i as u32, -sx, -sy));
        collapse
    }

    /// The tangential impulse of a rough collision (`rough`'s module comment has the
    /// law): `d` = r_i − r_j at contact, `g` = v_i − v_j before the collision (its
    /// tangential part is untouched by the normal impulse), `r2` = |d|².
    #[inline(never)]
    fn tangential(&mut self, i: usize, j: usize, rough: Rough, d: [R; 2], g: [R; 2], r2: R) {
        let r = r2.sqrt();
        let (tx, ty) = (-d[1] / r, d[0] / r);
        let (mi, mj) = (self.species.mass(i), self.species.mass(j));
        let (ri, rj) = (
            R::from_f64(0.5 * self.species.diameter(i)),
            R::from_f64(0.5 * self.species.diameter(j)),
        );
        let gt = g[0] * tx + g[1] * ty - (ri * self.spin[i] + rj * self.spin[j]);
        let jt = R::from_f64(-rough.k * mi * mj / (mi + mj)) * gt;
        let (ai, aj) = (jt / R::from_f64(mi), jt / R::from_f64(mj));
        let di = &mut self.disks[i];
        di.vx += ai * tx;
        di.vy += ai * ty;
        let dj = &mut self.disks[j];
        dj.vx -= aj * tx;
        dj.vy -= aj * ty;
        let q = R::from_f64(rough.q);
        self.spin[i] -= ai / (q * ri);
        self.spin[j] -= aj / (q * rj);
        if let Some(w) = self.world.get_mut() {
            // r_ij ⊗ Δp_i of the tangential impulse (xx, xy = r_x Δp_y, yy).
            w.stress[0] += (d[0] * jt * tx).to_f64();
            w.stress[1] += (d[0] * jt * ty).to_f64();
            w.stress[2] += (d[1] * jt * ty).to_f64();
        }
    }

    /// Counts consecutive collisions of each disk that came faster than the stall
    /// threshold; a disk with `limit` of them in a row is collapsing.
    #[inline(always)]
    fn detect_collapse(
        &mut self,
        i: usize,
        j: usize,
        dti: R,
        dtj: R,
        t: R,
    ) -> Option<CollapseInfo> {
        let stall = self.collapse.rel * self.t_scale;
        let mut hit = 0u16;
        for (d, dt) in [(i, dti), (j, dtj)] {
            let b = &mut self.burst[d];
            if dt.to_f64() <= stall {
                *b = b.saturating_add(1);
                hit = hit.max(*b);
            } else {
                *b = 0;
            }
        }
        if hit >= self.collapse.limit {
            self.burst[i] = 0;
            self.burst[j] = 0;
            Some(CollapseInfo {
                time: self.absolute(t),
                disks: (i.min(j), i.max(j)),
                burst: hit as u32,
                stall_dt: stall,
            })
        } else {
            None
        }
    }

    /// Predicts every disk afresh from its stored state and rebuilds the calendar
    /// (when the surroundings change under a running engine, at the start of a
    /// sheared scene).
    pub fn predict_all(&mut self) {
        for i in 0..self.n() {
            self.disks[i].pred = self.scan_all(i, NONE);
            let k = self.event_key(i);
            self.calendar.set_key_only(i, k);
        }
        self.key_system_slot();
        let origin = self.now.to_f64();
        self.calendar.rebuild(origin);
    }

    /// After disk i (the calendar's first) crossed into interior cell (cx, cy), along
    /// x if `through_x`, in direction `dir`: scans only the three cells that just
    /// became adjacent, keeps the stored collision if still earlier (even if stale:
    /// checking would cost a cache miss on the partner, and a stale prediction still
    /// fires no later than the disk's true next event), and reschedules.
    #[inline(always)]
    fn scan_new_strip(&mut self, i: usize, cx: u32, cy: u32, through_x: bool, dir: i32) {
        let me = self.disks[i];
        let mut best = me.pred;
        let g = &self.grid;
        let mx = g.mx as isize;
        let centre = g.index(cx, cy) as isize;
        let (first, step) = if through_x {
            (centre + dir as isize, mx)
        } else {
            (centre + dir as isize * mx, 1)
        };
        let block = [first - step, first, first + step].map(|c| c as usize);
        self.scan_block(&me, i, block, NONE, &mut best);
        self.disks[i].pred = best;
        let k = self.event_key(i);
        self.calendar.reschedule_first(i, k);
    }

    // Inlined by hand: with two copies of the event loop (`advance`) this has two
    // callers and LLVM stops inlining it, which costs more than the copies save.
    #[inline(always)]
    fn cross(&mut self, i: usize, t: R) {
        let through_x = self.cell[i] & THROUGH_X != 0;
        self.move_to(i, t);
        self.unlink(i);
        let (cx, cy) = unpack_cell(self.cell[i]);
        let d = self.disks[i];
        let (dir, wrapped) = if through_x {
            let dir: i32 = if d.vx > R::ZERO { 1 } else { -1 };
            let (nx, sx) = self.grid.wrap_x(cx as i32 + dir);
            self.cell[i] = pack_cell(nx, cy);
            self.disks[i].x -= R::from_f64(sx as f64 * self.grid.lx);
            (dir, sx != 0)
        } else {
            let dir: i32 = if d.vy > R::ZERO { 1 } else { -1 };
            let (ny, sy) = self.grid.wrap_y(cy as i32 + dir);
            self.cell[i] = pack_cell(cx, ny);
            self.disks[i].y -= R::from_f64(sy as f64 * self.grid.ly);
            (dir, sy != 0)
        };
        self.link(i);
        self.counters.crossings += 1;

        if wrapped {
            // Wrapping shifts the disk's stored coordinates by a box length, so every
            // prediction made against it names the wrong periodic image now: bump its
            // stamp to make them stale (as a collision would), and predict afresh.
            self.disks[i].stamp = self.disks[i].stamp.wrapping_add(1);
            self.predict::<true>(i, NONE);
            return;
        }
        // Only the three cells that just became adjacent are new. The stored collision
        // is kept even if it has gone stale (checking would cost a cache miss on the
        // partner): it still fires no later than the disk's true next event, and is
        // renewed then.
        let me = self.disks[i];
        let mut best = me.pred;
        let (cx, cy) = unpack_cell(self.cell[i]);
        let g = &self.grid;
        if g.is_interior(cx, cy) {
            // Interior cell: the new cells have no periodic images.
            self.scan_new_strip(i, cx, cy, through_x, dir);
            return;
        }
        for o in -1..=1 {
            let (nx, sx, ny, sy) = if through_x {
                let (nx, sx) = self.grid.wrap_x(cx as i32 + dir);
                let (ny, sy) = self.grid.wrap_y(cy as i32 + o);
                (nx, sx, ny, sy)
            } else {
                let (nx, sx) = self.grid.wrap_x(cx as i32 + o);
                let (ny, sy) = self.grid.wrap_y(cy as i32 + dir);
                (nx, sx, ny, sy)
            };
            self.scan_cell::<true>(&me, i, self.grid.index(nx, ny), sx, sy, NONE, &mut best);
        }
        self.disks[i].pred = best;
        let k = self.event_key(i);
        self.calendar.reschedule_first(i, k);
    }

    /// Asks the memory system for what the coming events will read first while this
    /// one is processed: the record, cell word and calendar entry of the disk three
    /// events ahead; and, when the records outgrow the cache (`far`), those of the
    /// partner of the disk two ahead (whose record the previous hint brought in) and
    /// the next link of the calendar's walk through its next bucket. Hints only:
    /// they change no value. Measured (alternating runs against the binary without
    /// each): one hint per line three ahead, 13 % faster at N = 9·10⁴ than hinting
    /// each of the next four disks every event; the walk and the partner hints
    /// together, +6.5 % at N = 9·10⁴ (median of 10 paired runs, 8 of them faster) and
    /// +25 % at N = 10⁶ (6 of 6 paired runs), nothing measurable at N = 10⁴, where
    /// they are off.
    #[inline(always)]
    fn prefetch_upcoming(&self, far: bool, blocks: bool) {
        // Each upcoming disk once, three events ahead: enough time for its line to
        // arrive, and one hint per event.
        let k = self.calendar.upcoming(3) as usize;
        if let Some(d) = self.disks.get(k) {
            prefetch(d);
        }
        if let Some(c) = self.cell.get(k) {
            prefetch(c);
        }
        self.calendar.prefetch_entry(k);
        if !far {
            return;
        }
        self.calendar.walk_ahead();
        // The 3×3 blocks the coming events scan, in two stages: the head words of
        // the block of the disk two ahead (its cell word arrived with its record),
        // then, one event later, the first disk of each cell of the block of the
        // disk one ahead (its head words have arrived by then).
        let k2 = self.calendar.upcoming(2) as usize;
        if blocks {
            if let Some(&c) = self.cell.get(k2) {
                self.prefetch_block(c, false);
            }
            if let Some(&c) = self.cell.get(self.calendar.upcoming(1) as usize) {
                self.prefetch_block(c, true);
            }
        }
        // The partner of the event two ahead, if a collision: its record arrived
        // with the hint one event ago.
        if let Some(d) = self.disks.get(k2) {
            if d.pred.partner != NONE && d.pred.time <= self.calendar.key(k2) {
                let j = (d.pred.partner >> 4) as usize;
                if let Some(o) = self.disks.get(j) {
                    prefetch(o);
                }
                if let Some(c) = self.cell.get(j) {
                    prefetch(c);
                }
                self.calendar.prefetch_entry(j);
            }
        }
    }

    /// Hints the 3×3 block around the packed cell `c`: its rows' head words, or with
    /// `disks` the record of each cell's first disk (read from the head words, which
    /// an earlier call brought in). Neighbours wrap as in a periodic box; next to a
    /// wall the wrapped cells are merely useless hints.
    #[inline(always)]
    fn prefetch_block(&self, c: u32, disks: bool) {
        let (cx, cy) = unpack_cell(c & !THROUGH_X);
        let (mx, my) = (self.grid.mx, self.grid.my);
        if cx >= mx || cy >= my {
            return;
        }
        let left = if cx == 0 { mx - 1 } else { cx - 1 };
        let right = if cx + 1 == mx { 0 } else { cx + 1 };
        let below = if cy == 0 { my - 1 } else { cy - 1 };
        let above = if cy + 1 == my { 0 } else { cy + 1 };
        for y in [below, cy, above] {
            if disks {
                for x in [left, cx, right] {
                    let h = self.head[self.grid.index(x, y)];
                    if let Some(d) = self.disks.get(h as usize) {
                        prefetch(d);
                    }
                }
            } else {
                // A row's three words share a line but at its ends (the wrap).
                prefetch(&self.head[self.grid.index(cx, y)]);
                if left > cx || right < cx {
                    prefetch(&self.head[self.grid.index(left, y)]);
                    prefetch(&self.head[self.grid.index(right, y)]);
                }
            }
        }
    }

    /// Processes the earliest event.
    fn process<const SPECIAL: bool>(&mut self, i: usize, t: R) -> (Event, Option<CollapseInfo>) {
        let progressed = t != self.now;
        if progressed {
            self.same_time_events = 0;
        }
        self.now = t;
        self.events_since_rebase += 1;
        if !W::PLAIN && i == self.n() {
            let (_, window) = self
                .world
                .get()
                .expect("a general world")
                .next_system(self.grid.wx);
            let ev = if window {
                self.shear_window(t)
            } else {
                self.kick(t)
            };
            return (ev, None);
        }
        let p = self.disks[i].pred;
        if p.partner != NONE && p.time == t {
            let (j, _, _) = unpack_partner(p.partner);
            if self.disks[j].stamp != p.stamp {
                self.move_to(i, t);
                self.predict::<true>(i, NONE);
                self.counters.invalidated += 1;
                return (Event::Invalidated { disk: i }, None);
            }
            let c = self.collide::<SPECIAL>(i, p.partner, t);
            return (Event::Collision { a: i, b: j }, c);
        }
        if !W::PLAIN {
            if self.moves_as_periodic(self.cell[i]) {
                // Keyed as in the periodic box: the crossing's axis is in the cell word.
                let through_x = self.cell[i] & THROUGH_X != 0;
                let d = &self.disks[i];
                let (axis, up) = if through_x {
                    (0, d.vx > R::ZERO)
                } else {
                    (1, d.vy > R::ZERO)
                };
                if !progressed {
                    self.same_time_events += 1;
                }
                self.cross_general(i, t, axis, up);
                return (Event::CellCrossing { disk: i }, None);
            }
            // The motion that was keyed, recomputed from the unchanged stored state.
            match self.motion(i).1 {
                Motion::Wall { axis, upper } => return self.hit_wall(i, t, axis, upper),
                Motion::Near { .. } => {
                    // No contact up to here: the search resumes from the disk's state
                    // now (its flight, and so its collision prediction, unchanged).
                    if !progressed {
                        self.same_time_events += 1;
                    }
                    self.move_to(i, t);
                    let k = self.event_key(i);
                    self.calendar.reschedule_first(i, k);
                    self.counters.invalidated += 1;
                    return (Event::Invalidated { disk: i }, None);
                }
                Motion::Cross { axis, up } => {
                    if !progressed {
                        self.same_time_events += 1;
                    }
                    self.cross_general(i, t, axis, up);
                    return (Event::CellCrossing { disk: i }, None);
                }
            }
        }
        // Only crossings count towards the zero-progress guard: collisions and the
        // renewals they cause at one instant are the collapse detector's business.
        if !progressed {
            self.same_time_events += 1;
        }
        self.cross(i, t);
        (Event::CellCrossing { disk: i }, None)
    }

    // ---- the clock ----------------------------------------------------------------

    /// Makes the present (the last event) the observation time.
    #[inline]
    fn observe_present(&mut self) {
        self.obs = self.now;
        self.obs_abs = self.absolute(self.now);
    }

    /// Renumbers the disks' slots in cell order (row-major), stable in the old order,
    /// so that neighbours are neighbours in memory too: a 3×3 scan then reads a few
    /// nearby cache lines instead of scattered ones. Slots are internal; the host's
    /// disk numbers (`ids`) never change. Runs only inside a rebase, so it is part of
    /// the deterministic event sequence.
    fn sort_by_cell(&mut self, scratch: SortScratch) {
        let n = self.n();
        let cells = self.grid.cells();
        let SortScratch {
            mut start,
            mut slot_of,
            mut done,
        } = scratch;
        // Slices of known length, so that the passes below index without checks.
        let (start, slot_of) = (&mut start[..cells + 1], &mut slot_of[..n]);
        // The linear cell index, recomputed in each pass rather than stored: a
        // rebase's transient memory is `slot_of` and the counts (4 bytes a disk and
        // a cell) and a bitset.
        let grid = &self.grid;
        let lin = |c: u32| {
            let (cx, cy) = unpack_cell(c);
            grid.index(cx, cy)
        };
        for &c in &self.cell {
            start[lin(c) + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        for (k, &c) in self.cell.iter().enumerate() {
            let l = lin(c);
            slot_of[k] = start[l];
            start[l] += 1;
        }
        for d in self.disks.iter_mut() {
            if d.pred.partner != NONE {
                let (j, sx, sy) = unpack_partner(d.pred.partner);
                d.pred.partner = pack_partner(slot_of[j], sx, sy);
            }
        }
        let done = &mut done[..n.div_ceil(64)];
        let slot_of = &slot_of[..];
        permute_in_place(&mut self.disks, slot_of, done);
        permute_in_place(&mut self.burst, slot_of, done);
        permute_in_place(&mut self.last_collision, slot_of, done);
        permute_in_place(&mut self.spin, slot_of, done);
        permute_in_place(&mut self.cell, slot_of, done);
        permute_in_place(&mut self.ids, slot_of, done);
        self.species.permute(slot_of, done);
        for h in self.head.iter_mut() {
            *h = NONE;
        }
        for i in (0..n).rev() {
            self.link(i);
        }
    }

    /// Puts the big arrays the event loop reads at random on huge pages (advice
    /// only: contents and bits unchanged).
    #[cold]
    fn advise_pages(&mut self) {
        crate::pages::advise_huge(&self.disks);
        self.calendar.advise_pages();
        crate::pages::advise_huge(&self.head);
        crate::pages::advise_huge(&self.cell);
        crate::pages::advise_huge(&self.burst);
        crate::pages::advise_huge(&self.last_collision);
        crate::pages::advise_huge(&self.spin);
        self.advised = self.disks.as_ptr() as usize;
    }

    /// Runs events until the goal, a collapse, or the budget. Returns the outcome and
    /// the last event processed.
    pub fn advance(&mut self, until: Until, budget: u64) -> (Outcome, Option<Event>) {
        if self.advised != self.disks.as_ptr() as usize {
            self.advise_pages();
        }
        // Two compiled copies of the event loop: a constant law without the TC model
        // runs one whose `collide` has neither the TC rule nor the impact speed in
        // it; the TC model and the velocity-dependent laws run the other
        // (instruction counts of both in docs/performance.md).
        let (outcome, last) = if self.law.special || self.rough.is_some() {
            self.run::<true>(until, budget)
        } else {
            self.run::<false>(until, budget)
        };
        (outcome, last.map(|ev| self.host_event(ev)))
    }

    /// The event loop proper; events and diagnostics in slots.
    fn run<const SPECIAL: bool>(&mut self, until: Until, budget: u64) -> (Outcome, Option<Event>) {
        let n = self.n() as u64;
        let target_collisions = match until {
            Until::Collisions(k) => self.counters.collisions.saturating_add(k),
            _ => u64::MAX,
        };
        let quiet_limit = 1_000_000u64.max(1000 * n);
        let stall_limit = 16 * n + 1024;
        // Whether the records outgrow a 2 MB cache, so that the further hints pay.
        let far = self.n() * core::mem::size_of::<Disk<R>>() > FAR_BYTES;
        let blocks = self.n() * core::mem::size_of::<Disk<R>>() > BLOCK_BYTES;
        let mut events = 0u64;
        let mut since_collision = 0u64;
        let mut last = None;
        loop {
            if let Until::Collisions(_) = until {
                if self.counters.collisions >= target_collisions {
                    self.observe_present();
                    return (Outcome::Reached, last);
                }
            }
            if events >= budget {
                self.observe_present();
                return (Outcome::BudgetExhausted, last);
            }
            // A rebase that cannot get its room changes nothing: report it.
            if (self.events_since_rebase >= self.rebase_every || self.now > self.rebase_before)
                && self.rebase().is_err()
            {
                self.observe_present();
                return (Outcome::OutOfMemory, last);
            }
            let next = self.calendar.first();
            let (i, t) = match next {
                Some(i) => (i, self.calendar.key(i)),
                None => (0, R::INFINITY),
            };
            match until {
                Until::Time(abs) => {
                    let target = self.local(abs);
                    if !(t <= target) {
                        if target >= self.now {
                            self.obs = target;
                            self.obs_abs = abs;
                        } else {
                            self.observe_present();
                        }
                        return (Outcome::Reached, last);
                    }
                }
                _ => {
                    if t == R::INFINITY {
                        self.observe_present();
                        return (Outcome::NoCollisions { events }, last);
                    }
                }
            }
            self.prefetch_upcoming(far, blocks);
            let (ev, collapse) = self.process::<SPECIAL>(i, t);
            events += 1;
            last = Some(ev);
            if let Some(mut c) = collapse {
                c.disks = self.host_pair(c.disks.0, c.disks.1);
                self.observe_present();
                return (Outcome::Collapse(c), last);
            }
            // The zero-progress guard first, so that stepping event by event rebases
            // at the same events as a longer call does.
            if self.same_time_events > stall_limit {
                if self.now != R::ZERO {
                    if self.rebase().is_err() {
                        self.observe_present();
                        return (Outcome::OutOfMemory, last);
                    }
                    self.same_time_events = 0;
                } else {
                    self.observe_present();
                    return (Outcome::Stalled, last);
                }
            }
            if let Until::OneEvent = until {
                self.observe_present();
                return (Outcome::Reached, last);
            }
            if let Event::Collision { .. } = ev {
                since_collision = 0;
            } else {
                since_collision += 1;
                if since_collision > quiet_limit && target_collisions != u64::MAX {
                    self.observe_present();
                    return (
                        Outcome::NoCollisions {
                            events: since_collision,
                        },
                        last,
                    );
                }
            }
        }
    }

    // ---- observation (pure) -------------------------------------------------------

    /// An event in the host's disk numbers.
    fn host_event(&self, ev: Event) -> Event {
        match ev {
            Event::Collision { a, b } => Event::Collision {
                a: self.ids[a] as usize,
                b: self.ids[b] as usize,
            },
            Event::CellCrossing { disk } => Event::CellCrossing {
                disk: self.ids[disk] as usize,
            },
            Event::Invalidated { disk } => Event::Invalidated {
                disk: self.ids[disk] as usize,
            },
            Event::Wall { disk } => Event::Wall {
                disk: self.ids[disk] as usize,
            },
            Event::Kick { disk } => Event::Kick {
                disk: self.ids[disk] as usize,
            },
            Event::ShearWindow => Event::ShearWindow,
        }
    }

    fn host_pair(&self, a: usize, b: usize) -> (usize, usize) {
        let (a, b) = (self.ids[a] as usize, self.ids[b] as usize);
        (a.min(b), a.max(b))
    }

    /// Per-disk values in the host's order.
    pub fn try_in_host_order<T: Copy + Default>(
        &self,
        f: impl Fn(usize) -> T,
    ) -> Result<Vec<T>, OutOfMemory> {
        let mut out = crate::pages::huge_filled(self.n(), T::default())?;
        for (k, &id) in self.ids.iter().enumerate() {
            out[id as usize] = f(k);
        }
        Ok(out)
    }

    /// As [`try_in_host_order`](Self::try_in_host_order), aborting if memory runs out.
    pub fn in_host_order<T: Copy + Default>(&self, f: impl Fn(usize) -> T) -> Vec<T> {
        let mut out = vec![T::default(); self.n()];
        for (k, &id) in self.ids.iter().enumerate() {
            out[id as usize] = f(k);
        }
        out
    }

    /// Position of disk i at the observation time, wrapped into the box.
    pub fn position(&self, i: usize) -> (f64, f64) {
        let d = &self.disks[i];
        let (lx, ly) = (self.grid.lx, self.grid.ly);
        if let Some(w) = self.world.get() {
            // Wrapped along periodic axes only; between walls a centre stays inside.
            let (mut x, mut y, _, _) = self.state_at(d, self.obs);
            if let Some(le) = w.shear {
                // A disk in the skin beyond the sliding boundary is shown in the box,
                // in the frame of the image it is in (see `velocity`).
                let ky = self.sliding_image(y);
                if ky != 0 {
                    let k = R::from_f64(ky as f64);
                    y -= k * R::from_f64(ly);
                    x -= k * le.offset(self.obs);
                    let l = R::from_f64(lx);
                    while x >= l {
                        x -= l;
                    }
                    while x < R::ZERO {
                        x += l;
                    }
                }
            }
            let fold = |p: R, axis: usize, l: f64| {
                if w.walls_of(axis).is_some() {
                    p.to_f64()
                } else {
                    wrap(wrap(p, R::from_f64(l)).to_f64(), l)
                }
            };
            return (fold(x, 0, lx), fold(y, 1, ly));
        }
        let dt = self.obs - d.t;
        // Wrapped in the state's precision, then again in f64 (a no-op for f64
        // states; rounding a wider value can land on the box side).
        (
            wrap(wrap(d.x + d.vx * dt, R::from_f64(lx)).to_f64(), lx),
            wrap(wrap(d.y + d.vy * dt, R::from_f64(ly)).to_f64(), ly),
        )
    }

    /// Velocity of disk i at the observation time (its stored one without a field),
    /// in the frame of the box: a disk in the skin beyond a sliding boundary moves
    /// with its image's frame, ∓u.
    #[inline]
    pub fn velocity(&self, i: usize) -> (R, R) {
        let d = &self.disks[i];
        let (vx, vy) = if W::FIELD {
            let (_, _, vx, vy) = self.state_at(d, self.obs);
            (vx, vy)
        } else {
            (d.vx, d.vy)
        };
        if let Some(le) = self.world.get().and_then(|w| w.shear) {
            let (_, y, _, _) = self.state_at(d, self.obs);
            let ky = self.sliding_image(y);
            return (vx - R::from_f64(ky as f64 * le.u), vy);
        }
        (vx, vy)
    }

    /// Which box along y (−1 below, 0, +1 above) a coordinate lies in.
    #[inline]
    fn sliding_image(&self, y: R) -> i32 {
        if y < R::ZERO {
            -1
        } else if y >= R::from_f64(self.grid.ly) {
            1
        } else {
            0
        }
    }

    /// Potential energy Σ −m g·x at the observation time (0 without a field), with
    /// the origin at the box's corner (0, 0).
    pub fn potential_energy(&self) -> f64 {
        let Some(w) = self.world.get() else {
            return 0.0;
        };
        if !W::FIELD {
            return 0.0;
        }
        let mut sum = 0.0;
        for i in 0..self.n() {
            let (x, y) = self.position(i);
            sum -= self.species.mass(i) * (w.gravity[0] * x + w.gravity[1] * y);
        }
        sum
    }

    /// Bytes of heap memory held by the engine's own arrays.
    pub fn heap_bytes(&self) -> usize {
        use core::mem::size_of;
        let n = self.n();
        n * (size_of::<Disk<R>>() + 2 + 4 + 4)
            + self.last_collision.len() * size_of::<R>()
            + self.spin.len() * size_of::<R>()
            + self.species.heap_bytes()
            + self.head.len() * 4
            + self.calendar.bytes()
    }
}

/// Above this many bytes of disk records (a 2 MB L2 cache: N ≈ 3·10⁴ in f64), the
/// walk through the calendar's next bucket and the partner hints are worth their
/// instructions; below it everything is cached anyway.
const FAR_BYTES: usize = 2 << 20;

/// Above this many bytes of disk records (N ≈ 2.6·10⁵ in f64), the 3×3 blocks of the
/// coming events are hinted too: +7 to +25 % at N = 10⁶–10⁷ in paired runs, while at
/// 9·10⁴ their 16 % more instructions did not pay (docs/performance.md, "Large N").
const BLOCK_BYTES: usize = 16 << 20;

/// α = ½(1 + ε(v_n)) of a velocity-dependent law for an approaching pair at
/// contact (`rg` = r·g < 0, r = (dx, dy)): the impact speed v_n = |k·g| = −r·g/|r|,
/// computed in the state's precision and handed to the law as an f64. Out of line
/// and taking values only: only the second copy of the event loop calls it, and a
/// call that took the engine would make the loop reload the engine's fields.
#[inline(never)]
fn alpha_at_impact<R: Real>(law: Restitution, dx: R, dy: R, rg: R) -> R {
    let v_n = (R::ZERO - rg) / (dx * dx + dy * dy).sqrt();
    R::from_f64(0.5 * (1.0 + law.coefficient(v_n.to_f64())))
}

/// A cache hint for the line holding `r` (a no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch<T>(r: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: prefetching is a hint that never faults, and `r` is a valid reference.
    unsafe {
        core::arch::x86_64::_mm_prefetch(
            r as *const T as *const i8,
            core::arch::x86_64::_MM_HINT_T0,
        )
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = r;
}

/// Wraps a coordinate that is at most one box length outside [0, l) back into it.
#[inline]
pub(crate) fn wrap<R: Real>(p: R, l: R) -> R {
    let q = if p >= l {
        p - l
    } else if p < R::ZERO {
        p + l
    } else {
        p
    };
    if q >= R::ZERO && q < l {
        q
    } else {
        R::ZERO
    }
}

impl<S: Species, W: World> Engine<S, f64, W> {
    /// The same scene in another precision, started afresh at the present: positions
    /// and velocities rounded to R, cells and predictions recomputed. Used once, when
    /// a scene is built (the clock has just been restarted, so every disk is at the
    /// present, time zero).
    pub fn into_precision<R: Real>(mut self) -> Result<Engine<S, R, W>, OutOfMemory> {
        debug_assert!(self.now == 0.0 && self.disks.iter().all(|d| d.t == 0.0));
        let (lx, ly) = (R::from_f64(self.grid.lx), R::from_f64(self.grid.ly));
        let n = self.n();
        // Everything but the records and ids is made afresh: freed first, and the
        // records handed back as they are converted, so that the two engines never
        // coexist (at 10⁸ disks, f32 from f64 peaked at 163 bytes a disk).
        (self.head, self.cell, self.burst, self.last_collision) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        self.calendar = Calendar::new(0)?;
        let disks = crate::pages::map_releasing(core::mem::take(&mut self.disks), |d| {
            Disk::at_rest(
                wrap(R::from_f64(d.x), lx),
                wrap(R::from_f64(d.y), ly),
                R::from_f64(d.vx),
                R::from_f64(d.vy),
            )
        })?;
        Engine::assemble(Parts {
            species: self.species,
            world: self.world,
            law: self.law,
            grid: self.grid,
            disks,
            fresh: true,
            burst: crate::pages::huge_zeroed(n)?,
            last_collision: if self.law.tc > 0.0 {
                crate::pages::huge_filled(n, R::NEG_INFINITY)?
            } else {
                Vec::new()
            },
            rough: self.rough,
            spin: self.spin.iter().map(|&w| R::from_f64(w.to_f64())).collect(),
            cell: None,
            ids: self.ids,
            now: R::ZERO,
            obs: R::ZERO,
            obs_abs: self.obs_abs,
            base: self.base,
            events_since_rebase: 0,
            rebase_before: None,
            counters: self.counters,
            virial: self.virial,
            collapse: self.collapse,
            t_scale: self.t_scale,
            window_start: self.window_start,
            same_time_events: 0,
        })
    }
}

/// What re-sorting the disks by cell needs, allocated before a rebase changes
/// anything, so that an allocation failure leaves the state as it was.
pub(super) struct SortScratch {
    start: Vec<u32>,
    slot_of: Vec<u32>,
    done: Vec<u64>,
}

impl SortScratch {
    /// Zeroed room for `n` disks on a grid of `cells` cells.
    pub(super) fn new(n: usize, cells: usize) -> Result<SortScratch, OutOfMemory> {
        use crate::pages::try_zeroed;
        Ok(SortScratch {
            start: try_zeroed(cells + 1)?,
            slot_of: try_zeroed(n)?,
            done: try_zeroed(n.div_ceil(64))?,
        })
    }
}

#[cfg(test)]
impl<S: Species, R: Real, W: World> Engine<S, R, W> {
    /// The first disk found outside its cell's extent widened by the skin (plus half
    /// the rounding margin) at the present: the bound the 3×3 guarantee rests on.
    pub(crate) fn disk_outside_its_cell(&self) -> Option<usize> {
        let g = &self.grid;
        let slack = 0.5 * crate::grid::rounding_margin(g.lx, g.ly, self.species.max_diameter());
        (0..self.n()).find(|&i| {
            let d = &self.disks[i];
            let dt = self.now - d.t;
            let (x, y) = ((d.x + d.vx * dt).to_f64(), (d.y + d.vy * dt).to_f64());
            let (cx, cy) = unpack_cell(self.cell[i]);
            !g.within_widened(cx, cy, x, y, slack)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::{Body, Simulation};
    use crate::{Scene, State};
    use alloc::vec::Vec;

    /// A crowded mixture: 36 disks of σ = 1 on a coarse lattice, small disks of
    /// σ = 0.05 on a fine one around them (some 20 a cell), random velocities.
    fn crowded_mixture() -> Simulation {
        let l = 13.5;
        let mut r = crate::random::Random::new(3);
        let big: Vec<[f64; 2]> = (0..36)
            .map(|k| {
                [
                    (2 * (k % 6) + 1) as f64 * l / 12.0,
                    (2 * (k / 6) + 1) as f64 * l / 12.0,
                ]
            })
            .collect();
        let mut positions = big.clone();
        for a in 0..60 {
            for b in 0..60 {
                let p = [(a as f64 + 0.5) * l / 60.0, (b as f64 + 0.5) * l / 60.0];
                if big.iter().all(|c| (p[0] - c[0]).hypot(p[1] - c[1]) > 0.6) {
                    positions.push(p);
                }
            }
        }
        let diameters: Vec<f64> = (0..positions.len())
            .map(|k| if k < 36 { 1.0 } else { 0.05 })
            .collect();
        let masses = diameters.iter().map(|d| d * d).collect();
        let velocities = (0..positions.len())
            .map(|_| [r.uniform() - 0.5, r.uniform() - 0.5])
            .collect();
        let state = State {
            positions,
            velocities,
            diameters: Some(diameters),
            masses: Some(masses),
            diameter: 1.0,
            mass: 1.0,
        };
        Simulation::new(&Scene::given([l, l], state)).unwrap()
    }

    /// The queue scan of an interior block (the 3×3 block of a prediction, and the
    /// three cells a crossing newly faces) finds the same prediction, to the bit, as
    /// scanning the block's cells one by one, also when the block holds more disks
    /// than the queue and the scan takes its overflow path.
    #[test]
    fn queue_scans_match_the_per_cell_scan_in_crowded_blocks() {
        let mut sim = crowded_mixture();
        assert_eq!(sim.advance_collisions(3000), crate::Outcome::Reached);
        let Body::Poly(e) = &sim.body else {
            panic!("a mixture runs on the polydisperse engine")
        };
        let count = |c: usize| {
            let (mut k, mut j) = (0, e.head[c]);
            while j != NONE {
                k += 1;
                j = e.disks[j as usize].next;
            }
            k
        };
        let (mut overflows, mut found) = ([0; 2], 0);
        for i in 0..e.n() {
            let (cx, cy) = unpack_cell(e.cell[i]);
            let g = &e.grid;
            if !g.is_interior(cx, cy) {
                continue;
            }
            let me = e.disks[i];
            let (mx, c) = (g.mx as usize, g.index(cx, cy));
            let rows = [c - mx, c, c + mx];
            let block: [usize; 9] = core::array::from_fn(|k| rows[k / 3] + k % 3 - 1);
            let strips: [[usize; 3]; 4] = [
                rows.map(|r| r - 1),
                rows.map(|r| r + 1),
                [c - mx - 1, c - mx, c - mx + 1],
                [c + mx - 1, c + mx, c + mx + 1],
            ];
            let per_cell = |cells: &[usize]| {
                let mut best = Prediction::NONE;
                for &c in cells {
                    e.scan_cell::<false>(&me, i, c, 0, 0, NONE, &mut best);
                }
                best
            };
            let mut best = Prediction::NONE;
            e.scan_block(&me, i, block, NONE, &mut best);
            assert_eq!(best, per_cell(&block), "disk {i}, 3×3 block");
            found += (best.partner != NONE) as usize;
            overflows[0] += (block.iter().map(|&c| count(c)).sum::<usize>() > 16) as usize;
            for strip in strips {
                let mut best = Prediction::NONE;
                e.scan_block(&me, i, strip, NONE, &mut best);
                assert_eq!(best, per_cell(&strip), "disk {i}, strip {strip:?}");
                overflows[1] += (strip.iter().map(|&c| count(c)).sum::<usize>() > 16) as usize;
            }
        }
        // The overflow paths are taken, and the scans find collisions.
        assert!(overflows[0] > 1000 && overflows[1] > 1000, "{overflows:?}");
        assert!(found > 1000, "{found}");
    }

    /// An f64 record is one cache line; an f32 record packs into 40 bytes; a
    /// double-double record two lines.
    #[test]
    fn disk_records_have_their_intended_sizes() {
        use core::mem::{align_of, size_of};
        assert_eq!((size_of::<Disk<f64>>(), align_of::<Disk<f64>>()), (64, 64));
        assert_eq!(size_of::<Disk<f32>>(), 40);
        assert_eq!(size_of::<Disk<crate::real::Dd>>(), 128);
    }
}
