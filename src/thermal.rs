//! The thermal start: Maxwellian velocities and spins at temperature kT, drawn from
//! the scene's seed. The draws, their order and every sum are pinned by the goldens,
//! so the passes below are arranged for memory traffic without changing one value:
//! at 10⁸ disks each pass over the records moves 6.4 GB.

use crate::engine::Disk;
use crate::math::sqrt;
use crate::random::Random;
use alloc::vec::Vec;

/// Maxwellian velocities, drawn disk by disk while the records are made
/// ([`draw`](Self::draw)), then settled over the records ([`settle`](Self::settle)):
/// total momentum removed (twice: the second removes what rounding left of the
/// first), rescaled so that Σ m v² / (2 (N − 1)) = kT exactly to rounding.
pub(crate) struct Maxwellian {
    rng: Random,
    kt: f64,
    px: f64,
    py: f64,
}

impl Maxwellian {
    pub fn new(kt: f64, seed: u64) -> Maxwellian {
        Maxwellian {
            rng: Random::new(seed),
            kt,
            px: 0.0,
            py: 0.0,
        }
    }

    /// The next disk's velocity (disks in index order), of mass `m`.
    #[inline]
    pub fn draw(&mut self, m: f64) -> (f64, f64) {
        let (a, b) = self.rng.gaussian_pair();
        let s = sqrt(self.kt / m);
        let (vx, vy) = (a * s, b * s);
        self.px += m * vx;
        self.py += m * vy;
        (vx, vy)
    }

    /// Removes the momentum and rescales, in at most three passes over the records,
    /// each sum taken in the pass that writes its terms; returns Σ v² of the final
    /// velocities, in index order (the engine's first time scale).
    pub fn settle(self, disks: &mut [Disk<f64>], mass: impl Fn(usize) -> f64) -> f64 {
        let n = disks.len();
        let total_mass: f64 = (0..n).map(&mass).sum();
        let (ux, uy) = (self.px / total_mass, self.py / total_mass);
        let (mut px, mut py) = (0.0, 0.0);
        for (i, d) in disks.iter_mut().enumerate() {
            d.vx -= ux;
            d.vy -= uy;
            let m = mass(i);
            px += m * d.vx;
            py += m * d.vy;
        }
        let (ux, uy) = (px / total_mass, py / total_mass);
        let (mut twice_e, mut v2) = (0.0, 0.0);
        for (i, d) in disks.iter_mut().enumerate() {
            d.vx -= ux;
            d.vy -= uy;
            twice_e += mass(i) * (d.vx * d.vx + d.vy * d.vy);
            v2 += d.vx * d.vx + d.vy * d.vy;
        }
        if n < 2 {
            (disks[0].vx, disks[0].vy) = (0.0, 0.0);
            return 0.0;
        }
        let kt_now = twice_e / (2.0 * (n - 1) as f64);
        if kt_now > 0.0 {
            let s = sqrt(self.kt / kt_now);
            v2 = 0.0;
            for d in disks.iter_mut() {
                d.vx *= s;
                d.vy *= s;
                v2 += d.vx * d.vx + d.vy * d.vy;
            }
        }
        v2
    }
}

/// Angular velocities at temperature kT: ω_i Gaussian with ⟨I_i ω_i²⟩ = kT, rescaled so
/// that Σ I ω² / N is kT exactly. Drawn from the velocity seed's own stream (a salted
/// seed), so the translational start is the smooth scene's.
pub(crate) fn thermal_spins(inertia: &[f64], kt: f64, seed: u64) -> Vec<f64> {
    let mut rng = Random::new(seed ^ 0x7370_696e_7370_696e);
    let n = inertia.len();
    let mut w = Vec::with_capacity(n);
    while w.len() < n {
        let (a, b) = rng.gaussian_pair();
        for g in [a, b] {
            if w.len() < n {
                w.push(g * sqrt(kt / inertia[w.len()]));
            }
        }
    }
    let twice_e: f64 = w.iter().zip(inertia).map(|(w, i)| i * w * w).sum();
    if twice_e > 0.0 {
        let s = sqrt(kt * n as f64 / twice_e);
        for x in w.iter_mut() {
            *x *= s;
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The velocities' arithmetic as it was first written, seven sweeps over copies:
    /// the fused passes must give its bits.
    fn seven_sweeps(n: usize, mass: impl Fn(usize) -> f64, kt: f64, seed: u64) -> Vec<[f64; 2]> {
        let mut rng = Random::new(seed);
        let mut v: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let (a, b) = rng.gaussian_pair();
                let s = sqrt(kt / mass(i));
                [a * s, b * s]
            })
            .collect();
        let total_mass: f64 = (0..n).map(&mass).sum();
        for _ in 0..2 {
            let px: f64 = v.iter().enumerate().map(|(i, v)| mass(i) * v[0]).sum();
            let py: f64 = v.iter().enumerate().map(|(i, v)| mass(i) * v[1]).sum();
            let (ux, uy) = (px / total_mass, py / total_mass);
            for v in v.iter_mut() {
                v[0] -= ux;
                v[1] -= uy;
            }
        }
        if n < 2 {
            return vec![[0.0; 2]; n];
        }
        let twice_e: f64 = v
            .iter()
            .enumerate()
            .map(|(i, v)| mass(i) * (v[0] * v[0] + v[1] * v[1]))
            .sum();
        let kt_now = twice_e / (2.0 * (n - 1) as f64);
        if kt_now > 0.0 {
            let s = sqrt(kt / kt_now);
            for v in v.iter_mut() {
                v[0] *= s;
                v[1] *= s;
            }
        }
        v
    }

    fn fused(n: usize, mass: impl Fn(usize) -> f64, kt: f64, seed: u64) -> (Vec<[f64; 2]>, f64) {
        let mut draw = Maxwellian::new(kt, seed);
        let mut disks: Vec<Disk<f64>> = (0..n)
            .map(|i| {
                let (vx, vy) = draw.draw(mass(i));
                Disk::at_rest(0.0, 0.0, vx, vy)
            })
            .collect();
        let v2 = draw.settle(&mut disks, &mass);
        (disks.iter().map(|d| [d.vx, d.vy]).collect(), v2)
    }

    #[test]
    fn the_fused_passes_give_the_seven_sweeps_bits() {
        let poly = |i: usize| 0.5 + (i % 7) as f64 * 0.25;
        for (n, kt, seed) in [
            (1, 1.0, 3),
            (2, 1.0, 4),
            (1000, 1.0, 2007),
            (999, 0.37, 11),
            (50, 0.0, 5),
        ] {
            for mono in [true, false] {
                let mass = |i: usize| if mono { 1.0 } else { poly(i) };
                let want = seven_sweeps(n, mass, kt, seed);
                let (got, v2) = fused(n, mass, kt, seed);
                let bits =
                    |v: &[[f64; 2]]| v.iter().map(|v| v.map(f64::to_bits)).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "n {n} kt {kt} mono {mono}");
                let sum: f64 = want.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum();
                assert_eq!(v2.to_bits(), sum.to_bits(), "n {n} kt {kt} mono {mono}");
            }
        }
    }
}
