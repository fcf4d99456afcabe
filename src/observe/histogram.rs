//! A fixed-width histogram.

use super::error::{within, zeroed, ObserveError};
use alloc::vec;
use alloc::vec::Vec;

/// Counts in equal bins over [lo, lo + bins·width), with the samples outside kept
/// apart so that densities stay normalised over everything that was counted.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// Lower edge of the first bin.
    pub lo: f64,
    /// Bin width.
    pub width: f64,
    /// Samples per bin.
    pub counts: Vec<u64>,
    /// Samples below `lo`.
    pub below: u64,
    /// Samples at or above the upper edge (and NaN).
    pub above: u64,
}

impl Histogram {
    /// An empty histogram of `bins` bins over [lo, hi) (hi > lo, bins > 0 assumed).
    pub fn new(lo: f64, hi: f64, bins: usize) -> Histogram {
        Histogram {
            lo,
            width: (hi - lo) / bins as f64,
            counts: vec![0; bins],
            below: 0,
            above: 0,
        }
    }

    /// [`Histogram::new`] for a caller's bin count: at most [`MAX_BINS`](super::MAX_BINS),
    /// allocated fallibly.
    pub(crate) fn checked(lo: f64, hi: f64, bins: usize) -> Result<Histogram, ObserveError> {
        if bins == 0 {
            return Err(ObserveError::Empty { what: "bins" });
        }
        within("bins", bins as u64, super::MAX_BINS)?;
        Ok(Histogram {
            lo,
            width: (hi - lo) / bins as f64,
            counts: zeroed(bins, "the histogram's bins")?,
            below: 0,
            above: 0,
        })
    }

    /// Counts one sample: bin ⌊(x − lo) / width⌋.
    #[inline]
    pub fn add(&mut self, x: f64) {
        if x < self.lo {
            self.below += 1;
            return;
        }
        let b = (x - self.lo) / self.width;
        if b < self.counts.len() as f64 {
            self.counts[b as usize] += 1;
        } else {
            self.above += 1;
        }
    }

    /// All samples counted, inside the range or not.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.below + self.above
    }

    /// Centre of bin k.
    pub fn centre(&self, k: usize) -> f64 {
        self.lo + (k as f64 + 0.5) * self.width
    }

    /// Probability density per bin: counts / (total · width).
    pub fn density(&self) -> Vec<f64> {
        let norm = self.total() as f64 * self.width;
        self.counts
            .iter()
            .map(|&c| if norm > 0.0 { c as f64 / norm } else { 0.0 })
            .collect()
    }
}
