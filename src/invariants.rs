//! The state check: one O(N) test of every invariant the event loop relies on, run
//! wherever a state enters the engine (a scene's build, a restore from memory or a
//! stream, and so the checkpoints inside a trace). What it refuses names the
//! invariant and the disks, in the host's numbering.
//!
//! The invariants: every value finite; the masses, sizes, box and the world's drives
//! within the scales of `scales.rs`, and every speed, spin and the total energy too;
//! each disk's clock not after the present and its pending prediction not before
//! it, a prediction with a partner exactly when it has a time, the thermostat's
//! next kick not in the past; each disk inside its cell's extent widened by the skin
//! (at its own time and at the present, so all along its path in between) and clear
//! of the walls; no two disks overlapping at the present, and (for a state that
//! carries predictions) no two neighbours meeting before either's next predicted
//! event. Pairs are found with the engine's own cell lists, each pair once.

use crate::engine::{Engine, NONE};
use crate::error::SceneError;
use crate::grid::{rounding_margin, unpack_cell};
use crate::real::Real;
use crate::scales::{disk_speeds_ok, Extent};
use crate::species::Species;
use crate::world::{Surroundings, World};

/// Relative slack under which two disks closer than contact count as touching
/// (rounding), not as overlapping.
pub(crate) const OVERLAP_TOLERANCE: f64 = 1e-12;

/// Relative slack (of the radius) under which a centre closer to a wall than its
/// radius counts as touching it: a contact time under a field is a root of a
/// parabola, and the centre there can sit some 1e-11 radii beyond the plane.
pub(crate) const WALL_TOLERANCE: f64 = 1e-9;

impl<S: Species, R: Real, W: World> Engine<S, R, W> {
    /// What the state's scales are measured against.
    pub(crate) fn extent(&self) -> Extent {
        let s = &self.species;
        let disks = (0..self.n()).map(|i| (s.mass(i), s.diameter(i)));
        Extent::of(self.grid.lx.max(self.grid.ly), self.n(), disks)
    }

    /// Every invariant of the state (see the module's header), or the first one
    /// broken. O(N): one pass over the disks and one over their cells. `predicted`:
    /// the disks carry predictions to check (a restored state; a fresh one is
    /// predicted after the check).
    pub(crate) fn check_state(&self, predicted: bool) -> Result<(), SceneError> {
        self.check_disks()?;
        let eps = R::EPSILON.max(f64::EPSILON);
        self.check_pairs(16.0 * eps * self.grid.lx.max(self.grid.ly), predicted)
    }

