//! Exact area of a union of disks on the torus, by arc integration.
//!
//! Green's theorem on the cylinder [0, Lx] × (ℝ / Ly ℤ) with the field F = (x, 0),
//! whose divergence is 1 and which is single-valued there, gives for the union U
//! of the disks (and all their periodic images)
//!
//! ```text
//! |U| = Σ_i ∫_{exposed arcs of circle i} w(X) n_x ds + Lx · ℓ₀,
//! ```
//!
//! where an arc point at unwrapped abscissa X = c_x + ρ cos θ (c_x ∈ [0, Lx) the
//! centre) contributes at its wrapped abscissa w(X) = X − Lx ⌊X / Lx⌋, n_x = cos θ,
//! and ℓ₀ is the length of the line x = 0 (≡ Lx) covered by U — the only piece of
//! the cylinder's edge where F·n ≠ 0. It holds whatever the topology of U (bands
//! wrapping the box, a box covered entirely: no arcs and ℓ₀ = Ly).
//!
//! An arc of circle i is exposed when no other disk covers it. Each overlapping
//! neighbour covers the arc between the two intersection points, whose
//! directions are (q·d ± k·d⊥) for the displacement d, with q = d² + ρ_i² − ρ_j²
//! and k from Heron's form of the triangle of d and the two radii (so a tangency
//! gives k = 0 without cancellation, and both circles of a pair see the same
//! intersection points to rounding). The covered arcs are ordered by a
//! division-only pseudo-angle, merged, and only the end points of the exposed
//! gaps need an atan2. Degenerate cases are decided exactly: disjoint or
//! externally tangent circles do not interact; a circle inside (or internally
//! tangent to) a larger one has no exposed arc; of two identical circles at one
//! centre only the first (in cell order) keeps its boundary. Sums are
//! compensated: the brute-force reference agrees to ~10⁻¹⁶ (tests), and the
//! absolute error stays near 10⁻¹⁵ of the box area at N = 10⁶.

use super::cells::{CellList, Region};
use super::numeric::Sum;
use alloc::vec::Vec;
use core::f64::consts::PI;

const TWO_PI: f64 = 2.0 * PI;

/// Covered area |U| of circles centred on the points of `cells` with radii
/// `radius(i)` (i the caller's index). The cell list must have been built with a
/// cutoff ≥ twice the largest radius, and 2·max radius < half the smaller side.
pub(crate) fn covered_area(cells: &CellList, l: [f64; 2], radius: impl Fn(usize) -> f64) -> f64 {
    // The 3×3 cells around a centre come first (measured on the main job's
    // snapshots: 2.6× faster than one pass, and faster than 1 or 5×5 cells).
    covered_area_in_passes(cells, l, radius, Some(1)).0
}

