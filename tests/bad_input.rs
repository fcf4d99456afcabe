//! Every invalid input is rejected with its typed error (never a panic, never Ok), the
//! error names the offending field or disk, and the simulation stays usable after a
//! refused call. Corrupt checkpoints are rejected with the right `CheckpointError`.

use granular::{
    AdvanceError, Arrangement, CheckpointError, EngineOptions, Outcome, Restitution, Scene,
    SceneError, Simulation, Sizes, State, CHECKPOINT_VERSION,
};

const L: f64 = 10.0;

/// Four well separated disks of diameter 1 in a 10 × 10 box.
fn good_state() -> State {
    State {
        positions: vec![[1.0, 1.0], [3.0, 1.0], [5.0, 5.0], [7.0, 8.0]],
        velocities: vec![[0.1, 0.2], [-0.3, 0.1], [0.5, -0.5], [0.0, 0.4]],
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 1.0,
    }
}

fn build(state: State) -> Result<Simulation, SceneError> {
    Simulation::new(&Scene::given([L, L], state))
}

fn err(state: State) -> SceneError {
    match build(state) {
        Ok(_) => panic!("an invalid state was accepted"),
        Err(e) => e,
    }
}

fn scene_err(scene: &Scene) -> SceneError {
    match Simulation::new(scene) {
        Ok(_) => panic!("an invalid scene was accepted: {scene:?}"),
        Err(e) => e,
    }
}

#[test]
fn the_good_state_is_accepted() {
    // The baseline of every mutation below.
    assert!(build(good_state()).is_ok());
}

#[test]
fn non_finite_positions_and_velocities_name_the_disk() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for c in 0..2 {
            let mut s = good_state();
            s.positions[2][c] = bad;
            match err(s) {
                SceneError::InvalidDisk {
                    disk: 2,
                    what,
                    value,
                } => {
                    assert_eq!(what, "position");
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
                }
                e => panic!("position {bad}: got {e:?}"),
            }
            let mut s = good_state();
            s.velocities[3][c] = bad;
            match err(s) {
                SceneError::InvalidDisk {
                    disk: 3,
                    what: "velocity",
                    ..
                } => {}
                e => panic!("velocity {bad}: got {e:?}"),
            }
        }
    }
}

#[test]
fn position_outside_the_box_is_outside_box() {
    for p in [
        [L, 5.0],
        [5.0, L],
        [-0.1, 5.0],
        [5.0, -1e-300],
        [11.0, 11.0],
        [1e300, 0.0],
    ] {
        let mut s = good_state();
        s.positions[1] = p;
        match err(s) {
            SceneError::OutsideBox { disk: 1, x, y } => assert_eq!([x, y], p),
            e => panic!("{p:?}: got {e:?}"),
        }
    }
    // Just inside is fine.
    let mut s = good_state();
    s.positions[1] = [L - 1e-12, 1.0];
    s.positions[0] = [0.0, 3.0];
    assert!(build(s).is_ok());
}

#[test]
fn bad_common_diameter_or_mass_is_invalid_parameter() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut s = good_state();
        s.diameter = bad;
        match err(s) {
            SceneError::InvalidParameter {
                name: "diameter", ..
            } => {}
            e => panic!("diameter {bad}: got {e:?}"),
        }
        let mut s = good_state();
        s.mass = bad;
        match err(s) {
            SceneError::InvalidParameter { name: "mass", .. } => {}
            e => panic!("mass {bad}: got {e:?}"),
        }
    }
}

#[test]
fn bad_per_disk_diameter_or_mass_names_the_disk() {
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut s = good_state();
        let mut d = vec![1.0; 4];
        d[2] = bad;
        s.diameters = Some(d);
        match err(s) {
            SceneError::InvalidDisk {
                disk: 2,
                what: "diameter",
                ..
            } => {}
            e => panic!("diameter {bad}: got {e:?}"),
        }
        let mut s = good_state();
        let mut m = vec![1.0; 4];
        m[1] = bad;
        s.masses = Some(m);
        match err(s) {
            SceneError::InvalidDisk {
                disk: 1,
                what: "mass",
                ..
            } => {}
            e => panic!("mass {bad}: got {e:?}"),
        }
    }
}

