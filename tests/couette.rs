//! Plane Couette flow between sliding thermal walls: the re-emission's Galilean
//! invariance, Enskog's shear viscosity of elastic disks, the energy and momentum
//! ledgers, the shear band an inelastic gas forms, and the usual guarantees (no
//! overlap after any event, the same bits across chunking and checkpoints).
//! Formulas, tolerances and the measured figures: docs/validation.md, "Couette flow".

mod common;

use granular::{Outcome, Restitution, Scene, SceneError, Simulation, Wall, WallPair};
use std::f64::consts::PI;

fn chi(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2) - nu.powi(3) / (128.0 * (1.0 - nu).powi(4))
}

/// Enskog's shear viscosity of hard disks over √(m kT) (Gass 1971):
/// η = η₀ [1/χ + 2ν + (1 + 8/π) ν² χ], η₀ = (1/2σ) √(m kT/π).
fn eta1(nu: f64, sigma: f64) -> f64 {
    (1.0 / (2.0 * sigma))
        * (1.0 / PI).sqrt()
        * (1.0 / chi(nu) + 2.0 * nu + (1.0 + 8.0 / PI) * nu * nu * chi(nu))
}

/// The gas's momentum along x (unit masses).
fn momentum_x(sim: &Simulation) -> f64 {
    sim.velocities().iter().map(|v| v[0]).sum()
}

/// The momentum ledger along the walls: collisions keep momentum, so the gas's
/// change is exactly minus what the walls took (to rounding).
fn assert_momentum_ledger(p0: f64, f0: [f64; 2], sim: &Simulation, scale: f64) {
    let f = sim.wall_traction().unwrap()[1];
    let taken = (f[0] - f0[0]) + (f[1] - f0[1]);
    let gained = momentum_x(sim) - p0;
    assert!(
        (gained + taken).abs() < 1e-9 * scale,
        "the gas gained {gained} while the walls took {taken}"
    );
}

fn sliding(kt: f64, lower: f64, upper: f64) -> Option<WallPair> {
    Some(WallPair {
        lower: Wall::SlidingThermal { kt, speed: lower },
        upper: Wall::SlidingThermal { kt, speed: upper },
    })
}

/// Time averages over slabs along y: disks, Σ v, Σ v_x v_y and Σ |v|².
struct Slabs {
    h: f64,
    count: Vec<f64>,
    vx: Vec<f64>,
    vy: Vec<f64>,
    vxy: Vec<f64>,
    v2: Vec<f64>,
    samples: usize,
}

impl Slabs {
    fn new(bins: usize, ly: f64) -> Slabs {
        Slabs {
            h: ly / bins as f64,
            count: vec![0.0; bins],
            vx: vec![0.0; bins],
            vy: vec![0.0; bins],
            vxy: vec![0.0; bins],
            v2: vec![0.0; bins],
            samples: 0,
        }
    }

    /// Adds the configuration now (unit masses).
    fn add(&mut self, sim: &Simulation) {
        let bins = self.count.len();
        for (p, v) in sim.positions().iter().zip(sim.velocities()) {
            let b = ((p[1] / self.h) as usize).min(bins - 1);
            self.count[b] += 1.0;
            self.vx[b] += v[0];
            self.vy[b] += v[1];
            self.vxy[b] += v[0] * v[1];
            self.v2[b] += v[0] * v[0] + v[1] * v[1];
        }
        self.samples += 1;
    }

    fn centre(&self, b: usize) -> f64 {
        (b as f64 + 0.5) * self.h
    }

    /// The slab's mean flow u_x.
    fn ux(&self, b: usize) -> f64 {
        self.vx[b] / self.count[b]
    }

    /// kT of the motion about the slab's mean flow.
    fn kt(&self, b: usize) -> f64 {
        let (n, ux, uy) = (self.count[b], self.ux(b), self.vy[b] / self.count[b]);
        0.5 * (self.v2[b] / n - ux * ux - uy * uy)
    }

    /// Area fraction, for disks of diameter σ in slabs of width lx.
    fn nu(&self, b: usize, lx: f64, sigma: f64) -> f64 {
        self.count[b] / (self.samples as f64 * lx * self.h) * PI * sigma * sigma / 4.0
    }

    /// The kinetic shear stress summed over the box, Σ m c_x c_y with c the
    /// velocity about each slab's mean flow, averaged over the samples.
    fn kinetic_xy(&self) -> f64 {
        (0..self.count.len())
            .map(|b| self.vxy[b] - self.vx[b] * self.vy[b] / self.count[b])
            .sum::<f64>()
            / self.samples as f64
    }

