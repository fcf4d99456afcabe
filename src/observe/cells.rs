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
//!
//! With a sliding Lees–Edwards boundary ([`CellList::with_shear`]) a cell's block
//! changes across it: the rows reached through the top (bottom) of the box hold the
//! images one box up (down), which sit δ further (less far) along x, so their
//! columns are those the slid images cover: with q = ⌊δ / w_x⌋, the image of column
//! j one box up spans columns j + q to j + q + 1, so a cell in column c faces
//! columns c − r − q − 1 ..= c + r − q there (2r + 2, one more than the periodic
//! block's), and c − r + q ..= c + r + q + 1 one box down. The rule is in whole
//! cells, so it is symmetric (cell b is in a's block iff a is in b's), which keeps
//! "each unordered pair of cells once" exact. When the rows wrap onto themselves
//! (few rows), a row may be reached both directly and through the boundary: its
//! columns are the union of both ranges, each cell still visited once. The
//! displacements are then those of [`Disks::displacement`](super::Disks::displacement).
//! Without shear none of this runs: the periodic path is unchanged.

use super::disks::{minimum_image_shift, sheared_image};
use super::error::{zeroed, ObserveError};
#[cfg(test)]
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
    /// The sliding boundary, if any.
    slide: Option<Slide>,
}

/// A Lees–Edwards offset as the cell list uses it.
#[derive(Clone, Copy, Debug)]
struct Slide {
    /// δ in [−Lx/2, Lx/2]: the image one box up sits δ further along x.
    delta: f64,
    /// ⌊δ / w_x⌋, the slide in whole cells.
    q: i64,
}

