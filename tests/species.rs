//! The polydisperse code path is the monodisperse physics when all disks are alike:
//! per-disk data must change nothing but the cost.

use granular::{Restitution, Scene, Simulation, Sizes};

#[test]
fn polydisperse_path_with_equal_disks_reproduces_monodisperse_bits() {
    let n = 900;
    let sigma = (0.25f64 / n as f64).sqrt();
    for law in [Restitution::Elastic, Restitution::MomentumExchange(0.9)] {
        let mono = Scene::lattice(n, 0.25)
            .seed(4)
            .thermalise(2.0)
            .restitution(law);
        let poly = mono.clone().sizes(Sizes::PerDisk {
            diameters: vec![sigma; n],
            masses: vec![1.0; n],
        });
        let mut a = Simulation::new(&mono).expect("valid scene");
        let mut b = Simulation::new(&poly).expect("valid scene");
        assert!(!a.is_polydisperse() && b.is_polydisperse());
        assert_eq!(a.advance_collisions(30_000), granular::Outcome::Reached);
        assert_eq!(b.advance_collisions(30_000), granular::Outcome::Reached);
        // Same diameters and masses enter the hash, so equal hashes mean equal bits.
        assert_eq!(a.state_hash(), b.state_hash(), "{law:?}");
        assert_eq!(a.time().to_bits(), b.time().to_bits());
    }
}