    /// The invariants of each disk on its own (all but the overlaps), and the total
    /// energy.
    pub(crate) fn check_disks(&self) -> Result<(), SceneError> {
        let x = self.extent();
        let g = &self.grid;
        let no_walls = crate::world::Walls::default();
        let w = self.world.get();
        crate::scales::check_drives(
            &x,
            &crate::scales::Drives {
                kt: None,
                walls: w.map_or(&no_walls, |w| &w.walls),
                gravity: w.map_or([0.0; 2], |w| w.gravity),
                box_size: [g.lx, g.ly],
                thermostat: w.and_then(|w| w.thermostat.as_ref()),
                shear_rate: w.and_then(|w| w.shear).map_or(0.0, |le| le.rate),
                q: self.rough.map(|r| r.q),
            },
        )?;
        if let Some(w) = w {
            w.check_strokes(g, self.species.max_diameter())?;
        }
        let (lx, ly) = (g.lx, g.ly);
        let now = self.now;
        // A system event (the thermostat's next kick) is never due before the
        // present either.
        if let Some(w) = w {
            if !(w.next_kick >= now.to_f64()) {
                return Err(SceneError::BrokenInvariant {
                    disk: 0,
                    invariant: "the thermostat's next kick is due before the present",
                    value: w.next_kick,
                });
            }
        }
        let broken = |slot: usize, invariant: &'static str, value: f64| {
            Err(SceneError::BrokenInvariant {
                disk: self.ids[slot] as usize,
                invariant,
                value,
            })
        };
        // Rounding of a coordinate the size of the box, in the state's precision and
        // in the f64 the checks compute in.
        let eps = R::EPSILON.max(f64::EPSILON);
        let cell_slack = 0.5 * rounding_margin(lx, ly, self.species.max_diameter());
        let world = self.world.get();
        let mut energy = 0.0;
        for (i, d) in self.disks.iter().enumerate() {
            let (t, pred) = (d.t.to_f64(), d.pred.time.to_f64());
            let (vx, vy) = (d.vx.to_f64(), d.vy.to_f64());
            for (what, v) in [("position", d.x.to_f64()), ("position", d.y.to_f64())]
                .into_iter()
                .chain([("velocity", vx), ("velocity", vy), ("clock", t)])
            {
                if !v.is_finite() {
                    return Err(SceneError::InvalidDisk {
                        disk: self.ids[i] as usize,
                        what,
                        value: v,
                    });
                }
            }
            if d.t > now {
                return broken(i, "its clock is after the present", t);
            }
            // A pending prediction never lies before the present (it would have fired).
            if pred.is_nan() || d.pred.time < now {
                return broken(
                    i,
                    "its next collision is predicted before the present",
                    pred,
                );
            }
            let p = d.pred.partner;
            if p != NONE && ((p >> 4) as usize >= self.n() || (p & 15) > 8) {
                return broken(i, "its predicted partner does not exist", p as f64);
            }
            // A prediction without a partner is "none" (it would fire as a crossing).
            if (p == NONE) != (pred == f64::INFINITY) {
                return broken(i, "its prediction has a time but no partner", pred);
            }
            let v2 = vx * vx + vy * vy;
            let rim = match self.spin.get(i) {
                Some(w) => {
                    let w = w.to_f64();
                    if !w.is_finite() {
                        return Err(SceneError::InvalidDisk {
                            disk: self.ids[i] as usize,
                            what: "angular velocity",
                            value: w,
                        });
                    }
                    w * 0.5 * self.species.diameter(i)
                }
                None => 0.0,
            };
            if !disk_speeds_ok(&x, v2, rim) {
                return broken(
                    i,
                    "its speed or its rim's speed times the box side is beyond 1e100",
                    libm::sqrt(v2).max(libm::fabs(rim)),
                );
            }
            let m = self.species.mass(i);
            energy += m * v2;
            if let Some(r) = &self.rough {
                let w = self.spin[i].to_f64();
                energy += r.inertia(m, self.species.diameter(i)) * w * w;
            }
            // Inside its cell's widened extent and clear of the walls, all along its
            // path from its own time to the present.
            let (cx, cy) = unpack_cell(self.cell[i]);
            let half = 0.5 * self.species.diameter(i);
            for (px, py) in path_points(d, now - d.t, world).into_iter().flatten() {
                if !g.within_widened(cx, cy, px, py, cell_slack) {
                    return broken(i, "it lies outside its cell", px);
                }
                if let Some(w) = world {
                    for (axis, c, l) in [(0, px, lx), (1, py, ly)] {
                        let tol = WALL_TOLERANCE * half + 16.0 * eps * l;
                        if w.walls_of(axis).is_some() && !(c >= half - tol && c <= l - half + tol) {
                            return Err(SceneError::BeyondWall {
                                disk: self.ids[i] as usize,
                                axis: ["x", "y"][axis],
                                coordinate: c,
                                radius: half,
                            });
                        }
                    }
                }
            }
            // Clear of a moving wall where it is at the disk's own time.
            if let Some(w) = world.filter(|w| w.moving_walls()) {
                let t = self.absolute(d.t);
                for (axis, c, l) in [(0, d.x.to_f64(), lx), (1, d.y.to_f64(), ly)] {
                    let Some(p) = w.walls_of(axis) else { continue };
                    let tol = WALL_TOLERANCE * half + 16.0 * eps * l;
                    let s = |wall: crate::Wall| wall.stroke().map_or(0.0, |s| s.offset(t));
                    if !(c >= half + s(p.lower) - tol && c <= l - half - s(p.upper) + tol) {
                        return Err(SceneError::BeyondWall {
                            disk: self.ids[i] as usize,
                            axis: ["x", "y"][axis],
                            coordinate: c,
                            radius: half,
                        });
                    }
                }
            }
        }
        if !(0.5 * energy <= crate::scales::SCALE_LIMIT) {
            return Err(SceneError::BrokenInvariant {
                disk: 0,
                invariant: "the total energy of the disks is beyond 1e100",
                value: 0.5 * energy,
            });
        }
        Ok(())
    }

    /// No two disks overlap at the present by more than `slack` (the rounding of a
    /// coordinate) and a relative [`OVERLAP_TOLERANCE`], nor (`predicted`) before
    /// either's next predicted event: each pair once, from the
    /// disk whose cell comes first in a half stencil (the same cell, then right,
    /// upper left, up and upper right, with their periodic images; across a sliding
    /// boundary the four cells it faces). Of several overlaps, the first found is
    /// named.
    fn check_pairs(&self, slack: f64, predicted: bool) -> Result<(), SceneError> {
        const HALF: [(i32, i32); 5] = [(0, 0), (1, 0), (-1, 1), (0, 1), (1, 1)];
        let g = &self.grid;
        let world = self.world.get();
        let shear = world.and_then(|w| w.shear);
        let now = self.now;
        let at = |j: usize| {
            let (x, y, vx, vy) = self.state_at(&self.disks[j], now);
            (x.to_f64(), y.to_f64(), vx.to_f64(), vy.to_f64())
        };
        // The widest a relative displacement can grow while both disks keep their
        // present cells' neighbourhood.
        let reach_time = 2.0 * g.wx.min(g.wy);
        let neighbour = |axis: usize, c: i32| -> Option<(u32, i32)> {
            match world {
                Some(w) => w.neighbour(axis, c, [g.mx, g.my][axis]),
                None if axis == 0 => Some(g.wrap_x(c)),
                None => Some(g.wrap_y(c)),
            }
        };
        for i in 0..self.n() {
            let (cx, cy) = unpack_cell(self.cell[i]);
            let (xi, yi, vxi, vyi) = at(i);
            let test = |nx: u32, ny: u32, sx: i32, sy: i32, own: bool| {
                let (mut ox, mut ou) = (sx as f64 * g.lx, 0.0);
                if sy != 0 {
                    if let Some(le) = shear {
                        // The image across the sliding boundary: offset and faster by ±u.
                        ox += sy as f64 * le.offset(now).to_f64();
                        ou = sy as f64 * le.u;
                    }
                }
                let oy = sy as f64 * g.ly;
                let mut j = self.head[g.index(nx, ny)];
                while j != NONE {
                    let ju = j as usize;
                    // In its own cell a pair is met twice: kept from the lower slot.
                    if !own || ju > i {
                        let (xj, yj, vxj, vyj) = at(ju);
                        let (dx, dy) = (xi - (xj + ox), yi - (yj + oy));
                        let d2 = dx * dx + dy * dy;
                        let c2: f64 = self.species.contact2(i, ju);
                        // The exact bound only for pairs within contact (few).
                        let bound = || {
                            let c = libm::sqrt(c2);
                            (c, c * (1.0 - 0.5 * OVERLAP_TOLERANCE) - slack)
                        };
                        let (c, reach) = if d2 < c2 { bound() } else { (0.0, 0.0) };
                        if reach > 0.0 && d2 < reach * reach {
                            let (a, b) = (self.ids[i] as usize, self.ids[ju] as usize);
                            return Err(SceneError::Overlap {
                                first: a.min(b),
                                second: a.max(b),
                                distance: libm::sqrt(d2),
                                contact: c,
                            });
                        }
                        // Nor may they meet before either's next predicted event: a
                        // prediction is the earliest over the disk's block when made,
                        // and every change since was rescanned by the disk it changed.
                        // Both move under the same field, so their relative motion is
                        // straight; its closest approach is checked up to that event
                        // (and while both stay in their blocks).
                        let (ux, uy) = (vxi - (vxj + ou), vyi - vyj);
                        let u2 = ux * ux + uy * uy;
                        let du = dx * ux + dy * uy;
                        // Only approaching pairs whose line passes within contact.
                        if !(predicted && du < 0.0 && d2 - du * du / u2 < c2) {
                            j = self.disks[ju].next;
                            continue;
                        }
                        let (_, reach) = bound();
                        let next = (self.disks[i].pred.time.to_f64())
                            .min(self.disks[ju].pred.time.to_f64());
                        let until = (next - now.to_f64()).min(reach_time / libm::sqrt(u2));
                        let t = -du / u2;
                        if reach > 0.0 && until >= 0.0 {
                            let t = t.min(until);
                            let (ex, ey) = (dx + ux * t, dy + uy * t);
                            if ex * ex + ey * ey < reach * reach {
                                let (a, b) = (self.ids[i] as usize, self.ids[ju] as usize);
                                return Err(SceneError::MissedCollision {
                                    first: a.min(b),
                                    second: a.max(b),
                                    time: self.absolute(now + R::from_f64(t)),
                                });
                            }
                        }
                    }
                    j = self.disks[ju].next;
                }
                Ok(())
            };
            for (k, (dx, dy)) in HALF.into_iter().enumerate() {
                let Some((ny, sy)) = neighbour(1, cy as i32 + dy) else {
                    continue;
                };
                if sy != 0 {
                    if let Some(le) = shear {
                        // Across the sliding boundary: the four columns it faces, once
                        // (from the upward row of the stencil's first entry there).
                        if dx == -1 {
                            for (nx, sx) in le.facing(cx, sy, g.mx) {
                                test(nx, ny, sx, sy, false)?;
                            }
                        }
                        continue;
                    }
                }
                let Some((nx, sx)) = neighbour(0, cx as i32 + dx) else {
                    continue;
                };
                test(nx, ny, sx, sy, k == 0)?;
            }
        }
        Ok(())
    }
}

