//! Static structure: the radial distribution function g(r) (2D normalisation) and
//! the static structure factor S(k) on the box's reciprocal lattice.

use super::disks::Disks;
use super::error::{check, ObserveError};
use super::numeric::polyfit_at;
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

/// g(r) accumulated over one or more configurations.
///
/// Pairs at minimum-image distance d = sqrt(dx·dx + dy·dy) (across a sliding
/// Lees–Edwards boundary that of [`Disks::displacement`]: the box still tiles the
/// plane, so the normalisation holds unchanged) with r_min ≤ d and
/// d² < r_max² fall in bin `⌊(d − r_min) / Δr⌋` (capped at the last bin),
/// Δr = (r_max − r_min)/bins. The 2D normalisation divides the pair count of a bin
/// by its ideal-gas expectation Σ_snapshots N(N − 1)/(2A) · π(r_{k+1}² − r_k²), so
/// g → 1 at large r for any N.
///
/// Sample configurations at fixed times (`advance_to`), not right after
/// `advance_collisions`: that call stops at a collision, with one pair exactly at
/// contact, which adds one pair per snapshot to the first bin (a bias of about
/// +10 % there for N = 2000 at ν = 0.1, 0.01σ bins).
#[derive(Clone, Debug, PartialEq)]
pub struct RadialDistribution {
    /// Lower edge of the first bin.
    pub r_min: f64,
    /// Upper edge of the last bin (below half the smaller box side).
    pub r_max: f64,
    /// Unordered pairs per bin, summed over the configurations added.
    pub pair_counts: Vec<u64>,
    /// Configurations added.
    pub snapshots: u64,
    /// Σ N(N − 1) / (2A) over the configurations added.
    pair_density: f64,
}

impl RadialDistribution {
    /// An empty accumulator for bins of equal width over [r_min, r_max).
    pub fn new(r_min: f64, r_max: f64, bins: usize) -> Result<RadialDistribution, ObserveError> {
        check("r_min", r_min, r_min >= 0.0, "finite, >= 0")?;
        check("r_max", r_max, r_max > r_min, "finite, > r_min")?;
        if bins == 0 {
            return Err(ObserveError::Empty { what: "bins" });
        }
        super::error::within("bins", bins as u64, super::MAX_BINS)?;
        Ok(RadialDistribution {
            r_min,
            r_max,
            pair_counts: super::error::zeroed(bins, "the g(r) bins")?,
            snapshots: 0,
            pair_density: 0.0,
        })
    }

    /// Number of bins.
    pub fn bins(&self) -> usize {
        self.pair_counts.len()
    }

    /// Bin width Δr.
    pub fn width(&self) -> f64 {
        (self.r_max - self.r_min) / self.bins() as f64
    }

    /// Lower edge of bin k.
    pub fn edge(&self, k: usize) -> f64 {
        self.r_min + k as f64 * self.width()
    }

    /// Bin centres.
    pub fn centres(&self) -> Vec<f64> {
        (0..self.bins())
            .map(|k| self.r_min + (k as f64 + 0.5) * self.width())
            .collect()
    }

    /// [`new`](Self::new) for configurations in a box of sides `box_size`: r_max
    /// below half its smaller side, as [`add`](Self::add) requires.
    pub fn for_box(
        box_size: [f64; 2],
        r_min: f64,
        r_max: f64,
        bins: usize,
    ) -> Result<RadialDistribution, ObserveError> {
        let g = RadialDistribution::new(r_min, r_max, bins)?;
        super::disks::check_range_in(box_size, "g(r) range r_max", r_max)?;
        Ok(g)
    }

    /// Whether configurations in a box of sides `box_size` with these `periodic`
    /// axes can be added: the one check of [`add`](Self::add), also behind a size
    /// query that measures nothing ([`sim::radial_distribution_bins`](super::sim::radial_distribution_bins)).
    pub(crate) fn check_geometry(
        &self,
        box_size: [f64; 2],
        periodic: [bool; 2],
    ) -> Result<(), ObserveError> {
        // Its normalisation assumes every shell lies in the box: no walls.
        if periodic != [true, true] {
            return Err(ObserveError::NotPeriodic { boundary: "walls" });
        }
        super::disks::check_range_in(box_size, "g(r) range r_max", self.r_max)
    }