#[test]
fn bad_lattice_sizes_are_rejected() {
    for bad in [0.0, -0.5, f64::NAN] {
        let e = scene_err(&Scene::lattice(100, 0.25).sizes(Sizes::Diameter {
            sigma: bad,
            mass: 1.0,
        }));
        assert!(
            matches!(e, SceneError::InvalidParameter { name: "sigma", .. }),
            "sigma {bad}: {e:?}"
        );
        let e = scene_err(&Scene::lattice(100, 0.25).sizes(Sizes::Diameter {
            sigma: 0.01,
            mass: bad,
        }));
        assert!(
            matches!(e, SceneError::InvalidParameter { name: "mass", .. }),
            "mass {bad}: {e:?}"
        );
        let e = scene_err(&Scene::lattice(100, bad));
        assert!(
            matches!(e, SceneError::InvalidParameter { name: "rho", .. }),
            "rho {bad}: {e:?}"
        );
        let mut d = vec![0.01; 100];
        d[17] = bad;
        let e = scene_err(&Scene::lattice(100, 0.25).sizes(Sizes::PerDisk {
            diameters: d,
            masses: vec![1.0; 100],
        }));
        assert!(
            matches!(
                e,
                SceneError::InvalidDisk {
                    disk: 17,
                    what: "diameter",
                    ..
                }
            ),
            "per-disk {bad}: {e:?}"
        );
    }
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = scene_err(&Scene::lattice(100, 0.25).kt(bad));
        assert!(
            matches!(e, SceneError::InvalidParameter { name: "kt", .. }),
            "kt {bad}: {e:?}"
        );
        let e = scene_err(&Scene::lattice(100, 0.25).thermalise(bad));
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "thermalise",
                    ..
                }
            ),
            "thermalise {bad}: {e:?}"
        );
    }
}

#[test]
fn overlapping_pair_is_overlap_with_its_indices() {
    let mut s = good_state();
    s.positions[3] = [3.5, 1.2]; // 0.54 from disk 1
    match err(s) {
        SceneError::Overlap {
            first: 1,
            second: 3,
            distance,
            contact,
        } => {
            assert!(
                (distance - (0.25f64 + 0.04).sqrt()).abs() < 1e-12,
                "{distance}"
            );
            assert_eq!(contact, 1.0);
        }
        e => panic!("got {e:?}"),
    }
    // Through the periodic boundary.
    let mut s = good_state();
    s.positions[0] = [0.2, 5.0];
    s.positions[2] = [9.5, 5.1];
    match err(s) {
        SceneError::Overlap {
            first: 0,
            second: 2,
            distance,
            ..
        } => {
            assert!(
                (distance - (0.49f64 + 0.01).sqrt()).abs() < 1e-12,
                "{distance}"
            );
        }
        e => panic!("periodic overlap: got {e:?}"),
    }
    // Unequal diameters: contact at (σ₁ + σ₂)/2.
    let mut s = good_state();
    s.diameters = Some(vec![1.0, 3.1, 1.0, 1.0]); // contact 2.05 > distance 2
    match err(s) {
        SceneError::Overlap {
            first: 0,
            second: 1,
            contact,
            ..
        } => assert_eq!(contact, 2.05),
        e => panic!("polydisperse overlap: got {e:?}"),
    }
}

#[test]
fn disks_exactly_in_contact_at_the_start_are_accepted() {
    let mut s = good_state();
    s.positions[1] = [2.0, 1.0]; // distance exactly 1 from disk 0
    s.velocities[0] = [1.0, 0.0];
    s.velocities[1] = [-1.0, 0.0];
    // Across the periodic boundary: 0.25 and 9.25 are exactly 1 apart.
    s.positions[2] = [0.25, 6.0];
    s.positions[3] = [9.25, 6.0];
    let mut sim = build(s).expect("touching disks are not overlapping");
    // The touching, approaching pair collides at once, and the run goes on.
    assert_eq!(sim.advance_collisions(1), Outcome::Reached);
    assert_eq!(sim.time(), 0.0);
    assert!(sim.velocities()[0][0] < 0.0);
    assert_eq!(sim.advance_to(5.0), Ok(Outcome::Reached));
}

#[test]
fn invalid_restitution_is_invalid_parameter() {
    for r in [-0.1, 1.1, f64::NAN, f64::INFINITY] {
        let e = scene_err(
            &Scene::given([L, L], good_state()).restitution(Restitution::ContactVelocity(r)),
        );
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "restitution r",
                    ..
                }
            ),
            "r = {r}: {e:?}"
        );
        let e = scene_err(&Scene::lattice(100, 0.25).restitution(Restitution::ContactVelocity(r)));
        assert!(
            matches!(e, SceneError::InvalidParameter { .. }),
            "lattice r = {r}: {e:?}"
        );
    }
    for rm in [0.49, 1.01, 0.0, -1.0, f64::NAN] {
        let e = scene_err(
            &Scene::given([L, L], good_state()).restitution(Restitution::MomentumExchange(rm)),
        );
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "momentum exchange r_M",
                    ..
                }
            ),
            "r_M = {rm}: {e:?}"
        );
    }
    // The bounds themselves are valid.
    for law in [
        Restitution::ContactVelocity(0.0),
        Restitution::ContactVelocity(1.0),
        Restitution::MomentumExchange(0.5),
        Restitution::MomentumExchange(1.0),
    ] {
        assert!(
            Simulation::new(&Scene::given([L, L], good_state()).restitution(law)).is_ok(),
            "{law:?}"
        );
    }
}

