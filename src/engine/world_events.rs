//! The events of a general world other than pair collisions: a disk's motion to
//! its next wall contact or cell crossing (through the world's neighbours), the
//! wall contacts themselves (each kind's response is its own file's, under
//! `world/wall/`), the thermostat's kicks and the Lees–Edwards windows. The
//! periodic box never runs this code: every call sits behind `!W::PLAIN`.

use super::*;
use crate::world::{wall, Flight};

impl<S: Species, R: Real, W: World> Engine<S, R, W> {
    /// Whether a cell lies at a walled end of an axis.
    #[inline(always)]
    pub(super) fn by_a_wall(&self, cell: u32) -> bool {
        let Some(w) = self.world.get() else {
            return false;
        };
        let (cx, cy) = unpack_cell(cell);
        let g = &self.grid;
        (w.walls.x.is_some() && (cx == 0 || cx + 1 == g.mx))
            || (w.walls.y.is_some() && (cy == 0 || cy + 1 == g.my))
    }

    /// A general world's next event of disk i other than a collision, from its stored
    /// state: the time from the disk's own time and what it is. Along each axis the
    /// disk leaves its widened cell, or, in the first or last cell of a walled axis,
    /// touches the wall at distance σᵢ/2 instead. Ties go to x, then to the upper end.
    /// A moving wall's contact is searched for up to that time (`world/wall/vibrating.rs`),
    /// in an engine of its own ([`World::MOVING`]), so that scenes without one run the
    /// fixed walls' code as it was (a run-time branch here cost 3.6 % of a walled
    /// scene's instructions).
    #[inline(always)]
    pub(super) fn motion(&self, i: usize) -> (R, Motion) {
        if W::MOVING {
            self.motion_by_moving_walls(i)
        } else {
            self.fixed_motion(i)
        }
    }

    #[inline(never)]
    fn motion_by_moving_walls(&self, i: usize) -> (R, Motion) {
        let best = self.fixed_motion(i);
        self.moving_wall_contact(i, best)
    }

    /// [`motion`](Self::motion) with every wall at rest on its plane.
    #[inline(always)]
    fn fixed_motion(&self, i: usize) -> (R, Motion) {
        let w = self.world.get().expect("a general world");
        let d = &self.disks[i];
        let (cx, cy) = unpack_cell(self.cell[i]);
        let g = &self.grid;
        let a = self.acceleration();
        let half = R::from_f64(0.5 * self.species.diameter(i));
        let mut best = (R::INFINITY, Motion::Cross { axis: 0, up: true });
        for axis in 0..2 {
            let (flight, c, m, skin, lo, hi, l) = if axis == 0 {
                let f = Flight::new(d.x, d.vx, a.0);
                (
                    f,
                    cx,
                    g.mx,
                    g.skin_x,
                    g.lo_x::<R>(cx),
                    g.hi_x::<R>(cx),
                    g.lx,
                )
            } else {
                let f = Flight::new(d.y, d.vy, a.1);
                (
                    f,
                    cy,
                    g.my,
                    g.skin_y,
                    g.lo_y::<R>(cy),
                    g.hi_y::<R>(cy),
                    g.ly,
                )
            };
            let skin = R::from_f64(skin);
            let walled = w.walls_of(axis).is_some();
            // The upper plane: the wall contact in the last cell of a walled axis
            // (for a moving wall, its plane at rest: it is met there at the latest).
            let (hi_plane, hi_wall) = if walled && c + 1 == m {
                (R::from_f64(l) - half, true)
            } else {
                (hi + skin, false)
            };
            let (lo_plane, lo_wall) = if walled && c == 0 {
                (half, true)
            } else {
                (lo - skin, false)
            };
            let (t, up) = if W::FIELD {
                flight.exit(lo_plane, hi_plane)
            } else {
                let (p, v) = (flight.p, flight.v);
                (
                    world::straight_exit(p, v, lo_plane, hi_plane, R::ZERO),
                    v > R::ZERO,
                )
            };
            if t < best.0 {
                let wall = if up { hi_wall } else { lo_wall };
                let what = if wall {
                    Motion::Wall { axis, upper: up }
                } else {
                    Motion::Cross { axis, up }
                };
                best = (t, what);
            }
        }
        best
    }