    /// Adds the pairs of one configuration (O(N) with a cell list). r_max must be
    /// below half its smaller box side.
    pub fn add(&mut self, disks: &Disks<'_>) -> Result<(), ObserveError> {
        self.check_geometry(disks.box_size(), disks.periodic)?;
        let n = disks.n();
        let spacing = crate::math::sqrt(disks.area() / n as f64);
        let k = libm::round(self.r_max / spacing).clamp(1.0, 4.0) as usize;
        let cells = disks.cells(self.r_max, k)?;
        let (r_min, r_max2) = (self.r_min, self.r_max * self.r_max);
        let dr = self.width();
        let last = self.bins() - 1;
        let counts = &mut self.pair_counts;
        cells.for_each_pair(|_, _, dx, dy, _, _| {
            let d2 = dx * dx + dy * dy;
            if d2 < r_max2 {
                let d = crate::math::sqrt(d2);
                if d >= r_min {
                    let b = ((d - r_min) / dr) as usize;
                    counts[if b > last { last } else { b }] += 1;
                }
            }
        });
        self.snapshots += 1;
        self.pair_density += n as f64 * (n as f64 - 1.0) / (2.0 * disks.area());
        Ok(())
    }

    /// Pools another accumulator with the same bins (e.g. batches of one run, or
    /// independent runs) into this one.
    pub fn merge(&mut self, other: &RadialDistribution) -> Result<(), ObserveError> {
        if other.r_min != self.r_min || other.r_max != self.r_max || other.bins() != self.bins() {
            return Err(ObserveError::InvalidParameter {
                name: "bins of the merged g(r)",
                value: other.r_max,
                allowed: "the same r_min, r_max and number of bins",
            });
        }
        for (a, b) in self.pair_counts.iter_mut().zip(&other.pair_counts) {
            *a += b;
        }
        self.snapshots += other.snapshots;
        self.pair_density += other.pair_density;
        Ok(())
    }

