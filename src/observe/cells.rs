//! A periodic cell list over a snapshot of centres: the one O(N) neighbour search
//! behind every metric.
//!
//! The points are counting-sorted by cell (cells of side ≥ cutoff / k, k ≤
//! [`MAX_REACH`]), so every point within `cutoff` of a point lies in the
//! (2·reach + 1)² block of cells around it, reach = ⌈cutoff·(1 + 10⁻⁹) / side⌉.
//! The relative slack of 10⁻⁹ covers the rounding of a coordinate to its cell
//! index. When the block would wrap onto itself (few cells along a side), each
//! cell is visited once. The list only proposes candidates: callers test the
//! distance with the minimum-image displacement of [`minimum_image`](super::minimum_image),
//! so the result never depends on the cell size.

use super::disks::minimum_image_shift;
use alloc::vec;
use alloc::vec::Vec;

/// Largest stencil half-width in cells.
pub(crate) const MAX_REACH: usize = 4;
const SLACK: f64 = 1e-9;

pub(crate) struct CellList {
    l: [f64; 2],
    /// Which axes wrap (an axis between walls has no images: plain differences).
    periodic: [bool; 2],
    m: [usize; 2],
    inv_w: [f64; 2],
    reach: [usize; 2],
    /// Slots of cell c are `start[c]..start[c + 1]`; cell c = cy·mx + cx.
    start: Vec<u32>,
    /// Points in slot (cell) order.
    pts: Vec<[f64; 2]>,
    /// Slot → index of the point in the caller's array.
    idx: Vec<u32>,
}

/// A part of a point's block of cells (see [`CellList::for_each_near_in`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Region {
    /// The cells near the point's own.
    Inner,
    /// The rest of the block.
    Outer,
}

/// Up to 2·MAX_REACH + 1 cell coordinates along one axis.
#[derive(Clone, Copy)]
struct Axis {
    c: [u32; 2 * MAX_REACH + 1],
    len: usize,
}

impl CellList {
    /// Sorts `points` (inside [0, L)) into cells of side ≥ `cutoff / subdivide`,
    /// at most about 4N + 64 cells in all.
    pub fn new(points: &[[f64; 2]], l: [f64; 2], cutoff: f64, subdivide: usize) -> CellList {
        CellList::with_axes(points, l, [true, true], cutoff, subdivide)
    }

