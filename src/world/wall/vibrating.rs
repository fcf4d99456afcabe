//! A hard wall vibrating along its normal: displaced into the box by
//! s(t) = A (1 − cos ωt) at absolute time t, so at rest on its plane at t = 0 and
//! never beyond it. A disk meeting it has its normal velocity relative to the wall
//! reversed and scaled by the restitution.
//!
//! # The first contact
//! The gap between a disk's contact point and the wall, h(s) = q(s) − s_w(t₀ + s)
//! (q the disk's distance from the wall's plane less its radius, on its flight),
//! is not a polynomial, so its first root is found by conservative advancement:
//! |h''| ≤ M = |a| + Aω² (a the field along the normal), so
//! h(s + Δ) ≥ h(s) + h'(s) Δ − ½ M Δ², and stepping Δ to the root of that bound
//! never passes a root of h. Near a simple root the steps converge as Newton's do;
//! the search starts only where the disk's flight enters the stroke (q ≤ 2A, a
//! plane the flight reaches in closed form) and stops at the horizon (the disk's
//! next other event). A contact is a gap within `tol` while approaching; a search
//! that needs more than [`MAX_STEPS`] steps (a disk grazing the wall) ends in a
//! continuation: an event at the point reached, from which the search resumes
//! (no contact was passed to get there).

use super::{Incoming, Outgoing};

/// Steps of one search before it hands back a continuation.
pub(crate) const MAX_STEPS: u32 = 64;

/// How a wall moves along its normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stroke {
    pub amplitude: f64,
    pub frequency: f64,
}

impl Stroke {
    /// The displacement into the box at absolute time `t`: A (1 − cos ωt).
    #[inline]
    pub fn offset(&self, t: f64) -> f64 {
        self.amplitude * (1.0 - libm::cos(self.frequency * t))
    }

    /// The velocity into the box at absolute time `t`: Aω sin ωt.
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        self.amplitude * self.frequency * libm::sin(self.frequency * t)
    }

    /// How far into the box the wall reaches: 2A.
    #[inline]
    pub fn reach(&self) -> f64 {
        2.0 * self.amplitude
    }

    /// The peak speed Aω.
    pub fn peak_speed(&self) -> f64 {
        self.amplitude * self.frequency
    }
}

/// Where a search for the first contact ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Found {
    /// The disk meets the wall after this time.
    Contact(f64),
    /// No contact before this time; search again from there.
    Continue(f64),
    /// No contact before the horizon.
    None,
}

/// The first contact of a disk with a moving wall, `s` from the disk's own time,
/// which is absolute time `t0`. The disk's flight along the normal is `q` (its
/// contact point's distance from the wall's plane, positive into the box), `u`
/// (its velocity into the box) and `a` (its acceleration into the box); `tol` is
/// the gap that counts as touching.
pub(crate) fn contact(q: f64, u: f64, a: f64, w: Stroke, t0: f64, horizon: f64, tol: f64) -> Found {
    let gap = |s: f64| {
        // The disk's coordinate after s as the engine moves it (`flight::advance`).
        let qs = q + (u + 0.5 * a * s) * s;
        let t = t0 + s;
        (qs - w.offset(t), (u + a * s) - w.velocity(t))
    };
    // Above the stroke no contact is possible: start where the flight enters it.
    let top = w.reach() + tol;
    let mut s = if q > top {
        crate::world::Flight::new(q - top, u, a).reach_zero()
    } else {
        0.0
    };
    if !(s < horizon) {
        return Found::None;
    }
    let m = libm::fabs(a) + w.amplitude * w.frequency * w.frequency;
    for _ in 0..MAX_STEPS {
        let (h, dh) = gap(s);
        if h <= tol && dh < 0.0 {
            return Found::Contact(s);
        }
        // The first root of the lower bound h + dh Δ − ½ M Δ² of the gap (of the
        // gap plus `tol` while touching but not approaching), in the form without
        // cancellation.
        let c = if h > tol { h } else { h + tol };
        let c = if c > 0.0 { c } else { 0.0 };
        let root = crate::math::sqrt(dh * dh + 2.0 * m * c);
        let step = if dh > 0.0 {
            (dh + root) / m
        } else {
            2.0 * c / (root - dh)
        };
        if !(step > 0.0) {
            // Held against the wall with nothing to move it off at this instant:
            // hand back the instant, and the engine's zero-progress guard counts it.
            return Found::Continue(s);
        }
        s += step;
        if !(s < horizon) {
            return Found::None;
        }
    }
    Found::Continue(s)
}

/// The hard wall's law in the wall's frame: the relative normal velocity reversed
/// and scaled (elastic under the TC rule), the tangential velocity kept.
pub(super) fn respond(restitution: f64, c: Incoming) -> Outgoing {
    let e = if c.tc_elastic { 1.0 } else { restitution };
    let relative = c.toward + c.wall_velocity;
    Outgoing {
        toward: if relative > 0.0 {
            -(e * relative) - c.wall_velocity
        } else {
            c.toward
        },
        along: c.along,
        inelastic: e < 1.0,
        works: true,
    }
}

