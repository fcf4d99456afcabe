//! Randomised scenes through the whole engine: many small boxes of every shape,
//! density, law and size mix, each checked for the invariants that must always hold.
//! (A seeded loop, so a failure names its case and reproduces exactly.)

mod common;
use common::closest_pair_ratio;
use granular::{Outcome, Precision, Restitution, Scene, Simulation, Sizes};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn random_scene(case: u64) -> Scene {
    let mut r = Lcg(case.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0x1234);
    let n = 2 + (r.next() * 80.0) as usize;
    let aspect = r.range(0.5, 2.0);
    let rho = r.range(0.02, 0.5);
    let law = match (r.next() * 4.0) as u32 {
        0 => Restitution::Elastic,
        1 => Restitution::ContactVelocity(r.range(0.7, 1.0)),
        2 => Restitution::MomentumExchange(r.range(0.85, 1.0)),
        _ => Restitution::ContactVelocity(r.range(0.2, 0.7)),
    };
    let mut scene = Scene::lattice(n, rho)
        .box_size(1.0, aspect)
        .seed(case)
        .thermalise(r.range(0.0, 3.0))
        .restitution(law);
    if r.next() < 0.3 {
        scene = scene.tc(1e-5);
    }
    if r.next() < 0.3 {
        // A mixture at about the same area fraction.
        let sigma = (rho * aspect / n as f64).sqrt();
        let d: Vec<f64> = (0..n)
            .map(|i| {
                if i % 2 == 0 {
                    0.8 * sigma
                } else {
                    1.15 * sigma
                }
            })
            .collect();
        let m = d.iter().map(|x| x * x).collect();
        scene = scene.sizes(Sizes::PerDisk {
            diameters: d,
            masses: m,
        });
    }
    scene
}

/// What rounding may cost in a precision: overlap (in contact distances), elastic
/// energy change and momentum (relative).
struct Tolerance {
    overlap: f64,
    energy: f64,
    momentum: f64,
}

const F64: Tolerance = Tolerance {
    overlap: 1e-9,
    energy: 1e-12,
    momentum: 1e-12,
};

/// Runs the invariants on `cases` random scenes in precision `p`; returns how many
/// scenes were valid.
fn check_random_scenes(cases: core::ops::Range<u64>, p: Precision, tol: &Tolerance) -> usize {
    let mut ran = 0;
    for case in cases {
        let scene = random_scene(case).precision(p);
        let Ok(start) = Simulation::new(&scene) else {
            continue; // too dense for its lattice: refused with a typed error, fine
        };
        ran += 1;
        let elastic = start.restitution() == Restitution::Elastic;
        let k = 40 * start.n() as u64;

        // One long call.
        let mut one = start.clone();
        let out = one.advance_collisions_bounded(k, 50 * k + 100_000);
        // A gas cooled down to the kinetic energy of its centre of mass (the total
        // momentum that rounding left) drifts as a block: cell crossings but hardly
        // any collisions, so a bounded call runs out of budget. With f32 that floor
        // is E/E0 ~ 1e-16, within reach of these small, strongly inelastic scenes.
        let drifting = {
            let m = one.momentum();
            let mass: f64 = one.masses().iter().sum();
            one.kinetic_energy() <= 10.0 * (m[0] * m[0] + m[1] * m[1]) / (2.0 * mass)
        };
        assert!(
            matches!(
                out,
                Outcome::Reached | Outcome::Collapse(_) | Outcome::NoCollisions { .. }
            ) || (out == Outcome::BudgetExhausted && drifting),
            "case {case} {p:?}: {out:?}"
        );
        let ratio = closest_pair_ratio(&one);
        assert!(
            ratio >= 1.0 - tol.overlap,
            "case {case} {p:?}: closest pair at {ratio} contact distances"
        );
        if elastic {
            let rel =
                (one.kinetic_energy() - start.kinetic_energy()).abs() / start.kinetic_energy();
            assert!(
                rel < tol.energy,
                "case {case} {p:?}: elastic energy changed by {rel:e}"
            );
        } else {
            assert!(
                one.kinetic_energy() <= start.kinetic_energy() * (1.0 + tol.energy),
                "case {case} {p:?}: energy grew"
            );
        }
        let m = one.momentum();
        let scale = (2.0 * start.kinetic_energy() * start.masses().iter().sum::<f64>()).sqrt();
        assert!(
            m[0].abs() + m[1].abs() <= tol.momentum * scale.max(1.0),
            "case {case} {p:?}: momentum {m:?}"
        );

        // The same events in chunks, with a checkpoint in the middle, give the same bits.
        if let Outcome::Reached = out {
            let mut two = start.clone();
            assert_eq!(two.advance_collisions(k / 3), granular::Outcome::Reached);
            let mut two = Simulation::restore(&two.checkpoint()).expect("own checkpoint restores");
            assert_eq!(
                two.advance_collisions(k - k / 3),
                granular::Outcome::Reached
            );
            assert_eq!(
                two.state_hash(),
                one.state_hash(),
                "case {case} {p:?}: chunked/restored run differs"
            );
        }
    }
    ran
}

#[test]
fn random_scenes_keep_every_invariant() {
    let ran = check_random_scenes(0..400, Precision::F64, &F64);
    assert!(ran >= 300, "only {ran} of 400 random scenes were valid");
}

#[test]
fn random_scenes_keep_every_invariant_in_f32_and_double_double() {
    // f32 rounds the start by up to 2^-24 of the box side, a few 1e-6 contact
    // distances here, and each collision by ~6e-8 relative.
    let f32_tol = Tolerance {
        overlap: 1e-4,
        energy: 1e-4,
        momentum: 1e-5,
    };
    let ran = check_random_scenes(1000..1150, Precision::F32, &f32_tol);
    assert!(ran >= 100, "only {ran} of 150 random scenes were valid");
    let ran = check_random_scenes(2000..2100, Precision::DoubleDouble, &F64);
    assert!(ran >= 70, "only {ran} of 100 random scenes were valid");
}