#[test]
fn set_restitution_rejects_bad_values_and_keeps_the_simulation_usable() {
    let scene = Scene::lattice(200, 0.25).seed(4).thermalise(1.0);
    let mut twin = Simulation::new(&scene).unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    for (law, tc) in [
        (Restitution::ContactVelocity(1.1), 0.0),
        (Restitution::MomentumExchange(0.49), 0.0),
        (Restitution::Elastic, -1.0),
        (Restitution::Elastic, f64::NAN),
    ] {
        assert!(
            matches!(
                sim.set_restitution(law, tc),
                Err(SceneError::InvalidParameter { .. })
            ),
            "{law:?} {tc}"
        );
    }
    assert_eq!(sim.restitution(), Restitution::Elastic);
    assert_eq!(sim.tc(), 0.0);
    assert_eq!(sim.advance_collisions(1000), granular::Outcome::Reached);
    assert_eq!(twin.advance_collisions(1000), granular::Outcome::Reached);
    assert_eq!(sim.state_hash(), twin.state_hash());
}

#[test]
fn no_disks_is_no_disks() {
    assert_eq!(scene_err(&Scene::lattice(0, 0.25)), SceneError::NoDisks);
    let s = State {
        positions: vec![],
        velocities: vec![],
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 1.0,
    };
    assert_eq!(err(s), SceneError::NoDisks);
}

#[test]
fn box_smaller_than_a_disk_is_box_too_small() {
    let s = State {
        positions: vec![[0.5, 0.5]],
        velocities: vec![[0.0, 0.0]],
        diameters: None,
        masses: None,
        diameter: 2.0,
        mass: 1.0,
    };
    match Simulation::new(&Scene::given([1.5, 10.0], s.clone())) {
        Err(SceneError::BoxTooSmall { side, diameter }) => assert_eq!((side, diameter), (1.5, 2.0)),
        other => panic!("got {other:?}"),
    }
    // A side equal to the diameter is too small as well.
    assert!(matches!(
        Simulation::new(&Scene::given([2.0, 10.0], s)),
        Err(SceneError::BoxTooSmall { .. })
    ));
    let e = scene_err(&Scene::lattice(1, 0.25).sizes(Sizes::Diameter {
        sigma: 1.0,
        mass: 1.0,
    }));
    assert!(matches!(e, SceneError::BoxTooSmall { .. }), "{e:?}");
    for side in [0.0, -1.0, f64::NAN] {
        let e = scene_err(&Scene::lattice(10, 0.25).box_size(side, 1.0));
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "box_size[0]",
                    ..
                }
            ),
            "{side}: {e:?}"
        );
    }
}

#[test]
fn too_dense_for_the_lattice_is_too_dense_for_lattice() {
    // Square array of 10 × 10 with spacing 0.1; ρ* = 1.05 gives σ ≈ 0.1025 > 0.1.
    match Simulation::new(&Scene::lattice(100, 1.05)) {
        Err(SceneError::TooDenseForLattice { spacing, diameter }) => {
            assert!((spacing - 0.1).abs() < 1e-15);
            assert!(diameter > spacing);
        }
        other => panic!("got {:?}", other.map(|_| ())),
    }
    let e = scene_err(&Scene::lattice(100, 1.05).arrangement(Arrangement::Triangular));
    assert!(matches!(e, SceneError::TooDenseForLattice { .. }), "{e:?}");
    // Just below the square array's limit is accepted.
    assert!(Simulation::new(&Scene::lattice(100, 0.99)).is_ok());
}

#[test]
fn length_mismatch_names_the_array() {
    let mut s = good_state();
    s.velocities.pop();
    assert_eq!(
        err(s),
        SceneError::LengthMismatch {
            name: "velocities",
            len: 3,
            expected: 4
        }
    );
    let mut s = good_state();
    s.diameters = Some(vec![1.0; 5]);
    assert_eq!(
        err(s),
        SceneError::LengthMismatch {
            name: "diameters",
            len: 5,
            expected: 4
        }
    );
    let mut s = good_state();
    s.masses = Some(vec![1.0; 3]);
    assert_eq!(
        err(s),
        SceneError::LengthMismatch {
            name: "masses",
            len: 3,
            expected: 4
        }
    );
    let e = scene_err(&Scene::lattice(10, 0.25).sizes(Sizes::PerDisk {
        diameters: vec![0.01; 9],
        masses: vec![1.0; 10],
    }));
    assert_eq!(
        e,
        SceneError::LengthMismatch {
            name: "diameters",
            len: 9,
            expected: 10
        }
    );
    let e = scene_err(&Scene::lattice(10, 0.25).sizes(Sizes::PerDisk {
        diameters: vec![0.01; 10],
        masses: vec![1.0; 11],
    }));
    assert_eq!(
        e,
        SceneError::LengthMismatch {
            name: "masses",
            len: 11,
            expected: 10
        }
    );
}

#[test]
fn negative_or_nan_tc_is_invalid_parameter() {
    for tc in [-1e-6, -1.0, f64::NAN, f64::INFINITY] {
        let e = scene_err(&Scene::given([L, L], good_state()).tc(tc));
        assert!(
            matches!(e, SceneError::InvalidParameter { name: "tc", .. }),
            "tc = {tc}: {e:?}"
        );
    }
}

