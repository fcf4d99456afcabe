//! Planted divergences are found at their true first event: a velocity changed by
//! 1 ulp (by a driver during verify, or recorded into a second trace), a different
//! precision, and a different restitution after event k. Each answer is checked
//! against a brute step-by-step comparison of the two runs, and is found by
//! bisection when only every 1000th trace hash was recorded.

use granular::trace::{self, Detail, Field, Options, Recorder, Trace};
use granular::{Event, Precision, Restitution, Scene, Simulation};

const EVENTS: u64 = 30_000;

fn scene(precision: Precision) -> Scene {
    Scene::lattice(500, 0.25)
        .seed(17)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.9))
        .precision(precision)
}

fn options(detail: Detail) -> Options {
    Options {
        detail,
        hash_every: 1000,
        checkpoint_every: 10_000,
    }
}

/// Records `EVENTS` events; `at(rec, k)` runs after event k.
fn record(scene: &Scene, o: Options, mut at: impl FnMut(&mut Recorder<Vec<u8>>, u64)) -> Vec<u8> {
    let sim = Simulation::new(scene).unwrap();
    let mut rec = Recorder::new(sim, o, "planted", Vec::new()).unwrap();
    for k in 1..=EVENTS {
        assert!(rec.step().unwrap().event.is_some());
        at(&mut rec, k);
    }
    rec.finish().unwrap().1
}

/// The brute comparison: both runs stepped side by side; `perturb_b` acts on the
/// second after each event. Returns the first event after which the states differ
/// (`by_events`: after which the events, i.e. kind, disks or time bits, differ).
fn brute(
    a: &Scene,
    b: &Scene,
    by_events: bool,
    mut perturb_b: impl FnMut(&mut Simulation, u64),
) -> Option<u64> {
    let (mut x, mut y) = (Simulation::new(a).unwrap(), Simulation::new(b).unwrap());
    for k in 1..=EVENTS {
        let (ex, ey) = (x.step().event, y.step().event);
        perturb_b(&mut y, k);
        let differ = if by_events {
            ex != ey || x.time().to_bits() != y.time().to_bits()
        } else {
            x.state_hash() != y.state_hash()
        };
        if differ {
            return Some(k);
        }
    }
    None
}

const K: u64 = 7_321;
const DISK: usize = 123;

#[test]
fn a_one_ulp_nudge_by_a_driver_is_found_at_its_event() {
    let s = scene(Precision::F64);
    let expected = brute(&s, &s, false, |sim, k| {
        if k == K {
            assert!(sim.nudge_velocity(DISK, 0, 1));
        }
    });
    assert_eq!(expected, Some(K));
    for detail in [Detail::Hashes, Detail::Collisions, Detail::Events] {
        let bytes = record(&s, options(detail), |_, _| {});
        let t = Trace::parse(&bytes).unwrap();
        assert_eq!(trace::verify(&t).unwrap().divergence, None);
        let mut driver = |sim: &mut Simulation, k: u64| {
            if k == K {
                sim.nudge_velocity(DISK, 0, 1);
            }
        };
        let r = trace::verify_with(&t, &mut driver).unwrap();
        let d = r.divergence.expect("the nudge is seen");
        println!("{detail:?}:\n{d}");
        assert_eq!(
            (d.event, d.exact, d.last_agreeing),
            (K, true, K - 1),
            "{detail:?}: {d}"
        );
        assert_eq!(
            (d.field, d.disk, d.component, d.ulps),
            (Field::Velocity, Some(DISK), Some(0), 1),
            "{detail:?}: {d}"
        );
        assert_eq!(d.actual.value.to_bits(), d.expected.value.to_bits() + 1);
    }
}

#[test]
fn a_recorded_nudge_is_found_by_diff_at_the_next_event() {
    let s = scene(Precision::F64);
    // The recorded nudge acts between events K and K + 1.
    let expected = brute(&s, &s, false, |sim, k| {
        if k == K {
            sim.nudge_velocity(DISK, 1, -1);
        }
    });
    assert_eq!(expected, Some(K));
    for detail in [Detail::Hashes, Detail::Collisions] {
        let a = record(&s, options(detail), |_, _| {});
        let b = record(&s, options(detail), |rec, k| {
            if k == K {
                rec.nudge_velocity(DISK, 1, -1).unwrap();
            }
        });
        let (ta, tb) = (Trace::parse(&a).unwrap(), Trace::parse(&b).unwrap());
        // Each replays as recorded.
        assert_eq!(trace::verify(&tb).unwrap().divergence, None);
        let d = trace::diff(&ta, &tb)
            .unwrap()
            .divergence
            .expect("the nudge is seen");
        // The brute run nudged after its event K step: state after K differs; the
        // recorded nudge is made before event K + 1 and shows after it.
        assert_eq!(
            (d.event, d.exact, d.last_agreeing),
            (K + 1, true, K),
            "{detail:?}: {d}"
        );
        assert_eq!(
            (d.disk, d.component),
            (Some(DISK), Some(1)),
            "{detail:?}: {d}"
        );
        assert!(matches!(d.field, Field::Velocity), "{detail:?}: {d}");
    }
}