/// [`covered_area`], visiting the cells within `inner` cells of each centre first
/// (`None`: all cells in one pass, nothing skipped); also returns how many circles
/// the arcs from those cells alone showed to be covered (not counting circles
/// buried inside one neighbour, which skip the rest in either mode). The area is the same to the bit for
/// every `inner`: arcs are merged in an order of their own, and a circle skipped
/// after the first pass has no exposed arc in the full merge either.
fn covered_area_in_passes(
    cells: &CellList,
    l: [f64; 2],
    radius: impl Fn(usize) -> f64,
    inner: Option<usize>,
) -> (f64, usize) {
    let [lx, ly] = l;
    let mut covered_early = 0;
    // Two passes only pay when there is an outer region to skip.
    let inner = inner.filter(|&k| cells.has_outer(k));
    let mut total = Sum::default();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut line: Vec<(f64, f64)> = Vec::new();
    for a in 0..cells.len() {
        let ra = radius(cells.index(a));
        let c = cells.point(a);
        // The line x = 0 ≡ Lx.
        let dl = if c[0] < lx - c[0] { c[0] } else { lx - c[0] };
        if dl < ra {
            let h = sqrt((ra - dl) * (ra + dl));
            push_periodic(&mut line, c[1] - h, c[1] + h, ly);
        }
        pieces.clear();
        let mut buried = false;
        let visit = |b: usize, dx: f64, dy: f64, pieces: &mut Vec<Piece>, buried: &mut bool| {
            consider(pieces, buried, a, ra, b, radius(cells.index(b)), dx, dy)
        };
        // Pieces sorted so far (arcs are merged in their own order; see `piece_order`).
        let mut sorted = 0;
        match inner {
            // The cells near the centre first: their disks cover the widest arcs,
            // and when they cover the whole circle already (most circles, for large
            // radii) the outer cells cannot uncover any of it and are never visited.
            Some(inner) => {
                cells.for_each_near_in(c, inner, Region::Inner, |b, dx, dy| {
                    visit(b, dx, dy, &mut pieces, &mut buried)
                });
                if !buried {
                    pieces.sort_unstable_by(piece_order);
                    sorted = pieces.len();
                    if covers_all(&pieces) {
                        covered_early += 1;
                        continue;
                    }
                    cells.for_each_near_in(c, inner, Region::Outer, |b, dx, dy| {
                        visit(b, dx, dy, &mut pieces, &mut buried)
                    });
                }
            }
            None => cells.for_each_near(c, |b, dx, dy| visit(b, dx, dy, &mut pieces, &mut buried)),
        }
        if buried {
            continue;
        }
        if pieces.len() > sorted {
            pieces.sort_unstable_by(piece_order);
        }
        let arc = Arc::new(c[0], ra, lx);
        if pieces.is_empty() {
            total.add(arc.full());
            continue;
        }
        let (mut pos, mut at) = (0.0, EAST);
        for p in &pieces {
            if p.ps > pos {
                total.add(arc.between(at, false, p.s, p.ps >= 4.0));
            }
            if p.pe > pos {
                pos = p.pe;
                at = p.e;
            }
        }
        if pos < 4.0 {
            total.add(arc.between(at, false, EAST, true));
        }
    }
    // ℓ₀: union length of the chords on the line x = 0.
    line.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    let mut covered = Sum::default();
    let (mut lo, mut hi) = (0.0, -1.0);
    for &(s, e) in &line {
        if s > hi {
            if hi > lo {
                covered.add(hi - lo);
            }
            lo = s;
            hi = e;
        } else if e > hi {
            hi = e;
        }
    }
    if hi > lo {
        covered.add(hi - lo);
    }
    total.add(lx * covered.get());
    (total.get(), covered_early)
}

/// Examines neighbour b (radius rb, displacement (dx, dy)) of circle a: adds the
/// arc of a it covers, or marks a as buried (nothing is left to do then).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn consider(
    pieces: &mut Vec<Piece>,
    buried: &mut bool,
    a: usize,
    ra: f64,
    b: usize,
    rb: f64,
    dx: f64,
    dy: f64,
) {
    if b == a || *buried {
        return;
    }
    let s = ra + rb;
    let d2 = dx * dx + dy * dy;
    if d2 >= s * s {
        return; // disjoint or externally tangent
    }
    *buried = cover(pieces, a, b, ra, rb, [dx, dy], d2);
}