    /// The earlier of `best` and disk i's first contact with a moving wall whose
    /// end cell it is in (or the point its search reached, [`Motion::Near`]).
    #[inline(always)]
    fn moving_wall_contact(&self, i: usize, mut best: (R, Motion)) -> (R, Motion) {
        let w = self.world.get().expect("a general world");
        let d = &self.disks[i];
        let (cx, cy) = unpack_cell(self.cell[i]);
        let g = &self.grid;
        let a = self.acceleration();
        let half = 0.5 * self.species.diameter(i);
        let t0 = self.absolute(d.t);
        for axis in 0..2 {
            let Some(pair) = w.walls_of(axis) else {
                continue;
            };
            let (p, v, acc, c, m, l) = if axis == 0 {
                (d.x, d.vx, a.0, cx, g.mx, g.lx)
            } else {
                (d.y, d.vy, a.1, cy, g.my, g.ly)
            };
            let (p, v, acc) = (p.to_f64(), v.to_f64(), acc.to_f64());
            for (upper, wall) in [(false, pair.lower), (true, pair.upper)] {
                let Some(stroke) = wall.stroke() else {
                    continue;
                };
                if (upper && c + 1 != m) || (!upper && c != 0) {
                    continue;
                }
                // Along the wall's inward normal, from its plane.
                let (q, u, an) = if upper {
                    ((l - half) - p, -v, -acc)
                } else {
                    (p - half, v, acc)
                };
                let tol = wall::CONTACT_TOLERANCE * (l + stroke.reach());
                let horizon = best.0.to_f64();
                let (s, what) = match wall::moving_contact(q, u, an, stroke, t0, horizon, tol) {
                    wall::Found::Contact(s) => (s, Motion::Wall { axis, upper }),
                    wall::Found::Continue(s) => (s, Motion::Near { axis, upper }),
                    wall::Found::None => continue,
                };
                let s = R::from_f64(s);
                if s <= best.0 {
                    best = (s, what);
                }
            }
        }
        best
    }

    /// A general world's cell crossing along `axis`: as [`cross`](Self::cross), with
    /// the direction from the recomputed motion (under a field the velocity's sign
    /// at the crossing says nothing about which side was reached), and the new cells
    /// found through the world's neighbours.
    pub(super) fn cross_general(&mut self, i: usize, t: R, axis: usize, up: bool) {
        self.move_to(i, t);
        self.unlink(i);
        let (cx, cy) = unpack_cell(self.cell[i]);
        let dir: i32 = if up { 1 } else { -1 };
        let w = self.world.get().expect("a general world");
        let (mx, my) = (self.grid.mx, self.grid.my);
        let wrapped = if axis == 0 {
            let (nx, sx) = w
                .neighbour(0, cx as i32 + dir, mx)
                .expect("a crossing never leads through a wall");
            self.cell[i] = pack_cell(nx, cy);
            self.disks[i].x -= R::from_f64(sx as f64 * self.grid.lx);
            sx != 0
        } else {
            let (ny, sy) = w
                .neighbour(1, cy as i32 + dir, my)
                .expect("a crossing never leads through a wall");
            self.cell[i] = pack_cell(cx, ny);
            self.disks[i].y -= R::from_f64(sy as f64 * self.grid.ly);
            if sy != 0 {
                if let Some(le) = w.shear {
                    // Through the sliding boundary: into the image's frame, where the
                    // disk lands at another column.
                    let s = R::from_f64(sy as f64);
                    let lx = R::from_f64(self.grid.lx);
                    let d = &mut self.disks[i];
                    d.x -= s * le.offset(t);
                    d.vx -= s * R::from_f64(le.u);
                    while d.x >= lx {
                        d.x -= lx;
                    }
                    while d.x < R::ZERO {
                        d.x += lx;
                    }
                    let nx = self.grid.column(d.x);
                    self.cell[i] = pack_cell(nx, ny);
                }
            }
            sy != 0
        };
        self.link(i);
        self.counters.crossings += 1;
        if wrapped {
            self.disks[i].stamp = self.disks[i].stamp.wrapping_add(1);
            self.predict::<true>(i, NONE);
            return;
        }
        let (nx, ny) = unpack_cell(self.cell[i]);
        if self.grid.is_interior(nx, ny) {
            // No image, wall or sliding boundary near: the three new cells as in the
            // periodic box.
            self.scan_new_strip(i, nx, ny, axis == 0, dir);
            return;
        }
        let sheared = self.world.get().is_some_and(|w| w.shear.is_some());
        if sheared && (ny == 0 || ny + 1 == my) {
            // Into or along a row by the sliding boundary: the cells faced across it
            // are not the three a periodic box adds; scan all.
            self.predict::<true>(i, NONE);
            return;
        }
        let me = self.disks[i];
        let mut best = me.pred;
        let (cx, cy) = unpack_cell(self.cell[i]);
        let w = self.world.get().expect("a general world");
        for o in -1..=1 {
            let (nx, ny) = if axis == 0 {
                (
                    w.neighbour(0, cx as i32 + dir, mx),
                    w.neighbour(1, cy as i32 + o, my),
                )
            } else {
                (
                    w.neighbour(0, cx as i32 + o, mx),
                    w.neighbour(1, cy as i32 + dir, my),
                )
            };
            if let (Some((nx, sx)), Some((ny, sy))) = (nx, ny) {
                self.scan_cell::<true>(&me, i, self.grid.index(nx, ny), sx, sy, NONE, &mut best);
            }
        }
        self.disks[i].pred = best;
        let k = self.event_key(i);
        self.calendar.reschedule_first(i, k);
    }

