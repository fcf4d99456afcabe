//! Helpers shared by the integration tests (each test crate uses some of them).
#![allow(dead_code)]

use granular::Simulation;

mod sizes;
#[allow(unused_imports)] // not every test binary uses it
pub use sizes::bidisperse;

/// Minimum-image displacement in a periodic box of side `l`.
pub fn min_image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// The separation along an axis: minimum image if periodic, plain between walls.
pub fn separation(d: f64, l: f64, periodic: bool) -> f64 {
    if periodic {
        min_image(d, l)
    } else {
        d
    }
}

/// Which axes of the simulation are periodic.
pub fn periodic_axes(s: &Simulation) -> [bool; 2] {
    let w = s.walls();
    [w.x.is_none(), w.y.is_none()]
}

/// The smallest distance from a disk's rim to a wall, in diameters (+∞ without
/// walls): negative would mean a disk reaching through a wall.
pub fn wall_clearance(s: &Simulation) -> f64 {
    let p = s.positions();
    let d = s.diameters();
    let [lx, ly] = s.box_size();
    let per = periodic_axes(s);
    let mut worst = f64::INFINITY;
    for (q, &di) in p.iter().zip(&d) {
        for (axis, l) in [(0, lx), (1, ly)] {
            if !per[axis] {
                let gap = (q[axis] - 0.5 * di).min(l - 0.5 * di - q[axis]);
                worst = worst.min(gap / di);
            }
        }
    }
    worst
}

/// The displacement from j to i: minimum image along periodic axes, plain between
/// walls, and across a Lees–Edwards boundary (offset δ) from the slid image.
pub fn displacement(
    pi: [f64; 2],
    pj: [f64; 2],
    l: [f64; 2],
    per: [bool; 2],
    delta: f64,
) -> (f64, f64) {
    let mut dy = pi[1] - pj[1];
    let mut dx = pi[0] - pj[0];
    if per[1] {
        let k = (dy / l[1]).round();
        dy -= k * l[1];
        dx -= k * delta;
    }
    (separation(dx, l[0], per[0]), dy)
}

/// Smallest centre distance over contact distance, by brute force over all pairs.
pub fn closest_pair_ratio(s: &Simulation) -> f64 {
    let p = s.positions();
    let d = s.diameters();
    let [lx, ly] = s.box_size();
    let per = periodic_axes(s);
    let delta = s.shear_offset();
    let mut worst = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            let (dx, dy) = displacement(p[i], p[j], [lx, ly], per, delta);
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
    let per = periodic_axes(s);
    if s.shear_rate() != 0.0 {
        // The slid images break the cell sweep's wrap: all pairs instead.
        return closest_pair_ratio(s);
    }
    // Cells at least σ wide (so a closer pair shares a 3×3 block), and no more
    // of them per side than √N: a dilute gas gets wide cells, not millions.
    let cap = (p.len() as f64).sqrt().ceil() as usize;
    let (mx, my) = (
        ((lx / sigma).floor() as usize).clamp(1, cap.max(1)),
        ((ly / sigma).floor() as usize).clamp(1, cap.max(1)),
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
                        let dx = separation(q[0] - p[ju][0], lx, per[0]);
                        let dy = separation(q[1] - p[ju][1], ly, per[1]);
                        worst = worst.min((dx * dx + dy * dy).sqrt() / sigma);
                    }
                    j = next[ju];
                }
            }
        }
    }
    worst
}