/// Adds the arc of circle a (radius ra) that neighbour b (radius rb, displacement
/// d, d2 = |d|² below (ra + rb)²) covers. Returns whether b covers all of circle a
/// (a buries it), so that a contributes no boundary at all.
#[inline]
fn cover(
    pieces: &mut Vec<Piece>,
    a: usize,
    b: usize,
    ra: f64,
    rb: f64,
    d: [f64; 2],
    d2: f64,
) -> bool {
    let [dx, dy] = d;
    if d2 == 0.0 && ra == rb {
        return b < a; // coincident twins: the first keeps the boundary
    }
    let d = sqrt(d2);
    if d + ra <= rb {
        return true; // inside b
    }
    if d + rb <= ra {
        return false; // b inside a: covers none of a's boundary
    }
    // The covered arc runs from the direction (dx, dy) rotated by −φ to it
    // rotated by +φ, cos φ ∝ q, sin φ ∝ k (both scaled by 2dρ_a).
    let q = d2 + ra * ra - rb * rb;
    let k2 = (d + ra + rb) * (ra + rb - d) * (d - ra + rb) * (d + ra - rb);
    let k = sqrt(if k2 > 0.0 { k2 } else { 0.0 });
    let sv = [dx * q + dy * k, dy * q - dx * k];
    let ev = [dx * q - dy * k, dy * q + dx * k];
    let (ps, pe) = (pseudo_angle(sv), pseudo_angle(ev));
    let w = if pe >= ps { pe - ps } else { pe - ps + 4.0 };
    // Width ≤ π (q ≥ 0) means pseudo-width ≤ 2, width > π means ≥ 2: a
    // width on the wrong side of that is a rounding wrap of a (nearly)
    // empty or (nearly) full arc.
    if q >= 0.0 && w > 3.0 {
        return false;
    }
    if q < 0.0 && w < 1.0 {
        return true;
    }
    if pe >= ps {
        pieces.push(Piece {
            ps,
            pe,
            s: sv,
            e: ev,
        });
    } else {
        pieces.push(Piece {
            ps,
            pe: 4.0,
            s: sv,
            e: EAST,
        });
        pieces.push(Piece {
            ps: 0.0,
            pe,
            s: EAST,
            e: ev,
        });
    }
    false
}

/// The order in which covered arcs are merged: by every field (start, end, then
/// the end's and the start's direction vectors, which the merge reads), so the merge
/// never depends on the order in which the arcs were found. Two arcs from one triple
/// point tie on the pseudo-angles and differ in the vectors.
fn piece_order(p: &Piece, q: &Piece) -> core::cmp::Ordering {
    p.ps.total_cmp(&q.ps)
        .then(p.pe.total_cmp(&q.pe))
        .then(p.e[0].total_cmp(&q.e[0]))
        .then(p.e[1].total_cmp(&q.e[1]))
        .then(p.s[0].total_cmp(&q.s[0]))
        .then(p.s[1].total_cmp(&q.s[1]))
}

/// Whether sorted arcs leave no gap on the circle, decided exactly as the merge in
/// `covered_area` would (no exposed arc, no closing arc); more arcs cannot open one.
fn covers_all(sorted: &[Piece]) -> bool {
    let mut pos = 0.0;
    for p in sorted {
        if p.ps > pos {
            return false;
        }
        if p.pe > pos {
            pos = p.pe;
        }
    }
    pos >= 4.0
}

#[inline(always)]
fn sqrt(x: f64) -> f64 {
    crate::math::sqrt(x)
}

const EAST: [f64; 2] = [1.0, 0.0];

/// A covered angular interval of one circle: pseudo-angles and the (unnormalised)
/// direction vectors of its ends.
#[derive(Clone, Copy)]
struct Piece {
    ps: f64,
    pe: f64,
    s: [f64; 2],
    e: [f64; 2],
}

/// A monotone stand-in for the polar angle of a nonzero vector, in [0, 4) for
/// angles in [0, 2π) ("diamond angle": one division, no transcendental). It maps
/// v and −v exactly 2 apart, so an arc wider than π has a pseudo-width above 2.
#[inline(always)]
fn pseudo_angle(v: [f64; 2]) -> f64 {
    let [x, y] = v;
    if y >= 0.0 {
        if x >= 0.0 {
            y / (x + y)
        } else {
            1.0 - x / (y - x)
        }
    } else if x < 0.0 {
        2.0 + y / (x + y)
    } else {
        3.0 + x / (x - y)
    }
}

/// Pushes the interval (s, e), e − s ≤ period, s ∈ (−period, period), as pieces
/// inside [0, period).
fn push_periodic(out: &mut Vec<(f64, f64)>, s: f64, e: f64, period: f64) {
    let shift = libm::floor(s / period) * period;
    let (s, e) = (s - shift, e - shift);
    if e > period {
        out.push((s, period));
        out.push((0.0, e - period));
    } else {
        out.push((s, e));
    }
}

