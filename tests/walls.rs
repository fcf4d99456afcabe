//! Walls, gravity, thermal walls and the thermostat: single-disk motions with known
//! answers, the exactness guarantees (no overlap and no disk through a wall after
//! any event; the same bits across chunking and checkpoints), and the errors for
//! what cannot be built.

mod common;
use granular::{
    Event, Outcome, Restitution, Scene, SceneError, Simulation, State, Thermostat, Wall, WallPair,
};

fn one_disk(p: [f64; 2], v: [f64; 2]) -> State {
    State {
        positions: vec![p],
        velocities: vec![v],
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 2.0,
    }
}

/// A disk between hard walls 10 apart bounces at distance σ/2 = 0.5 from each,
/// with its normal velocity scaled by the wall's restitution; the wall takes the
/// momentum change.
#[test]
fn a_disk_bounces_between_hard_walls_at_its_radius() {
    let walls = WallPair {
        lower: Wall::Hard { restitution: 0.5 },
        upper: Wall::Hard { restitution: 1.0 },
    };
    let scene = Scene::given([10.0, 10.0], one_disk([5.0, 5.0], [1.0, 0.0])).walls_x(Some(walls));
    let mut sim = Simulation::new(&scene).unwrap();
    // To the upper wall: 4.5 at speed 1.
    let mut walls_hit = vec![];
    while walls_hit.len() < 3 {
        let step = sim.step();
        assert_eq!(step.outcome, Outcome::Reached);
        if let Some(Event::Wall { disk }) = step.event {
            walls_hit.push((disk, sim.time(), sim.velocities()[0]));
        }
    }
    assert_eq!(walls_hit[0], (0, 4.5, [-1.0, 0.0]));
    // Back across 9 at speed 1, then the lower wall halves the speed.
    assert_eq!(walls_hit[1], (0, 13.5, [0.5, 0.0]));
    assert_eq!(walls_hit[2], (0, 31.5, [-0.5, 0.0]));
    let imp = sim.wall_impulse();
    // m = 2: the upper wall took 2·(1 + 1) + 2·(0.5 + 0.5), the lower 2·(1 + 0.5).
    assert_eq!(imp[0], [3.0, 6.0]);
    assert_eq!(imp[1], [0.0, 0.0]);
    assert_eq!(sim.counters().walls, 3);
}

/// Under gravity a disk dropped from rest onto an elastic floor returns to its
/// height, the flight times are √(2h/g), and kinetic plus potential energy stays
/// what it was.
#[test]
fn a_dropped_disk_bounces_back_to_its_height() {
    let g = 2.0;
    let scene = Scene::given([10.0, 10.0], one_disk([5.0, 8.5], [0.0, 0.0]))
        .walls_y(Some(WallPair::hard(1.0)))
        .gravity([0.0, -g]);
    let mut sim = Simulation::new(&scene).unwrap();
    let e0 = sim.kinetic_energy() + sim.potential_energy();
    assert_eq!(e0, 2.0 * g * 8.5);
    // It falls h = 8 to y = 0.5 in t = √(2h/g) = √8.
    let fall = (2.0f64 * 8.0 / g).sqrt();
    let mut hits = vec![];
    while hits.len() < 4 {
        let step = sim.step();
        if let Some(Event::Wall { .. }) = step.event {
            hits.push(sim.time());
            let e = sim.kinetic_energy() + sim.potential_energy();
            assert!((e - e0).abs() <= 1e-14 * e0, "energy {e} against {e0}");
            assert!((sim.positions()[0][1] - 0.5).abs() < 1e-14);
        }
    }
    for (k, t) in hits.iter().enumerate() {
        let expected = fall * (2 * k + 1) as f64;
        assert!(
            (t - expected).abs() < 1e-13 * expected,
            "hit {k} at {t}, expected {expected}"
        );
    }
    // At the top of each flight the disk is back at rest at 8.5.
    let t_top = hits[0] + fall;
    assert_eq!(sim.advance_to(hits[3] + fall).unwrap(), Outcome::Reached);
    let _ = t_top;
    assert!(
        (sim.positions()[0][1] - 8.5).abs() < 1e-12,
        "{:?}",
        sim.positions()
    );
    assert!(sim.velocities()[0][1].abs() < 1e-12);
}

