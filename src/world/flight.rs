//! Free flight as a value: a coordinate `p`, its velocity `v` and a constant
//! acceleration `a`, x(t) = p + v t + ½ a t², with the first time it reaches a plane
//! or leaves an interval. With a = 0 (no field) these are straight lines; the
//! periodic box's own form of the exit, [`straight_exit`], is kept beside them,
//! written as selects for its hot loop.
//!
//! Pair predictions need nothing here: both disks of a pair feel the same
//! acceleration, so their relative motion is a straight line and
//! `predict::collision_time` applies unchanged to their relative state (taken at one
//! time, each velocity advanced by a·Δt to it).

use crate::real::Real;

/// One coordinate's flight from its disk's own time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Flight<R> {
    pub p: R,
    pub v: R,
    pub a: R,
}

impl<R: Real> Flight<R> {
    #[inline(always)]
    pub fn new(p: R, v: R, a: R) -> Flight<R> {
        Flight { p, v, a }
    }

    /// The coordinate and velocity after `dt`, as [`advance`] moves them.
    #[inline(always)]
    pub fn at(self, dt: R) -> (R, R) {
        at(self.p, self.v, self.a, dt)
    }

    /// Time until the coordinate, below `plane`, rises to it (+∞ if never).
    #[inline(always)]
    pub fn rise_to(self, plane: R) -> R {
        reach(plane - self.p, self.v, self.a)
    }

    /// Time until the coordinate, above `plane`, falls to it (+∞ if never).
    #[inline(always)]
    pub fn fall_to(self, plane: R) -> R {
        reach(self.p - plane, -self.v, -self.a)
    }

    /// Time until the coordinate, at distance `p` ≥ 0 above zero, falls to zero.
    #[inline(always)]
    pub fn reach_zero(self) -> R {
        self.fall_to(R::ZERO)
    }

    /// The first time the coordinate leaves [lo, hi], and whether through `hi`
    /// (ties go to `hi`).
    #[inline(always)]
    pub fn exit(self, lo: R, hi: R) -> (R, bool) {
        exit(self.p, self.v, self.a, lo, hi)
    }
}

/// Time until a coordinate p moving at speed v leaves [lo − skin, hi + skin]; +∞ for
/// v = 0, and 0 once past the bound (by rounding). Both bounds' times are computed
/// and one is selected, so that for f64 and f32 the selection needs no branch (the
/// double-double division branches anyway).
#[inline(always)]
pub(crate) fn straight_exit<R: Real>(p: R, v: R, lo: R, hi: R, skin: R) -> R {
    let zero = R::ZERO;
    let up = v > zero;
    let bound = if up { hi + skin } else { lo - skin };
    let t = (bound - p) / v;
    let t = if t > zero { t } else { zero };
    if v == zero {
        R::INFINITY
    } else {
        t
    }
}

/// Advances one coordinate and its velocity by `dt` under acceleration `a`.
#[inline(always)]
pub(crate) fn advance<R: Real>(p: &mut R, v: &mut R, a: R, dt: R) {
    let half = R::from_f64(0.5);
    *p += (*v + half * a * dt) * dt;
    *v += a * dt;
}

/// The coordinate and velocity after `dt`, the same arithmetic as [`advance`].
#[inline(always)]
pub(crate) fn at<R: Real>(p: R, v: R, a: R, dt: R) -> (R, R) {
    let (mut p, mut v) = (p, v);
    advance(&mut p, &mut v, a, dt);
    (p, v)
}

