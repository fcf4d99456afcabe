//! The trace fixtures of `tests/fixtures/traces/`: traces written by libgranular
//! 0.2.0 (trace format 1), the first version that writes traces, kept so that every
//! later version is checked to read and verify them (`tests/trace_fixtures.rs`).
//! `cargo run --release --example trace_fixtures` writes them again; it must write
//! the same bytes (the test checks that too), so a change of the format or of the
//! trajectories shows as a failure rather than as new fixtures.
//!
//! Every detail (hashes only, every collision, every event), every precision (f32,
//! f64, double-double, periodic), and walls with gravity, Lees–Edwards shear and
//! rough disks (f64); one trace changes its law part-way. N = 64, 1000–1500
//! collisions each (some 20 collisions per disk).

use granular::trace::{Detail, Options, Recorder};
use granular::{Outcome, Precision, Restitution, Roughness, Scene, Simulation, Wall, WallPair};

/// One fixture: its file name, scene, what it records and for how long.
pub struct Fixture {
    /// The file name in `tests/fixtures/traces/`.
    pub name: &'static str,
    /// The scene.
    pub scene: Scene,
    /// What the trace records.
    pub options: Options,
    /// Collisions run.
    pub collisions: u64,
    /// A law change after this many collisions.
    pub law_change: Option<(u64, Restitution)>,
}

fn gas(seed: u64) -> Scene {
    Scene::lattice(64, 0.25)
        .seed(seed)
        .thermalise(1.0)
        .restitution(Restitution::MomentumExchange(0.9))
}

fn opts(detail: Detail, hash_every: u64, checkpoint_every: u64) -> Options {
    Options {
        detail,
        hash_every,
        checkpoint_every,
    }
}

/// Every fixture, in order.
pub fn fixtures() -> Vec<Fixture> {
    let f = |name, scene, options, collisions| Fixture {
        name,
        scene,
        options,
        collisions,
        law_change: None,
    };
    vec![
        Fixture {
            law_change: Some((800, Restitution::ContactVelocity(0.8))),
            ..f(
                "periodic-f64-hashes.trace",
                gas(11),
                opts(Detail::Hashes, 100, 2500),
                1500,
            )
        },
        f(
            "periodic-f64-collisions.trace",
            gas(11),
            opts(Detail::Collisions, 250, 2500),
            1500,
        ),
        f(
            "periodic-f64-events.trace",
            gas(11),
            opts(Detail::Events, 500, 0),
            1000,
        ),
        f(
            "periodic-f32-collisions.trace",
            gas(11).precision(Precision::F32),
            opts(Detail::Collisions, 250, 2500),
            1500,
        ),
        f(
            "periodic-dd-collisions.trace",
            gas(11).precision(Precision::DoubleDouble),
            opts(Detail::Collisions, 250, 2500),
            1500,
        ),
        f(
            "walls-gravity-f64-events.trace",
            Scene::lattice(64, 0.25)
                .seed(12)
                .walls_x(Some(WallPair::hard(0.9)))
                .walls_y(Some(WallPair {
                    lower: Wall::Hard { restitution: 0.9 },
                    upper: Wall::Hard { restitution: 1.0 },
                }))
                .gravity([0.0, -2.0])
                .thermalise(1.0)
                .restitution(Restitution::MomentumExchange(0.9)),
            opts(Detail::Events, 250, 2500),
            1000,
        ),
        f(
            "sheared-f64-events.trace",
            Scene::lattice(64, 0.25)
                .seed(13)
                .shear_rate(5.0)
                .thermalise(1.0)
                .restitution(Restitution::ContactVelocity(0.9)),
            opts(Detail::Events, 250, 2500),
            1000,
        ),
        f(
            "rough-f64-collisions.trace",
            gas(14).roughness(Some(Roughness::disks(0.5))),
            opts(Detail::Collisions, 250, 2500),
            1500,
        ),
    ]
}

/// The trace the fixture's recording writes with this build.
pub fn record(f: &Fixture) -> Vec<u8> {
    let sim = Simulation::new(&f.scene).expect("a fixture's scene builds");
    let text = format!("{} (tests/common/trace_fixtures.rs)", f.name);
    let mut rec = Recorder::new(sim, f.options, &text, Vec::new()).expect("the recorder starts");
    let reached = |o: Result<Outcome, _>| {
        assert_eq!(o.expect("the run records"), Outcome::Reached, "{}", f.name)
    };
    match f.law_change {
        Some((at, law)) => {
            reached(rec.advance_collisions(at));
            rec.set_restitution(law, 0.0).expect("the law is valid");
            reached(rec.advance_collisions(f.collisions - at));
        }
        None => reached(rec.advance_collisions(f.collisions)),
    }
    rec.finish().expect("the trace ends").1
}