/// ∫ w(X) n_x ds along arcs of one circle.
struct Arc {
    cx: f64,
    r: f64,
    lx: f64,
    /// The part of the circle left of x = 0: θ ∈ (π − ψ, π + ψ), with sin ψ.
    left: Option<(f64, f64)>,
    /// The part right of x = Lx: θ ∈ [0, ψ) ∪ (2π − ψ, 2π], with sin ψ.
    right: Option<(f64, f64)>,
}

/// A point on the circle: angle θ ∈ [0, 2π] and its sine and cosine.
#[derive(Clone, Copy)]
struct At {
    t: f64,
    s: f64,
    c: f64,
}

impl Arc {
    fn new(cx: f64, r: f64, lx: f64) -> Arc {
        // ψ = acos(δ/r), δ the distance to the line, taken as atan2 of the half
        // chord h = √((r − δ)(r + δ)) so that r·sin ψ equals the h of ℓ₀ to
        // rounding even for a circle that barely reaches the line (acos is
        // ill-conditioned there and would leave an O(√ε·r) mismatch).
        let cut = |delta: f64| {
            if delta < r {
                let h = sqrt((r - delta) * (r + delta));
                Some((libm::atan2(h, delta), h / r))
            } else {
                None
            }
        };
        let left = cut(cx);
        let right = cut(lx - cx);
        Arc {
            cx,
            r,
            lx,
            left,
            right,
        }
    }

    /// The point in direction v (any length); `end` maps the direction θ = 0 to 2π.
    #[inline]
    fn at(v: [f64; 2], end: bool) -> At {
        if v == EAST {
            return At {
                t: if end { TWO_PI } else { 0.0 },
                s: 0.0,
                c: 1.0,
            };
        }
        let n = sqrt(v[0] * v[0] + v[1] * v[1]);
        let mut t = libm::atan2(v[1], v[0]);
        if t < 0.0 {
            t += TWO_PI;
        }
        At {
            t,
            s: v[1] / n,
            c: v[0] / n,
        }
    }

    /// The whole circle: π r², plus −2 Lx r sin ψ if it crosses a side of the
    /// box, which the circle's chord in ℓ₀ cancels.
    fn full(&self) -> f64 {
        let zero = At {
            t: 0.0,
            s: 0.0,
            c: 1.0,
        };
        let two_pi = At {
            t: TWO_PI,
            s: 0.0,
            c: 1.0,
        };
        self.integral(zero, two_pi)
    }

    /// The arc from direction `from` counterclockwise to direction `to`.
    #[inline]
    fn between(&self, from: [f64; 2], from_end: bool, to: [f64; 2], to_end: bool) -> f64 {
        let a = Arc::at(from, from_end);
        let b = Arc::at(to, to_end || to == EAST);
        if b.t > a.t {
            self.integral(a, b)
        } else {
            0.0 // a rounding-level inversion of an empty gap
        }
    }

    /// The integral over θ ∈ [a, b] ⊂ [0, 2π].
    fn integral(&self, a: At, b: At) -> f64 {
        let r = self.r;
        // ∫ (c_x + r cos θ) cos θ r dθ
        let mut v =
            self.cx * r * (b.s - a.s) + r * r * (0.5 * (b.t - a.t) + 0.5 * (b.s * b.c - a.s * a.c));
        // w(X) = X + Lx where X < 0, X − Lx where X ≥ Lx: ± Lx ∫ n_x ds = ± Lx r Δsin θ.
        if let Some((psi, sp)) = self.left {
            v += self.lx * r * sin_over(a, b, (PI - psi, sp), (PI + psi, -sp));
        }
        if let Some((psi, sp)) = self.right {
            v -= self.lx
                * r
                * (sin_over(a, b, (0.0, 0.0), (psi, sp))
                    + sin_over(a, b, (TWO_PI - psi, -sp), (TWO_PI, 0.0)));
        }
        v
    }
}