/// A dense elastic gas between walls on both axes under a tilted field, and an
/// inelastic one in a walled channel with a thermal floor and a thermostat: no pair
/// closer than contact and no disk into a wall after any event.
#[test]
fn no_overlap_and_no_disk_through_a_wall_after_any_event() {
    let scenes = [
        Scene::lattice(400, 0.5)
            .seed(3)
            .walls_x(Some(WallPair::hard(1.0)))
            .walls_y(Some(WallPair::hard(1.0)))
            .gravity([3.0, -20.0])
            .thermalise(2.0),
        Scene::lattice(300, 0.3)
            .seed(4)
            .box_size(1.0, 2.0)
            .walls_y(Some(WallPair {
                lower: Wall::Thermal { kt: 2.0 },
                upper: Wall::Hard { restitution: 0.9 },
            }))
            .gravity([0.0, -5.0])
            .thermostat(Some(Thermostat {
                rate: 0.5,
                strength: 0.3,
            }))
            .restitution(Restitution::ContactVelocity(0.9))
            .thermalise(1.0),
    ];
    for scene in scenes {
        let mut sim = Simulation::new(&scene).unwrap();
        let out = common::advance_checked(&mut sim, 4000, u64::MAX, 1);
        assert_eq!(out, Outcome::Reached);
        assert!(sim.counters().walls > 100, "{:?}", sim.counters());
    }
}

