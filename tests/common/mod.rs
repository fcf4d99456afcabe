//! Helpers shared by the integration tests (each test crate uses some of them).
#![allow(dead_code)]

use granular::Simulation;

/// Minimum-image displacement in a periodic box of side `l`.
pub fn min_image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// Smallest centre distance over contact distance, by brute force over all pairs.
pub fn closest_pair_ratio(s: &Simulation) -> f64 {
    let p = s.positions();
    let d = s.diameters();
    let [lx, ly] = s.box_size();
    let mut worst = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            let dx = min_image(p[i][0] - p[j][0], lx);
            let dy = min_image(p[i][1] - p[j][1], ly);
            worst = worst.min((dx * dx + dy * dy).sqrt() / (0.5 * (d[i] + d[j])));
        }
    }
    worst
}

/// As [`closest_pair_ratio`], in O(N) through a cell sweep (monodisperse scenes).
#[allow(dead_code)]
pub fn closest_pair_ratio_cells(s: &Simulation) -> f64 {
    let p = s.positions();
    let sigma = s.diameters()[0];
    let [lx, ly] = s.box_size();
    let (mx, my) = (
        ((lx / sigma).floor() as usize).max(1),
        ((ly / sigma).floor() as usize).max(1),
    );
    let (wx, wy) = (lx / mx as f64, ly / my as f64);
    let mut head = vec![u32::MAX; mx * my];
    let mut next = vec![u32::MAX; p.len()];
    let cell = |q: &[f64; 2]| {
        (
            ((q[0] / wx) as usize).min(mx - 1),
            ((q[1] / wy) as usize).min(my - 1),
        )
    };
    for (i, q) in p.iter().enumerate() {
        let (cx, cy) = cell(q);
        next[i] = head[cy * mx + cx];
        head[cy * mx + cx] = i as u32;
    }
    let mut worst = f64::INFINITY;
    for (i, q) in p.iter().enumerate() {
        let (cx, cy) = cell(q);
        for oy in [my - 1, 0, 1] {
            for ox in [mx - 1, 0, 1] {
                let mut j = head[((cy + oy) % my) * mx + (cx + ox) % mx];
                while j != u32::MAX {
                    let ju = j as usize;
                    if ju > i {
                        let dx = min_image(q[0] - p[ju][0], lx);
                        let dy = min_image(q[1] - p[ju][1], ly);
                        worst = worst.min((dx * dx + dy * dy).sqrt() / sigma);
                    }
                    j = next[ju];
                }
            }
        }
    }
    worst
}

/// A 1:1 mixture of diameters σ and 1.4σ with masses proportional to the area, as
/// per-disk sizes for a lattice scene.
#[allow(dead_code)]
pub fn bidisperse(n: usize, sigma: f64) -> granular::Sizes {
    let diameters: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { sigma } else { 1.4 * sigma })
        .collect();
    let masses = diameters
        .iter()
        .map(|d| (d / sigma) * (d / sigma))
        .collect();
    granular::Sizes::PerDisk { diameters, masses }
}

/// Advances `s` until `collisions` more collisions have happened (or another
/// outcome ends it, or `budget` events are spent: `BudgetExhausted`), one event at
/// a time, and after every `every`-th event checks the whole configuration: no pair
/// closer than contact (1 − 1e-9), every position and velocity finite. A lost
/// collision lets two disks pass through each other and separate again, so a check
/// at the end alone would miss it; the pair overlaps for about the mean free time,
/// during which the gas processes of order N events (docs/validation.md, "No
/// overlap, every event").
#[allow(dead_code)]
pub fn advance_checked(
    s: &mut Simulation,
    collisions: u64,
    budget: u64,
    every: u64,
) -> granular::Outcome {
    let target = s.collisions() + collisions;
    let mono = s.diameters().iter().all(|&d| d == s.diameters()[0]);
    for event in 1..=budget {
        if s.collisions() >= target {
            return granular::Outcome::Reached;
        }
        let step = s.step();
        if event % every == 0 || step.outcome != granular::Outcome::Reached {
            let ratio = if mono {
                closest_pair_ratio_cells(s)
            } else {
                closest_pair_ratio(s)
            };
            assert!(
                ratio >= 1.0 - 1e-9,
                "after event {event} ({:?}) at t = {}: closest pair at {ratio} contact distances",
                step.event,
                s.time()
            );
            for (i, (p, v)) in s.positions().iter().zip(s.velocities()).enumerate() {
                assert!(
                    p.iter().chain(v.iter()).all(|x| x.is_finite()),
                    "after event {event}: disk {i} not finite"
                );
            }
        }
        if step.outcome != granular::Outcome::Reached {
            return step.outcome;
        }
    }
    if s.collisions() >= target {
        granular::Outcome::Reached
    } else {
        granular::Outcome::BudgetExhausted
    }
}