    /// The least-squares slope of u_x over the slabs `bins`.
    fn shear_rate(&self, bins: core::ops::Range<usize>) -> f64 {
        let ys: Vec<f64> = bins.clone().map(|b| self.centre(b)).collect();
        let us: Vec<f64> = bins.map(|b| self.ux(b)).collect();
        let (my, mu) = (
            ys.iter().sum::<f64>() / ys.len() as f64,
            us.iter().sum::<f64>() / us.len() as f64,
        );
        ys.iter()
            .zip(&us)
            .map(|(y, u)| (y - my) * (u - mu))
            .sum::<f64>()
            / ys.iter().map(|y| (y - my).powi(2)).sum::<f64>()
    }
}

/// Two walls at one temperature sliding at one speed U: the gas takes the walls'
/// motion and temperature (the re-emission is the Maxwell flux distribution in the
/// walls' frame), mean v_x → U and kT about it → T_w, within 1 %.
#[test]
fn walls_sliding_together_carry_the_gas_along_at_their_temperature() {
    let (tw, u) = (0.5, 2.0);
    let scene = Scene::lattice(400, 0.15)
        .walls_y(sliding(tw, u, u))
        .kt(tw)
        .seed(12)
        .drive_seed(13);
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.advance_to(300.0), Ok(Outcome::Reached));
    let (mut flow, mut kt, samples) = (0.0, 0.0, 4000);
    for k in 1..=samples {
        assert_eq!(
            sim.advance_to(300.0 + 0.05 * k as f64),
            Ok(Outcome::Reached)
        );
        let v = sim.velocities();
        let n = v.len() as f64;
        let (ux, uy) = (
            v.iter().map(|v| v[0]).sum::<f64>() / n,
            v.iter().map(|v| v[1]).sum::<f64>() / n,
        );
        flow += ux;
        kt += v
            .iter()
            .map(|v| (v[0] - ux).powi(2) + (v[1] - uy).powi(2))
            .sum::<f64>()
            / (2.0 * (n - 1.0));
    }
    let (flow, kt) = (flow / samples as f64, kt / samples as f64);
    eprintln!("walls sliding together: mean v_x {flow:.5} against {u}, kT {kt:.5} against {tw}");
    assert!((flow / u - 1.0).abs() < 0.01, "mean v_x {flow} against {u}");
    assert!((kt / tw - 1.0).abs() < 0.01, "kT {kt} against {tw}");
    // Steady: the walls' drag averages to nothing against the gas's momentum.
    let traction = sim
        .wall_traction()
        .expect("sliding walls track their traction");
    assert!(
        traction[0] == [0.0; 2],
        "no traction on periodic x: {traction:?}"
    );
}

