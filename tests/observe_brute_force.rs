//! Every fast (cell-list, O(N)) metric against an O(N²) reference written here
//! from the documented definitions, on random configurations: hard-disk
//! (non-overlapping), ideal-gas (Poisson, overlapping) and bidisperse ones, in
//! square and rectangular boxes, with ranges up to nearly half the box.
//!
//! Counts (bonds, cluster labels and wrapping, neighbourhood counts, g(r) bins,
//! bullets passed) must agree exactly: both sides compute the same minimum-image
//! distances, so any difference is a pair the cell list missed or double counted.
//! Areas agree to rounding (relative 1e-12): the reference recomputes every
//! circle's exposed arcs from all N − 1 others. S(k) agrees to 1e-9 relative
//! (the reference uses std's sin/cos directly per wave vector).

use granular::observe::{self, Disks, PerDisk};
use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;

fn mi(d: f64, l: f64) -> f64 {
    if d > 0.5 * l {
        d - l
    } else if d < -0.5 * l {
        d + l
    } else {
        d
    }
}

fn disp(p: [f64; 2], q: [f64; 2], l: [f64; 2]) -> (f64, f64) {
    (mi(q[0] - p[0], l[0]), mi(q[1] - p[1], l[1]))
}

/// Random sequential addition of non-overlapping disks (candidates from the
/// crate's public uniform stream).
fn rsa(n: usize, l: [f64; 2], diam: &dyn Fn(usize) -> f64, seed: u64) -> Vec<[f64; 2]> {
    let cand = observe::uniform_points(l, 400 * n, seed).unwrap();
    let mut out: Vec<[f64; 2]> = Vec::new();
    for c in cand {
        let k = out.len();
        if k == n {
            break;
        }
        let ok = out.iter().enumerate().all(|(j, &p)| {
            let (dx, dy) = disp(c, p, l);
            let s = 0.5 * (diam(k) + diam(j));
            dx * dx + dy * dy >= s * s
        });
        if ok {
            out.push(c);
        }
    }
    assert_eq!(out.len(), n, "RSA did not fill");
    out
}

struct Config {
    name: &'static str,
    pos: Vec<[f64; 2]>,
    l: [f64; 2],
    d: Vec<f64>,
    mono: bool,
}

impl Config {
    fn disks(&self) -> Disks<'_> {
        if self.mono {
            Disks::new(&self.pos, self.l, self.d[0]).unwrap()
        } else {
            Disks::new(&self.pos, self.l, &self.d[..]).unwrap()
        }
    }
}

fn configs() -> Vec<Config> {
    let mut v = Vec::new();
    // Hard disks at ν ≈ 0.3 in a rectangular box.
    let l = [1.0, 0.8];
    let n = 500;
    let sigma = (0.3 * 4.0 * l[0] * l[1] / (PI * n as f64)).sqrt();
    v.push(Config {
        name: "hard disks, rectangular box",
        pos: rsa(n, l, &|_| sigma, 1),
        l,
        d: vec![sigma; n],
        mono: true,
    });
    // Ideal gas (overlapping) at ν = 0.5, square box.
    let l = [2.0, 2.0];
    let n = 700;
    let sigma = (0.5 * 4.0 * 4.0 / (PI * n as f64)).sqrt();
    v.push(Config {
        name: "Poisson",
        pos: observe::uniform_points(l, n, 2).unwrap(),
        l,
        d: vec![sigma; n],
        mono: true,
    });
    // Bidisperse 1 : 1.6 hard disks, ν ≈ 0.35.
    let l = [1.3, 1.0];
    let n = 400;
    let s = (0.35 * 4.0 * 1.3 / (PI * n as f64 * 0.5 * (1.0 + 2.56))).sqrt();
    let d: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { s } else { 1.6 * s })
        .collect();
    let dd = d.clone();
    v.push(Config {
        name: "bidisperse",
        pos: rsa(n, l, &move |i| dd[i], 3),
        l,
        d,
        mono: false,
    });
    // A configuration from the engine (elastic fluid, ρ* = 0.4).
    let mut sim = Simulation::new(&Scene::lattice(400, 0.4).seed(4).thermalise(3.0)).unwrap();
    assert_eq!(sim.advance_collisions(2000), Outcome::Reached);
    v.push(Config {
        name: "engine fluid",
        pos: sim.positions(),
        l: sim.box_size(),
        d: sim.diameters(),
        mono: true,
    });
    v
}

