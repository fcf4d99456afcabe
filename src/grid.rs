//! The doubly periodic box and its cell grid.
//!
//! Every possible contact partner of a disk lies in the 3×3 block of cells around
//! the cell it is filed in. Cell bounds are exact: a cell's nominal extent is
//! [lo, hi), the last cell ending exactly at the box side, and a disk is first filed
//! by that extent.
//!
//! Membership has hysteresis: a disk stays in its cell until it is `skin` beyond
//! the nominal extent, and then enters the neighbour, `skin` deep. Two disks in
//! non-adjacent cells are therefore at least w − 2·skin apart along that axis, and
//! the skin is chosen so that this still exceeds the largest diameter by a margin
//! for rounding. The skin is the room the cell size leaves anyway (cells are wider
//! than a disk when their number is capped by memory), and it cuts the cell
//! crossings: a disk that turns back after a crossing has to travel 2·skin before it
//! crosses again (at ρ* = 0.25 with the default cells, 1.59 instead of 1.91 crossings
//! per collision).

use crate::real::Real;

/// Largest number of cells along one side (cell coordinates are packed in 16 and 15 bits).
pub(crate) const MAX_CELLS_PER_SIDE: u32 = 32_767;
/// Top bit of a packed cell word: the disk's next crossing is through an x boundary.
pub(crate) const THROUGH_X: u32 = 1 << 31;

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Grid {
    pub lx: f64,
    pub ly: f64,
    pub mx: u32,
    pub my: u32,
    pub wx: f64,
    pub wy: f64,
    /// How far beyond its cell's nominal x extent a disk goes before it crosses.
    pub skin_x: f64,
    /// The same along y.
    pub skin_y: f64,
    /// 1/wx and 1/wy: a first guess of a coordinate's cell without a division (the
    /// cell is then settled against the exact bounds, so the guess never matters).
    inv_wx: f64,
    inv_wy: f64,
}

/// The room left, beyond the largest diameter, between disks filed two cells
/// apart: 64 f32 epsilons of the longer box side (the coarsest state precision;
/// 64–128 units in the last place of a coordinate), far more than the rounding of
/// any position or cell bound, so the 3×3 guarantee holds in every precision (the
/// rounding of event times is kept inside it by the engine's clock limit). One
/// margin for every precision, because a scene is built and thermalised in f64 on
/// the grid of its final precision; for f64 it costs 1.4 % of the skin at N = 9·10⁴
/// and 5 % at N = 10⁶ (ρ* = 0.25).
pub(crate) fn rounding_margin(lx: f64, ly: f64, reach: f64) -> f64 {
    64.0 * f32::EPSILON as f64 * lx.max(ly) + 1e-9 * reach
}

impl Grid {
    /// A grid for disks of diameter at most `reach`: cells at least `cell_factor`
    /// diameters wide (plus the rounding margin), at most `max_cells` of them.
    pub fn new(lx: f64, ly: f64, reach: f64, cell_factor: f64, max_cells: u64) -> Grid {
        let min_cell = reach * cell_factor + rounding_margin(lx, ly, reach);
        let fit = |l: f64| -> u32 {
            let m = crate::math::floor(l / min_cell);
            if m < 1.0 {
                1
            } else if m > MAX_CELLS_PER_SIDE as f64 {
                MAX_CELLS_PER_SIDE
            } else {
                m as u32
            }
        };
        let (mut mx, mut my) = (fit(lx), fit(ly));
        // Bound memory in very dilute scenes: shrink both sides by the same factor,
        // then trim the longer side until the cap holds.
        let cap = max_cells.max(1);
        if (mx as u64) * (my as u64) > cap {
            let f = crate::math::sqrt(cap as f64 / ((mx as f64) * (my as f64)));
            mx = ((mx as f64 * f) as u32).max(1);
            my = ((my as f64 * f) as u32).max(1);
            while (mx as u64) * (my as u64) > cap {
                if mx >= my {
                    mx -= 1
                } else {
                    my -= 1
                }
            }
        }
        Grid::with_counts(lx, ly, mx, my, reach)
    }

    /// The grid of `mx` × `my` cells over the box, for disks of diameter at most
    /// `reach`, with the largest skin that keeps the 3×3 guarantee.
    pub fn with_counts(lx: f64, ly: f64, mx: u32, my: u32, reach: f64) -> Grid {
        let (wx, wy) = (lx / mx as f64, ly / my as f64);
        let gap = reach + rounding_margin(lx, ly, reach);
        let skin = |w: f64| if w > gap { 0.5 * (w - gap) } else { 0.0 };
        Grid {
            lx,
            ly,
            mx,
            my,
            wx,
            wy,
            skin_x: skin(wx),
            skin_y: skin(wy),
            inv_wx: 1.0 / wx,
            inv_wy: 1.0 / wy,
        }
    }

    /// Whether (x, y) lies within cell (cx, cy)'s extent widened by the skin and
    /// by `slack` more: the bound a disk filed there keeps (with half the rounding
    /// margin as slack), on which the 3×3 guarantee rests.
    pub fn within_widened(&self, cx: u32, cy: u32, x: f64, y: f64, slack: f64) -> bool {
        let (sx, sy) = (self.skin_x + slack, self.skin_y + slack);
        x >= self.lo_x::<f64>(cx) - sx
            && x <= self.hi_x::<f64>(cx) + sx
            && y >= self.lo_y::<f64>(cy) - sy
            && y <= self.hi_y::<f64>(cy) + sy
    }

    pub fn cells(&self) -> usize {
        self.mx as usize * self.my as usize
    }

