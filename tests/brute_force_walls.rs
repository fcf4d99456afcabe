//! The engine against a naive O(N²) reference for walls and gravity.
//!
//! The reference shares no code with the engine: no cells, no lazy states, no
//! calendar. A box with hard walls on both axes (restitution e_w) and gravity
//! (gx, gy). At every event it computes, from the present state of every disk,
//! every pair's contact time (their relative motion is a straight line, since both
//! fall alike: the smaller root of |r + g t|² = σ², cancellation-free) and every
//! disk's contact time with each of the four walls (the first positive root of
//! x(t) = σ/2 or L − σ/2 under constant acceleration, by the quadratic formula in
//! its stable form), advances *every* disk to the earliest, and applies the
//! contact-velocity rule with restitution r (pairs) or reverses and scales the
//! normal velocity (walls). The engine must give the same sequence of events
//! (colliding pairs and wall contacts, in order), at times agreeing to 1e-9.

use granular::{Event, Outcome, Restitution, Scene, Simulation, State, WallPair};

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

#[derive(Debug, PartialEq, Clone, Copy)]
enum Ev {
    Pair(usize, usize),
    Wall(usize),
}

struct Reference {
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    l: [f64; 2],
    g: [f64; 2],
    r: f64,
    e_wall: f64,
    t: f64,
    /// The last event's participants: a pair is not tested again until either
    /// changes velocity by another event (it recedes), a wall contact not at zero
    /// time.
    last: Option<Ev>,
}

/// First t ≥ 0 with p + u t + ½ a t² = b at which the disk moves into the wall
/// (`up`: the wall is above, so the velocity there must be positive). A root where
/// it moves away (the contact just processed, at t ≈ 0) does not count.
fn wall_time(p: f64, u: f64, a: f64, b: f64, up: bool) -> f64 {
    let c = p - b;
    let into = |t: f64| {
        let v = u + a * t;
        if up {
            v > 0.0
        } else {
            v < 0.0
        }
    };
    let roots = if a == 0.0 {
        [if u != 0.0 { -c / u } else { f64::INFINITY }, f64::INFINITY]
    } else {
        let disc = u * u - 2.0 * a * c;
        if disc < 0.0 {
            return f64::INFINITY;
        }
        let q = -(u + u.signum() * disc.sqrt());
        // Roots of ½a t² + u t + c: q/a and 2c/q (the stable pair).
        [q / a, if q != 0.0 { 2.0 * c / q } else { f64::INFINITY }]
    };
    roots
        .into_iter()
        .filter(|&t| t >= 0.0 && into(t))
        .fold(f64::INFINITY, f64::min)
}

impl Reference {
    fn next(&self) -> (f64, Ev) {
        let n = self.x.len();
        let mut best = (f64::INFINITY, Ev::Wall(usize::MAX));
        for i in 0..n {
            for j in 0..i {
                if self.last == Some(Ev::Pair(j, i)) {
                    continue;
                }
                let dx = [self.x[i][0] - self.x[j][0], self.x[i][1] - self.x[j][1]];
                let dv = [self.v[i][0] - self.v[j][0], self.v[i][1] - self.v[j][1]];
                let b = dx[0] * dv[0] + dx[1] * dv[1];
                if b >= 0.0 {
                    continue;
                }
                let c = dx[0] * dx[0] + dx[1] * dx[1] - 1.0;
                let a = dv[0] * dv[0] + dv[1] * dv[1];
                let disc = b * b - a * c;
                if disc <= 0.0 {
                    continue;
                }
                let t = c / (-b + disc.sqrt());
                if t < best.0 {
                    best = (t, Ev::Pair(j, i));
                }
            }
            for axis in 0..2 {
                for (b, up) in [(0.5, false), (self.l[axis] - 0.5, true)] {
                    let t = wall_time(self.x[i][axis], self.v[i][axis], self.g[axis], b, up);
                    if t < best.0 {
                        best = (t, Ev::Wall(i));
                    }
                }
            }
        }
        best
    }

