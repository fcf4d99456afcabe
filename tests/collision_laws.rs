//! The binary collision rules (docs/validation.md, "Collision rules"), checked on isolated
//! two-disk collisions, plus the equivalence of the two restitution models.
//!
//! Set-up: two disks (σ = 1) in a 10 × 10 periodic box on oblique, approaching paths.
//! We `step()` until the first `Event::Collision`; after that step `positions()` are the
//! contact positions, so k = (x₁ − x₂)/|x₁ − x₂| (minimum image) is the contact normal.
//! Velocities before the collision are the initial ones (they change only at collisions).
//!
//! Tolerances: energy balance to 1e-12 × the pre-collision kinetic energy; normal and
//! tangential relative velocity to 1e-12 × |g|; momentum to 1e-15 × Σ m|v| (a few ulps
//! of the largest momentum involved); contact distance to 1e-12 σ. Rounding leaves
//! ~1e-16 in each.

use granular::{Event, Outcome, Restitution, Scene, Simulation, State};

const L: f64 = 10.0;

/// Oblique approaching set-ups: (position 1, velocity 1, position 2, velocity 2).
///
/// Built backwards from the contact: disk 1 at `c`, disk 2 at `c − k` (unit normal k
/// at angle `phi`), relative velocity with k·g < 0, both moved back by time `t`. As
/// |r + g t|² is a convex parabola whose slope at the contact is 2 k·g < 0, that contact is
/// its first root: the pair meets there first (in the direct image). Contacts near the
/// box edges make the collision happen across the periodic boundary.
/// Two disks' positions and velocities: (x1, x2, v1, v2).
type Setup = ([f64; 2], [f64; 2], [f64; 2], [f64; 2]);

fn setups() -> Vec<Setup> {
    SPECS
        .iter()
        .map(|&(c, phi, v1, v2, t)| {
            let k = [phi.cos(), phi.sin()];
            let g = sub(v1, v2);
            assert!(dot(k, g) < -0.1, "set-up must approach: phi = {phi}");
            let p1 = [wrap(c[0] - v1[0] * t), wrap(c[1] - v1[1] * t)];
            let p2 = [wrap(c[0] - k[0] - v2[0] * t), wrap(c[1] - k[1] - v2[1] * t)];
            (p1, v1, p2, v2)
        })
        .collect()
}

/// (contact centre of disk 1, angle of k, v1, v2, contact time).
#[allow(clippy::type_complexity)]
const SPECS: [([f64; 2], f64, [f64; 2], [f64; 2], f64); 7] = [
    ([5.0, 5.0], 0.3, [-1.0, 0.2], [0.8, 0.1], 1.5),
    ([2.0, 7.0], 2.1, [0.7, -0.9], [-0.3, 0.6], 0.9),
    ([6.0, 3.0], -0.8, [0.0, 0.0], [0.6, -1.3], 2.2),
    ([4.0, 6.0], 1.4, [0.31, -1.2], [0.1, 0.4], 1.1),
    ([3.0, 4.0], 0.0, [-1.0, 0.3], [1.0, -0.3], 0.7),
    ([0.2, 5.0], 0.5, [-0.9, 0.1], [0.6, -0.2], 1.3),
    ([5.0, 9.8], -1.9, [0.2, 1.1], [-0.1, -0.4], 0.8),
];

fn wrap(x: f64) -> f64 {
    x.rem_euclid(L)
}

fn two_disk_scene(
    s: &([f64; 2], [f64; 2], [f64; 2], [f64; 2]),
    masses: Option<Vec<f64>>,
    law: Restitution,
) -> Scene {
    Scene::given(
        [L, L],
        State {
            positions: vec![s.0, s.2],
            velocities: vec![s.1, s.3],
            diameters: None,
            masses,
            diameter: 1.0,
            mass: 1.0,
        },
    )
    .restitution(law)
}

fn min_image(mut d: f64) -> f64 {
    d -= L * (d / L).round();
    d
}

struct Hit {
    /// Unit contact normal, from disk 1 to disk 0.
    k: [f64; 2],
    /// Centre distance at contact.
    distance: f64,
    v_before: [[f64; 2]; 2],
    v_after: [[f64; 2]; 2],
    masses: [f64; 2],
    e_before: f64,
    e_after: f64,
    time: f64,
}

