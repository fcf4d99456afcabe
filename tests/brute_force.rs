//! The engine against a completely independent, naive O(N²) event-driven simulator.
//!
//! The reference below shares no code or structure with the engine: no cells, no
//! lazy disk states, no calendar, no rebasing. At every event it scans all pairs in all
//! nine periodic images with the quadratic formula (smaller root, in its
//! cancellation-free form c/(−b + √(b² − ac))), advances *every* disk to
//! the event, and applies the contact-velocity rule
//!   v₁' = v₁ − ½(1 + r)(k·g)k,  v₂' = v₂ + ½(1 + r)(k·g)k.
//!
//! Both are run from the same random, non-overlapping state (a simple LCG, random
//! sequential addition) and must produce the same sequence of colliding pairs
//! (unordered, in order), at times agreeing to 1e-9 relative.
//!
//! On the number of collisions compared: hard-disk dynamics is chaotic, and the two
//! simulators round differently (the reference moves all disks at each event, the
//! engine moves them lazily), so their trajectories separate by a factor of roughly
//! e per collision per particle from ~1e-16 (measured: ~1e-12 after 6 collisions per
//! particle, ~1e-9 after 14). We therefore compare 8 independent runs of 6 collisions
//! per particle each (816 collisions per law in all). With a correct engine the worst
//! time disagreement measured was ~6e-12, except one slow, nearly grazing re-collision
//! (r = 0.8, seed 106, collision #107) at 2.6e-10, still below the 1e-9 tolerance; any
//! real difference (a missed or spurious collision, a wrong image, a wrong velocity
//! update) changes the pair sequence at once.

use granular::{Event, Outcome, Restitution, Scene, Simulation, State};

/// A 64-bit linear congruential generator (Knuth's MMIX constants).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// N disks of diameter 1 placed at random (rejecting any closer than 1.001 in the
/// minimum image) in an L × L box, velocities uniform in [−1, 1]².
fn random_state(n: usize, l: f64, seed: u64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut rng = Lcg(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x1234_5678);
    let mut pos: Vec<[f64; 2]> = Vec::with_capacity(n);
    let mut tries = 0;
    while pos.len() < n {
        tries += 1;
        assert!(tries < 1_000_000, "could not place the disks");
        let p = [rng.next() * l, rng.next() * l];
        if p[0] >= l || p[1] >= l {
            continue;
        }
        let ok = pos.iter().all(|q| {
            let dx = min_image(p[0] - q[0], l);
            let dy = min_image(p[1] - q[1], l);
            dx * dx + dy * dy > 1.001 * 1.001
        });
        if ok {
            pos.push(p);
        }
    }
    let vel = (0..n)
        .map(|_| [2.0 * rng.next() - 1.0, 2.0 * rng.next() - 1.0])
        .collect();
    (pos, vel)
}

fn min_image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// The naive reference simulator (σ = 1, equal masses).
struct Naive {
    l: f64,
    r: f64,
    t: f64,
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
}

impl Naive {
    /// Time until disks i and j (j seen shifted by (sx, sy) box lengths) touch, if ever.
    fn pair_time(&self, i: usize, j: usize, sx: f64, sy: f64) -> Option<f64> {
        let rx = self.pos[i][0] - (self.pos[j][0] + sx * self.l);
        let ry = self.pos[i][1] - (self.pos[j][1] + sy * self.l);
        let gx = self.vel[i][0] - self.vel[j][0];
        let gy = self.vel[i][1] - self.vel[j][1];
        let a = gx * gx + gy * gy;
        let b = rx * gx + ry * gy;
        let c = rx * rx + ry * ry - 1.0;
        if b >= 0.0 || a == 0.0 {
            return None;
        }
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        // The smaller root (−b − √disc)/a, written as c/(−b + √disc) (the same number;
        // the textbook form loses digits to cancellation when c is small).
        Some((c / (-b + disc.sqrt())).max(0.0))
    }

    /// Runs to the next collision and returns (i, j, time).
    fn next_collision(&mut self) -> (usize, usize, f64) {
        let n = self.pos.len();
        let mut best: Option<(f64, usize, usize, f64, f64)> = None;
        for i in 0..n {
            for j in (i + 1)..n {
                for sx in [-1.0, 0.0, 1.0] {
                    for sy in [-1.0, 0.0, 1.0] {
                        if let Some(dt) = self.pair_time(i, j, sx, sy) {
                            if best.is_none_or(|b| dt < b.0) {
                                best = Some((dt, i, j, sx, sy));
                            }
                        }
                    }
                }
            }
        }
        let (dt, i, j, sx, sy) = best.expect("the reference gas always has a next collision");
        // Advance every disk to the event, keeping positions in the box.
        for k in 0..n {
            for c in 0..2 {
                let x = self.pos[k][c] + self.vel[k][c] * dt;
                self.pos[k][c] = x.rem_euclid(self.l);
            }
        }
        self.t += dt;
        // Contact geometry: the shift found at prediction may change by a wrap; recompute
        // the minimum image, which is the touching one (|r| = 1 < L/2).
        let rx = min_image(self.pos[i][0] - self.pos[j][0], self.l);
        let ry = min_image(self.pos[i][1] - self.pos[j][1], self.l);
        let _ = (sx, sy);
        let d = (rx * rx + ry * ry).sqrt();
        let (kx, ky) = (rx / d, ry / d);
        let gx = self.vel[i][0] - self.vel[j][0];
        let gy = self.vel[i][1] - self.vel[j][1];
        let kg = kx * gx + ky * gy;
        let f = 0.5 * (1.0 + self.r) * kg;
        self.vel[i][0] -= f * kx;
        self.vel[i][1] -= f * ky;
        self.vel[j][0] += f * kx;
        self.vel[j][1] += f * ky;
        (i, j, self.t)
    }
}

