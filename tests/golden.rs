//! Golden trajectories: exact bits of the reference runs (the four laws and species,
//! and the f32 and double-double states), pinned with insta.
//!
//! Each snapshot holds the outcome, the state hash, the bits of the clock and of the
//! kinetic energy, the collision count, and the exact bits of the positions and
//! velocities of disks 0..5. Any change to the arithmetic of the event loop changes
//! them: that is the point. When a change of the bits is intended (and the physics
//! tests still pass), re-accept with `INSTA_UPDATE=always cargo test --test golden`
//! (or `cargo insta review`).

// The scenes and the fingerprint live once, for this file and for the programs that
// tests/cross_arch.rs builds with other compilers and for other architectures.
#[path = "common/golden_scenes.rs"]
mod golden_scenes;
use golden_scenes::{fingerprint, golden_scene, golden_scenes};

/// One test per golden scene, named as before, each pinned by its snapshot.
macro_rules! golden {
    ($($test:ident: $name:literal;)*) => {
        $(#[test]
        fn $test() {
            insta::assert_snapshot!($name, fingerprint(&golden_scene($name)));
        })*

        /// Every golden scene has its test above.
        #[test]
        fn every_golden_scene_is_pinned() {
            let mut pinned = vec![$($name),*];
            let mut scenes: Vec<&str> = golden_scenes().into_iter().map(|(n, _)| n).collect();
            pinned.sort();
            scenes.sort();
            assert_eq!(pinned, scenes);
        }
    };
}

golden! {
    golden_elastic: "elastic";
    golden_momentum_exchange_0_9: "momentum_exchange_0_9";
    golden_tc_model_dense: "tc_dense";
    golden_rough: "rough";
    golden_rough_polydisperse: "rough_polydisperse";
    golden_polydisperse: "polydisperse";
    golden_f32_state: "f32";
    golden_double_double_state: "double_double";
    golden_walls_and_gravity: "walls_gravity";
    golden_thermal_walls_and_thermostat: "thermal_thermostat";
    golden_lees_edwards: "lees_edwards";
    golden_threshold_law: "threshold";
    golden_viscoelastic_law: "viscoelastic";
    golden_viscoelastic_with_tc_in_double_double: "viscoelastic_tc_double_double";
    golden_threshold_law_between_hard_walls: "threshold_walls";
}