#[test]
fn a_different_restitution_after_event_k_is_found_at_k_plus_one() {
    let s = scene(Precision::F64);
    let expected = brute(&s, &s, false, |sim, k| {
        if k == K {
            sim.set_restitution(Restitution::MomentumExchange(0.8), 0.0)
                .unwrap();
        }
    });
    assert_eq!(expected, Some(K));
    for detail in [Detail::Hashes, Detail::Events] {
        let a = record(&s, options(detail), |_, _| {});
        let b = record(&s, options(detail), |rec, k| {
            if k == K {
                rec.set_restitution(Restitution::MomentumExchange(0.8), 0.0)
                    .unwrap();
            }
        });
        let (ta, tb) = (Trace::parse(&a).unwrap(), Trace::parse(&b).unwrap());
        let d = trace::diff(&ta, &tb)
            .unwrap()
            .divergence
            .expect("the law change is seen");
        assert_eq!(
            (d.event, d.exact, d.field),
            (K + 1, true, Field::Law),
            "{detail:?}: {d}"
        );
        assert_eq!((d.expected.value, d.actual.value), (0.9, 0.8));
        // Order does not matter to the event.
        let d2 = trace::diff(&tb, &ta).unwrap().divergence.unwrap();
        assert_eq!(d2.event, K + 1);
    }
}

/// The brute comparison across precisions: the collisions of both runs (pairs
/// unordered, time bits) side by side, whose cell crossings need not match. Returns
/// the first differing collision's number and its event number in the first run.
fn brute_collisions(a: &Scene, b: &Scene) -> Option<(u64, u64)> {
    let (mut x, mut y) = (Simulation::new(a).unwrap(), Simulation::new(b).unwrap());
    let next = |s: &mut Simulation, events: &mut u64| loop {
        let e = s.step().event.unwrap();
        *events += 1;
        if let Event::Collision { a, b } = e {
            return ((a.min(b), a.max(b)), s.time().to_bits());
        }
    };
    let (mut ex, mut ey) = (0, 0);
    for c in 1.. {
        if next(&mut x, &mut ex) != next(&mut y, &mut ey) {
            return Some((c, ex));
        }
        if ex >= EVENTS {
            return None;
        }
    }
    None
}

#[test]
fn a_different_precision_is_found_at_the_first_differing_collision() {
    let (f64s, dd) = (scene(Precision::F64), scene(Precision::DoubleDouble));
    let (collision, event) = brute_collisions(&f64s, &dd).expect("f64 and double-double part");
    for detail in [Detail::Hashes, Detail::Collisions] {
        let (a, b) = (
            record(&f64s, options(detail), |_, _| {}),
            record(&dd, options(detail), |_, _| {}),
        );
        let (ta, tb) = (Trace::parse(&a).unwrap(), Trace::parse(&b).unwrap());
        let r = trace::diff(&ta, &tb).unwrap();
        let d = r.divergence.expect("precisions part");
        assert_eq!(
            (d.event, d.collision, d.exact),
            (event, Some(collision), true),
            "{detail:?}: {d}"
        );
        assert!(matches!(d.field, Field::Time | Field::Disks), "{d}");
        assert!(
            r.notes.iter().any(|n| n.contains("precision")),
            "{:?}",
            r.notes
        );
    }
}

/// The hashes-only run found the divergence by bisection: the first bad trace hash
/// comes well after the event.
#[test]
fn with_hashes_every_1000_the_first_bad_hash_is_later_than_the_event() {
    let s = scene(Precision::F64);
    let visible = brute(&s, &s, true, |sim, k| {
        if k == K {
            sim.nudge_velocity(DISK, 0, 1);
        }
    })
    .expect("the nudge shows in the events");
    assert!(
        visible > K,
        "a 1-ulp change shows in an event time only later"
    );
    let next_hash = visible.div_ceil(1000) * 1000;
    assert!(
        next_hash > K + 1,
        "the hash at {next_hash} is after the event"
    );
}