    /// g(r) per bin (zeros before any configuration is added).
    pub fn g(&self) -> Vec<f64> {
        (0..self.bins())
            .map(|k| {
                let (a, b) = (self.edge(k), self.edge(k + 1));
                let ideal = self.pair_density * PI * (b * b - a * a);
                if ideal > 0.0 {
                    self.pair_counts[k] as f64 / ideal
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The contact value g(σ⁺): a least-squares quadratic through the bins whose
    /// centres lie in [r_contact, r_contact + fit_width], evaluated at r_contact
    /// (a straight line if only 2 bins qualify). With r_min = σ the first bin
    /// starts at contact. Needs ≥ 2 bins in the window.
    pub fn contact_value(&self, r_contact: f64, fit_width: f64) -> Result<f64, ObserveError> {
        check("r_contact", r_contact, r_contact >= 0.0, "finite, >= 0")?;
        check("fit_width", fit_width, fit_width > 0.0, "finite, > 0")?;
        let g = self.g();
        let (xs, ys): (Vec<f64>, Vec<f64>) = self
            .centres()
            .into_iter()
            .zip(g)
            .filter(|&(r, _)| r >= r_contact && r <= r_contact + fit_width)
            .unzip();
        if xs.len() < 2 {
            return Err(ObserveError::Empty {
                what: "bins in the contact fit window",
            });
        }
        let deg = if xs.len() >= 4 { 2 } else { 1 };
        polyfit_at(&xs, &ys, deg, r_contact).ok_or(ObserveError::Empty {
            what: "a solvable contact fit",
        })
    }
}

/// g(r) of one configuration; see [`RadialDistribution`].
pub fn radial_distribution(
    disks: &Disks<'_>,
    r_min: f64,
    r_max: f64,
    bins: usize,
) -> Result<RadialDistribution, ObserveError> {
    let mut g = RadialDistribution::new(r_min, r_max, bins)?;
    g.add(disks)?;
    Ok(g)
}

/// One wave vector of the structure factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkPoint {
    /// Reciprocal-lattice indices (n_x, n_y).
    pub n: [i32; 2],
    /// k = 2π (n_x / Lx, n_y / Ly).
    pub k: [f64; 2],
    /// |k|.
    pub k_abs: f64,
    /// S(k) = |Σ_j exp(i k·r_j)|² / N.
    pub s: f64,
}

/// Most wave vectors [`structure_factor`] evaluates in one call.
pub const MAX_WAVE_VECTORS: usize = 1 << 20;

fn too_many_wave_vectors(k_max: f64) -> ObserveError {
    ObserveError::InvalidParameter {
        name: "k_max",
        value: k_max,
        allowed: "a wavenumber with at most 1048576 wave vectors 0 < |k| <= k_max",
    }
}

/// The static structure factor S(k) = |Σ_j exp(i k·r_j)|² / N at every wave
/// vector of the box's reciprocal lattice, k = 2π (n_x / Lx, n_y / Ly), with
/// 0 < |k| ≤ k_max, one of each ±k pair (n_x > 0, or n_x = 0 and n_y > 0).
/// O(N·K): per disk, the powers exp(i q n x) of the per-axis phases (libm
/// cos/sin, refreshed every 16 powers, complex products in between: error
/// ≲ 10⁻¹⁵), then one complex product per wave vector. Sorted by |k|, then n.
///
/// Refuses walls ([`ObserveError::NotPeriodic`]) and a sliding Lees–Edwards boundary
/// ([`ObserveError::Sheared`]): a sheared box's reciprocal lattice follows its
/// offset, k = 2π (n_x / Lx, (n_y − n_x δ / Lx) / Ly), so it changes with time.
pub fn structure_factor(disks: &Disks<'_>, k_max: f64) -> Result<Vec<SkPoint>, ObserveError> {
    // Its wave vectors are those of the periodic box.
    disks.require_periodic()?;
    disks.require_unsheared(
        "S(k)",
        "the wave vectors of a sheared box are those of its image lattice, spanned by \
         (Lx, 0) and (delta, Ly): k = 2 pi (n_x / Lx, (n_y - n_x delta / Lx) / Ly), which \
         move with the offset, that is with time",
    )?;
    let [lx, ly] = disks.box_size();
    let (qx, qy) = (2.0 * PI / lx, 2.0 * PI / ly);
    check(
        "k_max",
        k_max,
        k_max >= qx.min(qy),
        "finite, >= 2*pi / (longer box side)",
    )?;
    // The half-plane's bounding rectangle holds about 4 × the wave vectors within
    // k_max; refusing it in floating point first keeps the integers below from
    // overflowing for any k_max.
    let rect = (k_max / qx + 2.0) * (2.0 * (k_max / qy) + 3.0);
    if !(rect <= 4.0 * MAX_WAVE_VECTORS as f64) {
        return Err(too_many_wave_vectors(k_max));
    }
    // One more than k_max/q rounds to: the |k| ≤ k_max test decides.
    let nx_max = libm::floor(k_max / qx) as i64 + 1;
    let ny_max = libm::floor(k_max / qy) as i64 + 1;
    // Wave vectors row by row: for each n_x the n_y with |k| ≤ k_max form one
    // contiguous range (n_y ≥ 1 on the row n_x = 0, the other half of ±k).
    let inside = |nx: i64, ny: i64| {
        let k = [nx as f64 * qx, ny as f64 * qy];
        k[0] * k[0] + k[1] * k[1] <= k_max * k_max
    };
    let mut rows: Vec<(usize, i64, usize)> = Vec::new(); // (n_x, first n_y, count)
    let mut total = 0usize;
    for nx in 0..=nx_max {
        let mut m = -1;
        while m < ny_max && inside(nx, m + 1) {
            m += 1;
        }
        let (lo, count) = if nx == 0 {
            (1, m.max(0) as usize)
        } else if m >= 0 {
            (-m, (2 * m + 1) as usize)
        } else {
            (0, 0)
        };
        if count > 0 {
            rows.push((nx as usize, lo, count));
            total += count;
        }
    }
    if total > MAX_WAVE_VECTORS {
        return Err(too_many_wave_vectors(k_max));
    }
    let (nxm, nym) = (nx_max as usize, ny_max as usize);
    let mut ex = vec![(0.0, 0.0); nxm + 1];
    // exp(i q_y n_y y) for n_y = −ny_max..=ny_max, split in cos and sin arrays.
    let mut cy = vec![0.0f64; 2 * nym + 1];
    let mut sy = vec![0.0f64; 2 * nym + 1];
    let mut ey = vec![(0.0, 0.0); nym + 1];
    let mut re = vec![0.0f64; total];
    let mut im = vec![0.0f64; total];
    for p in disks.positions() {
        powers(qx * p[0], &mut ex);
        powers(qy * p[1], &mut ey);
        for (m, &(c, s)) in ey.iter().enumerate() {
            cy[nym + m] = c;
            sy[nym + m] = s;
            cy[nym - m] = c;
            sy[nym - m] = -s;
        }
        let mut j = 0;
        for &(nx, lo, count) in &rows {
            let (ac, as_) = ex[nx];
            let from = (lo + nym as i64) as usize;
            let (c, s) = (&cy[from..from + count], &sy[from..from + count]);
            let (r, i) = (&mut re[j..j + count], &mut im[j..j + count]);
            for t in 0..count {
                r[t] += ac * c[t] - as_ * s[t];
                i[t] += ac * s[t] + as_ * c[t];
            }
            j += count;
        }
    }
    let n = disks.n() as f64;
    let mut ks: Vec<SkPoint> = Vec::with_capacity(total);
    let mut j = 0;
    for &(nx, lo, count) in &rows {
        for t in 0..count {
            let ny = lo + t as i64;
            let k = [nx as f64 * qx, ny as f64 * qy];
            ks.push(SkPoint {
                n: [nx as i32, ny as i32],
                k,
                k_abs: crate::math::sqrt(k[0] * k[0] + k[1] * k[1]),
                s: (re[j] * re[j] + im[j] * im[j]) / n,
            });
            j += 1;
        }
    }
    ks.sort_by(|a, b| a.k_abs.total_cmp(&b.k_abs).then(a.n.cmp(&b.n)));
    Ok(ks)
}

/// out[m] = exp(i m φ) for m = 0, 1, …: exact cos/sin every 16th power, complex
/// products in between.
fn powers(phi: f64, out: &mut [(f64, f64)]) {
    let (s1, c1) = libm::sincos(phi);
    let mut prev = (1.0, 0.0);
    for (m, o) in out.iter_mut().enumerate() {
        let v = if m % 16 == 0 {
            let (s, c) = libm::sincos(m as f64 * phi);
            (c, s)
        } else {
            (prev.0 * c1 - prev.1 * s1, prev.0 * s1 + prev.1 * c1)
        };
        *o = v;
        prev = v;
    }
}

/// S(k) averaged over shells of |k| of width `bin_width` starting at 0:
/// (mean |k|, mean S, number of wave vectors) for each non-empty shell.
pub fn radial_average(
    points: &[SkPoint],
    bin_width: f64,
) -> Result<Vec<(f64, f64, usize)>, ObserveError> {
    check("bin_width", bin_width, bin_width > 0.0, "finite, > 0")?;
    let mut out: Vec<(f64, f64, usize)> = Vec::new();
    let mut bins: Vec<(f64, f64, usize)> = Vec::new();
    for p in points {
        let b = (p.k_abs / bin_width) as usize;
        if bins.len() <= b {
            bins.resize(b + 1, (0.0, 0.0, 0));
        }
        bins[b].0 += p.k_abs;
        bins[b].1 += p.s;
        bins[b].2 += 1;
    }
    for (k, s, c) in bins {
        if c > 0 {
            out.push((k / c as f64, s / c as f64, c));
        }
    }
    Ok(out)
}
