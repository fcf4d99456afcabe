//! The engine against a naive O(N²) reference for Lees–Edwards boundaries.
//!
//! The reference shares no code with the engine: no cells, no lazy states, no
//! calendar, no wrapping along x. Every disk is kept between y = 0 and Ly; the
//! box's image ky boxes up sits ky·δ(t) further along x and moves ky·γ̇ Ly faster,
//! δ(t) = γ̇ Ly t. At every event it tests every pair against the images ky ∈ {−1,
//! 0, 1} of the partner, each at the three x-images nearest (relative motion in a
//! straight line, the smaller root in its cancellation-free form), and every
//! disk's passage through y = 0 or y = Ly, where it re-enters shifted by ∓δ along x
//! with v_x ∓ γ̇ Ly. It advances every
//! disk to the earliest event and applies the contact-velocity rule with the
//! image's velocity. The engine must give the same colliding pairs, in order, at
//! times within 10⁻⁹.

use granular::{Event, Outcome, Restitution, Scene, Simulation, State};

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

struct Reference {
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    l: [f64; 2],
    rate: f64,
    r: f64,
    t: f64,
    last: Option<(usize, usize)>,
}

enum Ev {
    /// A pair and the box ky of the first's image seen from the second (the
    /// x-image is the nearest at contact).
    Pair(usize, usize, f64),
    Pass(usize),
}

impl Reference {
    /// δ(t) = γ̇ Ly t (an image's offset, defined mod Lx: the images searched are
    /// the x-images nearest to it).
    fn delta(&self, t: f64) -> f64 {
        self.rate * self.l[1] * t
    }

    fn next(&self) -> (f64, Ev) {
        let n = self.x.len();
        let u = self.rate * self.l[1];
        let mut best = (f64::INFINITY, Ev::Pass(usize::MAX));
        let d = self.delta(self.t);
        for i in 0..n {
            for j in 0..i {
                if self.last == Some((j, i)) {
                    continue;
                }
                for ky in -1..=1 {
                    // The x-images of j nearest to i (positions run freely along x).
                    let near = ((self.x[i][0] - self.x[j][0] - ky as f64 * d) / self.l[0]).round();
                    for kx in -1..=1 {
                        let sx = (near + kx as f64) * self.l[0] + ky as f64 * d;
                        let sy = ky as f64 * self.l[1];
                        let dx = [
                            self.x[i][0] - (self.x[j][0] + sx),
                            self.x[i][1] - (self.x[j][1] + sy),
                        ];
                        let dv = [
                            self.v[i][0] - (self.v[j][0] + ky as f64 * u),
                            self.v[i][1] - self.v[j][1],
                        ];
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
                            best = (t, Ev::Pair(j, i, ky as f64));
                        }
                    }
                }
            }
            let vy = self.v[i][1];
            let t = if vy > 0.0 {
                (self.l[1] - self.x[i][1]) / vy
            } else if vy < 0.0 {
                -self.x[i][1] / vy
            } else {
                f64::INFINITY
            };
            if t < best.0 {
                best = (t, Ev::Pass(i));
            }
        }
        best
    }

    /// Advances to the next collision and returns its time and pair.
    fn collide(&mut self) -> (f64, (usize, usize)) {
        let u = self.rate * self.l[1];
        loop {
            let (dt, ev) = self.next();
            for (x, v) in self.x.iter_mut().zip(&self.v) {
                x[0] += v[0] * dt;
                x[1] += v[1] * dt;
            }
            self.t += dt;
            match ev {
                Ev::Pass(i) => {
                    // Through the top (y = Ly) into the bottom, or the reverse.
                    let up = self.v[i][1] > 0.0;
                    let k = if up { 1.0 } else { -1.0 };
                    self.x[i][1] = if up { 0.0 } else { self.l[1] };
                    let d = self.delta(self.t);
                    self.x[i][0] -= k * d;
                    self.v[i][0] -= k * u;
                }
                Ev::Pair(j, i, ky) => {
                    // At contact the nearest x-image is the one that touches.
                    let d = self.delta(self.t);
                    let raw = self.x[i][0] - self.x[j][0] - ky * d;
                    let sx = (raw / self.l[0]).round() * self.l[0] + ky * d;
                    let dx = [
                        self.x[i][0] - (self.x[j][0] + sx),
                        self.x[i][1] - (self.x[j][1] + ky * self.l[1]),
                    ];
                    let d2 = dx[0] * dx[0] + dx[1] * dx[1];
                    let dv = [
                        self.v[i][0] - (self.v[j][0] + ky * u),
                        self.v[i][1] - self.v[j][1],
                    ];
                    let f = 0.5 * (1.0 + self.r) * (dx[0] * dv[0] + dx[1] * dv[1]) / d2;
                    for (a, &d) in dx.iter().enumerate() {
                        self.v[i][a] -= f * d;
                        self.v[j][a] += f * d;
                    }
                    self.last = Some((j, i));
                    return (self.t, (j, i));
                }
            }
        }
    }
}

