//! The engine's clock: local event times against an absolute base (so that times
//! stay small and their resolution relative), the deterministic rebase that moves
//! the base, and the limit on how far the local clock may run.

use super::*;

impl<S: Species, R: Real, W: World> Engine<S, R, W> {
    /// Absolute time of a local time.
    #[inline]
    pub fn absolute(&self, local: R) -> f64 {
        let (h, l) = local.parts();
        if R::WORDS == 1 {
            self.base.0 + (self.base.1 + h)
        } else {
            self.base.0 + ((self.base.1 + h) + l)
        }
    }

    /// Local time of an absolute time.
    #[inline]
    pub fn local(&self, absolute: f64) -> R {
        R::from_f64((absolute - self.base.0) - self.base.1)
    }

    /// Moves every disk to `now` and makes `now` the new local zero, so event times
    /// stay small and their resolution relative. Deterministic: it runs at fixed
    /// points of the event sequence, never at the host's request. The room it needs
    /// is taken first: if it cannot be had, nothing has changed, and the same rebase
    /// runs when the host continues (so the trajectory keeps its bits).
    pub fn rebase(&mut self) -> Result<(), OutOfMemory> {
        let scratch = super::SortScratch::new(self.n(), self.grid.cells())?;
        let now = self.now;
        let n = self.n() as f64;
        let window = self.counters.collisions - self.window_start;
        if window > 0 && now > R::ZERO {
            self.t_scale = now.to_f64() * n / (2.0 * window as f64);
        }
        self.window_start = self.counters.collisions;
        if W::FIELD {
            for i in 0..self.disks.len() {
                self.move_to(i, now);
            }
        }
        for d in self.disks.iter_mut() {
            let dt = now - d.t;
            d.x += d.vx * dt;
            d.y += d.vy * dt;
            d.t = R::ZERO;
            d.pred.time -= now;
        }
        if let Some(w) = self.world.get_mut() {
            w.next_kick -= now.to_f64();
        }
        for t in self.last_collision.iter_mut() {
            *t -= now;
        }
        self.obs -= now;
        self.rebase_before = self.clock_limit();
        let (h, l) = now.parts();
        let (s, e) = two_sum(self.base.0, h);
        let low = if R::WORDS == 1 {
            self.base.1 + e
        } else {
            (self.base.1 + e) + l
        };
        self.base = two_sum(s, low);
        let (base, lx) = (self.base, self.grid.lx);
        if let Some(le) = self.world.get_mut().and_then(|w| w.shear.as_mut()) {
            let continued = le.offset0 + le.u * now.to_f64();
            le.offset0 = le.rebased(base, continued, lx);
        }
        self.now = R::ZERO;
        self.sort_by_cell(scratch);
        for i in 0..self.disks.len() {
            let k = self.event_key(i);
            self.calendar.set_key_only(i, k);
        }
        self.key_system_slot();
        self.calendar.rebuild(0.0);
        self.events_since_rebase = 0;
        self.counters.rebases += 1;
        Ok(())
    }

    /// How far the local clock may run before a rebase, so that rounding event
    /// times never moves a disk far past its crossing line: an event at local time
    /// t is off by up to ulp(t) ≤ 2ε·t, a disk of speed v then by 2ε·t·v, and the
    /// grid's rounding margin must cover that (a quarter of it, which leaves the rest
    /// for the rounding of positions). No disk is faster than √(2E/m_min) until the
    /// next rebase (collisions never add energy), so with the check once per event
    /// (one event may overshoot) the limit is margin / (16 ε √(2E/m_min)). Only f32
    /// states ever reach it (for f64 it is some 10⁷ box crossings of the fastest
    /// possible disk): there, a few disks that travel thousands of box lengths
    /// between event-count rebases would otherwise leave their widened cells.
    pub(crate) fn clock_limit(&self) -> R {
        let g = &self.grid;
        let (mut e2, mut m_min) = (0.0, f64::INFINITY);
        for (i, d) in self.disks.iter().enumerate() {
            let (vx, vy) = (d.vx.to_f64(), d.vy.to_f64());
            let m = self.species.mass(i);
            e2 += m * (vx * vx + vy * vy);
            m_min = m_min.min(m);
        }
        let mut v2 = e2 / m_min;
        if let Some(w) = self.world.get() {
            // Energy a disk may gain before the next rebase: falling across the box,
            // what a wall may give (each kind's bound, in its file), or kicks (bounded
            // by ten standard deviations, where the stream's 53-bit variates end).
            v2 += 2.0 * (libm::fabs(w.gravity[0]) * g.lx + libm::fabs(w.gravity[1]) * g.ly);
            for p in [w.walls.x, w.walls.y].into_iter().flatten() {
                for wall in [p.lower, p.upper] {
                    v2 += wall.gain(m_min);
                }
            }
            if let Some(th) = w.thermostat {
                v2 += 100.0 * th.strength * th.strength;
            }
            if let Some(le) = w.shear {
                // Each pass through the sliding boundary changes v_x by u.
                v2 += 100.0 * le.u * le.u;
            }
        }
        let v_bound = crate::math::sqrt(v2);
        let margin = crate::grid::rounding_margin(g.lx, g.ly, self.species.max_diameter());
        let limit = margin / (16.0 * R::EPSILON * v_bound);
        if limit.is_finite() {
            R::from_f64(limit)
        } else {
            R::INFINITY
        }
    }

    /// Makes the present time zero and clears the counters (end of thermalisation).
    pub fn restart_clock(&mut self) -> Result<(), OutOfMemory> {
        self.rebase()?;
        self.base = (0.0, 0.0);
        self.obs = R::ZERO;
        self.obs_abs = 0.0;
        self.counters = Counters::default();
        self.virial = 0.0;
        self.window_start = 0;
        self.same_time_events = 0;
        for b in self.burst.iter_mut() {
            *b = 0;
        }
        if let Some(w) = self.world.get_mut() {
            w.impulse = [[0.0; 2]; 2];
            w.injected = 0.0;
            w.heat = [[0.0; 2]; 2];
            w.stress = [0.0; 3];
            if let Some(t) = w.traction.as_mut() {
                *t = [[0.0; 2]; 2];
            }
        }
        Ok(())
    }
}