fn first_collision(scene: &Scene) -> Hit {
    let mut sim = Simulation::new(scene).expect("valid two-disk scene");
    let v = sim.velocities();
    let e_before = sim.kinetic_energy();
    let masses = sim.masses();
    for _ in 0..100_000 {
        let st = sim.step();
        assert_eq!(
            st.outcome,
            Outcome::Reached,
            "unexpected outcome {:?}",
            st.outcome
        );
        if let Some(Event::Collision { a, b }) = st.event {
            assert!(
                (a == 0 && b == 1) || (a == 1 && b == 0),
                "collision of {a}, {b}"
            );
            let p = sim.positions();
            let dx = min_image(p[0][0] - p[1][0]);
            let dy = min_image(p[0][1] - p[1][1]);
            let d = (dx * dx + dy * dy).sqrt();
            let w = sim.velocities();
            return Hit {
                k: [dx / d, dy / d],
                distance: d,
                v_before: [v[0], v[1]],
                v_after: [w[0], w[1]],
                masses: [masses[0], masses[1]],
                e_before,
                e_after: sim.kinetic_energy(),
                time: sim.time(),
            };
        }
    }
    panic!("no collision within 100000 events");
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn laws() -> Vec<Restitution> {
    let mut v: Vec<Restitution> = [0.0, 0.3, 0.8, 1.0]
        .into_iter()
        .map(Restitution::ContactVelocity)
        .collect();
    v.extend(
        [0.5, 0.75, 0.9, 1.0]
            .into_iter()
            .map(Restitution::MomentumExchange),
    );
    v.push(Restitution::Elastic);
    v
}

#[test]
fn energy_loss_equal_masses_is_one_minus_r2_over_4_m_kg2() {
    for law in laws() {
        let r = law.r();
        for s in setups() {
            let h = first_collision(&two_disk_scene(&s, None, law));
            let g = sub(h.v_before[0], h.v_before[1]);
            let kg = dot(h.k, g);
            assert!(
                kg < 0.0,
                "the pair must approach at contact ({law:?}, {s:?})"
            );
            let expected = (1.0 - r * r) / 4.0 * h.masses[0] * kg * kg;
            let lost = h.e_before - h.e_after;
            assert!(
                (lost - expected).abs() <= 1e-12 * h.e_before,
                "{law:?} {s:?}: lost {lost:e}, expected {expected:e}"
            );
        }
    }
}

#[test]
fn normal_relative_velocity_is_reversed_and_scaled_by_r() {
    for law in laws() {
        let r = law.r();
        for s in setups() {
            let h = first_collision(&two_disk_scene(&s, None, law));
            let g = sub(h.v_before[0], h.v_before[1]);
            let g2 = sub(h.v_after[0], h.v_after[1]);
            let scale = dot(g, g).sqrt();
            let (n0, n1) = (dot(h.k, g), dot(h.k, g2));
            assert!(
                (n1 + r * n0).abs() <= 1e-12 * scale,
                "{law:?} {s:?}: k·g' = {n1}, −r k·g = {}",
                -r * n0
            );
        }
    }
}

#[test]
fn tangential_relative_velocity_is_unchanged() {
    for law in laws() {
        for s in setups() {
            let h = first_collision(&two_disk_scene(&s, None, law));
            let t = [-h.k[1], h.k[0]];
            let g = sub(h.v_before[0], h.v_before[1]);
            let g2 = sub(h.v_after[0], h.v_after[1]);
            let scale = dot(g, g).sqrt();
            assert!(
                (dot(t, g2) - dot(t, g)).abs() <= 1e-12 * scale,
                "{law:?} {s:?}: t·g {} → {}",
                dot(t, g),
                dot(t, g2)
            );
        }
    }
}

fn momentum_check(masses: Option<Vec<f64>>) {
    for law in laws() {
        for s in setups() {
            let h = first_collision(&two_disk_scene(&s, masses.clone(), law));
            let m = h.masses;
            let scale: f64 = (0..2)
                .map(|i| m[i] * dot(h.v_before[i], h.v_before[i]).sqrt())
                .sum();
            for c in 0..2 {
                let p0 = m[0] * h.v_before[0][c] + m[1] * h.v_before[1][c];
                let p1 = m[0] * h.v_after[0][c] + m[1] * h.v_after[1][c];
                assert!(
                    (p1 - p0).abs() <= 1e-15 * scale,
                    "{law:?} {s:?} masses {m:?}: P[{c}] {p0} → {p1}"
                );
            }
        }
    }
}

#[test]
fn momentum_is_conserved_to_1e15_relative_equal_masses() {
    momentum_check(None);
}

#[test]
fn momentum_is_conserved_to_1e15_relative_unequal_masses() {
    momentum_check(Some(vec![1.0, 3.0]));
    momentum_check(Some(vec![2.5, 0.4]));
}

#[test]
fn disks_are_at_contact_distance_at_the_collision() {
    for law in laws() {
        for s in setups() {
            let h = first_collision(&two_disk_scene(&s, None, law));
            assert!(
                (h.distance - 1.0).abs() <= 1e-12,
                "{law:?} {s:?}: distance {}",
                h.distance
            );
        }
    }
}

/// The first collision is the constructed one: at the constructed time (to 1e-12
/// relative) and with the constructed normal (to 1e-12), through the right periodic image.
#[test]
fn first_collision_is_the_constructed_contact() {
    for (s, spec) in setups().iter().zip(SPECS.iter()) {
        let h = first_collision(&two_disk_scene(s, None, Restitution::Elastic));
        let t = spec.4;
        assert!(
            (h.time - t).abs() <= 1e-12 * t,
            "{s:?}: time {} expected {t}",
            h.time
        );
        let k = [spec.1.cos(), spec.1.sin()];
        assert!(
            (h.k[0] - k[0]).abs() <= 1e-12 && (h.k[1] - k[1]).abs() <= 1e-12,
            "{s:?}: k {:?} expected {k:?}",
            h.k
        );
    }
}

#[test]
fn energy_loss_unequal_masses_is_one_minus_r2_over_2_mu_kg2() {
    for masses in [vec![1.0, 3.0], vec![2.5, 0.4], vec![1.0, 1.0]] {
        let mu = masses[0] * masses[1] / (masses[0] + masses[1]);
        for law in laws() {
            let r = law.r();
            for s in setups() {
                let h = first_collision(&two_disk_scene(&s, Some(masses.clone()), law));
                assert_eq!(h.masses, [masses[0], masses[1]]);
                let g = sub(h.v_before[0], h.v_before[1]);
                let kg = dot(h.k, g);
                let expected = (1.0 - r * r) / 2.0 * mu * kg * kg;
                let lost = h.e_before - h.e_after;
                assert!(
                    (lost - expected).abs() <= 1e-12 * h.e_before,
                    "{law:?} {s:?} masses {masses:?}: lost {lost:e}, expected {expected:e}"
                );
                // The same normal/tangential rule holds for unequal masses.
                let g2 = sub(h.v_after[0], h.v_after[1]);
                let scale = dot(g, g).sqrt();
                assert!(
                    (dot(h.k, g2) + r * kg).abs() <= 1e-12 * scale,
                    "{law:?} {s:?} {masses:?}: normal"
                );
                let t = [-h.k[1], h.k[0]];
                assert!(
                    (dot(t, g2) - dot(t, g)).abs() <= 1e-12 * scale,
                    "{law:?} {s:?} {masses:?}: tangential"
                );
            }
        }
    }
}

#[test]
fn r_is_two_rm_minus_one() {
    for rm in [0.5, 0.6, 0.75, 0.8, 0.9, 0.95, 0.999, 1.0] {
        assert_eq!(
            Restitution::MomentumExchange(rm).r(),
            2.0 * rm - 1.0,
            "r_M = {rm}"
        );
        assert_eq!(Restitution::MomentumExchange(rm).alpha(), rm);
    }
    for r in [0.0, 0.3, 0.8, 1.0] {
        assert_eq!(Restitution::ContactVelocity(r).r(), r);
        assert_eq!(Restitution::ContactVelocity(r).alpha(), 0.5 * (1.0 + r));
    }
    assert_eq!(Restitution::Elastic.r(), 1.0);
    assert_eq!(Restitution::MomentumExchange(0.5).r(), 0.0);
    assert_eq!(Restitution::MomentumExchange(0.9).r(), 2.0 * 0.9 - 1.0);
}

/// MomentumExchange(x) and ContactVelocity(2x − 1) are the same law whenever
/// ½(1 + (2x − 1)) rounds back to x: the trajectories must be bit-identical.
#[test]
fn momentum_exchange_x_equals_contact_velocity_2x_minus_1_bitwise() {
    let base = Scene::lattice(400, 0.25).seed(5).thermalise(3.0);
    let mut checked = 0;
    for x in [0.5, 0.6, 0.75, 0.9, 0.95, 0.99, 1.0] {
        let r = 2.0 * x - 1.0;
        if 0.5 * (1.0 + r) != x {
            continue;
        }
        checked += 1;
        let mut a =
            Simulation::new(&base.clone().restitution(Restitution::MomentumExchange(x))).unwrap();
        let mut b =
            Simulation::new(&base.clone().restitution(Restitution::ContactVelocity(r))).unwrap();
        // r = 0 may end in a collapse: then both must collapse identically.
        let (oa, ob) = (a.advance_collisions(20_000), b.advance_collisions(20_000));
        assert_eq!(oa, ob, "x = {x}");
        assert_eq!(a.collisions(), b.collisions(), "x = {x}");
        assert!(
            a.collisions() >= 1000,
            "x = {x}: only {} collisions",
            a.collisions()
        );
        assert_eq!(a.state_hash(), b.state_hash(), "x = {x}, r = {r}");
        assert_eq!(
            a.kinetic_energy().to_bits(),
            b.kinetic_energy().to_bits(),
            "x = {x}"
        );
        assert_eq!(a.time().to_bits(), b.time().to_bits(), "x = {x}");
    }
    // Every x in [0.5, 1] satisfies the rounding condition (2x − 1 is exact by Sterbenz).
    assert_eq!(checked, 7);
}

/// A collision through the periodic boundary after the partner has wrapped around the
/// box between the prediction and the contact.
///
/// Disk 0 rests near one edge; disk 1 starts just inside the opposite edge and moves out
/// through it (wrapping to the far side of the box), then hits disk 0 obliquely (offset
/// 0.3 σ across the direction of motion). Expected, from the contact-velocity rule with
/// k = (x₀ − x₁)/σ at contact, k = (−√0.91, −0.3) for the x-wrap, g = v₀ − v₁ = (1, 0):
///   t* = 10.2 − x₀ − √0.91,  v₀' = −(k·g) k,  v₁' = v₁ + (k·g) k,
/// and it is the only collision at t*. Tolerance 1e-12 (rounding of a handful of
/// operations on O(1) numbers).
#[test]
fn collision_after_partner_wraps_across_the_boundary_uses_the_touching_image() {
    for axis in 0..2 {
        for step in 0..6 {
            let d = 0.013 * step as f64;
            // Coordinates along the motion (u) and across it (w), mapped to (x, y) or (y, x).
            let put = |u: f64, w: f64| if axis == 0 { [u, w] } else { [w, u] };
            let scene = Scene::given(
                [L, L],
                State {
                    positions: vec![put(8.6 + d, 5.0), put(0.2, 5.3)],
                    velocities: vec![put(0.0, 0.0), put(-1.0, 0.0)],
                    diameters: None,
                    masses: None,
                    diameter: 1.0,
                    mass: 1.0,
                },
            );
            let mut sim = Simulation::new(&scene).unwrap();
            let mut hit = None;
            for _ in 0..10_000 {
                let st = sim.step();
                if let Some(Event::Collision { .. }) = st.event {
                    hit = Some((sim.time(), sim.velocities()));
                    break;
                }
            }
            let (t, v) = hit.expect("the disks must collide");
            let kn = [-(0.91f64.sqrt()), -0.3];
            let k = put(kn[0], kn[1]);
            let g = put(1.0, 0.0);
            let kg = dot(k, g);
            let t_expected = 10.2 - (8.6 + d) - 0.91f64.sqrt();
            let v0 = [-kg * k[0], -kg * k[1]];
            let v1 = [put(-1.0, 0.0)[0] + kg * k[0], put(-1.0, 0.0)[1] + kg * k[1]];
            let tag = format!("axis {axis}, offset {d}");
            assert!(
                (t - t_expected).abs() <= 1e-12,
                "{tag}: collision at {t}, expected {t_expected}"
            );
            for c in 0..2 {
                assert!(
                    (v[0][c] - v0[c]).abs() <= 1e-12 && (v[1][c] - v1[c]).abs() <= 1e-12,
                    "{tag}: velocities after the collision {v:?}, expected [{v0:?}, {v1:?}]"
                );
            }
            // No second collision at the same instant.
            let before = sim.time();
            while sim.time() == before {
                let st = sim.step();
                if sim.time() == before {
                    assert!(
                        !matches!(st.event, Some(Event::Collision { .. })),
                        "{tag}: a second collision at {t}"
                    );
                }
                if matches!(st.outcome, Outcome::NoCollisions { .. }) {
                    break;
                }
            }
        }
    }
}