fn run(seed: u64, n: usize, l: [f64; 2], rate: f64, r: f64, collisions: usize) {
    let mut rng = Lcg(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x5eed);
    let mut x: Vec<[f64; 2]> = Vec::new();
    while x.len() < n {
        let p = [rng.next() * l[0], rng.next() * l[1]];
        let ok = x.iter().all(|q| {
            let dx = p[0] - q[0] - l[0] * ((p[0] - q[0]) / l[0]).round();
            let dy = p[1] - q[1] - l[1] * ((p[1] - q[1]) / l[1]).round();
            // Keep clear across the sliding boundary too: away from y = 0 and Ly.
            dx.hypot(dy) > 1.001
        }) && p[1] > 0.6
            && p[1] < l[1] - 0.6;
        if ok {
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
    let law = if r == 1.0 {
        Restitution::Elastic
    } else {
        Restitution::ContactVelocity(r)
    };
    let scene = Scene::given(l, state)
        .shear_rate(rate)
        .restitution(law)
        .options(granular::EngineOptions {
            max_cells_per_disk: 8.0,
            ..Default::default()
        });
    let mut sim = Simulation::new(&scene).unwrap();
    // The engine's start carries the flow's profile; so does the reference's.
    let v: Vec<[f64; 2]> = x
        .iter()
        .zip(&v)
        .map(|(p, v)| [v[0] + rate * (p[1] - 0.5 * l[1]), v[1]])
        .collect();
    assert_eq!(sim.velocities(), v);
    let mut reference = Reference {
        x,
        v,
        l,
        rate,
        r,
        t: 0.0,
        last: None,
    };
    let mut seen = 0;
    while seen < collisions {
        let step = sim.step();
        assert_eq!(step.outcome, Outcome::Reached);
        let Some(Event::Collision { a, b }) = step.event else {
            continue;
        };
        let (t, pair) = reference.collide();

        assert_eq!(
            (a.min(b), a.max(b)),
            pair,
            "seed {seed}: collision {seen} at t = {t}"
        );
        assert!(
            (sim.time() - t).abs() <= 1e-9 * t.max(1.0),
            "seed {seed}: collision {seen}: engine t = {}, reference t = {t}",
            sim.time()
        );
        seen += 1;
    }
    assert!(
        sim.counters().shear_windows > 0,
        "no window event in the run"
    );
}

/// 30 disks in a 12 × 10 box sheared at γ̇ = 0.3 (the images slide 3 per unit time,
/// past many cell widths), elastic and at r = 0.8: the same pairs for 100 collisions
/// (about 7 per disk, where chaos starts to part two correct codes by 10⁻⁹, as in
/// tests/brute_force.rs) in each of eight runs.
#[test]
fn the_engine_and_a_naive_reference_agree_under_lees_edwards() {
    for seed in 0..4 {
        run(seed, 30, [12.0, 10.0], 0.3, 1.0, 100);
        run(50 + seed, 30, [12.0, 10.0], 0.3, 0.8, 100);
    }
}