#[test]
fn invalid_engine_options_are_invalid_parameter() {
    let d = EngineOptions::default();
    for (o, name) in [
        (
            EngineOptions {
                cell_factor: 0.5,
                ..d
            },
            "cell_factor",
        ),
        (
            EngineOptions {
                cell_factor: f64::NAN,
                ..d
            },
            "cell_factor",
        ),
        (
            EngineOptions {
                max_cells_per_disk: 0.0,
                ..d
            },
            "max_cells_per_disk",
        ),
        (
            EngineOptions {
                collapse_rel: -1.0,
                ..d
            },
            "collapse_rel",
        ),
        (
            EngineOptions {
                collapse_limit: 0,
                ..d
            },
            "collapse_limit",
        ),
    ] {
        match scene_err(&Scene::lattice(10, 0.25).options(o)) {
            SceneError::InvalidParameter { name: got, .. } => assert_eq!(got, name, "{o:?}"),
            e => panic!("{o:?}: {e:?}"),
        }
    }
}

#[test]
fn invalid_advance_targets_are_refused_and_the_simulation_stays_usable() {
    let scene = Scene::lattice(200, 0.25).seed(2).thermalise(1.0);
    let mut twin = Simulation::new(&scene).unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.advance_to(0.5).unwrap(), granular::Outcome::Reached);
    assert_eq!(twin.advance_to(0.5).unwrap(), granular::Outcome::Reached);
    let h = sim.state_hash();
    for t in [f64::NAN, 0.4, -1.0, f64::NEG_INFINITY, f64::INFINITY] {
        match sim.advance_to(t) {
            Err(AdvanceError::InvalidTarget { target, now }) => {
                assert!(target.to_bits() == t.to_bits());
                assert_eq!(now, 0.5);
            }
            other => panic!("advance_to({t}) gave {other:?}"),
        }
        assert!(
            matches!(
                sim.advance_to_bounded(t, 10),
                Err(AdvanceError::InvalidTarget { .. })
            ),
            "{t}"
        );
        assert_eq!(sim.state_hash(), h, "a refused call changed the state");
    }
    // Usable afterwards, and on the same trajectory as a twin that never saw bad calls.
    assert_eq!(sim.advance_to(1.0), Ok(Outcome::Reached));
    assert_eq!(twin.advance_to(1.0).unwrap(), granular::Outcome::Reached);
    assert_eq!(sim.state_hash(), twin.state_hash());
    // The present time itself is a valid target.
    assert_eq!(sim.advance_to(1.0), Ok(Outcome::Reached));
}

#[test]
fn error_messages_name_the_offending_field_or_disk() {
    let mut s = good_state();
    s.positions[3][0] = f64::NAN;
    let m = err(s).to_string();
    assert!(m.contains("disk 3") && m.contains("position"), "{m}");

    let mut s = good_state();
    s.velocities[2][1] = f64::INFINITY;
    let m = err(s).to_string();
    assert!(m.contains("disk 2") && m.contains("velocity"), "{m}");

    let mut s = good_state();
    s.positions[3] = [3.5, 1.2];
    let m = err(s).to_string();
    assert!(
        m.contains('1') && m.contains('3') && m.contains("overlap"),
        "{m}"
    );

    let mut s = good_state();
    s.positions[1] = [12.0, 1.0];
    let m = err(s).to_string();
    assert!(m.contains("disk 1") && m.contains("outside"), "{m}");

    let m = scene_err(&Scene::given([L, L], good_state()).tc(-1.0)).to_string();
    assert!(m.contains("tc"), "{m}");
    let m = scene_err(
        &Scene::given([L, L], good_state()).restitution(Restitution::ContactVelocity(1.1)),
    )
    .to_string();
    assert!(m.contains("restitution") && m.contains("1.1"), "{m}");
    let m = scene_err(
        &Scene::given([L, L], good_state()).restitution(Restitution::MomentumExchange(0.49)),
    )
    .to_string();
    assert!(m.contains("r_M") && m.contains("0.49"), "{m}");

    let mut s = good_state();
    s.masses = Some(vec![1.0; 3]);
    let m = err(s).to_string();
    assert!(
        m.contains("masses") && m.contains('3') && m.contains('4'),
        "{m}"
    );

    assert!(!SceneError::NoDisks.to_string().is_empty());
    let mut sim = build(good_state()).unwrap();
    let m = sim.advance_to(f64::NAN).unwrap_err().to_string();
    assert!(m.contains("target") && m.contains("NaN"), "{m}");
    for e in [
        CheckpointError::Truncated,
        CheckpointError::BadMagic,
        CheckpointError::UnsupportedVersion(7),
        CheckpointError::ChecksumMismatch,
        CheckpointError::Invalid("position"),
    ] {
        let m = e.to_string();
        assert!(!m.is_empty());
        if let CheckpointError::UnsupportedVersion(_) = e {
            assert!(m.contains('7'), "{m}");
        }
        if let CheckpointError::Invalid(_) = e {
            assert!(m.contains("position"), "{m}");
        }
    }
    // Formats 1 and 2 are libgranular 0.1's: the message says why they are refused.
    for v in [1, 2] {
        let m = CheckpointError::UnsupportedVersion(v).to_string();
        assert!(m.contains("0.1") && m.contains("bit-identically"), "{m}");
    }
}

