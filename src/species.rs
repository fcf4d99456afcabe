//! What the disks are made of: sizes and masses, specialised at compile time.
//!
//! The event loop is generic over [`Species`], so a monodisperse scene is
//! compiled with constants folded in (no per-disk lookups, unit mass weights),
//! and only a polydisperse scene pays for per-disk radii and masses.

use crate::real::Real;
use alloc::vec::Vec;

/// Per-pair geometry and mass weights, inlined into the hot loop.
pub(crate) trait Species: Clone {
    /// Squared contact distance ((σᵢ + σⱼ)/2)², in the state's arithmetic.
    fn contact2<R: Real>(&self, i: usize, j: usize) -> R;
    /// Velocity-change weights `(wᵢ, wⱼ)` = (2mⱼ/(mᵢ+mⱼ), 2mᵢ/(mᵢ+mⱼ)); (1, 1) for equal masses.
    fn weights(&self, i: usize, j: usize) -> (f64, f64);
    /// Whether all masses are equal (so weights are exactly 1 and may be skipped).
    const EQUAL_MASSES: bool;
    /// Mass of disk i.
    fn mass(&self, i: usize) -> f64;
    /// Diameter of disk i.
    fn diameter(&self, i: usize) -> f64;
    /// The largest diameter (sets the cell size).
    fn max_diameter(&self) -> f64;
    /// Moves disk k's data to slot `slot_of[k]`.
    fn permute(&mut self, slot_of: &[u32], done: &mut [u64]);
    /// Heap bytes of per-disk data.
    fn heap_bytes(&self) -> usize;
}

/// All disks alike: one diameter, one mass.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Mono {
    pub sigma: f64,
    pub mass: f64,
}

impl Mono {
    pub fn new(sigma: f64, mass: f64) -> Self {
        Mono { sigma, mass }
    }
}

impl Species for Mono {
    #[inline(always)]
    fn contact2<R: Real>(&self, _: usize, _: usize) -> R {
        // σ² in the state's own precision (a multiplication the loop hoists).
        let s = R::from_f64(self.sigma);
        s * s
    }
    #[inline(always)]
    fn weights(&self, _: usize, _: usize) -> (f64, f64) {
        (1.0, 1.0)
    }
    const EQUAL_MASSES: bool = true;
    #[inline(always)]
    fn mass(&self, _: usize) -> f64 {
        self.mass
    }
    #[inline(always)]
    fn diameter(&self, _: usize) -> f64 {
        self.sigma
    }
    fn max_diameter(&self) -> f64 {
        self.sigma
    }
    fn permute(&mut self, _: &[u32], _: &mut [u64]) {}
    fn heap_bytes(&self) -> usize {
        0
    }
}

/// A mixture: per-disk diameters and masses.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Poly {
    /// Radii (a diameter is exactly twice its radius: scaling by 2 is exact).
    pub radius: Vec<f64>,
    pub mass: Vec<f64>,
    pub max_diameter: f64,
}

impl Poly {
    pub fn new(diameter: Vec<f64>, mass: Vec<f64>) -> Self {
        let radius = diameter.iter().map(|d| 0.5 * d).collect();
        let max_diameter = diameter.iter().copied().fold(0.0, f64::max);
        Poly {
            radius,
            mass,
            max_diameter,
        }
    }
}

impl Species for Poly {
    #[inline(always)]
    fn contact2<R: Real>(&self, i: usize, j: usize) -> R {
        let s = R::from_f64(self.radius[i]) + R::from_f64(self.radius[j]);
        s * s
    }
    #[inline(always)]
    fn weights(&self, i: usize, j: usize) -> (f64, f64) {
        let (mi, mj) = (self.mass[i], self.mass[j]);
        let inv = 2.0 / (mi + mj);
        (mj * inv, mi * inv)
    }
    const EQUAL_MASSES: bool = false;
    #[inline(always)]
    fn mass(&self, i: usize) -> f64 {
        self.mass[i]
    }
    #[inline(always)]
    fn diameter(&self, i: usize) -> f64 {
        2.0 * self.radius[i]
    }
    fn max_diameter(&self) -> f64 {
        self.max_diameter
    }
    fn permute(&mut self, slot_of: &[u32], done: &mut [u64]) {
        crate::slots::permute_in_place(&mut self.radius, slot_of, done);
        crate::slots::permute_in_place(&mut self.mass, slot_of, done);
    }
    fn heap_bytes(&self) -> usize {
        (self.radius.len() + self.mass.len()) * 8
    }
}