/// Advances `s` until `collisions` more collisions have happened (or another
/// outcome ends it, or `budget` events are spent: `BudgetExhausted`), `every`
/// events at a time, and after each stretch checks the whole configuration: no
/// pair closer than contact (1 − 1e-9), every position and velocity finite. With
/// `every` = 1 that is after every event. A lost collision lets two disks pass
/// through each other and separate again, so a check at the end alone would miss
/// it; the pair overlaps for about the mean free time, during which the gas
/// processes of order N events, so `every` up to about N still sees every such
/// overlap (docs/validation.md, "No overlap, every event").
#[allow(dead_code)]
pub fn advance_checked(
    s: &mut Simulation,
    collisions: u64,
    budget: u64,
    every: u64,
) -> granular::Outcome {
    let target = s.collisions() + collisions;
    let d = s.diameters();
    let mono = d.iter().all(|&x| x == d[0]);
    let mut spent = 0u64;
    loop {
        let stretch = every.min(budget - spent);
        let outcome = s.advance_collisions_bounded(target - s.collisions(), stretch);
        // A stretch that ran out of budget processed exactly `stretch` events; any
        // other outcome ends the loop below.
        spent += stretch;
        let ratio = if mono {
            closest_pair_ratio_cells(s)
        } else {
            closest_pair_ratio(s)
        };
        assert!(
            ratio >= 1.0 - 1e-9,
            "after {spent} events (t = {}): closest pair at {ratio} contact distances",
            s.time()
        );
        let clearance = wall_clearance(s);
        assert!(
            clearance >= -1e-9,
            "after {spent} events (t = {}): a disk reaches {clearance} diameters into a wall",
            s.time()
        );
        for (i, (p, v)) in s.positions().iter().zip(s.velocities()).enumerate() {
            assert!(
                p.iter().chain(v.iter()).all(|x| x.is_finite()),
                "after {spent} events: disk {i} not finite"
            );
        }
        match outcome {
            granular::Outcome::BudgetExhausted if spent < budget => continue,
            other => return other,
        }
    }
}

/// The report is a real collapse, judged without the detector: a twin of the run
/// whose detector would need 65535 stalls in a row (it reports nothing in the
/// stretch compared, and the detector never changes the trajectory) reaches the reported collision with
/// the same bits, and its last (up to) 1000 collisions before it took a time that is
/// vanishing against the gas's mean interval between collisions, 2/(N ω), among a
/// small group of disks (docs/validation.md, "Inelastic collapse").
#[allow(dead_code)]
pub fn collapse_is_real(scene: &granular::Scene, sim: &Simulation) {
    use granular::{EngineOptions, Outcome};
    let n = sim.n();
    let mut twin = Simulation::new(&scene.clone().options(EngineOptions {
        collapse_limit: u16::MAX,
        ..scene.options
    }))
    .unwrap();
    let at = sim.collisions();
    // The last k collisions (k = 1000, or half of them for a prompt collapse).
    let k = (at / 2).min(1000);
    assert!(k >= 200, "collapse after only {at} collisions");
    assert_eq!(twin.advance_collisions(at - k), Outcome::Reached);
    let (t_before, c_before) = (twin.time(), twin.collisions());
    // The gas's own pace before the burst: collisions per unit time per disk.
    let omega = 2.0 * c_before as f64 / (n as f64 * t_before);
    let mut disks = std::collections::BTreeSet::new();
    while twin.collisions() < at {
        let step = twin.step();
        assert_eq!(step.outcome, Outcome::Reached);
        if let Some(granular::Event::Collision { a, b }) = step.event {
            disks.insert(a);
            disks.insert(b);
        }
    }
    assert_eq!(
        twin.state_hash(),
        sim.state_hash(),
        "the detector changed the run"
    );
    let burst_time = twin.time() - t_before;
    let interval = 2.0 / (n as f64 * omega);
    // (A gas collapsed from the start, t = 0 throughout, has no pace: its burst
    // must take no time at all.)
    assert!(
        burst_time < 1e-3 * k as f64 * interval || (t_before == 0.0 && burst_time == 0.0),
        "{k} collisions took {burst_time:e}, {:e} mean intervals",
        burst_time / interval
    );
    assert!(
        disks.len() < n.div_ceil(10),
        "{} disks took part",
        disks.len()
    );
}

/// Gauss–Legendre nodes and weights on [a, b] (Newton's iteration on P_n from the
/// usual initial guesses), for the theories the tests integrate.
pub fn gauss_legendre(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * w)
        })
        .collect()
}
