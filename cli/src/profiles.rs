//! Profiles along y, averaged over time: the reduced density and the
//! temperature of the peculiar motion in slabs of equal height, and the mean
//! flow. A configuration's velocities are first taken relative to the scene's
//! flow (the Lees-Edwards profile and the gas's mean velocity at that instant,
//! as `observe::sim::peculiar` defines them); each slab's temperature then
//! subtracts that slab's own time-averaged flow, so a steady profile that is not
//! the imposed one (a plug in a shear band) is not counted as heat.

use crate::boundary::Boundary;
use granular::observe::sim::peculiar;
use granular::Simulation;

/// Sums over the averaged configurations.
#[derive(Clone, Debug)]
pub struct Accumulator {
    bins: usize,
    ly: f64,
    /// Disks counted per slab.
    count: Vec<f64>,
    mass: Vec<f64>,
    /// Σ m c and Σ m |c|² per slab.
    momentum: Vec<[f64; 2]>,
    energy: Vec<f64>,
    /// Configurations added.
    pub samples: u64,
}

/// Disk visits (disks × configurations) a slab needs for its temperature and
/// flow: fewer give noise, not a profile.
pub const MIN_VISITS: f64 = 20.0;

/// One slab of the result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slab {
    /// Centre height.
    pub y: f64,
    /// Reduced density ρ* = n σ² (n disks per unit area, σ the mean diameter).
    pub rho: f64,
    /// Area fraction ν = π ρ* / 4.
    pub area_fraction: f64,
    /// kT of the peculiar motion about the slab's mean flow; `None` in a slab
    /// with fewer than [`MIN_VISITS`] disk visits over the whole average.
    pub kt: Option<f64>,
    /// The slab's mean velocity relative to the imposed flow (u_x, u_y).
    pub flow: Option<[f64; 2]>,
    /// Mean number of disks in the slab.
    pub disks: f64,
}

/// The averaged profiles.
#[derive(Clone, Debug)]
pub struct ProfileResult {
    pub slabs: Vec<Slab>,
    /// Configurations averaged, and the collision counts of the first and last.
    pub samples: u64,
    pub first: u64,
    pub last: u64,
    pub sigma: f64,
}

impl Accumulator {
    pub fn new(bins: u32, ly: f64) -> Accumulator {
        let b = bins as usize;
        Accumulator {
            bins: b,
            ly,
            count: vec![0.0; b],
            mass: vec![0.0; b],
            momentum: vec![[0.0; 2]; b],
            energy: vec![0.0; b],
            samples: 0,
        }
    }

    /// Adds the simulation's configuration now.
    pub fn add(&mut self, sim: &Simulation) -> Result<(), String> {
        let boundary = Boundary::of(sim);
        // Between sliding walls the flow is measured in the walls' frame.
        let flow = if boundary.sliding().is_some() {
            [0.0; 2]
        } else {
            peculiar(sim)
                .map_err(|e| format!("profiles: {e}"))?
                .mean_flow
        };
        let (pos, vel, masses) = (sim.positions(), sim.velocities(), sim.masses());
        for ((p, v), &m) in pos.iter().zip(&vel).zip(&masses) {
            let k = ((p[1] / self.ly * self.bins as f64) as usize).min(self.bins - 1);
            let c = [v[0] - boundary.flow(p[1]) - flow[0], v[1] - flow[1]];
            self.count[k] += 1.0;
            self.mass[k] += m;
            self.momentum[k][0] += m * c[0];
            self.momentum[k][1] += m * c[1];
            self.energy[k] += m * (c[0] * c[0] + c[1] * c[1]);
        }
        self.samples += 1;
        Ok(())
    }

    /// The profiles, with σ the mean diameter and `lx` the slab width.
    pub fn finish(&self, sigma: f64, lx: f64, first: u64, last: u64) -> ProfileResult {
        let h = self.ly / self.bins as f64;
        let samples = self.samples.max(1) as f64;
        let slabs = (0..self.bins)
            .map(|k| {
                let disks = self.count[k] / samples;
                let rho = disks * sigma * sigma / (lx * h);
                let (m, p) = (self.mass[k], self.momentum[k]);
                let visited = self.count[k] >= MIN_VISITS;
                // kT = (Σ m|c|² − |Σ m c|²/Σ m) / (2 n): the slab's mean flow removed.
                let kt = visited.then(|| {
                    (self.energy[k] - (p[0] * p[0] + p[1] * p[1]) / m) / (2.0 * self.count[k])
                });
                Slab {
                    y: (k as f64 + 0.5) * h,
                    rho,
                    area_fraction: std::f64::consts::FRAC_PI_4 * rho,
                    kt,
                    flow: visited.then(|| [p[0] / m, p[1] / m]),
                    disks,
                }
            })
            .collect();
        ProfileResult {
            slabs,
            samples: self.samples,
            first,
            last,
            sigma,
        }
    }
}

/// Slabs of this many mean diameters for [`slab_temperature`].
pub const SLAB_DIAMETERS: f64 = 4.0;