    /// Disk i touches a wall of `axis` (the upper one if `upper`) at time t, and the
    /// wall's kind responds (`world/wall/`: a hard wall reverses and scales the
    /// normal velocity, elastic under the TC rule when the disk collided less than
    /// t_c before; a thermal wall re-emits the disk; a moving wall reflects it in its
    /// own frame). The push on the wall, and the energy a thermal or moving wall
    /// gives, are accumulated.
    /// Hits of one disk faster than the stall threshold count towards a collapse,
    /// as collisions do: a disk bouncing to rest on an inelastic floor under
    /// gravity makes infinitely many contacts in a finite time.
    pub(super) fn hit_wall(
        &mut self,
        i: usize,
        t: R,
        axis: usize,
        upper: bool,
    ) -> (Event, Option<CollapseInfo>) {
        let dti = t - self.disks[i].t;
        self.move_to(i, t);
        let mass = self.species.mass(i);
        let tc = self.law.tc;
        let tc_elastic = tc > 0.0 && t - self.last_collision[i] < R::from_f64(tc);
        if tc > 0.0 {
            self.last_collision[i] = t;
        }
        let pair = *self
            .world
            .get()
            .and_then(|w| w.walls_of(axis))
            .expect("a wall on this axis");
        let wall = if upper { pair.upper } else { pair.lower };
        let wall_velocity = match wall.stroke() {
            Some(s) => s.velocity(self.absolute(t)),
            None => 0.0,
        };
        let w = self.world.get_mut().expect("a general world");
        let d = &mut self.disks[i];
        let (vn, vt) = if axis == 0 {
            (&mut d.vx, &mut d.vy)
        } else {
            (&mut d.vy, &mut d.vx)
        };
        // Velocities towards the wall are positive in `toward`.
        let sign = if upper {
            R::from_f64(1.0)
        } else {
            R::from_f64(-1.0)
        };
        let toward = *vn * sign;
        let before = (*vn * *vn + *vt * *vt).to_f64();
        let along = vt.to_f64();
        let out = wall.respond(
            wall::Incoming {
                toward: toward.to_f64(),
                along,
                mass,
                tc_elastic,
                wall_velocity,
            },
            &mut w.random,
        );
        *vn = R::from_f64(out.toward) * sign;
        *vt = R::from_f64(out.along);
        if wall.speed().is_some() {
            if let Some(traction) = w.traction.as_mut() {
                traction[axis][upper as usize] += mass * (along - vt.to_f64());
            }
        }
        let inelastic = out.inelastic;
        let after_toward = *vn * sign;
        w.impulse[axis][upper as usize] += mass * (toward - after_toward).to_f64();
        if out.works {
            let after = (*vn * *vn + *vt * *vt).to_f64();
            let given = 0.5 * mass * (after - before);
            w.injected += given;
            if wall.is_thermal() {
                w.heat[axis][upper as usize] += given;
            }
        }
        self.counters.walls += 1;
        d.stamp = d.stamp.wrapping_add(1);
        let collapse = if inelastic {
            self.detect_wall_collapse(i, dti, t)
        } else {
            None
        };
        self.predict::<true>(i, NONE);
        (Event::Wall { disk: i }, collapse)
    }