// ---- clusters ----------------------------------------------------------------

/// Labels by BFS in index order, with lifted (unwrapped) positions to detect
/// loops of nonzero winding.
/// (labels, sizes, per-cluster (wraps x, wraps y, winding rank), bonds).
type BruteClusters = (Vec<u32>, Vec<u32>, Vec<(bool, bool, u8)>, u64);

fn brute_clusters(c: &Config, s: f64) -> BruteClusters {
    let n = c.pos.len();
    let cut = |i: usize, j: usize| -> f64 {
        if c.mono {
            (1.0 + s) * c.d[0]
        } else {
            0.5 * (1.0 + s) * (c.d[i] + c.d[j])
        }
    };
    let mut adj = vec![Vec::new(); n];
    let mut bonds = 0;
    for i in 0..n {
        for j in i + 1..n {
            let (dx, dy) = disp(c.pos[i], c.pos[j], c.l);
            let k = cut(i, j);
            if dx * dx + dy * dy < k * k {
                adj[i].push((j, dx, dy));
                adj[j].push((i, -dx, -dy));
                bonds += 1;
            }
        }
    }
    let mut label = vec![u32::MAX; n];
    let mut lifted = vec![[0.0; 2]; n];
    let mut sizes = Vec::new();
    let mut wraps = Vec::new();
    for start in 0..n {
        if label[start] != u32::MAX {
            continue;
        }
        let id = sizes.len() as u32;
        label[start] = id;
        lifted[start] = c.pos[start];
        let mut queue = vec![start];
        let mut size = 0;
        let mut w: Vec<[i64; 2]> = Vec::new();
        while let Some(i) = queue.pop() {
            size += 1;
            for &(j, dx, dy) in &adj[i] {
                let want = [lifted[i][0] + dx, lifted[i][1] + dy];
                if label[j] == u32::MAX {
                    label[j] = id;
                    lifted[j] = want;
                    queue.push(j);
                } else {
                    let kx = ((want[0] - lifted[j][0]) / c.l[0]).round() as i64;
                    let ky = ((want[1] - lifted[j][1]) / c.l[1]).round() as i64;
                    if kx != 0 || ky != 0 {
                        w.push([kx, ky]);
                    }
                }
            }
        }
        let x = w.iter().any(|v| v[0] != 0);
        let y = w.iter().any(|v| v[1] != 0);
        let rank = if w.is_empty() {
            0
        } else if w.iter().any(|v| v[0] * w[0][1] - v[1] * w[0][0] != 0) {
            2
        } else {
            1
        };
        sizes.push(size);
        wraps.push((x, y, rank));
    }
    (label, sizes, wraps, bonds)
}

#[test]
fn clusters_match_brute_force_exactly() {
    let mut wrapped = 0;
    for c in configs() {
        for &s in &[0.0, 0.1, 0.3, 0.8] {
            let fast = observe::clusters(&c.disks(), s).unwrap();
            let (labels, sizes, wraps, bonds) = brute_clusters(&c, s);
            assert_eq!(fast.bonds, bonds, "{} s={s}: bonds", c.name);
            assert_eq!(fast.labels, labels, "{} s={s}: labels", c.name);
            assert_eq!(fast.sizes, sizes, "{} s={s}: sizes", c.name);
            let fw: Vec<(bool, bool, u8)> =
                fast.wrapping.iter().map(|w| (w.x, w.y, w.rank)).collect();
            assert_eq!(fw, wraps, "{} s={s}: wrapping", c.name);
            wrapped += wraps.iter().filter(|w| w.2 > 0).count();
            // Moments from the size list.
            let nc = sizes.len() as f64;
            for k in 1..=4u32 {
                let m: f64 = sizes
                    .iter()
                    .map(|&i| (i as f64).powi(k as i32))
                    .sum::<f64>()
                    / nc;
                assert!((fast.moment(k) / m - 1.0).abs() < 1e-12);
            }
            assert!((fast.moment(1) - c.pos.len() as f64 / nc).abs() < 1e-9);
        }
    }
    assert!(
        wrapped > 0,
        "some configuration must exercise wrapping clusters"
    );
}