/// A bound on the speed² a disk gains from the wall between rebases: each impact
/// adds at most (1 + e) Aω ≤ 2Aω to its speed; ten of them, as the thermal walls'
/// ten standard deviations. General worlds run f64 states, whose clock limit lies
/// some 10⁷ box crossings away, so the bound is a guard, not a constraint.
pub(super) fn gain(amplitude: f64, frequency: f64) -> f64 {
    let v = 20.0 * amplitude * frequency;
    v * v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first root of the gap by brute force: sampled on a fine grid, the first
    /// sign change bisected.
    fn brute(q: f64, u: f64, a: f64, w: Stroke, t0: f64, horizon: f64) -> Option<f64> {
        let h = |s: f64| q + (u + 0.5 * a * s) * s - w.offset(t0 + s);
        let n = 200_000;
        let dt = horizon / n as f64;
        let mut prev = 0.0;
        for k in 1..=n {
            let s = k as f64 * dt;
            if h(s) <= 0.0 {
                let (mut lo, mut hi) = (prev, s);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if h(mid) <= 0.0 {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                return Some(hi);
            }
            prev = s;
        }
        None
    }

    #[test]
    fn the_search_finds_the_first_root_that_brute_force_finds() {
        let mut rng = crate::random::Random::new(7);
        let mut contacts = 0;
        for case in 0..3000 {
            let w = Stroke {
                amplitude: 0.05 + rng.uniform() * 2.0,
                frequency: 0.2 + rng.uniform() * 20.0,
            };
            let t0 = rng.uniform() * 100.0;
            // Clear of the wall where it is at t0 (a disk never starts inside it).
            let q = w.offset(t0) + rng.uniform() * 3.0 * w.reach();
            let u = (rng.uniform() - 0.5) * 10.0;
            let a = -rng.uniform() * 5.0;
            let horizon = 0.5 + rng.uniform() * 4.0;
            let tol = 1e-12;
            // Searches resume from their continuations, as the engine resumes them.
            let (mut base, mut found) = (0.0, None);
            for _ in 0..10_000 {
                let (qs, us) = (q + (u + 0.5 * a * base) * base, u + a * base);
                match contact(qs, us, a, w, t0 + base, horizon - base, tol) {
                    Found::Contact(s) => {
                        found = Some(base + s);
                        break;
                    }
                    Found::Continue(s) => base += s,
                    Found::None => break,
                }
            }
            let truth = brute(q, u, a, w, t0, horizon);
            match (found, truth) {
                (Some(s), Some(t)) => {
                    contacts += 1;
                    // Never later than the first root (it would have passed it),
                    // and at it to the sampling's resolution.
                    assert!(s <= t + 1e-9, "case {case}: found {s}, first root {t}");
                    assert!(
                        t - s < 2.0 * horizon / 200_000.0 + 1e-9,
                        "case {case}: found {s}, first root {t}"
                    );
                }
                (None, None) => {}
                // A root within the sampling's step of the horizon, or a graze the
                // grid misses: the search's gap there is within tolerance.
                (found, truth) => {
                    let s = found.or(truth).unwrap();
                    let h = q + (u + 0.5 * a * s) * s - w.offset(t0 + s);
                    assert!(
                        h.abs() < 1e-6 || horizon - s < 1e-4,
                        "case {case}: {found:?} vs {truth:?}, gap {h}"
                    );
                }
            }
        }
        assert!(contacts > 300, "{contacts} contacts");
    }

    #[test]
    fn a_disk_at_rest_on_the_plane_meets_the_rising_wall_at_once_and_a_falling_one_later() {
        let w = Stroke {
            amplitude: 0.1,
            frequency: 2.0,
        };
        // At t0 = 0 the wall is at rest on its plane and about to rise.
        match contact(0.0, 0.0, -1.0, w, 0.0, 10.0, 1e-12) {
            Found::Contact(s) => assert!(s < 1e-5, "{s}"),
            other => panic!("{other:?}"),
        }
        // Far above the stroke, falling from rest under a = −1: no contact before
        // the flight reaches the top of the stroke at s = √(2 (q − 2A)).
        match contact(5.0, 0.0, -1.0, w, 0.0, 100.0, 1e-12) {
            Found::Contact(s) => assert!(s >= (2.0f64 * (5.0 - 0.2)).sqrt() - 1e-12, "{s}"),
            other => panic!("{other:?}"),
        }
        // Rising away with no field: never.
        assert_eq!(contact(1.0, 1.0, 0.0, w, 0.0, 100.0, 1e-12), Found::None);
    }

    #[test]
    fn the_wall_reflects_in_its_own_frame() {
        let c = Incoming {
            toward: 1.0,
            along: 0.3,
            mass: 1.0,
            tc_elastic: false,
            wall_velocity: 0.5,
        };
        let out = respond(0.5, c);
        // Relative approach 1.5, after −0.75, so toward = −0.75 − 0.5.
        assert_eq!(out.toward, -1.25);
        assert_eq!(out.along, 0.3);
        // A disk the wall recedes from faster than it follows is not touched.
        let c = Incoming {
            wall_velocity: -2.0,
            ..c
        };
        assert_eq!(respond(0.5, c).toward, 1.0);
    }
}
