//! The anti-percolation function P(σ_B) of Section 5: the chance that a bullet of
//! diameter σ_B thrown at a random point of the box hits no disk.
//!
//! A bullet at p passes when every disk is at least (σ_i + σ_B)/2 away, so P is
//! exactly the fraction of the box not covered by the union of disks of radius
//! (σ_i + σ_B)/2 around the centres (the Widom insertion probability).
//! [`anti_percolation`] computes that area exactly ([`uncovered_fraction`]);
//! [`anti_percolation_mc`] throws bullets as the paper does and reports the
//! binomial standard error.

use super::cells::CellList;
use super::disks::{check_box, check_positions, Disks, PerDisk};
use super::error::{check, ObserveError};
use super::union::covered_area;
use crate::random::Random;
use alloc::vec;
use alloc::vec::Vec;

/// The paper's number of bullets per bullet size.
pub const PAPER_BULLETS: usize = 10_000;

/// Bullet diameters from 0.2σ to 8σ in steps of 0.2σ (the paper's range, 40 sizes).
/// `sigma` must be finite and > 0 ([`ObserveError::InvalidParameter`] otherwise).
pub fn paper_bullet_sizes(sigma: f64) -> Result<Vec<f64>, ObserveError> {
    check("sigma", sigma, sigma > 0.0, "finite and > 0")?;
    Ok((1..=40).map(|k| 0.2 * k as f64 * sigma).collect())
}

/// The fraction of the box [0, Lx) × [0, Ly) (periodic) not covered by the union
/// of the disks of radius `radii` around `centres`, exact to rounding (arc
/// integration, O(N) with a cell list; see the module `union`). Centres may
/// coincide and disks overlap freely; the result is clamped to [0, 1].
///
/// Every diameter 2ρ_i must be below half the smaller box side.
pub fn uncovered_fraction<'a>(
    centres: &[[f64; 2]],
    box_size: [f64; 2],
    radii: impl Into<PerDisk<'a>>,
) -> Result<f64, ObserveError> {
    let radii = radii.into();
    check_box(box_size)?;
    check_positions(centres, box_size)?;
    radii.validate("radius", centres.len(), |r| r > 0.0)?;
    let r_max = radii.max();
    let limit = 0.5 * box_size[0].min(box_size[1]);
    if 2.0 * r_max >= limit {
        return Err(ObserveError::RangeTooLarge {
            what: "the largest covering disk's diameter (for P(sigma_B): sigma_max + sigma_b)",
            value: 2.0 * r_max,
            limit,
        });
    }
    let n = centres.len();
    let spacing = crate::math::sqrt(box_size[0] * box_size[1] / n as f64);
    let k = libm::round(2.0 * r_max / spacing).clamp(1.0, 4.0) as usize;
    let cells = CellList::new(centres, box_size, 2.0 * r_max, k)?;
    let area = covered_area(&cells, box_size, |i| radii.get(i));
    let p = 1.0 - area / (box_size[0] * box_size[1]);
    Ok(p.clamp(0.0, 1.0))
}

/// Exact P(σ_B): the uncovered fraction for radii (σ_i + σ_B)/2. No Monte Carlo
/// noise: resolves values far below 1/√(bullets). σ_B must be finite and ≥ 0
/// (σ_B = 0 gives 1 − ν for non-overlapping disks), and σ_max + σ_B below half
/// the smaller box side. Refuses walls ([`ObserveError::NotPeriodic`]) and a
/// sliding boundary ([`ObserveError::Sheared`]); [`anti_percolation_mc`] takes both.
pub fn anti_percolation(disks: &Disks<'_>, sigma_b: f64) -> Result<f64, ObserveError> {
    // The exact area is integrated over the torus; between walls the Monte Carlo
    // estimate ([`anti_percolation_mc`]) applies.
    disks.require_periodic()?;
    disks.require_unsheared(
        "the exact P(sigma_B)",
        "its union area is integrated over the images of a torus whose images are not \
         offset (the Monte Carlo estimate takes a sliding boundary)",
    )?;
    check("sigma_b", sigma_b, sigma_b >= 0.0, "finite, >= 0")?;
    let d = disks.diameters();
    match d {
        PerDisk::All(s) => {
            uncovered_fraction(disks.positions(), disks.box_size(), 0.5 * (s + sigma_b))
        }
        PerDisk::Each(s) => {
            let r: Vec<f64> = s.iter().map(|s| 0.5 * (s + sigma_b)).collect();
            uncovered_fraction(disks.positions(), disks.box_size(), &r[..])
        }
    }
}

/// Exact P(σ_B) for several bullet sizes (e.g. [`paper_bullet_sizes`]).
pub fn anti_percolation_curve(
    disks: &Disks<'_>,
    sigma_b: &[f64],
) -> Result<Vec<f64>, ObserveError> {
    sigma_b
        .iter()
        .map(|&s| anti_percolation(disks, s))
        .collect()
}

/// `count` points uniform in [0, Lx) × [0, Ly) from the crate's seeded ChaCha20
/// stream (53 random bits per coordinate, x then y for each point): the bullets of
/// [`anti_percolation_mc`], and a Poisson (ideal-gas) configuration for tests.
pub fn uniform_points(
    box_size: [f64; 2],
    count: usize,
    seed: u64,
) -> Result<Vec<[f64; 2]>, ObserveError> {
    check_box(box_size)?;
    let mut points = Vec::new();
    points
        .try_reserve_exact(count)
        .map_err(|_| ObserveError::OutOfMemory {
            what: "the uniform points",
            bytes: (count as u64).saturating_mul(16),
        })?;
    let mut r = Random::new(seed);
    let mut unit = move |l: f64| {
        let x = (r.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0) * l;
        if x < l {
            x
        } else {
            super::disks::f64_below(l)
        }
    };
    points.extend((0..count).map(|_| {
        let x = unit(box_size[0]);
        let y = unit(box_size[1]);
        [x, y]
    }));
    Ok(points)
}