    fn advance(&mut self) -> (f64, Ev) {
        let (dt, ev) = self.next();
        for (x, v) in self.x.iter_mut().zip(self.v.iter_mut()) {
            for a in 0..2 {
                x[a] += v[a] * dt + 0.5 * self.g[a] * dt * dt;
                v[a] += self.g[a] * dt;
            }
        }
        self.t += dt;
        match ev {
            Ev::Pair(j, i) => {
                let dx = [self.x[i][0] - self.x[j][0], self.x[i][1] - self.x[j][1]];
                let d2 = dx[0] * dx[0] + dx[1] * dx[1];
                let dv = [self.v[i][0] - self.v[j][0], self.v[i][1] - self.v[j][1]];
                let f = 0.5 * (1.0 + self.r) * (dx[0] * dv[0] + dx[1] * dv[1]) / d2;
                for (a, &d) in dx.iter().enumerate() {
                    self.v[i][a] -= f * d;
                    self.v[j][a] += f * d;
                }
            }
            Ev::Wall(i) => {
                for a in 0..2 {
                    let p = self.x[i][a];
                    let toward = if p < 0.5 * self.l[a] {
                        -self.v[i][a]
                    } else {
                        self.v[i][a]
                    };
                    let near = p.min(self.l[a] - p) - 0.5;
                    if near.abs() < 1e-9 && toward > 0.0 {
                        self.v[i][a] *= -self.e_wall;
                    }
                }
            }
        }
        self.last = Some(ev);
        (self.t, ev)
    }
}

fn run(seed: u64, n: usize, l: [f64; 2], g: [f64; 2], r: f64, e_wall: f64, events: usize) {
    let mut rng = Lcg(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0xabcd);
    let mut x: Vec<[f64; 2]> = Vec::new();
    while x.len() < n {
        let p = [
            0.5 + rng.next() * (l[0] - 1.0),
            0.5 + rng.next() * (l[1] - 1.0),
        ];
        if x.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 1.001) {
            x.push(p);
        }
    }
    let v: Vec<[f64; 2]> = (0..n)
        .map(|_| [2.0 * rng.next() - 1.0, 2.0 * rng.next() - 1.0])
        .collect();
    let state = State {
        positions: x.clone(),
        velocities: v.clone(),
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 1.0,
    };
    let scene = Scene::given(l, state)
        .walls_x(Some(WallPair::hard(e_wall)))
        .walls_y(Some(WallPair::hard(e_wall)))
        .gravity(g)
        .restitution(Restitution::ContactVelocity(r));
    let mut sim = Simulation::new(&scene).unwrap();
    let mut reference = Reference {
        x,
        v,
        l,
        g,
        r,
        e_wall,
        t: 0.0,
        last: None,
    };
    let mut seen = 0;
    while seen < events {
        let step = sim.step();
        assert_eq!(step.outcome, Outcome::Reached);
        let ev = match step.event {
            Some(Event::Collision { a, b }) => Ev::Pair(a.min(b), a.max(b)),
            Some(Event::Wall { disk }) => Ev::Wall(disk),
            _ => continue,
        };
        let (t, expected) = reference.advance();
        assert_eq!(ev, expected, "seed {seed}: event {seen} at t = {t}");
        assert!(
            (sim.time() - t).abs() <= 1e-9 * t.max(1.0),
            "seed {seed}: event {seen}: engine t = {}, reference t = {t}",
            sim.time()
        );
        seen += 1;
    }
}

/// 30 disks in a 12 × 10 box under a tilted field, elastic and inelastic: the same
/// pair and wall sequence for 200 events in each of eight runs (about 7 events per
/// disk: beyond that, chaos parts two correct codes by more than 1e-9, as in
/// tests/brute_force.rs).
#[test]
fn the_engine_and_a_naive_reference_agree_on_walls_and_gravity() {
    for seed in 0..4 {
        run(seed, 30, [12.0, 10.0], [0.3, -1.5], 1.0, 1.0, 200);
        run(100 + seed, 30, [12.0, 10.0], [0.0, -2.0], 0.8, 0.7, 200);
    }
}