/// Elastic disks between walls sliding at ±U (kT_w = 1, ν = 0.1, a gap of about
/// 180 σ, γ̇ about 1 % of the collision rate): the shear stress, which is uniform
/// across the gap in a steady flow and so is measured over the whole box (kinetic
/// about each slab's flow plus collisional), over the bulk shear rate (a straight
/// line through the middle half, away from the walls' slip layers) is Enskog's
/// viscosity at the centre's density and temperature, within 10 %. The walls'
/// mean drag agrees with it within 5 % (each wall's own differs by the change of
/// the gas's momentum, which fluctuates by √N thermal momenta: the momentum ledger
/// below is exact); and an elastic gas's energy changes by exactly what the walls
/// gave.
#[test]
fn couette_flow_of_elastic_disks_has_enskogs_viscosity() {
    let (n, lx, ly, u) = (2000usize, 1.0, 2.0, 0.5);
    let sigma = (0.1 * lx * ly * 4.0 / (PI * n as f64)).sqrt();
    let scene = Scene::lattice(n, 0.0)
        .sizes(granular::Sizes::Diameter { sigma, mass: 1.0 })
        .box_size(lx, ly)
        .walls_y(sliding(1.0, -u, u))
        .kt(1.0)
        .seed(60)
        .drive_seed(61);
    let mut sim = Simulation::new(&scene).unwrap();
    let e_start = sim.kinetic_energy();
    assert_eq!(sim.advance_to(20.0), Ok(Outcome::Reached));
    let (t0, w0, f0, c0, p0) = (
        sim.time(),
        sim.collision_stress(),
        sim.wall_traction().unwrap()[1],
        sim.collisions(),
        momentum_x(&sim),
    );
    let bins = 40usize;
    let mut slabs = Slabs::new(bins, ly);
    let samples = 4000;
    for k in 1..=samples {
        assert_eq!(sim.advance_to(t0 + 0.01 * k as f64), Ok(Outcome::Reached));
        slabs.add(&sim);
    }
    let dt = sim.time() - t0;
    let area = lx * ly;
    let w = sim.collision_stress();
    let p_xy = (slabs.kinetic_xy() + (w[1] - w0[1]) / dt) / area;
    let f = sim.wall_traction().unwrap()[1];
    // The gas drags the upper wall (moving at +U) back and the lower one forward:
    // the stress on the gas is −P_xy = η γ̇ > 0.
    let (drag_lower, drag_upper) = ((f[0] - f0[0]) / (lx * dt), (f[1] - f0[1]) / (lx * dt));
    let rate = slabs.shear_rate(bins / 4..3 * bins / 4);
    let centre = bins / 2;
    let nu_c = 0.5 * (slabs.nu(centre - 1, lx, sigma) + slabs.nu(centre, lx, sigma));
    let kt_c = 0.5 * (slabs.kt(centre - 1) + slabs.kt(centre));
    let eta = -p_xy / rate;
    let theory = eta1(nu_c, sigma) * kt_c.sqrt();
    let omega = 2.0 * (sim.collisions() - c0) as f64 / (n as f64 * dt);
    eprintln!(
        "couette: γ̇ {rate:.4} (γ̇/ω {:.4}), centre ν {nu_c:.4} kT {kt_c:.4}: −P_xy {:.3}, η {eta:.3} against Enskog {theory:.3} ({:+.2} %); \
         wall drag {drag_lower:.3} (lower), {drag_upper:.3} (upper); slip u(wall slab) {:.3}, {:.3}",
        rate / omega,
        -p_xy,
        100.0 * (eta / theory - 1.0),
        slabs.ux(0),
        slabs.ux(bins - 1)
    );
    assert!(
        rate / omega < 0.02,
        "not a slow shear: γ̇/ω = {}",
        rate / omega
    );
    assert!(
        (eta / theory - 1.0).abs() < 0.10,
        "η {eta} against Enskog {theory}"
    );
    let drag = 0.5 * (drag_upper - drag_lower);
    assert!(
        (drag / p_xy - 1.0).abs() < 0.05,
        "wall drag {drag} against the bulk stress {p_xy}"
    );
    assert_momentum_ledger(p0, f0, &sim, n as f64);
    // The energy ledger: elastic collisions keep energy, so all of its change is
    // the walls' heat (with their work).
    let heat = sim.wall_heat()[1];
    let de = sim.kinetic_energy() - e_start;
    assert!(
        (de - (heat[0] + heat[1])).abs() < 1e-9 * e_start,
        "energy change {de} against the walls' {heat:?}"
    );
}

/// Inelastic disks (r = 0.7) between walls sliding at ±5 (kT_w = 1, mean ν = 0.31):
/// the gas splits into a shear band. Viscous heating near the walls keeps a hot
/// dilute layer there, which carries nearly all of the shear, and the middle
/// collapses into a dense, cold plug that moves as a block: its density is over
/// five times the layers' and its shear rate under a fifth of theirs. The walls
/// drag the gas their ways, and its momentum changes by exactly what they gave.
#[test]
fn inelastic_couette_flow_forms_a_shear_band() {
    let (n, l) = (4000usize, 100.0);
    let scene = Scene::lattice(n, 0.0)
        .sizes(granular::Sizes::Diameter {
            sigma: 1.0,
            mass: 1.0,
        })
        .box_size(l, l)
        .walls_y(sliding(1.0, -5.0, 5.0))
        .restitution(Restitution::ContactVelocity(0.7))
        // The plug collapses without the TC model (scenes/shear_band.toml).
        .tc(1e-3)
        .seed(1)
        .drive_seed(2)
        .thermalise(2.0);
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.advance_collisions(1_000_000), Outcome::Reached);
    let (t0, f0, p0) = (
        sim.time(),
        sim.wall_traction().unwrap()[1],
        momentum_x(&sim),
    );
    let bins = 25usize;
    let mut slabs = Slabs::new(bins, l);
    for _ in 0..100 {
        assert_eq!(sim.advance_collisions(10_000), Outcome::Reached);
        slabs.add(&sim);
    }
    let dt = sim.time() - t0;
    let f = sim.wall_traction().unwrap()[1];
    let (lower, upper) = (f[0] - f0[0], f[1] - f0[1]);
    let (plug, layers) = (bins / 2 - 2..bins / 2 + 3, [0..5, bins - 5..bins]);
    let nu = |r: core::ops::Range<usize>| {
        r.clone().map(|b| slabs.nu(b, l, 1.0)).sum::<f64>() / r.len() as f64
    };
    let (nu_plug, nu_layers) = (
        nu(plug.clone()),
        0.5 * (nu(layers[0].clone()) + nu(layers[1].clone())),
    );
    let rate_plug = slabs.shear_rate(plug);
    let rate_layers =
        0.5 * (slabs.shear_rate(layers[0].clone()) + slabs.shear_rate(layers[1].clone()));
    eprintln!(
        "shear band: plug ν {nu_plug:.3}, γ̇ {rate_plug:.4}; layers ν {nu_layers:.3}, γ̇ {rate_layers:.4}; \
         wall drag {:.3} (lower), {:.3} (upper) per length and time",
        lower / (l * dt),
        upper / (l * dt)
    );
    assert!(
        nu_plug > 5.0 * nu_layers,
        "no dense plug: ν {nu_plug} against {nu_layers}"
    );
    assert!(
        rate_plug.abs() < 0.2 * rate_layers,
        "the plug is sheared: γ̇ {rate_plug} against {rate_layers}"
    );
    assert!(rate_layers > 0.0);
    assert!(lower > 0.0 && upper < 0.0, "drags {lower}, {upper}");
    assert_momentum_ledger(p0, f0, &sim, 5.0 * n as f64);
}

