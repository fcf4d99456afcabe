//! The nearest-neighbourhood density n(ρ*) of Section 4: around every disk a
//! circular box of radius R = ασ; the histogram of how many disk centres the boxes
//! hold, and the same converted to the reduced density ρ* = count·σ² / (πR²).

use super::disks::Disks;
use super::error::{check, ObserveError};
use alloc::vec;
use alloc::vec::Vec;

/// Whether a disk counts itself. The paper centres the box on the disk (Fig. 2)
/// and its homogeneous peaks (ρ* = 0.258, 0.252, 0.251 for α = 4, 7, 10 at
/// ρ* = 0.25) match `Counted`: the mean count is then nπR² + S(0) with the
/// fluid's S(0) ≈ 0.43, while `NotCounted` would put the peaks near 0.239.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CentralDisk {
    /// The central disk is one of the disks in its own box (the paper's convention).
    Counted,
    /// Only the other disks are counted.
    NotCounted,
}

/// Per-disk neighbourhood counts for one α.
#[derive(Clone, Debug, PartialEq)]
pub struct Neighbourhood {
    /// α, the box radius in diameters.
    pub alpha: f64,
    /// The convention used.
    pub central: CentralDisk,
    /// For each disk i, the number of centres j ≠ i with |r_ij| < α σ_i (strictly),
    /// plus one for `CentralDisk::Counted`.
    pub counts: Vec<u32>,
}

impl Neighbourhood {
    /// The histogram: entry k is the number of boxes holding k disks (the paper's
    /// Fig. 3, upper panel). Its length is the largest count plus one.
    pub fn histogram(&self) -> Vec<u64> {
        let max = self.counts.iter().copied().max().unwrap_or(0) as usize;
        let mut h = vec![0u64; max + 1];
        for &c in &self.counts {
            h[c as usize] += 1;
        }
        h
    }

    /// A count converted to the paper's reduced density: ρ* = k σ² / (π R²) = k / (π α²)
    /// (σ the diameter of the disk at the centre of the box).
    pub fn density(&self, count: u32) -> f64 {
        count as f64 / (core::f64::consts::PI * self.alpha * self.alpha)
    }

    /// The histogram against density: (ρ*_k, number of boxes) for k = 0..=max (the
    /// paper's Fig. 3, lower panel).
    pub fn density_histogram(&self) -> Vec<(f64, u64)> {
        self.histogram()
            .into_iter()
            .enumerate()
            .map(|(k, h)| (self.density(k as u32), h))
            .collect()
    }

    /// Mean count per box.
    pub fn mean_count(&self) -> f64 {
        self.counts.iter().map(|&c| c as f64).sum::<f64>() / self.counts.len() as f64
    }

    /// Mean density per box, ⟨k⟩ / (π α²).
    pub fn mean_density(&self) -> f64 {
        self.mean_count() / (core::f64::consts::PI * self.alpha * self.alpha)
    }

    /// Variance of the count per box.
    pub fn count_variance(&self) -> f64 {
        let m = self.mean_count();
        self.counts
            .iter()
            .map(|&c| (c as f64 - m) * (c as f64 - m))
            .sum::<f64>()
            / self.counts.len() as f64
    }
}

/// Neighbourhood counts of every disk within R_i = α σ_i, periodic images
/// included (the slid images across a sliding boundary, none across a wall), in
/// O(N) with a cell list.
///
/// α must be finite and > 0, and the largest R below half the smaller box side
/// (otherwise a box would meet two images of one disk): [`ObserveError::RangeTooLarge`].
pub fn neighbourhood(
    disks: &Disks<'_>,
    alpha: f64,
    central: CentralDisk,
) -> Result<Neighbourhood, ObserveError> {
    check("alpha", alpha, alpha > 0.0, "finite, > 0")?;
    let r_max = alpha * disks.max_diameter();
    disks.check_range("neighbourhood radius R = alpha*sigma", r_max)?;
    let n = disks.n();
    let spacing = crate::math::sqrt(disks.area() / n as f64);
    let k = libm::round(r_max / spacing).clamp(1.0, 4.0) as usize;
    let cells = disks.cells(r_max, k)?;
    let mut slot_counts = vec![0u32; n];
    let d = disks.diameters();
    match d {
        super::PerDisk::All(sigma) => {
            let r2 = (alpha * sigma) * (alpha * sigma);
            cells.for_each_pair(|a, b, dx, dy, _, _| {
                if dx * dx + dy * dy < r2 {
                    slot_counts[a] += 1;
                    slot_counts[b] += 1;
                }
            });
        }
        super::PerDisk::Each(_) => {
            cells.for_each_pair(|a, b, dx, dy, _, _| {
                let d2 = dx * dx + dy * dy;
                let ra = alpha * d.get(cells.index(a));
                let rb = alpha * d.get(cells.index(b));
                slot_counts[a] += (d2 < ra * ra) as u32;
                slot_counts[b] += (d2 < rb * rb) as u32;
            });
        }
    }
    let own = match central {
        CentralDisk::Counted => 1,
        CentralDisk::NotCounted => 0,
    };
    let mut counts = vec![0u32; n];
    for (s, &c) in slot_counts.iter().enumerate() {
        counts[cells.index(s)] = c + own;
    }
    Ok(Neighbourhood {
        alpha,
        central,
        counts,
    })
}