/// kT of the motion about the mean flow of slabs [`SLAB_DIAMETERS`] high (at
/// least one): Σ m |v − u_slab|² / (2 (N − slabs holding disks)). Between sliding
/// walls the flow is not known beforehand (a shear band is no straight line), so
/// each slab's own flow is taken out, as the profiles do.
pub fn slab_temperature(sim: &Simulation) -> f64 {
    let (pos, vel, masses) = (sim.positions(), sim.velocities(), sim.masses());
    let d = sim.diameters();
    let sigma = d.iter().sum::<f64>() / d.len() as f64;
    let ly = sim.box_size()[1];
    let bins = ((ly / (SLAB_DIAMETERS * sigma)) as usize).max(1);
    let (mut mass, mut momentum, mut energy, mut count) = (
        vec![0.0; bins],
        vec![[0.0; 2]; bins],
        0.0,
        vec![0usize; bins],
    );
    for ((p, v), &m) in pos.iter().zip(&vel).zip(&masses) {
        let k = ((p[1] / ly * bins as f64) as usize).min(bins - 1);
        mass[k] += m;
        momentum[k][0] += m * v[0];
        momentum[k][1] += m * v[1];
        energy += m * (v[0] * v[0] + v[1] * v[1]);
        count[k] += 1;
    }
    let flow: f64 = (0..bins)
        .filter(|&k| count[k] > 0)
        .map(|k| (momentum[k][0].powi(2) + momentum[k][1].powi(2)) / mass[k])
        .sum();
    let held = count.iter().filter(|&&c| c > 0).count();
    (energy - flow) / (2.0 * (pos.len() - held).max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular::{Scene, WallPair};

    /// The slabs hold every disk, and their temperatures weighted by their disks
    /// give the gas's peculiar temperature (up to N/(N − 1) and the slabs' flows).
    #[test]
    fn slabs_add_up_to_the_gas() {
        let scene = Scene::lattice(400, 0.3)
            .seed(5)
            .thermalise(2.0)
            .walls_y(Some(WallPair::hard(1.0)))
            .gravity([0.0, -2.0]);
        let mut sim = Simulation::new(&scene).unwrap();
        let mut acc = Accumulator::new(10, 1.0);
        let mut kt = 0.0;
        for _ in 0..5 {
            assert_eq!(sim.advance_collisions(500), granular::Outcome::Reached);
            acc.add(&sim).unwrap();
            kt += peculiar(&sim).unwrap().kt / 5.0;
        }
        let sigma = (0.3f64 / 400.0).sqrt();
        let r = acc.finish(sigma, 1.0, 500, 2500);
        let disks: f64 = r.slabs.iter().map(|s| s.disks).sum();
        assert!((disks - 400.0).abs() < 1e-9, "{disks}");
        let mean: f64 = r
            .slabs
            .iter()
            .map(|s| s.kt.unwrap_or(0.0) * s.disks)
            .sum::<f64>()
            / 400.0;
        assert!((mean / kt - 1.0).abs() < 0.05, "{mean} vs {kt}");
        // With gravity, the bottom slab is denser than the top one.
        assert!(r.slabs[0].rho > r.slabs[9].rho);
    }

    /// A gas at rest shows the same slab temperature as its peculiar one (within
    /// the slabs' lost degrees of freedom and noise); a flow profile added to it,
    /// constant within each slab, changes nothing.
    #[test]
    fn slab_temperature_ignores_a_flow_profile() {
        use granular::{Wall, WallPair};
        let walls = |u: f64| {
            Some(WallPair {
                lower: Wall::sliding_thermal(1.0, -u),
                upper: Wall::sliding_thermal(1.0, u),
            })
        };
        let sim = Simulation::new(&Scene::lattice(2000, 0.3).seed(3).walls_y(walls(0.0))).unwrap();
        let (kt, plain) = (slab_temperature(&sim), peculiar(&sim).unwrap().kt);
        assert!((kt / plain - 1.0).abs() < 0.02, "{kt} vs {plain}");
        // The same disks with a step profile of ±5 in the lower and upper halves
        // (slab edges at multiples of 4σ fall on the half-height).
        let ly = sim.box_size()[1];
        let bins = ((ly / (SLAB_DIAMETERS * sim.diameters()[0])) as usize).max(1);
        let h = ly / bins as f64;
        let positions = sim.positions();
        let velocities = positions
            .iter()
            .zip(sim.velocities())
            .map(|(p, v)| {
                let k = ((p[1] / h) as usize).min(bins - 1);
                [v[0] + if k < bins / 2 { -5.0 } else { 5.0 }, v[1]]
            })
            .collect();
        let state = granular::State {
            positions,
            velocities,
            diameters: None,
            masses: None,
            diameter: sim.diameters()[0],
            mass: 1.0,
        };
        let moved = Simulation::new(&Scene::given(sim.box_size(), state).walls_y(walls(5.0)));
        let kt_moved = slab_temperature(&moved.unwrap());
        assert!((kt_moved - kt).abs() < 1e-9 * kt, "{kt_moved} vs {kt}");
    }
}