/// Points of a disk's path from its own time to the present (`dt` later) whose
/// hull bounds it: both ends, and under a field each axis's apex in between.
fn path_points<R: Real>(
    d: &crate::engine::Disk<R>,
    dt: R,
    w: Option<&Surroundings>,
) -> [Option<(f64, f64)>; 4] {
    let a = match w {
        Some(w) => w.gravity,
        None => [0.0; 2],
    };
    let at = |t: R| {
        let (x, _) = crate::world::Flight::new(d.x, d.vx, R::from_f64(a[0])).at(t);
        let (y, _) = crate::world::Flight::new(d.y, d.vy, R::from_f64(a[1])).at(t);
        (x.to_f64(), y.to_f64())
    };
    // A disk at the present (every disk of a fresh start) has one point.
    let end = (dt != R::ZERO).then(|| at(dt));
    let mut out = [Some((d.x.to_f64(), d.y.to_f64())), end, None, None];
    for (k, (v, acc)) in [(d.vx, a[0]), (d.vy, a[1])].into_iter().enumerate() {
        if acc != 0.0 {
            let apex = -v.to_f64() / acc;
            if apex > 0.0 && apex < dt.to_f64() {
                out[2 + k] = Some(at(R::from_f64(apex)));
            }
        }
    }
    out
}