// ---- neighbourhood -----------------------------------------------------------

#[test]
fn neighbourhood_counts_match_brute_force_exactly() {
    for c in configs() {
        let disks = c.disks();
        let half = disks.half_min_side();
        let dmax = disks.max_diameter();
        for &alpha in &[1.0, 2.5, 4.0, 7.0, 0.99 * half / dmax] {
            for central in [
                observe::CentralDisk::Counted,
                observe::CentralDisk::NotCounted,
            ] {
                let fast = observe::neighbourhood(&disks, alpha, central).unwrap();
                let own = (central == observe::CentralDisk::Counted) as u32;
                let n = c.pos.len();
                for i in 0..n {
                    let r = alpha * c.d[i];
                    let mut k = own;
                    for j in 0..n {
                        if j != i {
                            let (dx, dy) = disp(c.pos[i], c.pos[j], c.l);
                            if dx * dx + dy * dy < r * r {
                                k += 1;
                            }
                        }
                    }
                    assert_eq!(fast.counts[i], k, "{} alpha={alpha} disk {i}", c.name);
                }
                let h = fast.histogram();
                assert_eq!(h.iter().sum::<u64>(), n as u64);
            }
        }
    }
}

// ---- g(r) --------------------------------------------------------------------

#[test]
fn pair_histogram_matches_brute_force_exactly() {
    for c in configs() {
        let disks = c.disks();
        let half = disks.half_min_side();
        for &(r_min, r_max, bins) in &[(0.0, 0.3 * half, 37), (c.d[0], 0.999 * half, 200)] {
            let fast = observe::radial_distribution(&disks, r_min, r_max, bins).unwrap();
            let dr = (r_max - r_min) / bins as f64;
            let mut want = vec![0u64; bins];
            let n = c.pos.len();
            for i in 0..n {
                for j in i + 1..n {
                    let (dx, dy) = disp(c.pos[i], c.pos[j], c.l);
                    let d2 = dx * dx + dy * dy;
                    if d2 < r_max * r_max {
                        let d = d2.sqrt();
                        if d >= r_min {
                            let b = (((d - r_min) / dr) as usize).min(bins - 1);
                            want[b] += 1;
                        }
                    }
                }
            }
            assert_eq!(fast.pair_counts, want, "{} r_max={r_max}", c.name);
        }
    }
}

// ---- bullets -----------------------------------------------------------------

#[test]
fn bullet_counts_match_brute_force_exactly() {
    for c in configs() {
        let disks = c.disks();
        let dmax = disks.max_diameter();
        let sizes: Vec<f64> = [0.0, 0.2, 0.5, 1.0, 2.0, 4.0]
            .iter()
            .map(|s| s * dmax)
            .collect();
        let bullets = observe::uniform_points(c.l, 3000, 9).unwrap();
        let fast = observe::count_passing(&disks, &sizes, &bullets).unwrap();
        let mut want = vec![0u64; sizes.len()];
        for &p in &bullets {
            let mut h = f64::INFINITY;
            for (j, &q) in c.pos.iter().enumerate() {
                let (dx, dy) = disp(p, q, c.l);
                h = h.min((dx * dx + dy * dy).sqrt() - 0.5 * c.d[j]);
            }
            for (k, &s) in sizes.iter().enumerate() {
                want[k] += (h >= 0.5 * s) as u64;
            }
        }
        assert_eq!(fast, want, "{}", c.name);
        // The Monte Carlo wrapper uses exactly these bullets for seed 9.
        let mc = observe::anti_percolation_mc(
            &disks,
            &sizes,
            observe::MonteCarlo {
                bullets: 3000,
                seed: 9,
            },
        )
        .unwrap();
        assert_eq!(mc.iter().map(|e| e.passed).collect::<Vec<_>>(), want);
    }
}