/// What cannot be built is refused, naming the field.
#[test]
fn impossible_surroundings_are_refused() {
    let base = Scene::lattice(100, 0.25);
    let err = |s: Scene| Simulation::new(&s).unwrap_err();
    // A field along a periodic axis.
    assert!(matches!(
        err(base.clone().gravity([0.0, -1.0])),
        SceneError::InvalidParameter {
            name: "gravity[1]",
            ..
        }
    ));
    // Wall values out of range.
    assert!(matches!(
        err(base.clone().walls_x(Some(WallPair::hard(1.5)))),
        SceneError::InvalidParameter {
            name: "walls.x.lower",
            ..
        }
    ));
    assert!(matches!(
        err(base.clone().walls_y(Some(WallPair {
            lower: Wall::Hard { restitution: 1.0 },
            upper: Wall::Thermal { kt: -1.0 }
        }))),
        SceneError::InvalidParameter {
            name: "walls.y.upper",
            ..
        }
    ));
    // A thermostat without a rate.
    assert!(matches!(
        err(base.clone().thermostat(Some(Thermostat {
            rate: 0.0,
            strength: 1.0
        }))),
        SceneError::InvalidParameter {
            name: "thermostat.rate",
            ..
        }
    ));
    // Walls in another precision than f64.
    assert!(matches!(
        err(base
            .clone()
            .walls_x(Some(WallPair::hard(1.0)))
            .precision(granular::Precision::F32)),
        SceneError::InvalidParameter {
            name: "precision",
            ..
        }
    ));
    // A given disk closer to a wall than its radius.
    let s = Scene::given([10.0, 10.0], one_disk([0.4, 5.0], [0.0, 0.0]))
        .walls_x(Some(WallPair::hard(1.0)));
    let e = err(s);
    assert!(
        matches!(
            e,
            SceneError::BeyondWall {
                disk: 0,
                axis: "x",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("closer than its radius"), "{e}");
}

/// A driven scene with every feature: thermal floor, hard lid, gravity, thermostat.
fn everything() -> Scene {
    Scene::lattice(300, 0.3)
        .seed(21)
        .drive_seed(22)
        .box_size(1.0, 1.5)
        .walls_y(Some(WallPair {
            lower: Wall::Thermal { kt: 1.5 },
            upper: Wall::Hard { restitution: 0.8 },
        }))
        .walls_x(Some(WallPair::hard(0.95)))
        .gravity([0.5, -3.0])
        .thermostat(Some(Thermostat {
            rate: 1.0,
            strength: 0.2,
        }))
        .restitution(Restitution::MomentumExchange(0.9))
        .thermalise(2.0)
}

/// The same bits however the run is chunked, through a checkpoint taken mid-run
/// (the random stream's position included), and the same trajectory from the same
/// seeds; another drive seed gives another one.
#[test]
fn driven_walled_runs_are_bit_reproducible() {
    let mut whole = Simulation::new(&everything()).unwrap();
    assert_eq!(whole.advance_collisions(20_000), Outcome::Reached);
    let mut chunked = Simulation::new(&everything()).unwrap();
    let mut restored = None;
    for k in 0..39 {
        assert_eq!(chunked.advance_collisions(500), Outcome::Reached);
        // A stop between events, at a time of the host's choosing.
        let t = chunked.time() + 1e-4;
        assert_eq!(chunked.advance_to(t), Ok(Outcome::Reached));
        if k == 19 {
            restored = Some(Simulation::restore(&chunked.checkpoint()).unwrap());
            let r = restored.as_ref().unwrap();
            assert_eq!(r.state_hash(), chunked.state_hash());
            assert_eq!(r.checkpoint_size(), chunked.checkpoint().len());
        }
    }
    let rest = 20_000 - chunked.collisions();
    assert_eq!(chunked.advance_collisions(rest), Outcome::Reached);
    assert_eq!(chunked.state_hash(), whole.state_hash());
    let mut restored = restored.unwrap();
    let rest = 20_000 - restored.collisions();
    assert_eq!(restored.advance_collisions(rest), Outcome::Reached);
    assert_eq!(restored.state_hash(), whole.state_hash());
    assert!(
        whole.counters().kicks > 100 && whole.counters().walls > 1000,
        "{:?}",
        whole.counters()
    );
    let other = {
        let mut s = Simulation::new(&everything().drive_seed(23)).unwrap();
        let _ = s.advance_collisions(20_000);
        s.state_hash()
    };
    assert_ne!(other, whole.state_hash());
}

/// Checkpoints of libgranular 0.2 (format 3, a periodic box) still restore and
/// continue with the bits that version gave: the fixtures were written by it with
/// their state hashes and the hashes 1000 collisions on.
#[test]
fn format_3_checkpoints_restore_and_continue_identically() {
    for (file, now, later) in [
        (
            "checkpoint_v3_mono.bin",
            0x1e39036facdcb057u64,
            0x69b707b49dce601eu64,
        ),
        (
            "checkpoint_v3_tc.bin",
            0xd2f52ded35f74cfe,
            0x53f3cbea6f77ac36,
        ),
    ] {
        let bytes = std::fs::read(format!(
            "{}/tests/fixtures/{file}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 3);
        let mut sim = Simulation::restore(&bytes).unwrap();
        assert_eq!(sim.state_hash(), now, "{file}");
        assert_eq!(sim.advance_collisions(1000), Outcome::Reached);
        assert_eq!(sim.state_hash(), later, "{file}");
        // Written again, it is format 5: the oldest that holds every state but a
        // sliding wall's (which needs 6).
        let again = sim.checkpoint();
        assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), 5);
        assert_eq!(Simulation::restore(&again).unwrap().state_hash(), later);
    }
}

/// A checkpoint of libgranular 0.2.0 before the velocity-dependent laws (format 4:
/// walls, the TC model; written at 27ae2e3 with its state hash and the hash 1000
/// collisions on) restores and continues with that version's bits, and is written
/// again in format 5 (the oldest of the newer formats that holds it).
#[test]
fn format_4_checkpoints_restore_and_continue_identically() {
    let bytes = std::fs::read(format!(
        "{}/tests/fixtures/checkpoint_v4_walls_tc.bin",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 4);
    let mut sim = Simulation::restore(&bytes).unwrap();
    assert_eq!(sim.state_hash(), 0x1c72f2af4ed9e542);
    assert_eq!(sim.restitution(), Restitution::ContactVelocity(0.8));
    assert_eq!(sim.tc(), 1e-4);
    assert_eq!(sim.advance_collisions(1000), Outcome::Reached);
    assert_eq!(sim.state_hash(), 0x95e30c6c7cc97f41);
    let again = sim.checkpoint();
    assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), 5);
    // A constant law is laid out as in format 4; format 5 adds one word, the flag
    // for rough disks (none here).
    assert_eq!(again.len(), bytes.len() + 4);
    assert_eq!(
        Simulation::restore(&again).unwrap().state_hash(),
        sim.state_hash()
    );
}

/// Lees–Edwards: a disk passing through the sliding boundary lands shifted by the
/// offset with its x velocity changed by ∓γ̇ Ly; a sheared dense gas keeps every
/// pair apart after every event, across chunking and checkpoints.
#[test]
fn lees_edwards_shifts_disks_through_the_sliding_boundary() {
    let rate = 0.1;
    let state = State {
        positions: vec![[2.0, 9.0]],
        velocities: vec![[0.0, 1.0]],
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 1.0,
    };
    let cells = granular::EngineOptions {
        max_cells_per_disk: 100.0,
        ..Default::default()
    };
    let scene = Scene::given([10.0, 10.0], state)
        .shear_rate(rate)
        .options(cells);
    let mut sim = Simulation::new(&scene).unwrap();
    // The start adds the profile: v_x = γ̇ (y − Ly/2) = 0.4.
    assert_eq!(sim.velocities()[0], [0.4, 1.0]);
    // It reaches y = 10 at t = 1: x = 2.4, and the image frame is δ = γ̇ Ly t = 1 ahead.
    assert_eq!(sim.advance_to(1.5), Ok(Outcome::Reached));
    let p = sim.positions()[0];
    let v = sim.velocities()[0];
    assert!((v[0] - (0.4 - 1.0)).abs() < 1e-15, "{v:?}");
    // At t = 1.5: x = 2.4 − 1 + (−0.6)(0.5) = 1.1, y = 0.5.
    assert!(
        (p[0] - 1.1).abs() < 1e-12 && (p[1] - 0.5).abs() < 1e-12,
        "{p:?}"
    );
}

#[test]
fn sheared_gases_keep_disks_apart_and_their_bits() {
    let scene = Scene::lattice(300, 0.45)
        .seed(30)
        .shear_rate(2.0)
        .restitution(Restitution::ContactVelocity(0.9))
        .thermalise(2.0);
    let mut sim = Simulation::new(&scene).unwrap();
    // Past several shear windows (δ moves a cell width every wx/u ≈ 0.02 here).
    assert_eq!(
        common::advance_checked(&mut sim, 4000, u64::MAX, 1),
        Outcome::Reached
    );
    assert!(sim.time() > 0.1, "{}", sim.time());
    let mut whole = Simulation::new(&scene).unwrap();
    assert_eq!(whole.advance_collisions(30_000), Outcome::Reached);
    let mut chunked = Simulation::new(&scene).unwrap();
    for _ in 0..29 {
        assert_eq!(chunked.advance_collisions(1000), Outcome::Reached);
        let t = chunked.time() + 1e-3;
        assert_eq!(chunked.advance_to(t), Ok(Outcome::Reached));
        chunked = Simulation::restore(&chunked.checkpoint()).unwrap();
    }
    let rest = 30_000 - chunked.collisions();
    assert_eq!(chunked.advance_collisions(rest), Outcome::Reached);
    assert_eq!(chunked.state_hash(), whole.state_hash());
}

/// A disk dropped on an inelastic floor bounces infinitely often in a finite
/// time: the engine reports it as a collapse (a status, never a hang) at the
/// geometric series' limit, and the TC model turns the late bounces elastic.
#[test]
fn a_disk_bouncing_to_rest_is_a_collapse_and_tc_cures_it() {
    let drop = |tc: f64| {
        Scene::given([10.0, 10.0], one_disk([5.0, 3.0], [0.0, 0.0]))
            .walls_y(Some(WallPair::hard(0.5)))
            .gravity([0.0, -1.0])
            .tc(tc)
    };
    let mut sim = Simulation::new(&drop(0.0)).unwrap();
    // h = 2.5 above contact: the first fall takes √5, then flights of 2√5·eᵏ.
    let t_rest = 5f64.sqrt() * (1.0 + 2.0 * 0.5 / (1.0 - 0.5));
    match sim.advance_to_bounded(100.0, 1_000_000) {
        Ok(Outcome::Collapse(c)) => {
            assert_eq!(c.disks, (0, 0));
            assert!(
                (c.time - t_rest).abs() < 1e-6 * t_rest,
                "{} against {t_rest}",
                c.time
            );
        }
        other => panic!("expected a collapse, got {other:?}"),
    }
    // With t_c, a bounce that follows the last one within t_c is elastic: the
    // disk keeps bouncing at a small height instead.
    let mut cured = Simulation::new(&drop(1e-3)).unwrap();
    assert_eq!(
        cured.advance_to_bounded(100.0, 10_000_000),
        Ok(Outcome::Reached)
    );
    let e = cured.kinetic_energy() + cured.potential_energy();
    let floor = 2.0 * 1.0 * 0.5; // m g σ/2: at rest on the floor
    assert!(e > floor && e < floor * (1.0 + 1e-2), "energy {e}");
}

/// A dense, strongly inelastic gas between walls collapses as in the periodic box:
/// reported, with the state consistent.
#[test]
fn collapse_is_reported_between_walls() {
    let scene = Scene::lattice(400, 0.7)
        .seed(31)
        .walls_x(Some(WallPair::hard(1.0)))
        .walls_y(Some(WallPair::hard(1.0)))
        .thermalise(5.0)
        .restitution(Restitution::ContactVelocity(0.0));
    let mut sim = Simulation::new(&scene).unwrap();
    match sim.advance_collisions_bounded(1_000_000, 20_000_000) {
        Outcome::Collapse(c) => {
            assert_eq!(c.time, sim.time());
            assert!(c.burst >= 1000);
        }
        other => panic!("expected a collapse, got {other:?}"),
    }
    assert!(common::closest_pair_ratio(&sim) >= 1.0 - 1e-9);
    assert!(common::wall_clearance(&sim) >= -1e-9);
}