// ---- checkpoints ------------------------------------------------------------------

/// A small checkpoint (N = 3) of a running simulation.
fn small_checkpoint() -> Vec<u8> {
    let s = State {
        positions: vec![[1.0, 1.0], [4.0, 2.0], [6.0, 7.0]],
        velocities: vec![[0.7, 0.2], [-0.3, 0.5], [0.1, -0.9]],
        diameters: None,
        masses: None,
        diameter: 1.0,
        mass: 1.0,
    };
    let mut sim = build(s).unwrap();
    assert_eq!(sim.advance_to(3.0).unwrap(), granular::Outcome::Reached);
    let bytes = sim.checkpoint();
    assert!(
        Simulation::restore(&bytes).is_ok(),
        "the intact checkpoint must restore"
    );
    bytes
}

fn restore_err(bytes: &[u8]) -> CheckpointError {
    match Simulation::restore(bytes) {
        Ok(_) => panic!("corrupt checkpoint of {} bytes restored", bytes.len()),
        Err(e) => e,
    }
}

#[test]
fn restore_of_an_empty_slice_is_truncated() {
    assert_eq!(restore_err(&[]), CheckpointError::Truncated);
}

#[test]
fn restore_of_every_truncation_fails_without_panic() {
    let bytes = small_checkpoint();
    for len in 0..bytes.len() {
        let e = restore_err(&bytes[..len]);
        assert!(
            matches!(
                e,
                CheckpointError::Truncated | CheckpointError::ChecksumMismatch
            ),
            "truncated to {len} of {}: {e:?}",
            bytes.len()
        );
    }
}

/// The documented meaning of `Truncated` is "the buffer ended before the checkpoint
/// did": a prefix of a valid checkpoint should say so, not claim corruption.
#[test]
fn restore_of_every_truncation_reports_truncated() {
    let bytes = small_checkpoint();
    let mut wrong = Vec::new();
    for len in 0..bytes.len() {
        let e = restore_err(&bytes[..len]);
        if e != CheckpointError::Truncated {
            wrong.push((len, e));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {} truncations not reported as Truncated, e.g. {:?}",
        wrong.len(),
        bytes.len(),
        &wrong[..wrong.len().min(3)]
    );
}

#[test]
fn restore_with_a_single_bit_flip_is_rejected() {
    let bytes = small_checkpoint();
    // Every bit of every byte (a few thousand restores of a tiny checkpoint).
    for pos in 0..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[pos] ^= 1 << bit;
            let e = restore_err(&b);
            let ok = match pos {
                0..=7 => e == CheckpointError::BadMagic,
                8..=11 => {
                    let v = u32::from_le_bytes(b[8..12].try_into().unwrap());
                    if (3..=CHECKPOINT_VERSION).contains(&v) {
                        // Another version this library reads (4 for 6): the
                        // header's checksum covers the version word.
                        e == CheckpointError::ChecksumMismatch
                    } else {
                        matches!(e, CheckpointError::UnsupportedVersion(w) if w == v)
                    }
                }
                _ => e == CheckpointError::ChecksumMismatch,
            };
            assert!(ok, "bit {bit} of byte {pos}: {e:?}");
        }
    }
}

#[test]
fn restore_with_wrong_magic_is_bad_magic() {
    let mut b = small_checkpoint();
    b[..8].copy_from_slice(b"GRANULAX");
    assert_eq!(restore_err(&b), CheckpointError::BadMagic);
    assert_eq!(
        restore_err(b"not a checkpoint at all, just some text"),
        CheckpointError::BadMagic
    );
    assert_eq!(restore_err(b"XY"), CheckpointError::BadMagic);
}

#[test]
fn restore_with_wrong_version_is_unsupported_version() {
    for v in [0u32, 1, 2, CHECKPOINT_VERSION + 1, u32::MAX] {
        let mut b = small_checkpoint();
        b[8..12].copy_from_slice(&v.to_le_bytes());
        assert_eq!(restore_err(&b), CheckpointError::UnsupportedVersion(v));
    }
}

/// Reimplements the checkpoint checksum (the state hasher, documented as stable by
/// contract, over the little-endian 8-byte words of the body with the length first),
/// so that the restore validation behind the checksum can be exercised.
fn forge_checksum(body: &[u8]) -> [u8; 8] {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut word = |w: u64| {
        h = (h ^ w).wrapping_mul(0x0000_0100_0000_01b3);
        h ^= h >> 29;
    };
    word(body.len() as u64);
    let mut chunks = body.chunks_exact(8);
    for c in &mut chunks {
        word(u64::from_le_bytes(c.try_into().unwrap()));
    }
    let mut tail = [0u8; 8];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    word(u64::from_le_bytes(tail));
    let mut z = h;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)).to_le_bytes()
}