/// How many of the `bullets` (points inside the box) pass, for each bullet
/// diameter in `sigma_b`. A bullet at p passes a size σ_B when
/// `min_i (|p − c_i| − σ_i/2) ≥ σ_B/2` (touching is passing), |p − c_i| the
/// minimum-image distance `sqrt(dx·dx + dy·dy)` ([`Disks::displacement`]: plain
/// across walls, through the slid images across a sliding boundary). All sizes
/// share the bullets.
pub fn count_passing(
    disks: &Disks<'_>,
    sigma_b: &[f64],
    bullets: &[[f64; 2]],
) -> Result<Vec<u64>, ObserveError> {
    if sigma_b.is_empty() {
        return Err(ObserveError::Empty { what: "sigma_b" });
    }
    for &s in sigma_b {
        check("sigma_b", s, s >= 0.0, "finite, >= 0")?;
    }
    if !bullets.is_empty() {
        check_positions(bullets, disks.box_size())?;
    }
    let sb_max = sigma_b.iter().copied().fold(0.0, f64::max);
    let reach = 0.5 * (disks.max_diameter() + sb_max);
    disks.check_range("bullet reach (sigma + sigma_b)/2", reach)?;
    let spacing = crate::math::sqrt(disks.area() / disks.n() as f64);
    let k = libm::round(reach / spacing).clamp(1.0, 4.0) as usize;
    let cells = disks.cells(reach, k)?;
    // Candidates beyond reach·(1 + 10⁻⁶) cannot decide any size (their gap exceeds
    // σ_B,max/2 by far more than rounding), so skipping them changes no count.
    let reach2 = (reach * (1.0 + 1e-6)) * (reach * (1.0 + 1e-6));
    let mut passed = vec![0u64; sigma_b.len()];
    let d = disks.diameters();
    for &p in bullets {
        // h = the largest bullet radius that fits at p (∞ if no disk within reach).
        let mut h = f64::INFINITY;
        cells.for_each_near(p, |b, dx, dy| {
            let d2 = dx * dx + dy * dy;
            if d2 < reach2 {
                let g = crate::math::sqrt(d2) - 0.5 * d.get(cells.index(b));
                if g < h {
                    h = g;
                }
            }
        });
        for (k, &s) in sigma_b.iter().enumerate() {
            passed[k] += (h >= 0.5 * s) as u64;
        }
    }
    Ok(passed)
}

/// A Monte Carlo estimate of P(σ_B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct McEstimate {
    /// Bullet diameter σ_B.
    pub sigma_b: f64,
    /// Bullets that passed.
    pub passed: u64,
    /// Bullets thrown.
    pub bullets: u64,
    /// The estimate passed / bullets.
    pub p: f64,
    /// Its binomial standard error √(p(1 − p)/bullets) (0 when p is 0 or 1: use
    /// the exact method there).
    pub std_error: f64,
}

/// Settings of the paper's Monte Carlo method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MonteCarlo {
    /// Bullets per size (default 10000, the paper's).
    pub bullets: usize,
    /// Seed of the bullet stream (default 0).
    pub seed: u64,
}

impl Default for MonteCarlo {
    fn default() -> Self {
        MonteCarlo {
            bullets: PAPER_BULLETS,
            seed: 0,
        }
    }
}

/// The paper's Monte Carlo P(σ_B): `mc.bullets` bullets at uniform random points
/// ([`uniform_points`] with `mc.seed`), the same points for every size, so the
/// curve is monotone. Deterministic for a given seed.
pub fn anti_percolation_mc(
    disks: &Disks<'_>,
    sigma_b: &[f64],
    mc: MonteCarlo,
) -> Result<Vec<McEstimate>, ObserveError> {
    if mc.bullets == 0 {
        return Err(ObserveError::Empty { what: "bullets" });
    }
    super::error::within("bullets", mc.bullets as u64, super::item_limit(disks.n()))?;
    let bullets = uniform_points(disks.box_size(), mc.bullets, mc.seed)?;
    let passed = count_passing(disks, sigma_b, &bullets)?;
    let m = mc.bullets as u64;
    Ok(sigma_b
        .iter()
        .zip(passed)
        .map(|(&s, k)| {
            let p = k as f64 / m as f64;
            McEstimate {
                sigma_b: s,
                passed: k,
                bullets: m,
                p,
                std_error: crate::math::sqrt(p * (1.0 - p) / m as f64),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NaN or a negative σ gives no sizes (it gave NaN and negative diameters).
    #[test]
    fn bullet_sizes_need_a_diameter() {
        for bad in [f64::NAN, -1.0, 0.0, f64::INFINITY] {
            assert!(matches!(
                paper_bullet_sizes(bad),
                Err(ObserveError::InvalidParameter { name: "sigma", .. })
            ));
        }
        let s = paper_bullet_sizes(0.5).unwrap();
        assert_eq!((s.len(), s[0], s[39]), (40, 0.2 * 0.5, 8.0 * 0.5));
    }
}