/// The engine's first `k` collisions: (lower index, higher index, time).
fn engine_collisions(sim: &mut Simulation, k: usize) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::with_capacity(k);
    let mut events = 0u64;
    while out.len() < k {
        let st = sim.step();
        assert_eq!(
            st.outcome,
            Outcome::Reached,
            "engine outcome {:?} after {} collisions",
            st.outcome,
            out.len()
        );
        events += 1;
        assert!(events < 100_000_000, "engine made no progress");
        if let Some(Event::Collision { a, b }) = st.event {
            out.push((a.min(b), a.max(b), sim.time()));
        }
    }
    out
}

fn compare(n: usize, rho: f64, r: f64, seed: u64, collisions: usize) {
    let l = (n as f64 / rho).sqrt();
    let (pos, vel) = random_state(n, l, seed);
    let law = if r == 1.0 {
        Restitution::Elastic
    } else {
        Restitution::ContactVelocity(r)
    };
    let scene = Scene::given(
        [l, l],
        State {
            positions: pos.clone(),
            velocities: vel.clone(),
            diameters: None,
            masses: None,
            diameter: 1.0,
            mass: 1.0,
        },
    )
    .restitution(law);
    let mut sim = Simulation::new(&scene).expect("valid random state");
    let got = engine_collisions(&mut sim, collisions);

    let mut naive = Naive {
        l,
        r,
        t: 0.0,
        pos,
        vel,
    };
    for (idx, &(a, b, t)) in got.iter().enumerate() {
        let (i, j, tn) = naive.next_collision();
        assert_eq!(
            (a, b),
            (i, j),
            "N = {n}, r = {r}, seed {seed}: collision #{idx} differs: engine {a}-{b} at {t}, reference {i}-{j} at {tn}"
        );
        assert!(
            (t - tn).abs() <= 1e-9 * tn,
            "N = {n}, r = {r}, seed {seed}: collision #{idx} ({a}-{b}) at {t}, reference {tn} (relative {:e})",
            (t - tn).abs() / tn
        );
    }
}

/// (N, seed) of the independent runs: 3·(16 + 24 + 32 + 5·40) = 816 collisions per law.
const RUNS: [(usize, u64); 8] = [
    (16, 1),
    (24, 2),
    (32, 3),
    (40, 4),
    (40, 5),
    (40, 6),
    (40, 7),
    (40, 8),
];
/// 3 N collisions = 6 collisions per particle per run (see the module comment).
const COLLISIONS_PER_DISK: usize = 3;

#[test]
fn elastic_collision_sequence_matches_naive_reference() {
    for (n, seed) in RUNS {
        compare(n, 0.3, 1.0, seed, COLLISIONS_PER_DISK * n);
    }
}

#[test]
fn inelastic_r08_collision_sequence_matches_naive_reference() {
    for (n, seed) in RUNS {
        compare(n, 0.3, 0.8, seed + 100, COLLISIONS_PER_DISK * n);
    }
}

/// Between events every disk flies freely, and an event changes the velocities of its
/// own disks only: checked after every one of ~60 000 events of a 400-disk gas, across
/// several clock rebases (where the engine renumbers its internal storage), so the
/// host's disk numbers in events and observers must stay consistent. Each reported
/// collision pair must be at contact. Tolerances: free flight to 1e-9 (a few roundings
/// of O(1) coordinates), contact to 1e-9 σ.
#[test]
fn observed_state_is_consistent_with_reported_events_across_rebases() {
    const N: usize = 400;
    let scene = Scene::lattice(N, 0.3)
        .seed(21)
        .thermalise(2.0)
        .restitution(Restitution::ContactVelocity(0.9));
    let mut sim = Simulation::new(&scene).unwrap();
    let [lx, ly] = sim.box_size();
    let sigma = sim.diameters()[0];
    let mut p0 = sim.positions();
    let mut v0 = sim.velocities();
    let mut t0 = sim.time();
    let close = |a: f64, b: f64, l: f64| min_image(a - b, l).abs() <= 1e-9;
    for _ in 0..60_000 {
        let st = sim.step();
        assert_eq!(st.outcome, Outcome::Reached);
        let (p1, v1, t1) = (sim.positions(), sim.velocities(), sim.time());
        let movers: Vec<usize> = match st.event {
            Some(Event::Collision { a, b }) => {
                assert_ne!(a, b);
                let dx = min_image(p1[a][0] - p1[b][0], lx);
                let dy = min_image(p1[a][1] - p1[b][1], ly);
                let d = (dx * dx + dy * dy).sqrt();
                assert!(
                    (d / sigma - 1.0).abs() <= 1e-9,
                    "collision {a}-{b} at distance {d}, σ = {sigma}"
                );
                vec![a, b]
            }
            Some(_) => vec![],
            None => panic!("no event"),
        };
        for i in 0..N {
            if !movers.contains(&i) {
                assert_eq!(v1[i], v0[i], "disk {i} changed velocity in {:?}", st.event);
            }
            let dt = t1 - t0;
            assert!(
                close(p1[i][0], p0[i][0] + v0[i][0] * dt, lx)
                    && close(p1[i][1], p0[i][1] + v0[i][1] * dt, ly),
                "disk {i} left free flight at {:?}: {:?} → {:?}",
                st.event,
                p0[i],
                p1[i]
            );
        }
        (p0, v0, t0) = (p1, v1, t1);
    }
    assert!(sim.counters().rebases >= 3, "{:?}", sim.counters());
}
