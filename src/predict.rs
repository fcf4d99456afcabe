//! When two disks in free flight touch.

use crate::real::Real;

/// Time until two disks at relative position (dx, dy) with relative velocity
/// (dvx, dvy) reach the squared contact distance `s2`; +∞ if never.
///
/// Rules (Bannerman et al., Comput. Part. Mech. 1, 191 (2014)):
/// - a receding or sliding pair (r·v ≥ 0) never collides;
/// - an approaching pair that is in contact or overlaps (by rounding) collides now (0);
/// - otherwise the smaller root of |r + v t|² = s² in the cancellation-free form
///   t = (r² − s²) / (−b + √(b² − v²(r² − s²))), b = r·v.
#[inline(always)]
pub(crate) fn collision_time<R: Real>(dx: R, dy: R, dvx: R, dvy: R, s2: R) -> R {
    let b = dx * dvx + dy * dvy;
    if !(b < R::ZERO) {
        return R::INFINITY;
    }
    let d = dx * dx + dy * dy - s2;
    if d <= R::ZERO {
        return R::ZERO;
    }
    let v2 = dvx * dvx + dvy * dvy;
    let disc = b * b - v2 * d;
    if !(disc > R::ZERO) {
        return R::INFINITY;
    }
    d / (disc.sqrt() - b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::real::Dd;

    #[test]
    fn head_on() {
        // Centres 3 apart, closing at speed 2, contact at distance 1: t = 1.
        assert_eq!(collision_time(3.0, 0.0, -2.0, 0.0, 1.0), 1.0);
    }

    #[test]
    fn receding_and_missing_pairs_never_collide() {
        assert_eq!(collision_time(3.0, 0.0, 2.0, 0.0, 1.0), f64::INFINITY);
        assert_eq!(collision_time(0.0, 3.0, 1.0, 0.0, 1.0), f64::INFINITY);
        assert_eq!(collision_time(3.0, 2.0, -1.0, 0.0, 1.0), f64::INFINITY);
    }

    #[test]
    fn overlapping_approaching_pair_collides_now() {
        assert_eq!(collision_time(0.999, 0.0, -1.0, 0.0, 1.0), 0.0);
        assert_eq!(collision_time(0.999, 0.0, 1.0, 0.0, 1.0), f64::INFINITY);
    }

    #[test]
    fn root_is_accurate_for_near_contact() {
        // The gap r² − σ² cancels, so the root's error is absolute (a rounding of
        // the squared distance), never a wrong sign or a lost collision.
        for k in 1..200 {
            let d = 1.0 + k as f64 * 1e-14;
            let t = collision_time(d, 0.0, -1.0, 0.0, 1.0);
            assert!(t >= 0.0 && (t - (d - 1.0)).abs() < 4e-16, "{d} {t}");
        }
    }

    #[test]
    fn every_precision_finds_the_same_contact() {
        // Centres 3 apart closing at 2, contact distance 1: t = 1 in every precision.
        assert_eq!(collision_time(3.0f32, 0.0, -2.0, 0.0, 1.0), 1.0);
        let one = collision_time(
            Dd::from_f64(3.0),
            Dd::ZERO,
            Dd::from_f64(-2.0),
            Dd::ZERO,
            Dd::from_f64(1.0),
        );
        assert_eq!(one, Dd::from_f64(1.0));
        // Near contact, double-double resolves gaps f64 cannot: 1 + 1e-20 apart.
        let gap = collision_time(
            Dd::new(1.0, 1e-20),
            Dd::ZERO,
            Dd::from_f64(-1.0),
            Dd::ZERO,
            Dd::from_f64(1.0),
        );
        assert!((gap.to_f64() - 1e-20).abs() < 1e-34, "{gap:?}");
    }
}