fn couette_scene() -> Scene {
    Scene::lattice(300, 0.3)
        .seed(31)
        .drive_seed(32)
        .box_size(1.0, 1.2)
        .walls_y(Some(WallPair {
            lower: Wall::SlidingThermal {
                kt: 1.0,
                speed: -1.5,
            },
            upper: Wall::SlidingThermal {
                kt: 0.5,
                speed: 2.0,
            },
        }))
        .restitution(Restitution::ContactVelocity(0.8))
        .thermalise(1.0)
}

/// No pair closer than contact and no disk into a wall after any event.
#[test]
fn no_overlap_between_sliding_walls_after_any_event() {
    let mut sim = Simulation::new(&couette_scene()).unwrap();
    let out = common::advance_checked(&mut sim, 6000, u64::MAX, 1);
    assert_eq!(out, Outcome::Reached);
    assert!(sim.counters().walls > 100, "{:?}", sim.counters());
}

/// The same bits however the run is chunked and through a checkpoint (version 6,
/// the traction included); a scene without a sliding wall still writes version 5.
#[test]
fn couette_runs_are_bit_reproducible_across_chunks_and_checkpoints() {
    let mut whole = Simulation::new(&couette_scene()).unwrap();
    assert_eq!(whole.advance_collisions(20_000), Outcome::Reached);
    let mut chunked = Simulation::new(&couette_scene()).unwrap();
    let mut restored = None;
    for k in 0..40 {
        assert_eq!(chunked.advance_collisions(500), Outcome::Reached);
        if k == 19 {
            let bytes = chunked.checkpoint();
            assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 6);
            let r = Simulation::restore(&bytes).unwrap();
            assert_eq!(r.state_hash(), chunked.state_hash());
            assert_eq!(r.wall_traction(), chunked.wall_traction());
            assert_eq!(r.checkpoint(), bytes);
            restored = Some(r);
        }
    }
    let mut restored = restored.unwrap();
    assert_eq!(restored.advance_collisions(10_000), Outcome::Reached);
    for s in [&chunked, &restored] {
        assert_eq!(s.state_hash(), whole.state_hash());
        assert_eq!(s.wall_traction(), whole.wall_traction());
    }
    assert!(whole.wall_traction().unwrap()[1] != [0.0; 2]);
    // A stationary thermal wall's scene keeps format 5 and tracks no traction.
    let plain = Simulation::new(&Scene::lattice(100, 0.3).walls_y(Some(WallPair {
        lower: Wall::Thermal { kt: 1.0 },
        upper: Wall::Hard { restitution: 1.0 },
    })))
    .unwrap();
    assert_eq!(plain.wall_traction(), None);
    let bytes = plain.checkpoint();
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 5);
}

/// A sliding wall's temperature and speed are checked, naming the wall.
#[test]
fn bad_sliding_walls_are_refused() {
    for (kt, speed) in [
        (0.0, 1.0),
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
        (1.0, f64::NAN),
    ] {
        let s = Scene::lattice(100, 0.25).walls_y(Some(WallPair {
            lower: Wall::Hard { restitution: 1.0 },
            upper: Wall::SlidingThermal { kt, speed },
        }));
        let e = Simulation::new(&s).unwrap_err();
        assert!(
            matches!(
                e,
                SceneError::InvalidParameter {
                    name: "walls.y.upper",
                    ..
                }
            ),
            "kt {kt}, speed {speed}: {e:?}"
        );
    }
}