// ---- exact union area ----------------------------------------------------------

/// The reference: exposed arcs of every circle against all N − 1 others, then the
/// cylinder form of Green's theorem (see the module doc of `union`), written
/// without the cell list.
fn brute_covered_area(pos: &[[f64; 2]], l: [f64; 2], r: &[f64]) -> f64 {
    let n = pos.len();
    let tau = 2.0 * PI;
    let mut total = 0.0;
    let mut chords: Vec<(f64, f64)> = Vec::new();
    for i in 0..n {
        let (c, ra) = (pos[i], r[i]);
        let dl = c[0].min(l[0] - c[0]);
        if dl < ra {
            let h = ((ra - dl) * (ra + dl)).sqrt();
            let (s, e) = (c[1] - h, c[1] + h);
            let sh = (s / l[1]).floor() * l[1];
            let (s, e) = (s - sh, e - sh);
            if e > l[1] {
                chords.push((s, l[1]));
                chords.push((0.0, e - l[1]));
            } else {
                chords.push((s, e));
            }
        }
        let mut cov: Vec<(f64, f64)> = Vec::new();
        let mut buried = false;
        for j in 0..n {
            if j == i {
                continue;
            }
            let (dx, dy) = disp(c, pos[j], l);
            let rb = r[j];
            let d2 = dx * dx + dy * dy;
            if d2 >= (ra + rb) * (ra + rb) {
                continue;
            }
            if d2 == 0.0 && ra == rb {
                buried |= j < i;
                continue;
            }
            let d = d2.sqrt();
            if d + ra <= rb {
                buried = true;
                break;
            }
            if d + rb <= ra {
                continue;
            }
            let beta = dy.atan2(dx);
            let cosphi = ((d2 + ra * ra - rb * rb) / (2.0 * d * ra)).clamp(-1.0, 1.0);
            let phi = cosphi.acos();
            let s = beta - phi;
            let sh = (s / tau).floor() * tau;
            let (s, e) = (s - sh, s - sh + 2.0 * phi);
            if e > tau {
                cov.push((s, tau));
                cov.push((0.0, e - tau));
            } else {
                cov.push((s, e));
            }
        }
        if buried {
            continue;
        }
        cov.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        let mut gaps = Vec::new();
        let mut pos_ = 0.0f64;
        for &(s, e) in &cov {
            if s > pos_ {
                gaps.push((pos_, s));
            }
            pos_ = pos_.max(e);
        }
        if pos_ < tau {
            gaps.push((pos_, tau));
        }
        for (t1, t2) in gaps {
            // ∫ w(X) cos θ ρ dθ by splitting at the lines x = 0 and x = Lx.
            let mut cuts = vec![t1, t2];
            for &xline in &[0.0, l[0]] {
                let u = (xline - c[0]) / ra;
                if u.abs() < 1.0 {
                    let a = u.acos();
                    for t in [a, tau - a] {
                        if t > t1 && t < t2 {
                            cuts.push(t);
                        }
                    }
                }
            }
            cuts.sort_by(|a, b| a.partial_cmp(b).unwrap());
            for w in cuts.windows(2) {
                let (a, b) = (w[0], w[1]);
                let mid = 0.5 * (a + b);
                let xm = c[0] + ra * mid.cos();
                let shift = -(xm / l[0]).floor() * l[0];
                let cx = c[0] + shift;
                total += cx * ra * (b.sin() - a.sin())
                    + ra * ra * (0.5 * (b - a) + 0.25 * ((2.0 * b).sin() - (2.0 * a).sin()));
            }
        }
    }
    chords.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    let mut len = 0.0;
    let (mut lo, mut hi) = (0.0, -1.0f64);
    for &(s, e) in &chords {
        if s > hi {
            if hi > lo {
                len += hi - lo;
            }
            lo = s;
            hi = e;
        } else {
            hi = hi.max(e);
        }
    }
    if hi > lo {
        len += hi - lo;
    }
    total + l[0] * len
}