    // Cell bounds, computed in the state's own arithmetic R, so that the cell a
    // disk is filed in and the crossing times agree bit for bit.
    #[inline(always)]
    pub fn lo_x<R: Real>(&self, cx: u32) -> R {
        R::from_f64(cx as f64) * R::from_f64(self.wx)
    }
    #[inline(always)]
    pub fn hi_x<R: Real>(&self, cx: u32) -> R {
        if cx + 1 == self.mx {
            R::from_f64(self.lx)
        } else {
            R::from_f64((cx + 1) as f64) * R::from_f64(self.wx)
        }
    }
    #[inline(always)]
    pub fn lo_y<R: Real>(&self, cy: u32) -> R {
        R::from_f64(cy as f64) * R::from_f64(self.wy)
    }
    #[inline(always)]
    pub fn hi_y<R: Real>(&self, cy: u32) -> R {
        if cy + 1 == self.my {
            R::from_f64(self.ly)
        } else {
            R::from_f64((cy + 1) as f64) * R::from_f64(self.wy)
        }
    }

    /// The cell column holding coordinate x ∈ [0, lx), consistent with `lo_x`/`hi_x`.
    pub fn column<R: Real>(&self, x: R) -> u32 {
        // A guess, settled below: the cast truncates toward zero and saturates
        // (negative and NaN to 0), which is the floor wherever it matters.
        let mut c = ((x.to_f64() * self.inv_wx) as u32).min(self.mx - 1);
        while c > 0 && x < self.lo_x::<R>(c) {
            c -= 1;
        }
        while c + 1 < self.mx && x >= self.hi_x::<R>(c) {
            c += 1;
        }
        c
    }

    /// The cell row holding coordinate y ∈ [0, ly).
    pub fn row<R: Real>(&self, y: R) -> u32 {
        // A guess, settled below: the cast truncates toward zero and saturates
        // (negative and NaN to 0), which is the floor wherever it matters.
        let mut c = ((y.to_f64() * self.inv_wy) as u32).min(self.my - 1);
        while c > 0 && y < self.lo_y::<R>(c) {
            c -= 1;
        }
        while c + 1 < self.my && y >= self.hi_y::<R>(c) {
            c += 1;
        }
        c
    }

    /// Wraps a column index in [−1, mx] and returns it with the image shift (−1, 0, +1)
    /// to add, in units of lx, to the positions of the disks in that cell.
    #[inline(always)]
    pub fn wrap_x(&self, c: i32) -> (u32, i32) {
        if c < 0 {
            (self.mx - 1, -1)
        } else if c as u32 >= self.mx {
            (0, 1)
        } else {
            (c as u32, 0)
        }
    }
    #[inline(always)]
    pub fn wrap_y(&self, c: i32) -> (u32, i32) {
        if c < 0 {
            (self.my - 1, -1)
        } else if c as u32 >= self.my {
            (0, 1)
        } else {
            (c as u32, 0)
        }
    }

    #[inline(always)]
    pub fn index(&self, cx: u32, cy: u32) -> usize {
        cy as usize * self.mx as usize + cx as usize
    }

    /// Whether the cell's 3×3 block lies inside the grid, so that no cell of it is a
    /// periodic image (plain index arithmetic reaches its neighbours).
    #[inline(always)]
    pub fn is_interior(&self, cx: u32, cy: u32) -> bool {
        cx >= 1 && cx + 1 < self.mx && cy >= 1 && cy + 1 < self.my
    }
}

/// A cell's coordinates packed into one u32 (column in bits 0–15, row in 16–30).
#[inline(always)]
pub(crate) fn pack_cell(cx: u32, cy: u32) -> u32 {
    cx | (cy << 16)
}
#[inline(always)]
pub(crate) fn unpack_cell(c: u32) -> (u32, u32) {
    (c & 0xFFFF, (c >> 16) & 0x7FFF)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundaries_belong_to_the_upper_cell() {
        let g = Grid::new(1.0, 1.0, 0.099, 1.0, 1000);
        assert_eq!(g.mx, 10);
        for c in 0..g.mx {
            assert_eq!(g.column(g.lo_x::<f64>(c)), c);
            assert_eq!(g.column(g.hi_x::<f64>(c) - f64::EPSILON), c.min(g.mx - 1));
            assert_eq!(g.column(g.lo_x::<f32>(c)), c);
        }
        assert_eq!(g.hi_x::<f64>(g.mx - 1), 1.0);
    }

    /// A coordinate's cell is the one whose exact bounds hold it, whatever the first
    /// guess: at every bound and one ulp either side, in boxes of awkward widths.
    #[test]
    fn every_coordinate_is_filed_by_the_exact_bounds() {
        for (l, m) in [(1.0, 10), (0.3, 7), (17725.4, 32_767), (1e-3, 3), (2.5, 1)] {
            let g = Grid::with_counts(l, l, m, m, 0.0);
            let exact = |x: f64| (0..g.mx).find(|&c| g.lo_x::<f64>(c) <= x && x < g.hi_x::<f64>(c));
            for c in (0..g.mx).step_by((g.mx as usize / 500).max(1)) {
                let lo = g.lo_x::<f64>(c);
                let (up, down) = (
                    |x: f64| f64::from_bits(x.to_bits() + 1),
                    |x: f64| f64::from_bits(x.to_bits().saturating_sub(1)),
                );
                for x in [down(lo), lo, up(lo), down(g.hi_x::<f64>(c))] {
                    if (0.0..l).contains(&x) {
                        assert_eq!(Some(g.column(x)), exact(x), "l {l} m {m} x {x:e}");
                        assert_eq!(Some(g.row(x)), exact(x), "l {l} m {m} y {x:e}");
                    }
                }
            }
        }
    }

    #[test]
    fn dilute_boxes_are_capped() {
        let g = Grid::new(1000.0, 1000.0, 0.001, 1.0, 4096);
        assert!(g.cells() <= 4096);
        assert!(g.wx >= 0.001);
    }
}