/// sin(hi') − sin(lo') over the intersection [lo', hi'] of the arc [a, b] with the
/// angular interval [lo, hi] (given as (angle, sine) pairs).
#[inline]
fn sin_over(a: At, b: At, lo: (f64, f64), hi: (f64, f64)) -> f64 {
    let (t1, s1) = if a.t > lo.0 { (a.t, a.s) } else { lo };
    let (t2, s2) = if b.t < hi.0 { (b.t, b.s) } else { hi };
    if t2 > t1 {
        s2 - s1
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::cells::MAX_REACH;

    fn area(pts: &[[f64; 2]], l: [f64; 2], r: f64) -> f64 {
        let cells = CellList::new(pts, l, 2.0 * r, 1).unwrap();
        covered_area(&cells, l, |_| r)
    }

    fn lens(r: f64, d: f64) -> f64 {
        2.0 * r * r * libm::acos(d / (2.0 * r)) - 0.5 * d * libm::sqrt(4.0 * r * r - d * d)
    }

    /// Visiting the near cells first, and skipping the rest for circles they cover
    /// already, gives the one-pass area to the bit, in a fluid and in a clustered
    /// configuration, at radii where most circles are skipped.
    #[test]
    fn near_cells_first_changes_no_bit() {
        let l = [1.0, 1.0];
        let fluid = crate::observe::uniform_points(l, 2000, 3).unwrap();
        // Clusters: points gathered around 12 centres.
        let mut r = crate::random::Random::new(4);
        let clustered: Vec<[f64; 2]> = (0..2000)
            .map(|k| {
                let c = fluid[k % 12];
                let (dx, dy) = (0.08 * (r.uniform() - 0.5), 0.08 * (r.uniform() - 0.5));
                [
                    (c[0] + dx).rem_euclid(1.0) % 1.0,
                    (c[1] + dy).rem_euclid(1.0) % 1.0,
                ]
            })
            .collect();
        // Equal radii, and radii from 0.3 to 1 times the largest (small circles
        // buried inside large ones, found in the inner or the outer cells).
        let spread = |i: usize| 0.3 + 0.07 * ((i * 7919) % 11) as f64;
        for pts in [&fluid, &clustered] {
            for mixed in [false, true] {
                let mut most_skipped = 0.0f64;
                for &rad in &[0.002, 0.01, 0.02, 0.04, 0.08] {
                    let radius = |i: usize| if mixed { rad * spread(i) } else { rad };
                    let cells = CellList::new(pts, l, 2.0 * rad, 4).unwrap();
                    let (one_pass, none) = covered_area_in_passes(&cells, l, radius, None);
                    assert_eq!(none, 0);
                    for inner in 0..=MAX_REACH {
                        let (two, early) = covered_area_in_passes(&cells, l, radius, Some(inner));
                        assert_eq!(
                            two.to_bits(),
                            one_pass.to_bits(),
                            "r={rad} mixed={mixed} inner={inner}"
                        );
                        if inner == 1 {
                            most_skipped = most_skipped.max(early as f64 / pts.len() as f64);
                        }
                    }
                }
                // Measured: 0.5–0.7 with equal radii, 0.37 mixed (small circles
                // leave gaps that only the outer cells close).
                assert!(
                    most_skipped > if mixed { 0.3 } else { 0.5 },
                    "the early skip is exercised (mixed={mixed}): {most_skipped}"
                );
            }
        }
    }

    /// Two neighbours whose arcs of circle a start at one triple point and both run
    /// past east: the pieces tie on both pseudo-angles and the end vector and differ
    /// only in the start vector, which the merge reads. Found in either order (one
    /// pass, or the outer neighbour after the inner one), they give the same bits.
    #[test]
    fn arcs_from_one_triple_point_merge_in_either_order() {
        let l = [1.0, 1.0];
        let (a, ra) = ([0.5, 0.5], 0.05);
        let angle = -30f64.to_radians();
        let p = [a[0] + ra * angle.cos(), a[1] + ra * angle.sin()];
        let mut r = crate::random::Random::new(1);
        let mut ties = 0;
        for _ in 0..20_000 {
            // b1 in a's cell, b2 in the row below; both circles through p.
            let b1 = [
                a[0] + 0.012 * r.uniform(),
                a[1] + 0.01 * (r.uniform() - 0.5),
            ];
            let b2 = [
                a[0] + 0.06 + 0.015 * r.uniform(),
                a[1] - 0.016 - 0.004 * r.uniform(),
            ];
            let rad = [
                ra,
                libm::hypot(b1[0] - p[0], b1[1] - p[1]),
                libm::hypot(b2[0] - p[0], b2[1] - p[1]),
            ];
            let pts = [a, b1, b2];
            let cells = CellList::new(&pts, l, 2.0 * rad[0].max(rad[1]).max(rad[2]), 4).unwrap();
            let mut pieces = Vec::new();
            for b in [1, 2] {
                let d = [pts[b][0] - a[0], pts[b][1] - a[1]];
                let d2 = d[0] * d[0] + d[1] * d[1];
                if d2 < (ra + rad[b]) * (ra + rad[b]) {
                    cover(&mut pieces, 0, b, ra, rad[b], d, d2);
                }
            }
            let east: Vec<&Piece> = pieces.iter().filter(|q| q.pe == 4.0).collect();
            if !cells.has_outer(0)
                || east.len() != 2
                || east[0].ps != east[1].ps
                || east[0].s == east[1].s
            {
                continue;
            }
            ties += 1;
            let (one, _) = covered_area_in_passes(&cells, l, |i| rad[i], None);
            let (two, _) = covered_area_in_passes(&cells, l, |i| rad[i], Some(0));
            assert_eq!(
                one.to_bits(),
                two.to_bits(),
                "b1 {b1:?}, b2 {b2:?}: {one:e} vs {two:e}"
            );
            if ties == 200 {
                return;
            }
        }
        panic!("only {ties} tied pairs of arcs found");
    }

    #[test]
    fn single_and_pairs_anywhere_in_the_box() {
        let l = [1.0, 0.8];
        let r = 0.1;
        for &c in &[
            [0.5, 0.4],
            [0.0, 0.4],
            [0.95, 0.79],
            [0.02, 0.03],
            [0.999, 0.0],
        ] {
            let a = area(&[c], l, r);
            assert!((a - PI * r * r).abs() < 1e-15, "{c:?}: {a}");
        }
        // Two overlapping circles, straddling each edge and the corner.
        for &(p, q) in &[
            ([0.5, 0.4], [0.63, 0.4]),
            ([0.97, 0.4], [0.04, 0.45]),
            ([0.97, 0.78], [0.03, 0.02]),
        ] {
            let dx = crate::observe::disks::image(q[0] - p[0], l[0]);
            let dy = crate::observe::disks::image(q[1] - p[1], l[1]);
            let d = libm::sqrt(dx * dx + dy * dy);
            let want = 2.0 * PI * r * r - lens(r, d);
            let a = area(&[p, q], l, r);
            assert!((a - want).abs() < 1e-15, "{p:?} {q:?}: {a} vs {want}");
        }
        // Coincident twins count once; a tangent pair counts twice.
        let a = area(&[[0.3, 0.3], [0.3, 0.3]], l, r);
        assert!((a - PI * r * r).abs() < 1e-15);
        let a = area(&[[0.3, 0.3], [0.5, 0.3]], l, r);
        assert!((a - 2.0 * PI * r * r).abs() < 1e-15);
    }

    #[test]
    fn a_band_around_the_box_and_a_covered_box() {
        // Circles along y = 0.5 spaced 0.1 with r = 0.06 wrap around x.
        let l = [1.0, 1.0];
        let r = 0.06;
        let pts: Vec<[f64; 2]> = (0..10).map(|i| [i as f64 * 0.1 + 0.05, 0.5]).collect();
        let want = 10.0 * (PI * r * r - lens(r, 0.1));
        let a = area(&pts, l, r);
        assert!((a - want).abs() < 1e-14, "{a} vs {want}");
        // A dense square array of r = 0.2 at spacing 0.1 covers everything.
        let pts: Vec<[f64; 2]> = (0..100)
            .map(|i| [(i % 10) as f64 * 0.1, (i / 10) as f64 * 0.1])
            .collect();
        let a = area(&pts, l, 0.2);
        assert!((a - 1.0).abs() < 1e-14, "{a}");
    }
}