#[test]
fn exact_uncovered_area_matches_brute_force_arcs_to_rounding() {
    for c in configs() {
        let disks = c.disks();
        let half = disks.half_min_side();
        let dmax = disks.max_diameter();
        for &sb in &[0.0, 0.3, 1.0, 3.0, 0.49 * half / dmax * 2.0 - 1.0] {
            let sigma_b = sb * dmax;
            if dmax + sigma_b >= half {
                continue;
            }
            let fast = observe::anti_percolation(&disks, sigma_b).unwrap();
            let radii: Vec<f64> = c.d.iter().map(|d| 0.5 * (d + sigma_b)).collect();
            let area = c.l[0] * c.l[1];
            let want = (1.0 - brute_covered_area(&c.pos, c.l, &radii) / area).clamp(0.0, 1.0);
            eprintln!(
                "{} σ_B = {sb:.2}σ: P = {fast:.6}, |fast − brute| = {:.1e}",
                c.name,
                (fast - want).abs()
            );
            assert!(
                (fast - want).abs() <= 1e-12,
                "{} sigma_b={sigma_b}: fast {fast} vs brute {want}",
                c.name
            );
        }
    }
}

/// Lens of two circles of radii a, b at distance d (|a − b| < d < a + b).
fn lens2(a: f64, b: f64, d: f64) -> f64 {
    let t1 = a * a * ((d * d + a * a - b * b) / (2.0 * d * a)).acos();
    let t2 = b * b * ((d * d + b * b - a * a) / (2.0 * d * b)).acos();
    let k = ((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)).sqrt();
    t1 + t2 - 0.5 * k
}

fn lens(r: f64, d: f64) -> f64 {
    2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt()
}

/// Independent of any arc code: when no point of the plane is covered three
/// times, |∪| = Σ π ρ² − Σ_pairs lens exactly (inclusion–exclusion).
#[test]
fn exact_uncovered_area_matches_inclusion_exclusion() {
    let l = [1.0, 1.0];
    let r = 0.004;
    let pts = observe::uniform_points(l, 2500, 17).unwrap();
    let overl = |p: [f64; 2], q: [f64; 2]| {
        let (dx, dy) = disp(p, q, l);
        dx * dx + dy * dy < 4.0 * r * r
    };
    // Keep disks overlapping at most one other.
    let keep: Vec<[f64; 2]> = pts
        .iter()
        .filter(|&&p| pts.iter().filter(|&&q| q != p && overl(p, q)).count() <= 1)
        .copied()
        .collect();
    let mut area = keep.len() as f64 * PI * r * r;
    let mut pairs = 0;
    for i in 0..keep.len() {
        for j in i + 1..keep.len() {
            if overl(keep[i], keep[j]) {
                let (dx, dy) = disp(keep[i], keep[j], l);
                area -= lens(r, (dx * dx + dy * dy).sqrt());
                pairs += 1;
            }
        }
    }
    assert!(
        pairs > 100,
        "too few overlapping pairs ({pairs}) to test anything"
    );
    let p = observe::uncovered_fraction(&keep, l, r).unwrap();
    eprintln!(
        "inclusion–exclusion, {pairs} lenses: |Δ| = {:.1e}",
        (p - (1.0 - area)).abs()
    );
    assert!((p - (1.0 - area)).abs() < 1e-13, "{p} vs {}", 1.0 - area);
}

// ---- S(k) --------------------------------------------------------------------