    /// The collapse detector for one disk's wall contacts (see `detect_collapse`).
    pub(super) fn detect_wall_collapse(&mut self, i: usize, dti: R, t: R) -> Option<CollapseInfo> {
        let stall = self.collapse.rel * self.t_scale;
        let b = &mut self.burst[i];
        if dti.to_f64() <= stall {
            *b = b.saturating_add(1);
        } else {
            *b = 0;
        }
        if *b >= self.collapse.limit {
            let burst = *b as u32;
            *b = 0;
            Some(CollapseInfo {
                time: self.absolute(t),
                disks: (i, i),
                burst,
                stall_dt: stall,
            })
        } else {
            None
        }
    }

    /// The thermostat's kick at time t (the calendar's slot N): one disk drawn
    /// uniformly gets a Gaussian velocity kick, and the next kick is drawn an
    /// exponential time later. Draws, in order: the disk, the kick, the interval.
    pub(super) fn kick(&mut self, t: R) -> Event {
        let n = self.n();
        let w = self.world.get_mut().expect("a general world");
        let th = w.thermostat.expect("kicks come from a thermostat");
        let k = w.random.below(n);
        let (gx, gy) = w.random.gaussian_pair();
        let wait = w.kick_interval(th, n);
        w.next_kick = t.to_f64() + wait;
        self.counters.kicks += 1;
        let next = R::from_f64(w.next_system(self.grid.wx).0);
        // The system slot is the calendar's front: rescheduled before anything else.
        self.calendar.reschedule_first(n, next);
        self.move_to(k, t);
        let mass = self.species.mass(k);
        let d = &mut self.disks[k];
        let before = (d.vx * d.vx + d.vy * d.vy).to_f64();
        d.vx += R::from_f64(gx * th.strength);
        d.vy += R::from_f64(gy * th.strength);
        let after = (d.vx * d.vx + d.vy * d.vy).to_f64();
        d.stamp = d.stamp.wrapping_add(1);
        let w = self.world.get_mut().expect("a general world");
        w.injected += 0.5 * mass * (after - before);
        self.predict::<false>(k, NONE);
        Event::Kick { disk: k }
    }

    /// Keys the calendar's system slot (general worlds) with the next kick or
    /// shear window; the caller rebuilds or reschedules.
    pub(super) fn key_system_slot(&mut self) {
        let n = self.n();
        if let Some(w) = self.world.get() {
            let t = R::from_f64(w.next_system(self.grid.wx).0);
            self.calendar.set_key_only(n, t);
        }
    }

    /// The Lees–Edwards offset leaves its cell-width window (the calendar's slot N):
    /// the next window starts, and every disk in the two rows along the sliding
    /// boundary is predicted afresh against the columns it now faces. When the
    /// offset's branch moves by Lx, their stamps are bumped too, so that no stored
    /// prediction names an image by the old branch.
    pub(super) fn shear_window(&mut self, t: R) -> Event {
        let n = self.n();
        let (mx, my, lx, wx) = (self.grid.mx, self.grid.my, self.grid.lx, self.grid.wx);
        let w = self.world.get_mut().expect("a general world");
        let le = w.shear.as_mut().expect("windows come from a shear flow");
        let moved = le.advance_window(mx, lx);
        self.counters.shear_windows += 1;
        let next = R::from_f64(w.next_system(wx).0);
        self.calendar.reschedule_first(n, next);
        let mut rows = Vec::new();
        for cy in [0, my - 1] {
            for cx in 0..mx {
                let mut j = self.head[self.grid.index(cx, cy)];
                while j != NONE {
                    rows.push(j as usize);
                    j = self.disks[j as usize].next;
                }
            }
            if my == 1 {
                break;
            }
        }
        for i in rows {
            self.move_to(i, t);
            if moved {
                self.disks[i].stamp = self.disks[i].stamp.wrapping_add(1);
            }
            self.predict::<false>(i, NONE);
        }
        Event::ShearWindow
    }

    /// Draws the first kick of a thermostat (at time zero of a built scene).
    pub fn start_driving(&mut self) {
        let n = self.n();
        let now = self.now.to_f64();
        let Some(w) = self.world.get_mut() else {
            return;
        };
        let Some(th) = w.thermostat else { return };
        let wait = w.kick_interval(th, n);
        w.next_kick = now + wait;
        let t = R::from_f64(w.next_system(self.grid.wx).0);
        self.calendar.schedule(n, t);
    }
}