/// Most columns of one row of a sheared block before deduplication: three ranges
/// (images one box down, level and up) of at most 2·MAX_REACH + 2 columns.
const ROW_COLUMNS: usize = 3 * (2 * MAX_REACH + 2);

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
    /// at most about 4N + 64 cells in all. Its arrays are allocated fallibly
    /// ([`ObserveError::OutOfMemory`]).
    pub fn new(
        points: &[[f64; 2]],
        l: [f64; 2],
        cutoff: f64,
        subdivide: usize,
    ) -> Result<CellList, ObserveError> {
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
    ) -> Result<CellList, ObserveError> {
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
            slide: None,
        };
        let cells = m[0] * m[1];
        let mut cell: Vec<u32> = zeroed(points.len(), "a cell list")?;
        for (c, p) in cell.iter_mut().zip(points) {
            *c = list.cell_of(*p) as u32;
        }
        let mut start: Vec<u32> = zeroed(cells + 1, "a cell list")?;
        for &c in &cell {
            start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill: Vec<u32> = zeroed(cells + 1, "a cell list")?;
        fill.copy_from_slice(&start);
        let mut pts: Vec<[f64; 2]> = zeroed(points.len(), "a cell list")?;
        let mut idx: Vec<u32> = zeroed(points.len(), "a cell list")?;
        for (i, &c) in cell.iter().enumerate() {
            let s = fill[c as usize] as usize;
            fill[c as usize] += 1;
            pts[s] = points[i];
            idx[s] = i as u32;
        }
        list.start = start;
        list.pts = pts;
        list.idx = idx;
        Ok(list)
    }

    /// The same list with a sliding Lees–Edwards boundary: the image one box up sits
    /// `delta` (in [−Lx/2, Lx/2]) further along x. Both axes must be periodic.
    pub fn with_shear(mut self, delta: f64) -> CellList {
        debug_assert!(self.periodic == [true, true]);
        debug_assert!(delta.is_finite() && delta.abs() <= 0.5 * self.l[0]);
        // |δ / w_x| ≤ m_x / 2 ≤ 2²³: the floor is an exact integer.
        let q = libm::floor(delta * self.inv_w[0]) as i64;
        self.slide = Some(Slide { delta, q });
        self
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
        if let Some(slide) = self.slide {
            return self.for_each_pair_sheared(slide, f);
        }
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

    /// [`for_each_pair`](Self::for_each_pair) across a sliding boundary: (kx, ky) are
    /// the image's coordinates in the lattice of images, the displacement being
    /// `pts[b] − pts[a] + kx·(Lx, 0) + ky·(δ, Ly)`.
    fn for_each_pair_sheared(
        &self,
        slide: Slide,
        mut f: impl FnMut(usize, usize, f64, f64, i32, i32),
    ) {
        let [mx, my] = self.m;
        for cy in 0..my {
            for cx in 0..mx {
                let c = cy * mx + cx;
                let (a0, a1) = (self.start[c] as usize, self.start[c + 1] as usize);
                if a0 == a1 {
                    continue;
                }
                self.sheared_block(slide, cx, cy, |c2| {
                    if c2 < c {
                        return;
                    }
                    let (b0, b1) = (self.start[c2] as usize, self.start[c2 + 1] as usize);
                    for a in a0..a1 {
                        let pa = self.pts[a];
                        let from = if c2 == c { a + 1 } else { b0 };
                        for b in from..b1 {
                            let pb = self.pts[b];
                            let (d, k) =
                                sheared_image([pb[0] - pa[0], pb[1] - pa[1]], self.l, slide.delta);
                            f(a, b, d[0], d[1], k[0], k[1]);
                        }
                    }
                });
            }
        }
    }

    /// Calls `visit(c2)` once for every cell c2 of the block of cell (cx, cy) under
    /// a sliding boundary (see the module's notes): the rows within the y reach, each
    /// with the columns its images (one box down, level or one box up) cover.
    #[inline]
    fn sheared_block(&self, slide: Slide, cx: usize, cy: usize, mut visit: impl FnMut(usize)) {
        let [mx, my] = self.m;
        let [rx, ry] = self.reach;
        let (mxi, myi) = (mx as i64, my as i64);
        let mut cols = [0u32; ROW_COLUMNS];
        let mut row = |yy: usize, kys: &[i64]| {
            let mut len = 0;
            for &ky in kys {
                // Columns lo..lo + n (mod m_x) of the row's image ky.
                let (lo, n) = if ky == 0 {
                    (cx as i64 - rx as i64, 2 * rx + 1)
                } else {
                    // The image of column j spans columns j + f ..= j + f + 1.
                    let f = if ky > 0 { slide.q } else { -slide.q - 1 };
                    (cx as i64 - rx as i64 - f - 1, 2 * rx + 2)
                };
                if n >= mx {
                    for xx in 0..mx {
                        visit(yy * mx + xx);
                    }
                    return;
                }
                for i in 0..n as i64 {
                    cols[len] = (lo + i).rem_euclid(mxi) as u32;
                    len += 1;
                }
            }
            if kys.len() > 1 {
                cols[..len].sort_unstable();
            }
            let mut last = u32::MAX;
            for &xx in &cols[..len] {
                if xx != last {
                    visit(yy * mx + xx as usize);
                    last = xx;
                }
            }
        };
        if 2 * ry + 1 < my {
            // Each row once, through one image.
            for d in 0..2 * ry as i64 + 1 {
                let r = cy as i64 - ry as i64 + d;
                row(r.rem_euclid(myi) as usize, &[r.div_euclid(myi)]);
            }
        } else {
            // Few rows: every row, through each image within reach.
            for yy in 0..my {
                let mut kys = [0i64; 3];
                let mut k = 0;
                for ky in -1..=1 {
                    if (yy as i64 + ky * myi - cy as i64).abs() <= ry as i64 {
                        kys[k] = ky;
                        k += 1;
                    }
                }
                if k > 0 {
                    row(yy, &kys[..k]);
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
        debug_assert!(self.slide.is_none(), "regions are for the periodic box");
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
        if let Some(slide) = self.slide {
            let (cx, cy) = (self.coord(p[0], 0), self.coord(p[1], 1));
            return self.sheared_block(slide, cx, cy, |c| {
                for b in self.start[c] as usize..self.start[c + 1] as usize {
                    let pb = self.pts[b];
                    let (d, _) = sheared_image([pb[0] - p[0], pb[1] - p[1]], self.l, slide.delta);
                    f(b, d[0], d[1]);
                }
            });
        }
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
            let list = CellList::new(&pts, l, cut, k).unwrap();
            let mut seen = vec![0u32; n * n];
            list.for_each_pair(|a, b, dx, dy, _, _| {
                if dx * dx + dy * dy < cut * cut {
                    let (i, j) = (list.index(a), list.index(b));
                    seen[i.min(j) * n + i.max(j)] += 1;
                }
            });
            for i in 0..n {
                for j in i + 1..n {
                    let dx = crate::observe::disks::image(pts[j][0] - pts[i][0], l[0]);
                    let dy = crate::observe::disks::image(pts[j][1] - pts[i][1], l[1]);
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
                        let dx = crate::observe::disks::image(pts[j][0] - pts[i][0], l[0]);
                        let dy = crate::observe::disks::image(pts[j][1] - pts[i][1], l[1]);
                        j != i && dx * dx + dy * dy < cut * cut
                    })
                    .count();
                assert_eq!(count, want);
            }
        }
    }

    /// The squared distance to the nearest of the nine Lees–Edwards images of q seen
    /// from p (the image (kx, ky) at q + (kx·Lx + ky·δ, ky·Ly)), δ in [−Lx/2, Lx/2].
    fn nearest_sheared(p: [f64; 2], q: [f64; 2], l: [f64; 2], delta: f64) -> f64 {
        let mut best = f64::INFINITY;
        for ky in -1..=1 {
            for kx in -1..=1 {
                let dx = q[0] + kx as f64 * l[0] + ky as f64 * delta - p[0];
                let dy = q[1] + ky as f64 * l[1] - p[1];
                best = best.min(dx * dx + dy * dy);
            }
        }
        best
    }

    /// Across a sliding boundary, every pair of points is proposed at most once, and
    /// every pair within the cutoff (of its nearest image) exactly once; a near query
    /// finds the same partners. Offsets from −Lx/2 to Lx/2, boxes whose blocks wrap
    /// onto themselves along x, along y, or both, and ones that do not.
    #[test]
    fn sheared_pairs_are_complete_and_unique() {
        let mut r = Random::new(11);
        for &(n, l, cut, k) in &[
            (300usize, [1.0, 1.0], 0.05, 1usize),
            (300, [1.0, 0.7], 0.2, 2),
            (200, [1.0, 1.0], 0.45, 1),
            (50, [2.0, 0.3], 0.12, 3),
            (80, [0.3, 2.0], 0.12, 3),
            (120, [1.0, 1.0], 0.3, 4),
            // Four columns: the level rows' block is partial, the slid rows' whole.
            (200, [1.0, 1.0], 0.24, 1),
            (1, [1.0, 1.0], 0.1, 1),
        ] {
            let pts = random_points(&mut r, n, l);
            // Including offsets on cell edges (0.25, −0.25 for four columns).
            for frac in [
                0.0, 1e-3, 0.13, 0.25, 0.37, 0.4999, 0.5, -0.5, -0.25, -0.21, -1e-3,
            ] {
                let delta = frac * l[0];
                let list = CellList::new(&pts, l, cut, k).unwrap().with_shear(delta);
                let mut seen = vec![0u32; n * n];
                let mut proposed = vec![0u32; n * n];
                list.for_each_pair(|a, b, dx, dy, kx, ky| {
                    let (i, j) = (list.index(a), list.index(b));
                    let (pi, pj) = (list.point(a), list.point(b));
                    // The displacement is the image (kx, ky) of b seen from a.
                    let ex = pj[0] - pi[0] + ky as f64 * delta + kx as f64 * l[0];
                    let ey = pj[1] - pi[1] + ky as f64 * l[1];
                    assert!((ex - dx).abs() < 1e-12 && (ey - dy).abs() < 1e-12);
                    proposed[i.min(j) * n + i.max(j)] += 1;
                    if dx * dx + dy * dy < cut * cut {
                        seen[i.min(j) * n + i.max(j)] += 1;
                    }
                });
                for i in 0..n {
                    for j in i + 1..n {
                        assert!(proposed[i * n + j] <= 1, "pair {i},{j} twice");
                        let want = (nearest_sheared(pts[i], pts[j], l, delta) < cut * cut) as u32;
                        assert_eq!(
                            seen[i * n + j],
                            want,
                            "pair {i},{j} n={n} cut={cut} delta={delta}"
                        );
                    }
                }
                for a in 0..n {
                    let mut count = 0;
                    let mut visits = vec![0u32; n];
                    list.for_each_near(list.point(a), |b, dx, dy| {
                        visits[list.index(b)] += 1;
                        if b != a && dx * dx + dy * dy < cut * cut {
                            count += 1;
                        }
                    });
                    assert!(visits.iter().all(|&v| v <= 1));
                    let i = list.index(a);
                    let want = (0..n)
                        .filter(|&j| {
                            j != i && nearest_sheared(pts[i], pts[j], l, delta) < cut * cut
                        })
                        .count();
                    assert_eq!(count, want, "near {i} n={n} delta={delta}");
                }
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
            let list = CellList::new(&pts, l, cut, k).unwrap();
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