/// Well-checksummed checkpoints with nasty field values: restore must either refuse
/// (any variant but `ChecksumMismatch`) or give a simulation that runs without panicking.
#[test]
fn restore_of_forged_checkpoints_never_panics() {
    use granular::{Thermostat, Wall, WallPair};
    // The periodic box, a general world (walls hard and thermal, gravity, the
    // thermostat), a sheared one, rough disks and a vibrated bed.
    let general = |scene: Scene| {
        let mut sim = Simulation::new(&scene).unwrap();
        let _ = sim.advance_collisions(200);
        sim.checkpoint()
    };
    let walled = general(
        Scene::lattice(20, 0.2)
            .seed(4)
            .walls_x(Some(WallPair::hard(0.9)))
            .walls_y(Some(WallPair {
                lower: Wall::Thermal { kt: 1.5 },
                upper: Wall::Hard { restitution: 1.0 },
            }))
            .gravity([0.2, -1.0])
            .thermostat(Some(Thermostat {
                rate: 1.0,
                strength: 0.1,
            })),
    );
    let sheared = general(Scene::lattice(30, 0.2).seed(5).shear_rate(3.0).options(
        granular::EngineOptions {
            max_cells_per_disk: 4.0,
            ..Default::default()
        },
    ));
    let rough = general(
        Scene::lattice(20, 0.2)
            .seed(6)
            .roughness(Some(granular::Roughness::disks(0.5))),
    );
    // A vibrated bed: the moving wall's engine and its checkpoint format.
    let vibrated = general(
        Scene::lattice(20, 0.0)
            .sizes(granular::Sizes::Diameter {
                sigma: 1.0,
                mass: 1.0,
            })
            .box_size(12.0, 30.0)
            .seed(7)
            .walls_y(Some(WallPair {
                lower: Wall::vibrating(0.9, 0.3, 3.0),
                upper: Wall::hard(1.0),
            }))
            .gravity([0.0, -1.0]),
    );
    for (scene, bytes) in [
        ("periodic", small_checkpoint()),
        ("walled", walled),
        ("sheared", sheared),
        ("rough", rough),
        ("vibrated", vibrated),
    ] {
        forge_each_field(scene, &bytes);
    }
}

/// Forges every 4-byte position of a checkpoint's body with nasty values under a
/// good checksum: restore refuses, or gives a simulation that runs, stays finite
/// and writes a checkpoint that restores (a state it accepts is one it could reach).
fn forge_each_field(scene: &str, bytes: &[u8]) {
    let bytes = bytes.to_vec();
    let body_len = bytes.len() - 8;
    // Sanity: the forged checksum of the intact body is the real one.
    assert_eq!(
        forge_checksum(&bytes[..body_len]),
        bytes[body_len..],
        "checksum reimplementation is stale"
    );
    let patterns: [u64; 9] = [
        0,
        u64::MAX,
        f64::NAN.to_bits(),
        f64::INFINITY.to_bits(),
        (-1.0f64).to_bits(),
        1e300f64.to_bits(),
        1e150f64.to_bits(),
        u32::MAX as u64,
        0x0000_0001_0000_0001,
    ];
    let mut restored = 0;
    // Bytes 12..28 are the total length and the header checksum (covered by the
    // header checksum, not by the body's); forge everything after them.
    for at in (28..body_len).step_by(4) {
        for (k, &p) in patterns.iter().enumerate() {
            let mut b = bytes.clone();
            let width = if k % 2 == 0 { 8 } else { 4 };
            let end = (at + width).min(body_len);
            b[at..end].copy_from_slice(&p.to_le_bytes()[..end - at]);
            let sum = forge_checksum(&b[..body_len]);
            b[body_len..].copy_from_slice(&sum);
            match Simulation::restore(&b) {
                Ok(mut sim) => {
                    restored += 1;
                    let _ = sim.advance_collisions_bounded(5, 2000);
                    let _ = sim.state_hash();
                    let _ = sim.positions();
                    let what = format!("{scene}: {p:#x} at byte {at}");
                    assert!(
                        sim.kinetic_energy().is_finite() && sim.rotational_energy().is_finite(),
                        "{what}: accepted, and its energies became non-finite"
                    );
                    if let Err(e) = Simulation::restore(&sim.checkpoint()) {
                        panic!("{what}: accepted, but its own next checkpoint is refused: {e}");
                    }
                }
                Err(CheckpointError::ChecksumMismatch) => {
                    panic!("forged checksum rejected at {at}")
                }
                Err(_) => {}
            }
        }
    }
    assert!(
        restored < patterns.len() * (body_len - 28) / 4,
        "nothing was rejected"
    );
}