/// Time until a coordinate at distance `d` ≥ 0 below a plane (moving at `u` towards
/// it when positive, accelerated by `a` towards it when positive) reaches the plane;
/// +∞ if never. Each root is taken in the form without cancellation: towards the
/// plane t = 2d / (u + √(u² + 2ad)); away from it (only an acceleration back brings
/// it) t = (−u + √(u² + 2ad)) / a. A coordinate at the plane and moving onto it (by
/// rounding, past it) reaches it now (0); one at the plane moving away is not
/// counted as reaching it.
#[inline(always)]
pub(crate) fn reach<R: Real>(d: R, u: R, a: R) -> R {
    let zero = R::ZERO;
    let d = if d > zero { d } else { zero };
    let two = R::from_f64(2.0);
    if u > zero || (u == zero && a > zero) {
        if d == zero {
            return zero;
        }
        let disc = u * u + two * a * d;
        if !(disc >= zero) {
            return R::INFINITY; // decelerated before the plane
        }
        let den = u + disc.sqrt();
        if den > zero {
            two * d / den
        } else {
            R::INFINITY
        }
    } else if a > zero {
        let disc = u * u + two * a * d;
        (disc.sqrt() - u) / a
    } else {
        R::INFINITY
    }
}

/// The first time coordinate `p` (velocity `v`, acceleration `a`) leaves the
/// interval [lo, hi], and whether through `hi`. Ties go to `hi`.
#[inline(always)]
pub(crate) fn exit<R: Real>(p: R, v: R, a: R, lo: R, hi: R) -> (R, bool) {
    let f = Flight::new(p, v, a);
    let up = f.rise_to(hi);
    let down = f.fall_to(lo);
    if up <= down {
        (up, true)
    } else {
        (down, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_lines_reach_planes_at_distance_over_speed() {
        assert_eq!(reach(3.0, 2.0, 0.0), 1.5);
        assert_eq!(reach(3.0, -2.0, 0.0), f64::INFINITY);
        assert_eq!(reach(0.0, 1.0, 0.0), 0.0);
        assert_eq!(reach(-1e-17, 1.0, 0.0), 0.0);
        assert_eq!(reach(0.0, -1.0, 0.0), f64::INFINITY);
        assert_eq!(reach(1.0, 0.0, 0.0), f64::INFINITY);
    }

    #[test]
    fn parabolas_reach_planes_at_the_right_root() {
        // Falling from rest through d = 2 at a = 1: t = 2.
        assert_eq!(reach(2.0, 0.0, 1.0), 2.0);
        // Thrown up at 1 against a = −1 (towards the plane at 1/2): reaches it at
        // t = 1 (the apex), not before.
        assert!((reach(0.5f64, 1.0, -1.0) - 1.0).abs() < 1e-8);
        // Thrown up at 1 under a = −1 with the plane at 1: never (apex at 1/2).
        assert_eq!(reach(1.0, 1.0, -1.0), f64::INFINITY);
        // Leaving a floor at speed 3 under g = 1: back after 6.
        assert_eq!(reach(0.0, -3.0, 1.0), 6.0);
        // At the plane, moving onto it: now.
        assert_eq!(reach(0.0, 0.0, 1.0), 0.0);
    }

    #[test]
    fn roots_are_accurate_where_the_textbook_formula_cancels() {
        // A fast disk 1e-10 from a plane: t ≈ d/u, to full relative precision.
        let (d, u, a) = (1e-10f64, 1e3, 1e-3);
        let t = reach(d, u, a);
        let exact = d / u * (1.0 - 0.5 * a * d / (u * u));
        assert!(((t - exact) / exact).abs() < 4e-16, "{t} {exact}");
        // Its position at t is on the plane to rounding.
        let (p, _) = at(0.0, u, a, t);
        assert!((p - d).abs() < 1e-25, "{p}");
    }

    #[test]
    fn exits_pick_the_earlier_plane() {
        // Rising at 1 under a = −4 between 0 and 1: apex at 1/8, falls out through 0.
        let (t, up) = exit(0.5, 1.0, -4.0, 0.0, 1.0);
        assert!(!up);
        let (p, _) = at(0.5f64, 1.0, -4.0, t);
        assert!(p.abs() < 1e-15, "{p}");
        assert_eq!(exit(0.5, 1.0, 0.0, 0.0, 1.0), (0.5, true));
        assert_eq!(exit(0.5, 0.0, 0.0, 0.0, 1.0), (f64::INFINITY, true));
    }
}
