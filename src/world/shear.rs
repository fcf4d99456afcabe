//! Lees–Edwards boundaries: uniform shear flow at rate γ̇ along x, its gradient
//! along y. The periodic images above and below the box slide at ±u = ±γ̇ Ly along
//! x: an image one box up sits δ(t) further along x and moves u faster, where the
//! offset δ(t) = u t mod Lx is held in [−Lx/2, Lx/2] (so that an image needs only
//! the shifts −1, 0, +1 in Lx, as in the periodic box).
//!
//! Cell lists: a disk in the top row faces the bottom row's cells slid by δ. While
//! δ stays within one cell width ("window" k: δ ∈ [k wx, (k+1) wx]), four columns
//! of the other row cover every possible partner (the three of a periodic box plus
//! one for the slide), so the 3×3 guarantee holds across the sliding boundary.
//! When δ leaves the window, a system event (the calendar's slot N) moves to the
//! next window and predicts both boundary rows afresh.
//!
//! Exactness: δ is recomputed at every clock rebase from the absolute time, held in
//! double-double, as u·t mod Lx (the branch kept), so it does not drift with the
//! number of rebases.

use crate::real::{Dd, Real};

/// The shear flow's state in a general world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LeesEdwards {
    /// γ̇.
    pub rate: f64,
    /// u = γ̇ Ly, the images' relative speed.
    pub u: f64,
    /// δ at local time zero.
    pub offset0: f64,
    /// The window k: δ ∈ [k wx, (k+1) wx] until the next window event.
    pub window: i64,
}

impl LeesEdwards {
    pub fn new(rate: f64, ly: f64) -> LeesEdwards {
        // δ starts at 0, the lower end of window 0 when it grows, the upper end of
        // window −1 when it falls.
        LeesEdwards {
            rate,
            u: rate * ly,
            offset0: 0.0,
            window: if rate < 0.0 { -1 } else { 0 },
        }
    }

    /// δ at local time t.
    #[inline(always)]
    pub fn offset<R: Real>(&self, t: R) -> R {
        R::from_f64(self.offset0) + R::from_f64(self.u) * t
    }

    /// Local time of the next window event (δ leaving [k wx, (k+1) wx]).
    pub fn next_window(&self, wx: f64) -> f64 {
        if self.u > 0.0 {
            ((self.window + 1) as f64 * wx - self.offset0) / self.u
        } else if self.u < 0.0 {
            (self.window as f64 * wx - self.offset0) / self.u
        } else {
            f64::INFINITY
        }
    }

    /// Moves to the next window; returns whether δ's branch moved by Lx (then every
    /// prediction naming an image across the sliding boundary is stale).
    pub fn advance_window(&mut self, mx: u32, lx: f64) -> bool {
        self.window += if self.u > 0.0 { 1 } else { -1 };
        let half = (mx / 2) as i64;
        if self.window >= half {
            self.window -= mx as i64;
            self.offset0 -= lx;
            true
        } else if self.window < -half - 1 {
            self.window += mx as i64;
            self.offset0 += lx;
            true
        } else {
            false
        }
    }

    /// δ at the new local zero of a rebase at absolute time `base` (double-double),
    /// from u·t mod Lx in double-double, on the branch of `continued` (δ carried on
    /// in f64, which the exact value replaces).
    pub fn rebased(&self, base: (f64, f64), continued: f64, lx: f64) -> f64 {
        let p = Dd::new(base.0, base.1) * Dd::from_f64(self.u);
        let k = libm::round(p.to_f64() / lx);
        let exact = (p - Dd::from_f64(k) * Dd::from_f64(lx)).to_f64();
        exact + libm::round((continued - exact) / lx) * lx
    }

    /// The four columns of the row across the sliding boundary that disk column `cx`
    /// faces, as (column, image shift in Lx): `sy` = +1 looks up (images slid by
    /// +δ), −1 down (by −δ).
    #[inline]
    pub fn facing(&self, cx: u32, sy: i32, mx: u32) -> [(u32, i32); 4] {
        // The slide in cells during the window: [k, k + 1] up, [−k − 1, −k] down.
        let k = if sy > 0 {
            self.window
        } else {
            -self.window - 1
        };
        let m = mx as i64;
        core::array::from_fn(|a| {
            let image_col = cx as i64 - 2 + a as i64;
            let raw = image_col - k;
            let col = raw.rem_euclid(m);
            (col as u32, raw.div_euclid(m) as i32)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_offset_is_exact_after_many_rebases() {
        let mut le = LeesEdwards::new(0.37, 3.0);
        let lx = 5.0;
        // A clock rebased a thousand times at irregular steps.
        let mut base = (0.0f64, 0.0f64);
        for k in 0..1000 {
            let step = 0.123_456_789 * (1.0 + (k % 7) as f64);
            let continued = le.offset(step);
            let (s, e) = crate::math::two_sum(base.0, step);
            base = crate::math::two_sum(s, base.1 + e);
            le.offset0 = le.rebased(base, continued, lx);
        }
        let t = base.0 + base.1;
        let exact = (le.u * t) % lx;
        let d = (le.offset0 - exact) / lx;
        assert!(
            (d - d.round()).abs() < 1e-14,
            "{} against {exact}",
            le.offset0
        );
    }

    #[test]
    fn facing_columns_cover_the_slid_neighbours() {
        let le = LeesEdwards {
            rate: 1.0,
            u: 1.0,
            offset0: 2.5,
            window: 2,
        };
        // Slid by 2–3 cells up: column 5 faces image columns 3..=6, i.e. the other
        // row's columns 1..=4, unshifted.
        assert_eq!(le.facing(5, 1, 10), [(1, 0), (2, 0), (3, 0), (4, 0)]);
        // Column 0 faces image columns −2..=1: columns 6..=9 one box to the left.
        assert_eq!(le.facing(0, 1, 10), [(6, -1), (7, -1), (8, -1), (9, -1)]);
        // Looking down the slide is −3..−2 cells: column 8 faces 9, 0, 1, 2.
        assert_eq!(le.facing(8, -1, 10), [(9, 0), (0, 1), (1, 1), (2, 1)]);
    }
}