#[test]
fn an_unbounded_thermalisation_is_refused() {
    for t in [1e300, f64::INFINITY, 1.5 * granular::MAX_THERMALISE] {
        let e = scene_err(&Scene::lattice(100, 0.25).thermalise(t));
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "thermalise",
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().len() < 120, "{e}");
    }
}

#[test]
fn messages_print_extreme_numbers_short() {
    let e = scene_err(&Scene::lattice(100, 0.25).kt(-1e300));
    let m = e.to_string();
    assert!(m.contains("-1e300"), "{m}");
    assert!(m.len() < 120, "{m}");
    let mut sim = Simulation::new(&Scene::lattice(16, 0.2)).unwrap();
    let m = sim.advance_to(-1e300).unwrap_err().to_string();
    assert!(m.contains("-1e300") && m.len() < 150, "{m}");
}

/// Measurements whose value is undefined report an error, never NaN or ∞.
#[test]
fn undefined_measurements_are_errors_not_nan() {
    use granular::observe::{self, ObserveError, Sample};
    // a2 of one disk, and of disks that all move alike (⟨c²⟩ = 0).
    assert!(matches!(
        observe::a2(&[[1.0, 2.0]]),
        Err(ObserveError::TooFewDisks { n: 1, needed: 2 })
    ));
    assert!(observe::a2(&[[1.0, 2.0], [1.0, 2.0]]).is_err());
    assert!(observe::a2(&[[1.0, 2.0], [-1.0, 2.0]]).unwrap().is_finite());
    // τ at zero energy: the time unit σ/v is infinite.
    assert!(observe::tau(1.0, 0.01, 0.0, 1.0).is_err());
    assert!(observe::tau(1.0, 0.01, 1.0, 1.0).is_ok());
    let at_rest = Simulation::new(&Scene::lattice(16, 0.2).kt(0.0)).unwrap();
    let tau = observe::sim::tau(&at_rest, observe::TauConvention::CurrentEnergy);
    assert!(tau.is_err(), "{tau:?}");
    // Samples: a window at kT = 0 has no Z; hand-filled samples are validated.
    let s = |t: f64, e: f64, n: usize, lx: f64| Sample {
        time: t,
        collisions: 0,
        virial: 0.0,
        kinetic_energy: e,
        momentum: [0.0; 2],
        total_mass: n as f64,
        n,
        box_size: [lx, 1.0],
    };
    assert!(observe::virial_pressure(&s(0.0, 0.0, 10, 1.0), &s(1.0, 0.0, 10, 1.0)).is_err());
    assert!(observe::virial_pressure(&s(0.0, 9.0, 10, 1.0), &s(1.0, 9.0, 10, 1.0)).is_ok());
    for (a, b) in [
        (s(0.0, 9.0, 0, 1.0), s(1.0, 9.0, 0, 1.0)),
        (s(0.0, f64::NAN, 10, 1.0), s(1.0, 9.0, 10, 1.0)),
        (s(0.0, 9.0, 10, 0.0), s(1.0, 9.0, 10, 0.0)),
        (s(0.0, 9.0, 10, 1.0), s(f64::INFINITY, 9.0, 10, 1.0)),
    ] {
        for r in [
            observe::virial_pressure(&a, &b).map(|p| p.z),
            observe::collision_rate(&a, &b),
            observe::collision_frequency(&a, &b),
            a.temperature().and(b.temperature()),
        ] {
            assert!(r.is_err(), "accepted {a:?} .. {b:?}: {r:?}");
        }
    }
}

/// Counts a host passes must not ask for more than a configuration holds.
#[test]
fn requests_beyond_their_limits_are_typed_errors() {
    use granular::observe::{self, sim::Snapshot, MonteCarlo, ObserveError};
    let sim = Simulation::new(&Scene::lattice(400, 0.25).seed(3)).unwrap();
    let snap = Snapshot::of(&sim);
    let d = snap.disks().unwrap();
    let big = |r: Result<(), ObserveError>| {
        assert!(
            matches!(
                r,
                Err(ObserveError::TooLarge { .. } | ObserveError::InvalidParameter { .. })
            ),
            "{r:?}"
        )
    };
    for bins in [observe::MAX_BINS + 1, 1 << 32, usize::MAX] {
        big(observe::radial_distribution(&d, 0.0, 0.01, bins).map(|_| ()));
        big(observe::RadialDistribution::new(0.0, 0.01, bins).map(|_| ()));
        big(observe::speed_distribution(&sim.velocities(), 5.0, bins).map(|_| ()));
        big(observe::component_distribution(&sim.velocities(), 5.0, bins).map(|_| ()));
    }
    for bullets in [observe::item_limit(400) + 1, usize::MAX] {
        let mc = MonteCarlo { bullets, seed: 1 };
        big(observe::anti_percolation_mc(&d, &[0.01], mc).map(|_| ()));
    }
    for k_max in [1e300, f64::MAX, 1e7] {
        big(observe::structure_factor(&d, k_max).map(|_| ()));
    }
    assert!(observe::radial_distribution(&d, 0.0, 0.01, observe::MAX_BINS).is_ok());
}