    /// As [`new`](Self::new), with the axes that are not `periodic` bounded (their
    /// blocks end at the box side, and displacements along them are not wrapped).
    pub fn with_axes(
        points: &[[f64; 2]],
        l: [f64; 2],
        periodic: [bool; 2],
        cutoff: f64,
        subdivide: usize,
    ) -> CellList {
        let k = subdivide.clamp(1, MAX_REACH) as f64;
        let target = cutoff * (1.0 + SLACK) / k;
        let fit = |side: f64| -> usize {
            let m = if target > 0.0 {
                libm::floor(side / target)
            } else {
                f64::INFINITY
            };
            if m < 1.0 {
                1
            } else if m > (1u64 << 24) as f64 {
                1 << 24
            } else {
                m as usize
            }
        };
        let mut m = [fit(l[0]), fit(l[1])];
        let cap = 4 * points.len() + 64;
        if m[0] * m[1] > cap {
            let f = libm::sqrt(cap as f64 / (m[0] as f64 * m[1] as f64));
            m = [
                ((m[0] as f64 * f) as usize).max(1),
                ((m[1] as f64 * f) as usize).max(1),
            ];
            while m[0] * m[1] > cap {
                if m[0] >= m[1] {
                    m[0] -= 1
                } else {
                    m[1] -= 1
                }
            }
        }
        let w = [l[0] / m[0] as f64, l[1] / m[1] as f64];
        let reach_of = |w: f64| -> usize {
            let r = libm::ceil(cutoff * (1.0 + SLACK) / w);
            if r > MAX_REACH as f64 {
                MAX_REACH
            } else if r < 1.0 {
                1
            } else {
                r as usize
            }
        };
        let reach = [reach_of(w[0]), reach_of(w[1])];
        let inv_w = [m[0] as f64 / l[0], m[1] as f64 / l[1]];
        let mut list = CellList {
            l,
            periodic,
            m,
            inv_w,
            reach,
            start: Vec::new(),
            pts: Vec::new(),
            idx: Vec::new(),
        };
        let cells = m[0] * m[1];
        let cell: Vec<u32> = points.iter().map(|p| list.cell_of(*p) as u32).collect();
        let mut start = vec![0u32; cells + 1];
        for &c in &cell {
            start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut pts = vec![[0.0; 2]; points.len()];
        let mut idx = vec![0u32; points.len()];
        for (i, &c) in cell.iter().enumerate() {
            let s = fill[c as usize] as usize;
            fill[c as usize] += 1;
            pts[s] = points[i];
            idx[s] = i as u32;
        }
        list.start = start;
        list.pts = pts;
        list.idx = idx;
        list
    }

    #[inline(always)]
    fn coord(&self, x: f64, a: usize) -> usize {
        let c = (x * self.inv_w[a]) as usize; // x ≥ 0: truncation is floor; NaN → 0
        if c >= self.m[a] {
            self.m[a] - 1
        } else {
            c
        }
    }

    #[inline(always)]
    fn cell_of(&self, p: [f64; 2]) -> usize {
        self.coord(p[1], 1) * self.m[0] + self.coord(p[0], 0)
    }

    #[inline(always)]
    fn axis(&self, a: usize, c: usize) -> Axis {
        let (m, r) = (self.m[a], self.reach[a]);
        let mut out = Axis {
            c: [0; 2 * MAX_REACH + 1],
            len: 0,
        };
        if 2 * r + 1 >= m {
            for i in 0..m {
                out.c[i] = i as u32;
            }
            out.len = m;
        } else if !self.periodic[a] {
            // Bounded: the block stops at the box sides.
            for i in c.saturating_sub(r)..(c + r + 1).min(m) {
                out.c[out.len] = i as u32;
                out.len += 1;
            }
        } else {
            for i in 0..2 * r + 1 {
                out.c[i] = ((c + m - r + i) % m) as u32;
            }
            out.len = 2 * r + 1;
        }
        out
    }

    /// The displacement along axis `a` and its image shift: minimum image on a
    /// periodic axis, the plain difference between walls.
    #[inline(always)]
    fn image(&self, a: usize, d: f64, l: f64) -> (f64, i32) {
        if self.periodic[a] {
            minimum_image_shift(d, l)
        } else {
            (d, 0)
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.pts.len()
    }

    /// The point in `slot`.
    #[inline(always)]
    pub fn point(&self, slot: usize) -> [f64; 2] {
        self.pts[slot]
    }

    /// The caller's index of the point in `slot`.
    #[inline(always)]
    pub fn index(&self, slot: usize) -> usize {
        self.idx[slot] as usize
    }

    /// Calls `f(a, b, dx, dy, kx, ky)` once for every unordered pair of slots that
    /// may lie within the cutoff, with (dx, dy) the minimum-image displacement from
    /// a to b, equal to `pts[b] − pts[a] + (kx·Lx, ky·Ly)`.
    #[inline]
    pub fn for_each_pair(&self, mut f: impl FnMut(usize, usize, f64, f64, i32, i32)) {
        let [mx, my] = self.m;
        let [lx, ly] = self.l;
        for cy in 0..my {
            let ys = self.axis(1, cy);
            for cx in 0..mx {
                let c = cy * mx + cx;
                let (a0, a1) = (self.start[c] as usize, self.start[c + 1] as usize);
                if a0 == a1 {
                    continue;
                }
                let xs = self.axis(0, cx);
                for &yy in &ys.c[..ys.len] {
                    for &xx in &xs.c[..xs.len] {
                        let c2 = yy as usize * mx + xx as usize;
                        if c2 < c {
                            continue;
                        }
                        let (b0, b1) = (self.start[c2] as usize, self.start[c2 + 1] as usize);
                        for a in a0..a1 {
                            let pa = self.pts[a];
                            let from = if c2 == c { a + 1 } else { b0 };
                            for b in from..b1 {
                                let pb = self.pts[b];
                                let (dx, kx) = self.image(0, pb[0] - pa[0], lx);
                                let (dy, ky) = self.image(1, pb[1] - pa[1], ly);
                                f(a, b, dx, dy, kx, ky);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Whether [`Region::Outer`] holds any cell for this inner width.
    pub fn has_outer(&self, inner: usize) -> bool {
        (0..2).any(|a| 2 * self.reach[a] + 1 < self.m[a] && self.reach[a] > inner)
    }

    /// The candidates of [`for_each_near`](Self::for_each_near) split in two: those
    /// in the cells at most `inner` cells from p's cell along both axes
    /// ([`Region::Inner`]), or the rest ([`Region::Outer`]). The two regions visit
    /// every candidate exactly once between them (an axis whose block covers all
    /// its cells counts as inner throughout).
    pub fn for_each_near_in(
        &self,
        p: [f64; 2],
        inner: usize,
        region: Region,
        mut f: impl FnMut(usize, f64, f64),
    ) {
        let [mx, _] = self.m;
        let xs = self.axis(0, self.coord(p[0], 0));
        let ys = self.axis(1, self.coord(p[1], 1));
        // Along an axis whose block lists all its cells (once each), every cell is near.
        let near = |a: usize, k: usize| {
            2 * self.reach[a] + 1 >= self.m[a] || k.abs_diff(self.reach[a]) <= inner
        };
        for (ky, &yy) in ys.c[..ys.len].iter().enumerate() {
            let y_in = near(1, ky);
            for (kx, &xx) in xs.c[..xs.len].iter().enumerate() {
                if (y_in && near(0, kx)) != (region == Region::Inner) {
                    continue;
                }
                self.visit_cell(yy as usize * mx + xx as usize, p, &mut f);
            }
        }
    }

    /// Calls `f(slot, dx, dy)` for the slots of cell c, with their minimum-image
    /// displacements from p.
    #[inline(always)]
    fn visit_cell(&self, c: usize, p: [f64; 2], f: &mut impl FnMut(usize, f64, f64)) {
        let [lx, ly] = self.l;
        for b in self.start[c] as usize..self.start[c + 1] as usize {
            let pb = self.pts[b];
            let (dx, _) = self.image(0, pb[0] - p[0], lx);
            let (dy, _) = self.image(1, pb[1] - p[1], ly);
            f(b, dx, dy);
        }
    }

    /// Calls `f(slot, dx, dy)` for every slot that may lie within the cutoff of the
    /// point `p` (inside the box), (dx, dy) the minimum-image displacement from `p`.
    #[inline]
    pub fn for_each_near(&self, p: [f64; 2], mut f: impl FnMut(usize, f64, f64)) {
        let [mx, _] = self.m;
        let xs = self.axis(0, self.coord(p[0], 0));
        let ys = self.axis(1, self.coord(p[1], 1));
        for &yy in &ys.c[..ys.len] {
            for &xx in &xs.c[..xs.len] {
                self.visit_cell(yy as usize * mx + xx as usize, p, &mut f);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Random;

    /// n uniform points strictly inside an lx × ly box.
    fn random_points(r: &mut Random, n: usize, l: [f64; 2]) -> Vec<[f64; 2]> {
        (0..n)
            .map(|_| {
                [
                    r.uniform() * l[0] * 0.999_999,
                    r.uniform() * l[1] * 0.999_999,
                ]
            })
            .collect()
    }

    /// Every pair within the cutoff is proposed exactly once, for cell lists that
    /// wrap onto themselves (few cells) and ones that do not.
    #[test]
    fn pairs_are_complete_and_unique() {
        let mut r = Random::new(5);
        for &(n, l, cut, k) in &[
            (300usize, [1.0, 1.0], 0.05, 1usize),
            (300, [1.0, 0.7], 0.2, 2),
            (200, [1.0, 1.0], 0.45, 1),
            (50, [2.0, 0.3], 0.12, 3),
            (1, [1.0, 1.0], 0.1, 1),
        ] {
            let pts = random_points(&mut r, n, l);
            let list = CellList::new(&pts, l, cut, k);
            let mut seen = vec![0u32; n * n];
            list.for_each_pair(|a, b, dx, dy, _, _| {
                if dx * dx + dy * dy < cut * cut {
                    let (i, j) = (list.index(a), list.index(b));
                    seen[i.min(j) * n + i.max(j)] += 1;
                }
            });
            for i in 0..n {
                for j in i + 1..n {
                    let dx = crate::observe::minimum_image(pts[j][0] - pts[i][0], l[0]);
                    let dy = crate::observe::minimum_image(pts[j][1] - pts[i][1], l[1]);
                    let want = (dx * dx + dy * dy < cut * cut) as u32;
                    assert_eq!(seen[i * n + j], want, "pair {i},{j} n={n} cut={cut}");
                }
            }
            // Near queries find the same partners.
            for a in 0..n {
                let mut count = 0;
                list.for_each_near(list.point(a), |b, dx, dy| {
                    if b != a && dx * dx + dy * dy < cut * cut {
                        count += 1;
                    }
                });
                let i = list.index(a);
                let want = (0..n)
                    .filter(|&j| {
                        let dx = crate::observe::minimum_image(pts[j][0] - pts[i][0], l[0]);
                        let dy = crate::observe::minimum_image(pts[j][1] - pts[i][1], l[1]);
                        j != i && dx * dx + dy * dy < cut * cut
                    })
                    .count();
                assert_eq!(count, want);
            }
        }
    }

    /// The inner and outer regions split a point's candidates without loss or
    /// repetition, for every inner width, wrapped or not, and the inner region
    /// holds exactly the cells at most `inner` cells away along both axes.
    #[test]
    fn inner_and_outer_regions_partition_the_candidates() {
        let mut r = Random::new(9);
        for &(n, l, cut, k) in &[
            (400usize, [1.0, 1.0], 0.2, 4usize),
            (300, [1.0, 0.7], 0.2, 2),
            (200, [1.0, 1.0], 0.45, 1),
            (50, [2.0, 0.3], 0.12, 3),
        ] {
            let pts = random_points(&mut r, n, l);
            let list = CellList::new(&pts, l, cut, k);
            for inner in 0..=MAX_REACH {
                for a in (0..n).step_by(7) {
                    let p = list.point(a);
                    let mut all = Vec::new();
                    list.for_each_near(p, |b, dx, dy| all.push((b, dx.to_bits(), dy.to_bits())));
                    let mut split = Vec::new();
                    let mut inner_cells_ok = true;
                    for region in [Region::Inner, Region::Outer] {
                        list.for_each_near_in(p, inner, region, |b, dx, dy| {
                            split.push((b, dx.to_bits(), dy.to_bits()));
                            // Cell distance along each axis, in cells (an axis that
                            // lists all its cells counts as near).
                            let q = list.point(b);
                            let near = (0..2).all(|ax| {
                                let m = list.m[ax];
                                if 2 * list.reach[ax] + 1 >= m {
                                    return true;
                                }
                                let (ca, cb) = (list.coord(p[ax], ax), list.coord(q[ax], ax));
                                let d = ca.abs_diff(cb);
                                d.min(m - d) <= inner
                            });
                            inner_cells_ok &= near == (region == Region::Inner);
                        });
                    }
                    assert!(
                        inner_cells_ok,
                        "n={n} inner={inner}: a cell in the wrong region"
                    );
                    all.sort_unstable();
                    split.sort_unstable();
                    assert_eq!(all, split, "n={n} cut={cut} inner={inner}");
                }
            }
        }
    }
}
