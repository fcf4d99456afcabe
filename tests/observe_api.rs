//! The observation API's contracts: observing never changes the trajectory (bit
//! for bit), the plain-data input is validated with typed errors, and the errors
//! print what is wrong.

use granular::observe::{self, sim, Disks, MonteCarlo, ObserveError, PerDisk};
use granular::{Restitution, Scene, Simulation};

#[test]
fn observing_does_not_perturb_the_trajectory() {
    let scene = Scene::lattice(1000, 0.25)
        .seed(3)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.9));
    let mut quiet = Simulation::new(&scene).unwrap();
    let mut watched = Simulation::new(&scene).unwrap();
    let sigma = watched.diameters()[0];
    for _ in 0..5 {
        assert_eq!(quiet.advance_collisions(1000), granular::Outcome::Reached);
        assert_eq!(watched.advance_collisions(1000), granular::Outcome::Reached);
        let before = watched.state_hash();
        sim::clusters(&watched, observe::DEFAULT_GAP).unwrap();
        sim::neighbourhood(&watched, 4.0, observe::CentralDisk::Counted).unwrap();
        sim::anti_percolation(&watched, sigma).unwrap();
        sim::anti_percolation_mc(
            &watched,
            &observe::paper_bullet_sizes(sigma).unwrap(),
            MonteCarlo::default(),
        )
        .unwrap();
        sim::radial_distribution(&watched, sigma, 3.0 * sigma, 20).unwrap();
        sim::structure_factor(&watched, 0.5 / sigma).unwrap();
        sim::velocity_stats(&watched).unwrap();
        sim::temperature(&watched).unwrap();
        sim::tau(&watched, observe::TauConvention::CurrentEnergy).unwrap();
        observe::Sample::of(&watched);
        assert_eq!(watched.state_hash(), before);
    }
    assert_eq!(quiet.state_hash(), watched.state_hash());
}

#[test]
fn plain_data_is_validated() {
    let p = [[0.1, 0.2], [0.9, 0.5]];
    assert!(Disks::new(&p, [1.0, 1.0], 0.1).is_ok());
    assert_eq!(
        Disks::new(&[], [1.0, 1.0], 0.1).unwrap_err(),
        ObserveError::Empty { what: "positions" }
    );
    assert!(matches!(
        Disks::new(&p, [0.0, 1.0], 0.1),
        Err(ObserveError::InvalidBox { .. })
    ));
    assert!(matches!(
        Disks::new(&[[f64::NAN, 0.1]], [1.0, 1.0], 0.1),
        Err(ObserveError::InvalidDisk {
            index: 0,
            what: "position",
            ..
        })
    ));
    assert!(matches!(
        Disks::new(&[[0.1, 0.1], [0.5, 1.0]], [1.0, 1.0], 0.1),
        Err(ObserveError::OutsideBox { index: 1, .. })
    ));
    assert!(matches!(
        Disks::new(&p, [1.0, 1.0], f64::INFINITY),
        Err(ObserveError::InvalidParameter { .. })
    ));
    let d = [0.1, 0.2, 0.3];
    assert!(matches!(
        Disks::new(&p, [1.0, 1.0], &d[..]),
        Err(ObserveError::LengthMismatch {
            len: 3,
            expected: 2,
            ..
        })
    ));
    // Unwrapped coordinates from another code: wrap first.
    let mut q = [[-0.25, 1.5], [3.0, -2.0]];
    observe::wrap_into_box(&mut q, [1.0, 1.0]).unwrap();
    assert_eq!(q, [[0.75, 0.5], [0.0, 0.0]]);
    assert!(Disks::new(&q, [1.0, 1.0], PerDisk::All(0.1)).is_ok());
    // The disks view reports its derived quantities.
    let disks = Disks::new(&p, [2.0, 1.0], 0.1).unwrap();
    assert_eq!(disks.n(), 2);
    assert_eq!(disks.area(), 2.0);
    assert_eq!(disks.half_min_side(), 0.5);
    assert!((disks.area_fraction() - 2.0 * std::f64::consts::PI * 0.01 / 8.0).abs() < 1e-15);
}

#[test]
fn errors_print_what_is_wrong() {
    let cases: Vec<(ObserveError, &str)> = vec![
        (
            ObserveError::Empty { what: "bullets" },
            "bullets must not be empty",
        ),
        (
            ObserveError::RangeTooLarge {
                what: "neighbourhood radius R = alpha*sigma",
                value: 6.0,
                limit: 5.0,
            },
            "below half the smaller box side",
        ),
        (
            ObserveError::InvalidParameter {
                name: "alpha",
                value: -1.0,
                allowed: "finite, > 0",
            },
            "`alpha` = -1",
        ),
        (ObserveError::TooFewDisks { n: 1, needed: 2 }, "at least 2"),
    ];
    for (e, want) in cases {
        let s = e.to_string();
        assert!(s.contains(want), "{s:?} should contain {want:?}");
        let _: &dyn std::error::Error = &e;
    }
}