/// The triangular array is the denser packing: it starts every N the square one
/// starts and more, up to an area fraction of about 0.9 (the close packing is
/// π/(2√3) = 0.9069) where N is large enough to fill the box evenly.
#[test]
fn the_triangular_lattice_reaches_higher_densities_than_the_square() {
    let tri = |n: usize, nu: f64| {
        Simulation::new(
            &Scene::lattice(n, 4.0 * nu / std::f64::consts::PI)
                .arrangement(Arrangement::Triangular),
        )
    };
    // The case that used to be refused: N = 10⁴ at ρ* = 0.874 and above.
    for nu in [0.70, 0.80, 0.85, 0.89, 0.90] {
        assert!(
            tri(10_000, nu).is_ok(),
            "N = 10000, nu = {nu}: {:?}",
            tri(10_000, nu).err()
        );
    }
    assert!(tri(90_000, 0.90).is_ok());
    assert!(tri(10_000, 0.91).is_err(), "beyond close packing");
    // Wherever the square array fits, the triangular one fits too.
    for n in [10, 100, 400, 1000, 2500, 9999, 12345] {
        let nu = std::f64::consts::PI / 4.0 * 0.999;
        let square = Simulation::new(&Scene::lattice(n, 4.0 * nu / std::f64::consts::PI));
        if square.is_ok() {
            assert!(tri(n, nu).is_ok(), "N = {n}: {:?}", tri(n, nu).err());
        }
    }
}

/// More disks than the engine indexes are refused before anything is allocated.
#[test]
fn more_disks_than_the_engine_holds_is_too_many_disks() {
    let n = granular::MAX_DISKS + 1;
    let e = scene_err(&Scene::lattice(n, 0.25));
    assert!(
        matches!(e, SceneError::TooManyDisks { n: m, max } if m == n && max == granular::MAX_DISKS),
        "{e:?}"
    );
}

/// A checkpoint with bytes after its end is refused, not silently truncated.
#[test]
fn restore_with_trailing_bytes_is_refused() {
    let mut bytes = small_checkpoint();
    bytes.push(0);
    assert!(Simulation::restore(&bytes).is_err());
}

/// The overlap check scans each pair once (a half stencil of cells and their periodic
/// images): against every pair at every image, by brute force, it refuses exactly the
/// states that overlap, in boxes of one to nine cells a side, periodic or walled, and
/// names a pair that overlaps.
#[test]
fn the_overlap_check_agrees_with_brute_force() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut refused, mut accepted) = (0, 0);
    for trial in 0..3000 {
        let l = [1.2 + 8.0 * uniform(), 1.2 + 8.0 * uniform()];
        let walled = [trial % 4 == 1, trial % 4 == 2];
        let n = 2 + (uniform() * 10.0) as usize;
        let positions: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                let c = |a: usize, u: f64| {
                    if walled[a] {
                        0.5 + u * (l[a] - 1.0)
                    } else {
                        u * l[a]
                    }
                };
                [c(0, uniform()), c(1, uniform())]
            })
            .collect();
        let overlaps = |i: usize, j: usize| {
            let mut d2min = f64::INFINITY;
            for sx in -1i32..=1 {
                for sy in -1i32..=1 {
                    if (sx != 0 && walled[0]) || (sy != 0 && walled[1]) {
                        continue;
                    }
                    let dx = positions[i][0] - (positions[j][0] + sx as f64 * l[0]);
                    let dy = positions[i][1] - (positions[j][1] + sy as f64 * l[1]);
                    d2min = d2min.min(dx * dx + dy * dy);
                }
            }
            d2min < 1.0 - 1e-12
        };
        let expected = (0..n).any(|i| (i + 1..n).any(|j| overlaps(i, j)));
        let state = State {
            velocities: vec![[0.0, 0.0]; n],
            positions: positions.clone(),
            diameters: None,
            masses: None,
            diameter: 1.0,
            mass: 1.0,
        };
        let mut scene = Scene::given(l, state);
        if walled[0] {
            scene = scene.walls_x(Some(granular::WallPair::hard(1.0)));
        }
        if walled[1] {
            scene = scene.walls_y(Some(granular::WallPair::hard(1.0)));
        }
        match Simulation::new(&scene) {
            Ok(_) => {
                assert!(!expected, "trial {trial}: an overlap was accepted");
                accepted += 1;
            }
            Err(SceneError::Overlap { first, second, .. }) => {
                assert!(expected, "trial {trial}: refused without an overlap");
                assert!(first < second && overlaps(first, second), "trial {trial}");
                refused += 1;
            }
            Err(SceneError::BoxTooSmall { .. }) => {}
            Err(e) => panic!("trial {trial}: {e:?}"),
        }
    }
    // Both outcomes are well represented.
    assert!(
        refused > 500 && accepted > 500,
        "{refused} refused, {accepted} accepted"
    );
}