#[test]
fn structure_factor_matches_direct_sum() {
    for c in configs().into_iter().take(3) {
        let disks = c.disks();
        let k_max = 2.0 * PI / c.l[0].min(c.l[1]) * 6.0;
        let sk = observe::structure_factor(&disks, k_max).unwrap();
        assert!(!sk.is_empty());
        let mut count = 0;
        let (qx, qy) = (2.0 * PI / c.l[0], 2.0 * PI / c.l[1]);
        for nx in 0..=20i32 {
            for ny in -20..=20i32 {
                let k = [nx as f64 * qx, ny as f64 * qy];
                if (nx == 0 && ny <= 0) || k[0] * k[0] + k[1] * k[1] > k_max * k_max {
                    continue;
                }
                count += 1;
                let (mut re, mut im) = (0.0, 0.0);
                for p in &c.pos {
                    let ph = k[0] * p[0] + k[1] * p[1];
                    re += ph.cos();
                    im += ph.sin();
                }
                let want = (re * re + im * im) / c.pos.len() as f64;
                let got = sk
                    .iter()
                    .find(|s| s.n == [nx, ny])
                    .expect("wave vector listed");
                assert!(
                    (got.s - want).abs() <= 1e-9 * want.max(1.0),
                    "{} n=({nx},{ny}): {} vs {want}",
                    c.name,
                    got.s
                );
            }
        }
        assert_eq!(sk.len(), count, "{}: every wave vector once", c.name);
        let _ = PerDisk::All(1.0);
    }
}

/// Degenerate geometry, decided exactly: tangent chains, coincident twins, a disk
/// internally tangent to a larger one, disks touching the box edge, and three
/// circles through one point (triple point, zero triple overlap).
#[test]
fn exact_uncovered_area_handles_degenerate_geometry() {
    let l = [1.0, 1.0];
    let area = |pos: &[[f64; 2]], r: &[f64]| 1.0 - observe::uncovered_fraction(pos, l, r).unwrap();
    // Occupied sites of a grid of spacing 1/16 with radius 1/32 (every neighbour
    // pair tangent) and 1/16·√2/2 (diagonal pairs tangent, axis pairs overlap).
    let sites: Vec<[f64; 2]> = observe::uniform_points(l, 400, 23)
        .unwrap()
        .iter()
        .map(|p| [(p[0] * 16.0).floor() / 16.0, (p[1] * 16.0).floor() / 16.0])
        .collect();
    let mut uniq = sites.clone();
    uniq.sort_by(|a, b| a.partial_cmp(b).unwrap());
    uniq.dedup();
    for &r in &[1.0 / 32.0, 2f64.sqrt() / 32.0, 0.1] {
        let radii = vec![r; sites.len()];
        let fast = area(&sites, &radii);
        let brute = brute_covered_area(&sites, l, &radii);
        assert!((fast - brute).abs() < 1e-12, "r = {r}: {fast} vs {brute}");
        // Duplicated sites (coincident twins) change nothing.
        let once = area(&uniq, &vec![r; uniq.len()]);
        assert!((fast - once).abs() < 1e-13, "twins: {fast} vs {once}");
        if r == 1.0 / 32.0 {
            let want = uniq.len() as f64 * PI * r * r;
            assert!(
                (fast - want).abs() < 1e-13,
                "tangent grid: {fast} vs {want}"
            );
        }
    }
    // Internally tangent and nested disks: only the big one counts.
    let pos = [[0.5, 0.5], [0.6, 0.5], [0.5, 0.45]];
    let r = [0.2, 0.1, 0.05];
    assert!((area(&pos, &r) - PI * 0.04).abs() < 1e-15);
    // Disks whose edge touches x = 0 or y = 0 exactly, and one centred on x = 0.
    let pos = [[0.125, 0.5], [0.6, 0.125], [0.0, 0.8], [0.95, 0.45]];
    let r = [0.125, 0.125, 0.1, 0.1];
    // The last disk overlaps the first across x = 0 (distance √(0.175² + 0.05²)).
    let want = PI * (2.0 * 0.015625 + 0.02) - lens2(0.125, 0.1, (0.175f64.powi(2) + 0.0025).sqrt());
    let got = area(&pos, &r);
    assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    // Three circles through one point: |∪| = 3πρ² − 3 lens(ρ√3).
    let rho = 0.1;
    let o = [0.37, 0.61];
    let pos: Vec<[f64; 2]> = (0..3)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / 3.0 + 0.3;
            [o[0] + rho * t.cos(), o[1] + rho * t.sin()]
        })
        .collect();
    let want = 3.0 * PI * rho * rho - 3.0 * lens(rho, rho * 3f64.sqrt());
    let got = area(&pos, &[rho; 3]);
    assert!((got - want).abs() < 1e-14, "triple point: {got} vs {want}");
}
